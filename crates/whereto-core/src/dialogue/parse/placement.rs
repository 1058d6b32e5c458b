//! Placement rules: pins ("keep the kettle on the island", "the kettle lives on the
//! island"), bans ("never put …", "the cleaner doesn't belong in the fridge"), and
//! lifting them ("the cleaner may go in the cabinet again", "the kettle can go
//! anywhere").

use super::constructs::mentions;
use super::groups::{Group, except_at, group_of, place_group, which_or_all};
use super::reading_types::{Context, Reading, refuse_with};
use super::spans::{Found, content, object_of, split_prep, split_with, with_object, with_pair};
use super::words::{find, starts};
use crate::dialogue::intent::Intent;

#[derive(Clone, Copy, PartialEq)]
enum Rule {
    Pin,
    Ban,
    Unban,
}

const BAN_LEADS: &[&[&str]] = &[
    &["never", "ever", "put"],
    &["never", "put"],
    &["never", "keep"],
    &["never", "store"],
    &["never", "place"],
    &["never", "move"],
    &["never", "leave"],
    &["do", "not", "ever", "put"],
    &["do", "not", "put"],
    &["do", "not", "keep"],
    &["do", "not", "store"],
    &["do", "not", "place"],
    &["do", "not", "move"],
    &["do", "not", "leave"],
    &["stop", "putting"],
    &["stop", "keeping"],
    &["i", "do", "not", "want"],
    &["i", "never", "want"],
    &["i", "never", "keep"],
    &["i", "never", "put"],
    &["i", "would", "rather", "not", "have"],
    &["i", "would", "rather", "you", "did", "not", "put"],
    &["i", "would", "rather", "you", "did", "not", "keep"],
    &["i", "would", "prefer", "not", "to", "have"],
    &["i", "would", "prefer", "you", "did", "not", "put"],
    &["please", "do", "not", "put"],
    &["ban"],
    &["no"],
];

const BAN_VERBS: &[&[&str]] = &[
    &["should", "not", "go"],
    &["should", "not", "be"],
    &["should", "not", "live"],
    &["should", "not", "stay"],
    &["must", "not", "go"],
    &["must", "not", "be"],
    &["can", "not", "go"],
    &["can", "not", "be"],
    &["may", "not", "go"],
    &["may", "not", "be"],
    &["should", "never", "go"],
    &["should", "never", "be"],
    &["must", "never", "go"],
    &["must", "never", "be"],
    &["will", "never", "go"],
    &["should", "never", "end", "up"],
    &["should", "not", "end", "up"],
    &["must", "never", "end", "up"],
    &["never", "ends", "up"],
    &["never", "end", "up"],
    &["never", "goes"],
    &["never", "go"],
    &["never", "belongs"],
    &["never", "belong"],
    &["does", "not", "go"],
    &["do", "not", "go"],
    &["does", "not", "belong"],
    &["do", "not", "belong"],
    &["is", "not", "allowed"],
    &["are", "not", "allowed"],
    &["has", "no", "place"],
    &["have", "no", "place"],
];

const PIN_LEADS: &[&[&str]] = &[
    &["i", "always", "keep"],
    &["i", "always", "put"],
    &["i", "keep"],
    &["i", "put"],
    &["i", "want"],
    &["i", "would", "like"],
    &["i", "prefer"],
    &["keep"],
    &["put"],
    &["store"],
    &["place"],
    &["leave"],
    &["move"],
    &["pin"],
    &["hang"],
    &["keeping"],
    &["putting"],
    &["leaving"],
    &["storing"],
    &["hanging"],
    &["make", "sure"],
    &["i", "would", "prefer"],
];

