//! The pieces a re-weighting is read into — which construct slot changes how — and how
//! they settle into one intent, or into a question back when a slot could mean two
//! constructs.

use super::constructs::LEXICON;
use super::reading_types::{Choice, NotUnderstood, Question, Reading, refuse_with};
use super::weight_words::NOT_DESCRIPTIVE;
use crate::constructs::Construct;
use crate::dialogue::intent::{Direction, Intent, WeightChange, check_consistent};
use crate::dialogue::semantic::gloss;

/// How one construct changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum How {
    Change {
        direction: Direction,
        strength: f64,
        zero: bool,
    },
    Top,
    Bottom,
    /// "not important": less, or not at all — the person is asked.
    LessOrZero,
}

/// A construct slot (one, or candidates to ask about) and what happens to it.
#[derive(Debug, Clone)]
pub(super) struct Part {
    pub slot: Vec<Construct>,
    pub how: How,
}

pub(super) fn more_or_less_of_what() -> NotUnderstood {
    refuse_with(
        "more or less of what? Name a construct: layout, convenience, grouping or what other people expect",
        &["convenience matters more to me", "a bit less about layout"],
    )
}

/// The words of `w` that describe (not consumed, not direction words).
pub(super) fn descriptive<'a>(w: &[&'a str], used: &[bool]) -> Vec<&'a str> {
    w.iter()
        .enumerate()
        .filter(|(k, t)| !used[*k] && !NOT_DESCRIPTIVE.contains(t) && **t != ",")
        .map(|(_, t)| *t)
        .collect()
}

/// The intent of settled parts.
fn intent_of(parts: &[(Construct, How)]) -> Result<Intent, NotUnderstood> {
    if let [(c, how @ (How::Top | How::Bottom))] = parts {
        return Ok(Intent::Rank {
            construct: *c,
            top: *how == How::Top,
        });
    }
    let mut changes = Vec::new();
    for (c, how) in parts {
        match how {
            How::Change {
                direction,
                strength,
                zero,
            } => changes.push(WeightChange {
                construct: *c,
                direction: *direction,
                strength: *strength,
                zero: *zero,
            }),
            How::Top | How::Bottom | How::LessOrZero => {
                return Err(refuse_with(
                    "say what is most important on its own, e.g. 'convenience is the most important thing'",
                    &["convenience is the most important thing"],
                ));
            }
        }
    }
    check_consistent(&changes)
        .map_err(|reason| refuse_with(reason, &["convenience matters more to me"]))?;
    Ok(Intent::Reweight(changes))
}

