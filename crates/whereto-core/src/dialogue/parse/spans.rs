//! Names and spans: where an object ends and a place begins, and resolving each against
//! the scene — pronouns to the object last talked about, then the lexical name matcher
//! (words, plurals, typos), then sentence-embedding similarity ("the cleaning stuff",
//! "mantelpiece"), then tags ("the fruit"). Two close candidates become a question back.

use super::reading_types::{Choice, Context, NotUnderstood, Question, Reading, refuse_with};
use super::words::{join, starts};
use crate::dialogue::intent::Intent;
use crate::dialogue::names::{Kind, NameError, by_tag, candidates, content_words, nearest};
use crate::dialogue::semantic::{object_texts, ranked, receptacle_texts};

/// Prepositions that separate an object from a place ("the kettle | on | the island").
pub(super) const PREPS: &[&[&str]] = &[
    &["out", "of"],
    &["away", "from"],
    &["next", "to"],
    &["in", "front", "of"],
    &["on", "top", "of"],
    &["in"],
    &["on"],
    &["off"],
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

/// Split at the first "together with", "with" or "alongside" (keeping one thing with
/// another): (before, the word, after).
pub(super) fn split_with<'a, 'b>(
    w: &'b [&'a str],
) -> Option<(&'b [&'a str], String, &'b [&'a str])> {
    let at = w.iter().position(|t| matches!(*t, "with" | "alongside"))?;
    let before = match w[..at].last() {
        Some(&"together") => &w[..at - 1],
        _ => &w[..at],
    };
    Some((before, w[at].to_string(), &w[at + 1..]))
}

/// What a span names.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Found {
    One(usize),
    /// Close candidates, best first: ask which.
    Either(Vec<usize>),
    No(NotUnderstood),
}

const PRONOUNS: &[&str] = &[
    "it", "them", "they", "that", "this", "the", "one", "those", "these",
];

fn entity_count(cx: &Context, kind: Kind) -> usize {
    match kind {
        Kind::Object => cx.scene.n_objects(),
        Kind::Receptacle => cx.scene.n_receptacles(),
    }
}

fn texts(cx: &Context, kind: Kind, k: usize) -> Vec<String> {
    match kind {
        Kind::Object => object_texts(cx.scene, k),
        Kind::Receptacle => receptacle_texts(cx.scene, k),
    }
}

/// Resolve by similarity: `Some` when the vectors decide (one, or close candidates).
fn by_similarity(cx: &Context, kind: Kind, text: &str) -> Option<Found> {
    let t = cx.vectors.thresholds();
    cx.vectors.get(text)?;
    // The name decides; a description with tags counts a little less (tags are shared
    // by many things: "cleaning" is the cleaner's and the tea towel's).
    let scored: Vec<(usize, f32)> = (0..entity_count(cx, kind))
        .filter_map(|k| {
            texts(cx, kind, k)
                .iter()
                .enumerate()
                .filter_map(|(n, d)| {
                    cx.vectors
                        .similarity(text, d)
                        .map(|s| if n == 0 { s } else { s - 0.1 })
                })
                .reduce(f32::max)
                .map(|s| (k, s))
        })
        .collect();
    let ranked = ranked(scored);
    let (best, top) = *ranked.first()?;
    if top < t.name_floor {
        return None;
    }
    let close: Vec<usize> = ranked
        .iter()
        .take_while(|(_, s)| top - s < t.name_margin)
        .map(|(k, _)| *k)
        .take(3)
        .collect();
    Some(if close.len() > 1 {
        Found::Either(close)
    } else {
        Found::One(best)
    })
}

/// Resolve a span to an entity of `kind`.
pub(super) fn find(cx: &Context, kind: Kind, w: &[&str]) -> Found {
    let text = join(w);
    let lexical = candidates(cx.scene, kind, &text);
    match lexical.as_slice() {
        [one] => return Found::One(*one),
        [_, _, ..] => return Found::Either(lexical),
        [] => {}
    }
    if content_words(&text).is_empty() {
        return Found::No(
            NameError::Unknown {
                kind,
                text: text.clone(),
                known: nearest(cx.scene, kind, &text, 8),
            }
            .into(),
        );
    }
    // Tags ("the fruit", "the cleaning stuff"): one tagged thing is it; several are told
    // apart by similarity when the vectors clearly prefer one, else asked about.
    let tagged = by_tag(cx.scene, kind, &text);
    match tagged.as_slice() {
        [one] => return Found::One(*one),
        [_, _, ..] => {
            return match by_similarity_among(cx, kind, &text, &tagged) {
                Some(best) => Found::One(best),
                None => Found::Either(tagged),
            };
        }
        [] => {}
    }
    if let Some(found) = by_similarity(cx, kind, &text) {
        return found;
    }
    Found::No(
        NameError::Unknown {
            kind,
            text: text.clone(),
            known: nearest(cx.scene, kind, &text, 8),
        }
        .into(),
    )
}