const PIN_VERBS: &[&[&str]] = &[
    &["always", "goes"],
    &["always", "go"],
    &["should", "always", "be"],
    &["should", "always", "go"],
    &["has", "to", "be"],
    &["has", "to", "go"],
    &["has", "to", "stay"],
    &["have", "to", "be"],
    &["have", "to", "go"],
    &["needs", "to", "be"],
    &["need", "to", "be"],
    &["needs", "to", "go"],
    &["need", "to", "go"],
    &["should", "be"],
    &["must", "be"],
    &["should", "go"],
    &["must", "go"],
    &["should", "stay"],
    &["should", "live"],
    &["must", "stay"],
    &["is", "always"],
    &["are", "always"],
    &["could", "always"],
    &["can", "always"],
    &["would", "always"],
    &["always", "hang"],
    &["always", "sit"],
    &["hangs"],
    &["hang"],
    &["goes"],
    &["go"],
    &["belongs"],
    &["belong"],
    &["lives"],
    &["live"],
    &["stays"],
    &["stay"],
];

const UNBAN_VERBS: &[&[&str]] = &[
    &["can", "go"],
    &["may", "go"],
    &["can", "be"],
    &["may", "be"],
    &["can", "live"],
    &["can", "stay"],
    &["is", "allowed"],
    &["are", "allowed"],
    &["is", "fine"],
    &["are", "fine"],
    &["is", "ok"],
    &["are", "ok"],
    &["would", "be", "allowed"],
    &["be", "allowed"],
    &["can", "now", "go"],
];

const UNBAN_LEADS: &[&[&str]] = &[
    &["allow"],
    &["unban"],
    &["you", "can", "put"],
    &["you", "may", "put"],
    &["it", "is", "ok", "to", "put"],
    &["it", "is", "okay", "to", "put"],
    &["it", "is", "fine", "to", "put"],
    &["feel", "free", "to", "put"],
    &["lift", "the", "ban", "on"],
    &["remove", "the", "ban", "on"],
    &["you", "can", "use"],
];

/// Words to drop from the place part of a rule.
const PLACE_FILLER: &[&str] = &[
    "again", "anymore", "any", "more", "ever", ",", "please", "too", "instead", "now", "always",
];

pub(super) fn placement(w: &[&str], cx: &Context) -> Option<Reading> {
    // "don't ever put", "never ever leave": "ever" adds nothing to a rule.
    let kept: Vec<&str> = w
        .iter()
        .enumerate()
        .filter(|(k, t)| !(**t == "ever" && *k > 0 && matches!(w[k - 1], "not" | "never")))
        .map(|(_, t)| *t)
        .collect();
    let w = kept.as_slice();
    if let Some(r) = unpin(w, cx) {
        return Some(r);
    }
    if let Some(rest) = lead(w, UNBAN_LEADS) {
        return split_rule(rest, cx, Rule::Unban);
    }
    if let Some(rest) = lead(w, BAN_LEADS) {
        return split_rule(rest, cx, Rule::Ban);
    }
    if let Some(rest) = lead(w, &[&["keep"], &["get"], &["move"], &["take"], &["remove"]])
        && let Some((_, p, _)) = split_prep(rest)
        && (p == "out of"
            || p == "away from"
            || p == "off"
            || (p == "from" && starts(w, &["remove"])))
    {
        return split_rule(rest, cx, Rule::Ban);
    }
    if starts(w, &["not"])
        && let Some(k) = w.iter().position(|x| *x == "for")
    {
        return rule(cx, &w[k + 1..], &w[1..k], Rule::Ban);
    }
    for (verbs, kind) in [
        (BAN_VERBS, Rule::Ban),
        (UNBAN_VERBS, Rule::Unban),
        (PIN_VERBS, Rule::Pin),
    ] {
        if let Some(r) = verb_rule(w, cx, verbs, kind) {
            return Some(r);
        }
    }
    if let Some(r) = only_there(w, cx) {
        return Some(r);
    }
    if let Some(rest) = lead(w, PIN_LEADS)
        && let Some(r) = split_rule(rest, cx, Rule::Pin)
    {
        return Some(r);
    }
    verbless(w, cx)
}

/// The words after one of the leads, if the utterance starts with it.
fn lead<'a, 'b>(w: &'b [&'a str], leads: &[&[&str]]) -> Option<&'b [&'a str]> {
    leads.iter().find(|l| starts(w, l)).map(|l| &w[l.len()..])
}

