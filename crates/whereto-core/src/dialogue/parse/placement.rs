//! Placement rules: pins ("keep the kettle on the island"), bans ("never put …"),
//! unbans and unpins.

use super::spans::{content, object_of, place_of, split_prep};
use super::words::{find, starts};
use super::{Parsed, refuse_with};
use crate::dialogue::intent::Intent;
use crate::scene::Scene;

#[derive(Clone, Copy, PartialEq)]
pub(super) enum Rule {
    Pin,
    Ban,
    Unban,
}

pub(super) const BAN_LEADS: &[&[&str]] = &[
    &["never", "put"],
    &["never", "keep"],
    &["never", "store"],
    &["never", "place"],
    &["never", "move"],
    &["do", "not", "put"],
    &["do", "not", "keep"],
    &["do", "not", "store"],
    &["do", "not", "place"],
    &["do", "not", "move"],
    &["ban"],
    &["no"],
];

pub(super) const BAN_VERBS: &[&[&str]] = &[
    &["should", "not", "go"],
    &["should", "not", "be"],
    &["must", "not", "go"],
    &["must", "not", "be"],
    &["can", "not", "go"],
    &["can", "not", "be"],
    &["should", "never", "go"],
    &["should", "never", "be"],
    &["must", "never", "go"],
    &["must", "never", "be"],
    &["never", "goes"],
    &["never", "go"],
    &["never", "belongs"],
    &["does", "not", "go"],
    &["do", "not", "go"],
    &["does", "not", "belong"],
    &["do", "not", "belong"],
    &["is", "not", "allowed"],
    &["are", "not", "allowed"],
];

pub(super) const PIN_LEADS: &[&[&str]] = &[
    &["keep"],
    &["put"],
    &["store"],
    &["place"],
    &["leave"],
    &["move"],
    &["pin"],
    &["i", "want"],
    &["i", "would", "like"],
];

pub(super) const PIN_VERBS: &[&[&str]] = &[
    &["always", "goes"],
    &["should", "always", "be"],
    &["should", "always", "go"],
    &["has", "to", "be"],
    &["has", "to", "go"],
    &["have", "to", "be"],
    &["needs", "to", "be"],
    &["need", "to", "be"],
    &["should", "be"],
    &["must", "be"],
    &["should", "go"],
    &["must", "go"],
    &["should", "stay"],
    &["goes"],
    &["go"],
    &["belongs"],
    &["belong"],
    &["lives"],
    &["live"],
    &["stays"],
    &["stay"],
];

pub(super) const UNBAN_VERBS: &[&[&str]] = &[
    &["can", "go"],
    &["may", "go"],
    &["can", "be"],
    &["may", "be"],
    &["is", "allowed"],
    &["are", "allowed"],
];

pub(super) const UNBAN_LEADS: &[&[&str]] = &[
    &["allow"],
    &["unban"],
    &["you", "can", "put"],
    &["you", "may", "put"],
    &["it", "is", "ok", "to", "put"],
    &["it", "is", "fine", "to", "put"],
];

pub(super) fn placement(w: &[&str], scene: &Scene) -> Option<Parsed> {
    if let Some(r) = unpin(w, scene) {
        return Some(r);
    }
    if let Some(rest) = lead(w, UNBAN_LEADS) {
        return split_rule(rest, scene, Rule::Unban);
    }
    if let Some(rest) = lead(w, BAN_LEADS) {
        return split_rule(rest, scene, Rule::Ban);
    }
    if let Some(rest) = lead(w, &[&["keep"], &["get"], &["move"]])
        && let Some((_, p, _)) = split_prep(rest)
        && (p == "out of" || p == "away from")
    {
        return split_rule(rest, scene, Rule::Ban);
    }
    if starts(w, &["not"])
        && let Some(k) = w.iter().position(|x| *x == "for")
    {
        return Some(rule(scene, &w[k + 1..], &w[1..k], Rule::Ban));
    }
    for (verbs, kind) in [
        (BAN_VERBS, Rule::Ban),
        (UNBAN_VERBS, Rule::Unban),
        (PIN_VERBS, Rule::Pin),
    ] {
        if let Some(r) = verb_rule(w, scene, verbs, kind) {
            return Some(r);
        }
    }
    let rest = lead(w, PIN_LEADS)?;
    split_rule(rest, scene, Rule::Pin)
}

