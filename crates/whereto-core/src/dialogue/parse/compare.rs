//! Comparisons: "A more (less) than B" (A up, B down), "A over B", "A rather than B",
//! "prefer A to B", "A more than anything" (the most important), and relations: "A as
//! important as B", "A twice as important as B".

use super::constructs::{consume, described, mentions};
use super::reading::{How, Part, descriptive, finish, less, more};
use super::reading_types::Context;
use super::reading_types::{Reading, refuse_with};
use super::weight_words::LESS;
use super::words::{find, has};
use crate::constructs::Construct;
use crate::dialogue::intent::{Direction, Intent};

/// "A is as important as B", "A matters twice as much as B", "A is half as important as B".
pub(super) fn relation(w: &[&str], cx: &Context) -> Option<Reading> {
    // "A and B are equally important", "A matters as much as B".
    if has(w, &["equally"]) || has(w, &["the", "same"]) || has(w, &["just", "as", "much"]) {
        let mut used = vec![false; w.len()];
        let named = mentions(w, &mut used);
        if let [a, b] = named.as_slice()
            && a.constructs.len() == 1
            && b.constructs.len() == 1
        {
            return Some(Reading::Intent(Intent::Relate {
                construct: a.constructs[0],
                to: b.constructs[0],
                factor: 1.0,
            }));
        }
    }
    let first = w.iter().position(|t| *t == "as")?;
    let second = first + 1 + w[first + 1..].iter().position(|t| *t == "as")?;
    let between = &w[first + 1..second];
    if !between
        .iter()
        .any(|t| matches!(*t, "important" | "much" | "weight" | "high"))
    {
        return None;
    }
    let factor = if has(&w[..first], &["twice"]) || has(&w[..first], &["double"]) {
        2.0
    } else if has(&w[..first], &["three", "times"]) || has(&w[..first], &["triple"]) {
        3.0
    } else if has(&w[..first], &["half"]) {
        0.5
    } else {
        1.0
    };
    let negated = w[..first].contains(&"not");
    let a = slot_of(&w[..first], cx)?;
    let b = slot_of(&w[second + 1..], cx);
    let Some(b) = b else {
        // "twice as important" (as before): a plain change.
        let how = if factor >= 1.0 && !negated {
            How::Change {
                direction: Direction::More,
                strength: if factor > 1.0 {
                    2.0 * (factor - 1.0)
                } else {
                    1.0
                },
                zero: false,
            }
        } else {
            How::Change {
                direction: Direction::Less,
                strength: 1.0,
                zero: false,
            }
        };
        return Some(finish(vec![Part { slot: a, how }]));
    };
    if negated {
        // "A is not as important as B": A below B.
        return Some(finish(vec![
            Part {
                slot: a,
                how: less(1.0),
            },
            Part {
                slot: b,
                how: more(1.0),
            },
        ]));
    }
    if a.len() > 1 || b.len() > 1 {
        return Some(Reading::Refuse(refuse_with(
            "name both constructs plainly, e.g. 'convenience is as important as grouping'",
            &["convenience is as important as grouping"],
        )));
    }
    if a == b {
        return None;
    }
    Some(Reading::Intent(Intent::Relate {
        construct: a[0],
        to: b[0],
        factor,
    }))
}

/// "A more than B", "A over B", "A rather than B", "prefer A to B", "A, not B".
pub(super) fn comparative(w: &[&str], cx: &Context) -> Option<Reading> {
    let split = |pat: &[&str]| find(w, pat).map(|i| (i, pat.len()));
    let (at, len, left_up) = if let Some((i, n)) = split(&["rather", "than"])
        .or_else(|| split(&["instead", "of"]))
        .or_else(|| split(&["ahead", "of"]))
        .or_else(|| split(&["in", "favour", "of"]))
        .or_else(|| split(&["in", "favor", "of"]))
    {
        (i, n, true)
    } else if let Some((i, n)) = split(&["than"]) {
        let mut used = vec![false; i];
        let left = &w[..i];
        let less_left = consume(left, &mut used, LESS) && !has(left, &["more"]);
        (i, n, !less_left)
    } else if let Some((i, n)) = split(&["over"])
        .or_else(|| split(&["before"]))
        .or_else(|| split(&["beats"]))
        .or_else(|| split(&["trumps"]))
        .or_else(|| split(&["versus"]))
    {
        (i, n, true)
    } else if w.first() == Some(&"prefer")
        || (w.len() > 2 && w[..2] == ["i", "prefer"])
        || has(w, &["would", "rather", "have"])
    {
        let i = w.iter().position(|t| *t == "to")?;
        (i, 1, true)
    } else {
        return None;
    };
    let (left, right) = (&w[..at], &w[at + len..]);
    // "more than anything": the most important.
    if right.iter().all(|t| {
        matches!(
            *t,
            "anything" | "everything" | "else" | "all" | "the" | "rest" | "," | "other" | "things"
        )
    }) && !right.is_empty()
    {
        let a = slot_of(left, cx)?;
        return Some(finish(vec![Part {
            slot: a,
            how: How::Top,
        }]));
    }
    let a = left_slots(left, cx);
    let b = slot_of(right, cx);
    match (a, b) {
        (Some(a), Some(b)) if !a.is_empty() => {
            let (up, down) = if left_up {
                (more(1.0), less(1.0))
            } else {
                (less(1.0), more(1.0))
            };
            let mut parts: Vec<Part> = a.into_iter().map(|slot| Part { slot, how: up }).collect();
            parts.push(Part { slot: b, how: down });
            Some(finish(parts))
        }
        _ => None,
    }
}

/// The constructs on the left of a comparative ("convenience and grouping matter more").
fn left_slots(w: &[&str], cx: &Context) -> Option<Vec<Vec<Construct>>> {
    let mut used = vec![false; w.len()];
    let named = mentions(w, &mut used);
    if named.is_empty() {
        return described(cx, &descriptive(w, &used)).map(|s| vec![s]);
    }
    Some(named.into_iter().map(|m| m.constructs).collect())
}

/// The one construct slot of a span (lexicon, else similarity).
fn slot_of(w: &[&str], cx: &Context) -> Option<Vec<Construct>> {
    let mut used = vec![false; w.len()];
    let named = mentions(w, &mut used);
    match named.as_slice() {
        [m] => Some(m.constructs.clone()),
        [] => described(cx, &descriptive(w, &used)),
        _ => None,
    }
}
