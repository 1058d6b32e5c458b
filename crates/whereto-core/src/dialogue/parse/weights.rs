//! Re-weighting: which constructs, which way and how much. The structures: "A more (or
//! less) than B" (A up, B down), "A over B", "prefer A to B", "A as important as B",
//! "twice as important", "A is the most important thing", "don't care at all", "not …
//! any more", plain "more"/"less" with intensifiers, and numbers ("make spatial 0.5").
//! A word that could mean two constructs makes the question back.

use super::compare::{comparative, relation};
use super::constructs::{Mention, consume, described, mentions};
use super::reading::{How, Part, ask, descriptive, finish, more_or_less_of_what};
use super::reading_types::{Context, NotUnderstood, Reading, refuse_with};
use super::weight_words::{
    BOTTOM, LESS, LESS_OR_ZERO, MORE, NEGATIVE, STRONG, STRONG_MORE, TOP, WEAK, ZERO,
};
use super::words::has;
use crate::constructs::Construct;
use crate::dialogue::intent::{Direction, Intent};

/// Openings of a double negative that means yes ("it's not that I don't care …").
const RHETORICAL: &[&[&str]] = &[
    &["it", "is", "not", "that"],
    &["it", "is", "not", "as", "though"],
    &["it", "is", "not", "as", "if"],
    &["it", "is", "not", "like"],
    &["not", "that"],
    &["i", "would", "not", "say"],
    &["i", "would", "not", "say", "that"],
    &["i", "am", "not", "saying"],
];

/// "It isn't as though keeping related things together doesn't matter; it should count
/// for more": the rhetorical part up to the next break keeps only the constructs it
/// names (no direction), so that the rest of the sentence says which way.
fn unsay_rhetoric<'a>(w: &[&'a str]) -> Vec<&'a str> {
    let Some((at, lead)) = (0..w.len()).find_map(|k| {
        RHETORICAL
            .iter()
            .find(|l| super::words::starts(&w[k..], l))
            .map(|l| (k, l.len()))
            .filter(|_| k == 0 || w[k - 1] == ",")
    }) else {
        return w.to_vec();
    };
    let end = (at + lead..w.len())
        .find(|&k| w[k] == ",")
        .unwrap_or(w.len());
    let span = &w[at + lead..end];
    let mut used = vec![false; span.len()];
    let named = mentions(span, &mut used);
    let mut out: Vec<&str> = w[..at].to_vec();
    for (k, t) in span.iter().enumerate() {
        if used[k] && named.iter().any(|m| m.start <= k) {
            out.push(t);
        }
    }
    out.push(",");
    out.extend_from_slice(&w[end..]);
    out
}

/// Words that may sit inside a phrase without changing it ("where I actually use
/// them").
const TRANSPARENT: &[&str] = &["actually", "usually", "basically", "generally", "mostly"];

