//! Names and spans: where an object ends and a place begins, and resolving each
//! against the scene.

use super::words::{join, starts};
use super::{NotUnderstood, refuse_with};
use crate::dialogue::names::{Kind, NameError, resolve};
use crate::scene::Scene;

/// Prepositions that separate an object from a place ("the kettle | on | the island").
pub(super) const PREPS: &[&[&str]] = &[
    &["out", "of"],
    &["away", "from"],
    &["next", "to"],
    &["in"],
    &["on"],
    &["into"],
    &["onto"],
    &["inside"],
    &["at"],
    &["under"],
    &["near"],
    &["by"],
    &["to"],
    &["from"],
    &["within"],
    &["beside"],
];

/// Split at the first preposition: (before, preposition, after).
pub(super) fn split_prep<'a, 'b>(
    w: &'b [&'a str],
) -> Option<(&'b [&'a str], String, &'b [&'a str])> {
    for i in 0..w.len() {
        for p in PREPS {
            if starts(&w[i..], p) {
                return Some((&w[..i], p.join(" "), &w[i + p.len()..]));
            }
        }
    }
    None
}

pub(super) fn object_of(scene: &Scene, w: &[&str]) -> Result<usize, NotUnderstood> {
    if w.iter()
        .all(|x| matches!(*x, "it" | "them" | "that" | "this" | "the"))
    {
        return Err(refuse_with(
            "which object do you mean? Name it, e.g. 'the kettle'",
            &[],
        ));
    }
    Ok(resolve(scene, Kind::Object, &join(w))?)
}

/// Resolve a place; when the words name an object instead, say so.
pub(super) fn place_of(scene: &Scene, w: &[&str]) -> Result<usize, NotUnderstood> {
    let text = join(w);
    match resolve(scene, Kind::Receptacle, &text) {
        Ok(r) => Ok(r),
        Err(e @ NameError::Ambiguous { .. }) => Err(e.into()),
        Err(e) => match resolve(scene, Kind::Object, &text) {
            Ok(o) => Err(NotUnderstood {
                reason: format!(
                    "the {} is an object, not a place; I can keep things in or on places",
                    scene.objects[o].name
                ),
                suggestions: e.suggestions(),
            }),
            Err(_) => Err(e.into()),
        },
    }
}

/// Words that carry no name in questions and placement rules.
pub(super) const FILLER: &[&str] = &[
    "why", "is", "are", "was", "were", "does", "do", "did", "you", "put", "keep", "store", "place",
    "placed", "kept", "not", "there", "here", "go", "goes", "how", "come", "what", "about",
    "explain", "where", "would", "will", "should", "be", "been", "has", "have", "so", "end", "up",
    "ended", "instead", "rather", "than", "again", "it", "them", "now",
];

pub(super) fn content<'a>(w: &[&'a str]) -> Vec<&'a str> {
    w.iter()
        .copied()
        .filter(|x| !FILLER.contains(x) && *x != ",")
        .collect()
}