/// "X <prep> Y" after a lead verb. None when there is no preposition (not a rule).
fn split_rule(rest: &[&str], cx: &Context, kind: Rule) -> Option<Reading> {
    let rest: Vec<&str> = rest
        .iter()
        .copied()
        .filter(|t| {
            !matches!(
                *t,
                "that" | "back" | "always" | "lying" | "sitting" | "left" | "was" | "were"
            )
        })
        .collect();
    let (x, _, y) = split_prep(&rest).or_else(|| split_with(&rest))?;
    // "I'd prefer the magazine was never left on the settee": a pin said with a "never".
    let kind = if kind == Rule::Pin && x.iter().any(|t| matches!(*t, "never" | "not")) {
        Rule::Ban
    } else {
        kind
    };
    let x: Vec<&str> = x
        .iter()
        .copied()
        .filter(|t| !matches!(*t, "never" | "about" | "around"))
        .collect();
    rule(cx, &x, y, kind)
}

/// "I don't want the bananas anywhere but the fruit bowl": only there, a pin.
fn only_there(w: &[&str], cx: &Context) -> Option<Reading> {
    const ONLY: &[&[&str]] = &[
        &["anywhere", "but"],
        &["anywhere", "other", "than"],
        &["anywhere", "except"],
        &["anywhere", "apart", "from"],
        &["nowhere", "but"],
        &["nowhere", "except"],
        &["nowhere", "other", "than"],
    ];
    let (at, len) = ONLY.iter().find_map(|p| find(w, p).map(|i| (i, p.len())))?;
    let head = &w[..at];
    let x: Vec<&str> = content(head)
        .into_iter()
        .filter(|t| {
            !matches!(
                *t,
                "i" | "want"
                    | "wanted"
                    | "would"
                    | "like"
                    | "need"
                    | "never"
                    | "ever"
                    | "goes"
                    | "go"
            )
        })
        .collect();
    let y: Vec<&str> = w[at + len..]
        .iter()
        .copied()
        .filter(|t| !matches!(*t, "in" | "on" | "at"))
        .collect();
    rule(cx, &x, &y, Rule::Pin)
}

/// "knives and forks in the drawer, always", "Cleaning spray: bottom cupboard",
/// "legos NOT on the mantel", "not on the metal rack" (the object last talked about): a
/// rule said without a verb.
fn verbless(w: &[&str], cx: &Context) -> Option<Reading> {
    // "always, every time" adds nothing; "every shirt" names a group.
    let every_time = |k: usize| w.get(k + 1) == Some(&"time");
    let w: Vec<&str> = w
        .iter()
        .enumerate()
        .filter(|&(k, t)| {
            !(matches!(*t, "always" | "please" | "thanks" | "time" | "ever" | ",")
                || (*t == "every" && every_time(k)))
        })
        .map(|(_, t)| *t)
        .collect();
    // "Never the blanket on the mantelpiece", "not the puzzle box on the mantel": a ban.
    if let Some(first) = w.first()
        && matches!(*first, "never" | "not" | "no")
        && w.len() > 2
    {
        let (x, _, y) = split_prep(&w[1..])?;
        let y: Vec<&str> = y.split(|t| *t == "it").next().unwrap_or(y).to_vec();
        return rule(cx, x, &y, Rule::Ban);
    }
    // "tea towel on the island is allowed now": an unban.
    let allowed = w
        .iter()
        .any(|t| matches!(*t, "allowed" | "fine" | "ok" | "okay"));
    // Anything else with a negation, a modal or a verb is not a plain rule.
    if w.iter().any(|t| {
        matches!(
            *t,
            "never"
                | "possibly"
                | "should"
                | "must"
                | "could"
                | "would"
                | "can"
                | "may"
                | "might"
                | "put"
                | "keep"
                | "want"
                | "like"
                | "prefer"
                | "think"
                | "is"
                | "are"
                | "was"
        )
    }) && !allowed
    {
        return None;
    }
    if let Some(k) = w.iter().position(|t| *t == ":") {
        return rule(cx, &w[..k], &w[k + 1..], Rule::Pin);
    }
    let (x, p, y) = split_prep(&w)?;
    if !matches!(
        p.as_str(),
        "in" | "on" | "into" | "onto" | "inside" | "under"
    ) {
        return None;
    }
    if allowed {
        let y: Vec<&str> = y
            .iter()
            .copied()
            .take_while(|t| !matches!(*t, "is" | "are" | "allowed" | "fine" | "ok" | "okay"))
            .collect();
        return rule(cx, x, &y, Rule::Unban);
    }
    let negated = x.last().is_some_and(|t| matches!(*t, "not" | "never"));
    let x: Vec<&str> = x
        .iter()
        .copied()
        .filter(|t| !matches!(*t, "not" | "never"))
        .collect();
    let kind = if negated { Rule::Ban } else { Rule::Pin };
    if x.is_empty() {
        return match cx.last_object {
            Some(_) if negated => rule(cx, &["it"], y, kind),
            _ => None,
        };
    }
    // Only a plain "<object> <prep> <place>": every word of the object part names it
    // (or a list of them: "the kettle and the tea towel").
    let list = x.contains(&"and");
    if x.iter()
        .filter(|t| !(list && matches!(**t, "the" | "and" | "all" | "my")))
        .count()
        > 5
    {
        return None;
    }
    rule(cx, &x, y, kind)
}