/// The one of `among` the vectors clearly prefer for `text` (by the name margin).
fn by_similarity_among(cx: &Context, kind: Kind, text: &str, among: &[usize]) -> Option<usize> {
    cx.vectors.get(text)?;
    let scored: Vec<(usize, f32)> = among
        .iter()
        .filter_map(|&k| {
            let name = texts(cx, kind, k).into_iter().next()?;
            cx.vectors.similarity(text, &name).map(|s| (k, s))
        })
        .collect();
    let ranked = ranked(scored);
    match ranked.as_slice() {
        [(best, a), (_, b), ..] if a - b >= cx.vectors.thresholds().name_margin => Some(*best),
        _ => None,
    }
}

/// The object a span names; pronouns ("it", "them") are the object last talked about.
pub(super) fn object_of(cx: &Context, w: &[&str]) -> Found {
    if w.iter().all(|x| PRONOUNS.contains(x)) {
        return match cx.last_object {
            Some(o) if !w.is_empty() && w.iter().any(|x| *x != "the") => Found::One(o),
            _ => Found::No(refuse_with(
                "which object do you mean? Name it, e.g. 'the kettle'",
                &[],
            )),
        };
    }
    find(cx, Kind::Object, w)
}

/// The place a span names; when the words name an object instead, say so.
pub(super) fn place_of(cx: &Context, w: &[&str]) -> Found {
    match find(cx, Kind::Receptacle, w) {
        Found::No(e) => match candidates(cx.scene, Kind::Object, &join(w)).as_slice() {
            [o] => Found::No(NotUnderstood {
                reason: format!(
                    "the {} is an object, not a place; I can keep things in or on places",
                    cx.scene.objects[*o].name
                ),
                suggestions: e.suggestions,
            }),
            _ => Found::No(e),
        },
        other => other,
    }
}

fn name(cx: &Context, kind: Kind, k: usize) -> String {
    match kind {
        Kind::Object => cx.scene.objects[k].name.clone(),
        Kind::Receptacle => cx.scene.receptacles[k].name.clone(),
    }
}

/// "Which do you mean: the bag of potatoes or the reusable shopping bags?"
pub(super) fn which(
    cx: &Context,
    kind: Kind,
    ks: &[usize],
    build: &dyn Fn(usize) -> Intent,
) -> Reading {
    let names: Vec<String> = ks.iter().map(|&k| name(cx, kind, k)).collect();
    let listed = match names.as_slice() {
        [a, b] => format!("the {a} or the {b}"),
        _ => {
            let (last, rest) = names.split_last().unwrap_or((&names[0], &[]));
            format!(
                "{}, or the {last}",
                rest.iter()
                    .map(|n| format!("the {n}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    };
    Reading::Ask(Question {
        text: format!("Which {} do you mean: {listed}?", kind.noun()),
        choices: ks
            .iter()
            .zip(&names)
            .map(|(&k, n)| Choice {
                label: format!("the {n}"),
                keys: content_words(n),
                intent: build(k),
            })
            .collect(),
    })
}

/// The reading for an intent about one object.
pub(super) fn with_object(cx: &Context, w: &[&str], build: &dyn Fn(usize) -> Intent) -> Reading {
    match object_of(cx, w) {
        Found::One(o) => Reading::Intent(build(o)),
        Found::Either(os) => which(cx, Kind::Object, &os, build),
        Found::No(e) => Reading::Refuse(e),
    }
}

/// The reading for an intent about a place.
pub(super) fn with_place(cx: &Context, w: &[&str], build: &dyn Fn(usize) -> Intent) -> Reading {
    match place_of(cx, w) {
        Found::One(r) => Reading::Intent(build(r)),
        Found::Either(rs) => which(cx, Kind::Receptacle, &rs, build),
        Found::No(e) => Reading::Refuse(e),
    }
}

/// The reading for an intent about an object and a place (the object is settled first,
/// then the place: one question at a time).
pub(super) fn with_pair(
    cx: &Context,
    x: &[&str],
    y: &[&str],
    build: &dyn Fn(usize, usize) -> Intent,
) -> Reading {
    match object_of(cx, x) {
        Found::One(o) => with_place(cx, y, &|r| build(o, r)),
        Found::Either(os) => match place_of(cx, y) {
            Found::One(r) => which(cx, Kind::Object, &os, &|o| build(o, r)),
            Found::Either(_) => Reading::Refuse(refuse_with(
                "I'm not sure which object or which place you mean; name them, e.g. 'keep the kettle on the island'",
                &["keep the kettle on the island"],
            )),
            Found::No(e) => Reading::Refuse(e),
        },
        Found::No(e) => Reading::Refuse(e),
    }
}

/// Words that carry no name in questions and placement rules.
pub(super) const FILLER: &[&str] = &[
    "why", "is", "are", "was", "were", "does", "do", "did", "you", "put", "keep", "store", "place",
    "placed", "kept", "not", "there", "here", "go", "goes", "how", "come", "what", "about",
    "explain", "where", "would", "will", "should", "be", "been", "has", "have", "so", "end", "up",
    "ended", "instead", "rather", "than", "again", "now", "back", "always", "also", "really",
    "please", "just",
];

pub(super) fn content<'a>(w: &[&'a str]) -> Vec<&'a str> {
    w.iter()
        .copied()
        .filter(|x| !FILLER.contains(x) && *x != ",")
        .collect()
}