/// The words after one of the leads, if the utterance starts with it.
pub(super) fn lead<'a, 'b>(w: &'b [&'a str], leads: &[&[&str]]) -> Option<&'b [&'a str]> {
    leads.iter().find(|l| starts(w, l)).map(|l| &w[l.len()..])
}

/// "X <prep> Y" after a lead verb. None when there is no preposition (not a rule).
pub(super) fn split_rule(rest: &[&str], scene: &Scene, kind: Rule) -> Option<Parsed> {
    let (x, _, y) = split_prep(rest)?;
    Some(rule(scene, x, y, kind))
}

/// "X <verb> <prep> Y" (e.g. "the kettle goes on the island").
pub(super) fn verb_rule(
    w: &[&str],
    scene: &Scene,
    verbs: &[&[&str]],
    kind: Rule,
) -> Option<Parsed> {
    let (at, verb) = verbs
        .iter()
        .filter_map(|v| find(w, v).map(|i| (i, v.len())))
        .min_by_key(|&(i, len)| (i, std::cmp::Reverse(len)))?;
    if at == 0 {
        return None;
    }
    let after = &w[at + verb..];
    let (before_prep, _, y) = split_prep(after)?;
    if !content(before_prep).is_empty() {
        return None;
    }
    Some(rule(scene, &w[..at], y, kind))
}

pub(super) fn rule(scene: &Scene, x: &[&str], y: &[&str], kind: Rule) -> Parsed {
    let x = content(x);
    let y: Vec<&str> = y
        .iter()
        .copied()
        .filter(|w| !matches!(*w, "again" | "anymore" | "any" | "more" | "ever" | ","))
        .collect();
    if y.is_empty() {
        return Err(refuse_with(
            "which place? e.g. 'keep the kettle on the island'",
            &[],
        ));
    }
    let object = object_of(scene, &x)?;
    let receptacle = place_of(scene, &y)?;
    Ok(match kind {
        Rule::Pin => Intent::Pin { object, receptacle },
        Rule::Ban => Intent::Ban { object, receptacle },
        Rule::Unban => Intent::Unban { object, receptacle },
    })
}

pub(super) fn unpin(w: &[&str], scene: &Scene) -> Option<Parsed> {
    const LEADS: &[&[&str]] = &[
        &["unpin"],
        &["you", "can", "move"],
        &["you", "may", "move"],
        &["feel", "free", "to", "move"],
        &["free"],
        &["release"],
        &["unlock"],
        &["forget", "the", "pin", "on"],
        &["forget", "the", "pin", "for"],
        &["remove", "the", "pin", "on"],
        &["remove", "the", "pin", "for"],
    ];
    const TAIL: &[&str] = &[
        "again", "around", "wherever", "anywhere", "freely", "you", "like", "want", "if", "it",
        "is", "fine", ",",
    ];
    let x: Vec<&str> = if let Some(rest) = lead(w, LEADS) {
        if split_prep(rest).is_some_and(|(_, p, y)| p != "to" || !y.is_empty())
            && !rest.contains(&"again")
            && !rest.contains(&"anywhere")
            && !rest.contains(&"wherever")
        {
            return None;
        }
        rest.iter().copied().filter(|t| !TAIL.contains(t)).collect()
    } else if let Some(k) = find(w, &["go", "anywhere"]).or_else(|| find(w, &["move", "anywhere"]))
    {
        w[..k]
            .iter()
            .copied()
            .filter(|t| !matches!(*t, "can" | "may" | "is" | "free" | "to"))
            .collect()
    } else {
        return None;
    };
    Some(object_of(scene, &x).map(|object| Intent::Unpin { object }))
}