/// "X <verb> <prep> Y" (e.g. "the kettle goes on the island").
fn verb_rule(w: &[&str], cx: &Context, verbs: &[&[&str]], kind: Rule) -> Option<Reading> {
    let (at, verb) = verbs
        .iter()
        .filter_map(|v| find(w, v).map(|i| (i, v.len())))
        .min_by_key(|&(i, len)| (i, std::cmp::Reverse(len)))?;
    if at == 0 {
        return None;
    }
    // "needn't live on the sofa": a pin verb under a negation is no pin.
    if kind == Rule::Pin
        && w[at.saturating_sub(3)..at]
            .iter()
            .any(|t| matches!(*t, "not" | "never" | "no" | "longer"))
    {
        return None;
    }
    // "there's no reason the spice jar can't go in …": two negations allow it.
    let kind = if kind == Rule::Ban && w[..at].iter().any(|t| matches!(*t, "no" | "nothing")) {
        Rule::Unban
    } else {
        kind
    };
    let after = &w[at + verb..];
    let (before_prep, _, y) = split_prep(after).or_else(|| split_with(after))?;
    if !content(before_prep)
        .iter()
        .all(|t| matches!(*t, "kept" | "stored" | "placed" | "left" | "in" | "there"))
    {
        return None;
    }
    rule(cx, &w[..at], y, kind)
}

/// Words for things in general ("things", "everything"): not an object of the scene.
pub(super) const GENERIC: &[&str] = &[
    "things",
    "thing",
    "everything",
    "stuff",
    "items",
    "item",
    "objects",
    "all",
    "whatever",
    "anything",
    "those",
    "ones",
];