/// Settle the parts: one intent, or a question when one slot could mean two constructs.
pub(super) fn finish(parts: Vec<Part>) -> Reading {
    // The same construct said twice the same way is said once (the stronger wording).
    let mut unique: Vec<Part> = Vec::new();
    for p in parts {
        let same = unique.iter_mut().find(|u| {
            u.slot == p.slot
                && match (u.how, p.how) {
                    (
                        How::Change {
                            direction: a,
                            zero: za,
                            ..
                        },
                        How::Change {
                            direction: b,
                            zero: zb,
                            ..
                        },
                    ) => a == b && za == zb,
                    (a, b) => a == b,
                }
        });
        match same {
            Some(u) => {
                if let (How::Change { strength: a, .. }, How::Change { strength: b, .. }) =
                    (&mut u.how, p.how)
                {
                    *a = a.max(b);
                }
            }
            None => unique.push(p),
        }
    }
    let parts = unique;
    if let Some(k) = parts.iter().position(|p| p.how == How::LessOrZero) {
        if parts.iter().filter(|p| p.how == How::LessOrZero).count() > 1 || parts[k].slot.len() > 1
        {
            return Reading::Refuse(refuse_with(
                "say whether it should count less or not at all, e.g. 'convenience matters less' or 'convenience doesn't matter at all'",
                &[
                    "convenience matters less",
                    "convenience doesn't matter at all",
                ],
            ));
        }
        let c = parts[k].slot[0];
        let with = |how: How| {
            let settled: Vec<(Construct, How)> = parts
                .iter()
                .enumerate()
                .map(|(j, p)| (p.slot[0], if j == k { how } else { p.how }))
                .collect();
            intent_of(&settled)
        };
        let (less, zero) = match (
            with(How::Change {
                direction: Direction::Less,
                strength: 1.0,
                zero: false,
            }),
            with(How::Change {
                direction: Direction::Less,
                strength: 1.0,
                zero: true,
            }),
        ) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(e), _) | (_, Err(e)) => return Reading::Refuse(e),
        };
        return Reading::Ask(Question {
            text: format!("Should {} count less, or not at all?", c.title()),
            choices: vec![
                Choice {
                    label: "less".into(),
                    keys: vec!["less".into(), "lower".into(), "bit".into(), "little".into()],
                    intent: less,
                },
                Choice {
                    label: "not at all".into(),
                    keys: vec![
                        "all".into(),
                        "zero".into(),
                        "none".into(),
                        "ignore".into(),
                        "nothing".into(),
                    ],
                    intent: zero,
                },
            ],
        });
    }
    let ambiguous: Vec<usize> = (0..parts.len())
        .filter(|&k| parts[k].slot.len() > 1)
        .collect();
    match ambiguous.as_slice() {
        [] => {
            let settled: Vec<(Construct, How)> = parts.iter().map(|p| (p.slot[0], p.how)).collect();
            intent_of(&settled).into()
        }
        [k] => {
            let k = *k;
            let mut choices = Vec::new();
            for &c in &parts[k].slot {
                let settled: Vec<(Construct, How)> = parts
                    .iter()
                    .enumerate()
                    .map(|(j, p)| (if j == k { c } else { p.slot[0] }, p.how))
                    .collect();
                match intent_of(&settled) {
                    Ok(intent) => choices.push(choice(c, intent)),
                    Err(e) => return Reading::Refuse(e),
                }
            }
            question(choices)
        }
        _ => Reading::Refuse(refuse_with(
            "I'm not sure which constructs you mean; name them, e.g. 'grouping matters more than what guests expect'",
            &["grouping matters more than what guests expect"],
        )),
    }
}

/// Words too common to pick a reading in an answer.
const NOT_KEYS: &[&str] = &[
    "what", "the", "things", "thing", "you", "keeping", "where", "they", "are", "near", "use",
    "used", "often", "within", "to", "of", "it", "in", "at",
];

pub(super) fn choice(c: Construct, intent: Intent) -> Choice {
    let mut keys: Vec<String> = vec![c.key().to_string()];
    keys.extend(c.title().split(' ').map(str::to_string));
    keys.extend(gloss(c).split(' ').map(str::to_string));
    // Every word the lexicon reads as this construct alone picks it ("neighbours").
    for (phrase, cs) in LEXICON {
        if cs == &[c] {
            keys.extend(phrase.iter().map(|w| w.to_string()));
        }
    }
    keys.retain(|k| k.len() > 2 && !NOT_KEYS.contains(&k.as_str()));
    keys.sort();
    keys.dedup();
    Choice {
        label: format!("{} ({})", gloss(c), c.title()),
        keys,
        intent,
    }
}

pub(super) fn question(choices: Vec<Choice>) -> Reading {
    let labels: Vec<&str> = choices.iter().map(|c| c.label.as_str()).collect();
    Reading::Ask(Question {
        text: format!("Do you mean {}?", labels.join(" or ")),
        choices,
    })
}

/// The question for a construct slot of several candidates.
pub(super) fn ask(cs: &[Construct], build: impl Fn(Construct) -> Intent) -> Reading {
    question(cs.iter().map(|&c| choice(c, build(c))).collect())
}

pub(super) fn more(strength: f64) -> How {
    How::Change {
        direction: Direction::More,
        strength,
        zero: false,
    }
}

pub(super) fn less(strength: f64) -> How {
    How::Change {
        direction: Direction::Less,
        strength,
        zero: false,
    }
}
