//! Questions: "why is the kettle there?", "why not the drawers?", "what about …",
//! "wouldn't the kettle be better in the drawers?", "could the cleaner go under the
//! sink?", "where did you put the bananas?".

use super::reading_types::{Context, Reading, refuse_with};
use super::spans::{content, split_prep, with_object, with_pair, with_place};
use super::words::{find, starts};
use crate::dialogue::intent::Intent;

/// Leads of a "why not there?" question.
const WHY_NOT_LEADS: &[&[&str]] = &[
    &["what", "about"],
    &["how", "about"],
    &["what", "if"],
    &["why", "not"],
    &["would", "not"],
    &["could", "not"],
    &["should", "not"],
    &["would"],
    &["could"],
    &["can"],
    &["should"],
    &["is", "not"],
    &["is"],
    &["are"],
];

/// Words of a hypothetical ("better in the drawers", "go in the fridge").
const HYPOTHETICAL: &[&str] = &[
    "better", "go", "fit", "be", "live", "stay", "belong", "put", "move", "work",
];

pub(super) fn question(w: &[&str], asked: bool, cx: &Context) -> Option<Reading> {
    let why = starts(w, &["why"]) || starts(w, &["how", "come"]);
    // "where is …?" asks; "where things fit matters more" says.
    let where_ = (starts(w, &["where"])
        && w.get(1).is_some_and(|t| {
            matches!(
                *t,
                "is" | "are"
                    | "did"
                    | "does"
                    | "do"
                    | "would"
                    | "will"
                    | "has"
                    | "have"
                    | "should"
                    | "can"
                    | "was"
                    | "were"
            )
        }))
        || starts(w, &["explain"]);
    let about =
        starts(w, &["what", "about"]) || starts(w, &["how", "about"]) || starts(w, &["what", "if"]);
    let doing = (starts(w, &["what", "is"]) && find(w, &["doing"]).is_some())
        || starts(w, &["what", "is", "the", "reasoning"])
        || starts(w, &["what", "is", "the", "reason"])
        || starts(w, &["what", "is", "the", "thinking"])
        || starts(w, &["what", "is", "the", "logic"])
        || starts(w, &["what", "is", "the", "idea"])
        || starts(w, &["what", "made", "you"])
        || starts(w, &["how", "did"])
        || starts(w, &["explain", "why"]);
    if why || where_ || about || doing {
        return Some(why_or_why_not(w, about, cx));
    }
    // "wouldn't the kettle be better in the drawers?", "could the cleaner go in the cabinet?"
    if asked
        && WHY_NOT_LEADS.iter().any(|l| starts(w, l))
        && w.iter().any(|t| HYPOTHETICAL.contains(t))
        && split_prep(w).is_some()
    {
        let words = content(w);
        let words: Vec<&str> = words
            .into_iter()
            .filter(|t| !HYPOTHETICAL.contains(t) && !matches!(*t, "can" | "could" | "off"))
            .collect();
        if let Some((x, _, y)) = split_prep(&words) {
            // "could the things I use often be closer to hand?": a wish, not a question
            // about one object; and "can X always go in Y?" asks for a pin.
            if x.iter().any(|t| super::placement::GENERIC.contains(t)) || w.contains(&"always") {
                return None;
            }
            return Some(why_not(cx, &words, x, y));
        }
    }
    None
}

fn why_or_why_not(w: &[&str], about: bool, cx: &Context) -> Reading {
    let words: Vec<&str> = content(w)
        .into_iter()
        .filter(|t| {
            !matches!(
                *t,
                "doing"
                    | "did"
                    | "reasoning"
                    | "reason"
                    | "behind"
                    | "made"
                    | "went"
                    | "ended"
                    | "end"
                    | "up"
                    | "that"
            ) && (!matches!(*t, "it" | "them") || w.len() <= 3)
        })
        .collect();
    let (x, y) = match split_prep(&words) {
        Some((x, _, y)) => (x.to_vec(), y.to_vec()),
        None => (words.clone(), Vec::new()),
    };
    let negated = w.contains(&"not") || about;
    if negated {
        return why_not(cx, &words, &x, &y);
    }
    let x = if x.is_empty() && content(w).iter().any(|t| matches!(*t, "it" | "them")) {
        vec!["it"]
    } else {
        x
    };
    if x.is_empty()
        && let Some(object) = cx.last_object
    {
        return Reading::Intent(Intent::WhyHere { object });
    }
    if x.is_empty() {
        return Reading::Refuse(refuse_with(
            "which object? Ask, for example, 'why is the kettle on the countertop?'",
            &[
                "why is the kettle on the countertop?",
                "why not the drawers?",
            ],
        ));
    }
    with_object(cx, &x, &|object| Intent::WhyHere { object })
}

fn why_not(cx: &Context, words: &[&str], x: &[&str], y: &[&str]) -> Reading {
    // "how about the countertop for the kettle?": the place, then the object.
    if let Some(k) = words.iter().position(|t| *t == "for")
        && k > 0
        && k + 1 < words.len()
    {
        return with_pair(cx, &words[k + 1..], &words[..k], &|object, receptacle| {
            Intent::WhyNot {
                object: Some(object),
                receptacle,
            }
        });
    }
    // "why not the drawers?": no preposition, the words name the place.
    let (x, y) = if y.is_empty() {
        (&[][..], words)
    } else {
        (x, y)
    };
    let x: Vec<&str> = x
        .iter()
        .copied()
        .filter(|t| !matches!(*t, "putting" | "moving" | "keeping"))
        .collect();
    if y.is_empty() {
        return Reading::Refuse(refuse_with(
            "which place? Ask, for example, 'why not the drawers?'",
            &[
                "why not the drawers?",
                "why not put the kettle in the drawers?",
            ],
        ));
    }
    if x.is_empty() {
        return with_place(cx, y, &|receptacle| Intent::WhyNot {
            object: None,
            receptacle,
        });
    }
    with_pair(cx, &x, y, &|object, receptacle| Intent::WhyNot {
        object: Some(object),
        receptacle,
    })
}