pub(super) fn weights(w: &[&str], cx: &Context) -> Option<Reading> {
    let kept: Vec<&str> = w
        .iter()
        .copied()
        .filter(|t| !TRANSPARENT.contains(t))
        .collect();
    let kept = unsay_rhetoric(&kept);
    let w = kept.as_slice();
    let mut all_used = vec![false; w.len()];
    let named = mentions(w, &mut all_used);
    if let Some(r) = numbers(w, &named) {
        return Some(r);
    }
    if let Some(r) = relation(w, cx) {
        return Some(r);
    }
    if let Some(r) = comparative(w, cx) {
        return Some(r);
    }
    let mut parts: Vec<Part> = Vec::new();
    let mut last: Option<How> = None;
    let mut pending: Vec<Vec<Construct>> = Vec::new();
    // A clause that says how but not what ("above all, …") lends it to the next.
    let mut carry: Option<How> = None;
    for c in clauses(w) {
        match clause(c, cx) {
            Ok(Some((slots, Some(how)))) if slots.is_empty() => carry = Some(how),
            Ok(Some((slots, own))) => {
                let how = match (carry.take(), own) {
                    (Some(h @ (How::Top | How::Bottom)), _) => Some(h),
                    (_, Some(h)) => Some(h),
                    (Some(h), None) => Some(h),
                    (None, None) => None,
                };
                match how {
                    Some(how) => {
                        for slot in pending.drain(..) {
                            parts.push(Part { slot, how });
                        }
                        parts.extend(slots.into_iter().map(|slot| Part { slot, how }));
                        last = Some(how);
                    }
                    // A construct with no direction takes the one before it ("more
                    // convenience and grouping"), or the one after it ("convenience and
                    // grouping matter more").
                    None => match last {
                        Some(how) => parts.extend(slots.into_iter().map(|slot| Part { slot, how })),
                        None => pending.extend(slots),
                    },
                }
            }
            Ok(None) => {}
            Err(e) => return Some(Reading::Refuse(e)),
        }
    }
    // "Like with like, …, and that's how I'd like it": a direction said after the
    // constructs it is about.
    if let Some(how) = carry
        && !pending.is_empty()
    {
        parts.extend(pending.drain(..).map(|slot| Part { slot, how }));
    }
    if carry.is_some() && parts.is_empty() && pending.is_empty() {
        return Some(Reading::Refuse(more_or_less_of_what()));
    }
    if let Some(first) = pending.first() {
        let construct = first.first().copied().unwrap_or(Construct::Habitual);
        if parts.is_empty() && named.is_empty() {
            return None;
        }
        return Some(Reading::Refuse(refuse_with(
            format!("should {} matter more or less?", construct.title()),
            &["convenience matters more to me", "a bit less about layout"],
        )));
    }
    if parts.is_empty() {
        let mut used = vec![false; w.len()];
        let directed = [ZERO, LESS].iter().any(|p| consume(w, &mut used, p))
            || consume(w, &mut used, &[&["more"], &["less"], &["important"]]);
        return directed.then(|| Reading::Refuse(more_or_less_of_what()));
    }
    Some(finish(parts))
}

/// "make spatial 0.5", "set convenience to 40%", "s 0.5".
fn numbers(w: &[&str], named: &[Mention]) -> Option<Reading> {
    if named.is_empty() {
        return single_letter_set(w);
    }
    let n = number(w)?;
    Some(match (n, named) {
        (Err(e), _) => Reading::Refuse(e),
        (Ok(value), [m]) if m.constructs.len() == 1 => Reading::Intent(Intent::SetWeight {
            construct: m.constructs[0],
            value,
        }),
        (Ok(value), [m]) => ask(&m.constructs, |c| Intent::SetWeight {
            construct: c,
            value,
        }),
        (Ok(_), _) => Reading::Refuse(refuse_with(
            "give one number for one construct at a time, e.g. 'make spatial 0.5'",
            &["make spatial 0.5"],
        )),
    })
}

/// "s 0.5", "h = 0.3": single-letter construct codes with a number.
fn single_letter_set(w: &[&str]) -> Option<Reading> {
    let codes: Vec<Construct> = w
        .iter()
        .filter_map(|t| match *t {
            "s" => Some(Construct::Spatial),
            "h" => Some(Construct::Habitual),
            "se" => Some(Construct::Semantic),
            "c" => Some(Construct::Commonsense),
            _ => None,
        })
        .collect();
    let [construct] = codes.as_slice() else {
        return None;
    };
    let n = number(w)?;
    Some(match n {
        Ok(value) => Reading::Intent(Intent::SetWeight {
            construct: *construct,
            value,
        }),
        Err(e) => Reading::Refuse(e),
    })
}

/// A number said in words: "nought point three", "point five", "one point oh", "a half".
fn spoken_number(w: &[&str]) -> Option<f64> {
    let digit = |t: &str| -> Option<u32> {
        Some(match t {
            "zero" | "nought" | "naught" | "nil" | "oh" | "o" => 0,
            "one" => 1,
            "two" => 2,
            "three" => 3,
            "four" => 4,
            "five" => 5,
            "six" => 6,
            "seven" => 7,
            "eight" => 8,
            "nine" => 9,
            _ => return None,
        })
    };
    if let Some(k) = w.iter().position(|t| *t == "point") {
        let whole = if k > 0 {
            digit(w[k - 1]).unwrap_or(0)
        } else {
            0
        };
        let frac: String = w[k + 1..]
            .iter()
            .map_while(|t| digit(t))
            .map(|d| char::from_digit(d, 10).unwrap_or('0'))
            .collect();
        if !frac.is_empty() {
            return format!("{whole}.{frac}").parse().ok();
        }
    }
    for (pat, v) in [
        (&["a", "half"][..], 0.5),
        (&["half"][..], 0.5),
        (&["a", "quarter"][..], 0.25),
        (&["a", "third"][..], 1.0 / 3.0),
    ] {
        if super::words::has(w, pat) && (has(w, &["weight"]) || has(w, &["to"]) || has(w, &["at"]))
        {
            return Some(v);
        }
    }
    None
}