/// A pin, ban or unban of an object and a place; `None` when the words before the place
/// are not about an object at all ("things should be near their point of use", "put
/// commonsense at 10%"), so that re-weighting can read them.
fn rule(cx: &Context, x: &[&str], y: &[&str], kind: Rule) -> Option<Reading> {
    let said = x;
    let x = content(x);
    // The place ends at a comma ("on the couch, full stop").
    let y = y.split(|t| *t == ",").next().unwrap_or(y);
    // A group only some kind names ("all the containers") is about objects after all,
    // and so is a list too long to read.
    let grouped = matches!(kind, Rule::Pin | Rule::Ban);
    let group = if grouped { group_of(cx, said) } else { None };
    let a_group = matches!(group, Some(Group::Objects(_) | Group::TooLong(_)));
    // "Keep all the electronics on the tv stand" where no object's words or kind are
    // "electronics": a rule about things it cannot tell, not a re-weight ("keep" and "all"
    // are weight words too). Said so when the place is one of the room's.
    if let Some(Group::Refuse(e)) = &group
        && matches!(
            super::spans::place_of(cx, content(y).as_slice()),
            Found::One(_)
        )
    {
        return Some(Reading::Refuse(e.clone()));
    }
    if !a_group && matches!(object_of(cx, &x), Found::No(_)) {
        let all: Vec<&str> = x.iter().chain(y).copied().collect();
        let mut used = vec![false; all.len()];
        if x.iter().any(|t| GENERIC.contains(t)) || !mentions(&all, &mut used).is_empty() {
            return None;
        }
    }
    let y: Vec<&str> = y
        .iter()
        .copied()
        .filter(|w| !PLACE_FILLER.contains(w))
        .collect();
    if y.is_empty() {
        return Some(Reading::Refuse(refuse_with(
            "which place? e.g. 'keep the kettle on the island'",
            &[],
        )));
    }
    // "I put the kettle on twice a day": the words after "on" say how often, not where.
    if matches!(super::spans::place_of(cx, &y), Found::No(_))
        && y.iter().any(|t| {
            matches!(
                *t,
                "day"
                    | "week"
                    | "daily"
                    | "weekly"
                    | "times"
                    | "once"
                    | "twice"
                    | "morning"
                    | "evening"
                    | "night"
                    | "month"
                    | "weekend"
                    | "weekends"
                    | "weekday"
                    | "weekdays"
            )
        })
    {
        return None;
    }
    // "Keep all the fruit in the bowl", "never put any food in the lower cabinet"; an
    // exception said after the place ("… in the fridge except the potatoes") belongs to
    // the group when it names objects.
    if grouped {
        let ban = kind == Rule::Ban;
        if let Some(k) = except_at(&y)
            && let Some(group @ Group::Objects(_)) = group_of(cx, &[said, &y[k..]].concat())
        {
            return Some(place_group(cx, group, &y[..k], ban));
        }
        if let Some(group) = group {
            return Some(place_group(cx, group, &y, ban));
        }
    }
    // "Put the popcorn with the crisps": where an object is named instead of a place,
    // a pin keeps one with the other.
    if kind == Rule::Pin
        && matches!(super::spans::place_of(cx, &y), Found::No(_))
        && !y.iter().all(|t| matches!(*t, "it" | "them" | "the"))
        && let Found::One(with) = object_of(cx, &y)
    {
        return Some(with_object(cx, &x, &|object| Intent::PinWith {
            object,
            with,
        }));
    }
    // "The fruit goes in the bowl": which fruit — or all of it?
    if grouped
        && let Found::Either(os) = object_of(cx, &x)
        && let Found::One(r) = super::spans::place_of(cx, &y)
    {
        return Some(which_or_all(cx, &x, &os, r, kind == Rule::Ban));
    }
    Some(with_pair(cx, &x, &y, &|object, receptacle| match kind {
        Rule::Pin => Intent::Pin { object, receptacle },
        Rule::Ban => Intent::Ban { object, receptacle },
        Rule::Unban => Intent::Unban { object, receptacle },
    }))
}