/// A number in the clause: Some(Ok(value in [0, 1])) or an out-of-range refusal.
fn number(w: &[&str]) -> Option<Result<f64, NotUnderstood>> {
    if let Some(v) = spoken_number(w) {
        return Some(Ok(v));
    }
    let mut found = Vec::new();
    for (k, t) in w.iter().enumerate() {
        let (digits, pct) = match t.strip_suffix('%') {
            Some(d) => (d, true),
            None => (*t, matches!(w.get(k + 1), Some(&("percent" | "%")))),
        };
        let v = match digits {
            "zero" => Some(0.0),
            d => d.parse::<f64>().ok().filter(|v| v.is_finite()),
        };
        if let Some(v) = v {
            found.push(if pct { v / 100.0 } else { v });
        }
    }
    match found.as_slice() {
        [] => None,
        [v] if (0.0..=1.0).contains(v) => Some(Ok(*v)),
        [v] => Some(Err(refuse_with(
            format!(
                "weights go from 0 to 1 (or 0% to 100%); {} is out of range",
                super::words::format_count(*v)
            ),
            &["make spatial 0.5", "set convenience to 40%"],
        ))),
        _ => Some(Err(refuse_with(
            "give one number for one construct at a time, e.g. 'make spatial 0.5'",
            &["make spatial 0.5"],
        ))),
    }
}

fn clauses<'a, 'b>(w: &'b [&'a str]) -> Vec<&'b [&'a str]> {
    let breaks = |k: usize| -> bool {
        match w[k] {
            "," | "and" | "but" | "while" | "whereas" | "plus" | "though" | "although" | "yet"
            | "because" | "since" | ":" => true,
            // "so" joins clauses ("nobody visits, so …"), not "so much" or "so important".
            "so" => !w.get(k + 1).is_some_and(|n| {
                matches!(
                    *n,
                    "much"
                        | "many"
                        | "important"
                        | "bothered"
                        | "fussed"
                        | "keen"
                        | "very"
                        | "far"
                        | "long"
                        | "often"
                        | "little"
                        | "strict"
                        | "worried"
                )
            }),
            _ => false,
        }
    };
    let mut out = Vec::new();
    let mut start = 0;
    for k in 0..w.len() {
        if breaks(k) {
            if k > start {
                out.push(&w[start..k]);
            }
            start = k + 1;
        }
    }
    if start < w.len() {
        out.push(&w[start..]);
    }
    out
}

/// One clause: its construct slots and how they change (`None`: no direction named).
type ClauseReading = Option<(Vec<Vec<Construct>>, Option<How>)>;

fn clause(c: &[&str], cx: &Context) -> Result<ClauseReading, NotUnderstood> {
    let mut used = vec![false; c.len()];
    let named = mentions(c, &mut used);
    let top = consume(c, &mut used, TOP);
    let bottom = consume(c, &mut used, BOTTOM);
    let all = consume(
        c,
        &mut used,
        &[&["do", "not", "care", "at", "all"], &["not", "at", "all"]],
    );
    let any_more = has(c, &["any", "more"]) || c.contains(&"anymore");
    // "don't care so much" is less, not "don't care": the negated-less phrases first.
    let negated_less: Vec<&[&str]> = LESS
        .iter()
        .copied()
        .filter(|p| matches!(p.first(), Some(&("do" | "does" | "not"))))
        .collect();
    let less_first = consume(c, &mut used, &negated_less);
    let mut zero = consume(c, &mut used, ZERO) || all;
    let unsure = !zero && consume(c, &mut used, LESS_OR_ZERO);
    if unsure && any_more {
        zero = true;
    }
    let less = consume(c, &mut used, LESS) || less_first;
    let strong_more = consume(c, &mut used, STRONG_MORE);
    let more = consume(c, &mut used, MORE) || strong_more;
    let twice = c.contains(&"twice") || c.contains(&"double");
    let negated_more = more
        && !zero
        && !less
        && c.iter()
            .enumerate()
            .any(|(k, t)| matches!(*t, "not" | "never") && !used[k]);
    // "less mess", "more clutter": words against a construct turn the direction round.
    let against = !named.is_empty() && named.iter().all(|m| NEGATIVE.contains(&c[m.start]));
    // Only a real direction lets similarity read a description: "have", "keep", "make"
    // or "put" alone say too little ("that's how I've always kept a kitchen").
    let directed = zero
        || less
        || strong_more
        || top
        || bottom
        || unsure
        || (more
            && c.iter().any(|t| {
                matches!(
                    *t,
                    "want"
                        | "like"
                        | "care"
                        | "prefer"
                        | "important"
                        | "matters"
                        | "priority"
                        | "value"
                        | "need"
                        | "should"
                        | "ought"
                        | "rather"
                        | "love"
                )
            }));
    // "It's not that I don't care what visitors think": the negation is rhetorical; the
    // clause names what, and another says how.
    if RHETORICAL.iter().any(|lead| super::words::starts(c, lead)) {
        return Ok(if named.is_empty() {
            None
        } else {
            Some((named.into_iter().map(|m| m.constructs).collect(), None))
        });
    }
    let slots: Vec<Vec<Construct>> = if named.is_empty() {
        // A description read by similarity only where the clause itself says which way.
        let description = if directed {
            described(cx, &descriptive(c, &used))
        } else {
            None
        };
        match description {
            Some(slot) => vec![slot],
            // How, but not what ("…, and that's how I'd like it"): lent to a clause that
            // names the construct.
            None if zero || less || more || top || bottom || unsure => Vec::new(),
            None => return Ok(None),
        }
    } else {
        named.into_iter().map(|m| m.constructs).collect()
    };
    if slots.len() > 1 && (top || bottom) {
        return Err(refuse_with(
            "only one thing can be the most (or least) important; name one",
            &["convenience is the most important thing"],
        ));
    }
    // Caring words ("matters", "important") go with "less" ("matters a little less"); a
    // real "more" does not.
    let more = more && (strong_more || !(less || zero));
    if strong_more && (less || zero) && !any_more {
        let name = slots
            .first()
            .and_then(|s| s.first())
            .map(|c| c.title())
            .unwrap_or("that construct");
        return Err(refuse_with(
            format!("that says both more and less about {name}"),
            &["convenience matters more to me", "a bit less about layout"],
        ));
    }
    let how = if unsure && !any_more {
        Some(How::LessOrZero)
    } else if top {
        Some(How::Top)
    } else if bottom {
        Some(How::Bottom)
    } else if zero || (negated_more && any_more) {
        Some(How::Change {
            direction: Direction::Less,
            strength: 1.0,
            zero: true,
        })
    } else if less || negated_more {
        Some(How::Change {
            direction: Direction::Less,
            strength: intensity(c, &used),
            zero: false,
        })
    } else if more {
        Some(How::Change {
            direction: Direction::More,
            strength: if twice { 2.0 } else { intensity(c, &used) },
            zero: false,
        })
    } else {
        None
    };
    let how = match how {
        Some(How::Change {
            direction,
            strength,
            zero: false,
        }) if against => Some(How::Change {
            direction: match direction {
                Direction::More => Direction::Less,
                Direction::Less => Direction::More,
            },
            strength,
            zero: false,
        }),
        other => other,
    };
    if how.is_none() && slots.len() > 1 {
        return Err(refuse_with(
            format!(
                "that names {} at once; change one at a time, e.g. 'convenience matters more, layout less'",
                slots
                    .iter()
                    .filter_map(|s| s.first())
                    .map(|c| c.title())
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
            &["convenience matters more and layout less"],
        ));
    }
    Ok(Some((slots, how)))
}

fn intensity(c: &[&str], used: &[bool]) -> f64 {
    let free = |k: usize| !used[k];
    if c.iter()
        .enumerate()
        .any(|(k, t)| free(k) && STRONG.contains(t))
    {
        2.0
    } else if c
        .iter()
        .enumerate()
        .any(|(k, t)| free(k) && WEAK.contains(t))
    {
        0.5
    } else {
        1.0
    }
}