fn unpin(w: &[&str], cx: &Context) -> Option<Reading> {
    const LEADS: &[&[&str]] = &[
        &["unpin"],
        &["you", "can", "move"],
        &["you", "may", "move"],
        &["feel", "free", "to", "move"],
        &["free", "up"],
        &["free"],
        &["release"],
        &["unlock"],
        &["let"],
        &["stop", "pinning"],
        &["forget", "the", "pin", "on"],
        &["forget", "the", "pin", "for"],
        &["remove", "the", "pin", "on"],
        &["remove", "the", "pin", "for"],
        &["remove", "the", "pin", "from"],
        &["you", "can", "put"],
        &["you", "may", "put"],
        &["feel", "free", "to", "put"],
        &["stop", "forcing"],
        &["stop", "making"],
        &["stop", "keeping"],
        &["no", "need", "to", "keep"],
        &["you", "do", "not", "have", "to", "keep"],
        &["you", "need", "not", "keep"],
    ];
    const TAIL: &[&str] = &[
        "again", "around", "wherever", "anywhere", "freely", "you", "like", "want", "if", "is",
        "fine", ",", "move", "go", "be", "free", "it", "now",
    ];
    let x: Vec<&str> = if let Some(rest) = lead(w, LEADS) {
        if starts(w, &["let"]) && !rest.iter().any(|t| matches!(*t, "move" | "go" | "free")) {
            return None;
        }
        let forced = starts(w, &["stop"])
            || starts(w, &["no", "need"])
            || (starts(w, &["you"])
                && !starts(w, &["you", "can", "put"])
                && !starts(w, &["you", "may", "put"]));
        // "you can put the apples wherever": only with wherever/anywhere is that an unpin.
        if (starts(w, &["you", "can", "put"])
            || starts(w, &["you", "may", "put"])
            || starts(w, &["feel", "free", "to", "put"]))
            && !rest.iter().any(|t| matches!(*t, "wherever" | "anywhere"))
        {
            return None;
        }
        if !forced
            && split_prep(rest).is_some_and(|(_, p, y)| p != "to" || !y.is_empty())
            && !rest.contains(&"again")
            && !rest.contains(&"anywhere")
            && !rest.contains(&"wherever")
        {
            return None;
        }
        // "stop forcing the tea towel onto the oven handle": the object is before the place.
        let rest = match split_prep(rest) {
            Some((x, _, _)) if forced => x,
            _ => rest,
        };
        let named: Vec<&str> = rest.iter().copied().filter(|t| !TAIL.contains(t)).collect();
        if named.is_empty() && rest.contains(&"it") {
            vec!["it"]
        } else {
            named
        }
    } else if let Some(k) = find(w, &["go", "anywhere"])
        .or_else(|| find(w, &["move", "anywhere"]))
        .or_else(|| find(w, &["be", "anywhere"]))
        .or_else(|| find(w, &["does", "not", "have", "to", "stay"]))
        .or_else(|| find(w, &["do", "not", "have", "to", "stay"]))
        .or_else(|| find(w, &["no", "longer", "has", "to"]))
        .or_else(|| find(w, &["can", "move", "again"]))
        .or_else(|| find(w, &["is", "free", "to", "move"]))
        .or_else(|| find(w, &["does", "not", "need", "a", "fixed"]))
        .or_else(|| find(w, &["does", "not", "need", "to", "stay"]))
        .or_else(|| find(w, &["do", "not", "need", "to", "stay"]))
        .or_else(|| find(w, &["no", "longer", "needs"]))
        .or_else(|| find(w, &["does", "not", "need", "its", "own"]))
        .or_else(|| find(w, &["does", "not", "have", "a", "fixed"]))
        .or_else(|| find(w, &["do", "not", "have", "a", "fixed"]))
        .or_else(|| find(w, &["does", "not", "need", "a", "set"]))
        .or_else(|| find(w, &["no", "longer", "has", "a"]))
        .or_else(|| find(w, &["need", "not", "live"]))
        .or_else(|| find(w, &["need", "not", "stay"]))
        .or_else(|| find(w, &["need", "not", "be"]))
        .or_else(|| find(w, &["need", "not", "always"]))
        .or_else(|| find(w, &["need", "not", "go"]))
        .or_else(|| find(w, &["does", "not", "need", "to", "be"]))
        .or_else(|| find(w, &["do", "not", "need", "to", "be"]))
        .or_else(|| find(w, &["does", "not", "have", "to", "be"]))
        .or_else(|| find(w, &["do", "not", "have", "to", "be"]))
        .or_else(|| find(w, &["does", "not", "have", "to", "go"]))
        .or_else(|| find(w, &["no", "longer", "needs", "to"]))
        .or_else(|| find(w, &["no", "longer", "has", "to"]))
    {
        w[..k]
            .iter()
            .copied()
            .filter(|t| !matches!(*t, "can" | "may" | "is" | "are" | "free" | "to"))
            .collect()
    } else {
        return None;
    };
    Some(with_object(cx, &x, &|object| Intent::Unpin { object }))
}
