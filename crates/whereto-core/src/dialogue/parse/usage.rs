//! Usage facts: "I use the tea towel every day", "I rarely use the kettle".

use super::spans::{content, object_of};
use super::words::starts;
use super::{NotUnderstood, Parsed, refuse, refuse_with};
use crate::dialogue::intent::{Intent, MAX_PER_WEEK};
use crate::scene::Scene;

pub(super) const USE_WORDS: &[&str] = &["use", "uses", "used", "using", "need", "needs"];

pub(super) fn count_word(t: &str) -> Option<f64> {
    let n = match t {
        "one" | "once" | "a" => 1.0,
        "two" | "twice" => 2.0,
        "three" | "thrice" => 3.0,
        "four" => 4.0,
        "five" => 5.0,
        "six" => 6.0,
        "seven" => 7.0,
        "eight" => 8.0,
        "nine" => 9.0,
        "ten" => 10.0,
        "several" | "few" => 3.0,
        "many" => 5.0,
        _ => return t.parse::<f64>().ok().filter(|v| v.is_finite()),
    };
    Some(n)
}

/// Uses per week of one period word.
pub(super) fn period(t: &str) -> Option<f64> {
    match t {
        "day" | "days" | "daily" => Some(7.0),
        "week" | "weeks" | "weekly" => Some(1.0),
        "month" | "months" | "monthly" => Some(0.25),
        "year" | "years" | "yearly" => Some(1.0 / 52.0),
        _ => None,
    }
}

/// A frequency phrase: (uses per week, start, length).
pub(super) fn frequency(w: &[&str]) -> Option<Result<(f64, usize, usize), NotUnderstood>> {
    const FIXED: &[(&[&str], f64)] = &[
        (&["every", "other", "day"], 3.5),
        (&["all", "the", "time"], 14.0),
        (&["every", "single", "day"], 7.0),
        (&["every", "day"], 7.0),
        (&["each", "day"], 7.0),
        (&["every", "morning"], 7.0),
        (&["every", "evening"], 7.0),
        (&["every", "night"], 7.0),
        (&["everyday"], 7.0),
        (&["daily"], 7.0),
        (&["every", "week"], 1.0),
        (&["each", "week"], 1.0),
        (&["every", "weekend"], 1.0),
        (&["weekly"], 1.0),
        (&["every", "month"], 0.25),
        (&["monthly"], 0.25),
        (&["constantly"], 14.0),
        (&["hardly", "ever"], 0.25),
        (&["almost", "never"], 0.25),
        (&["rarely"], 0.25),
        (&["seldom"], 0.25),
        (&["occasionally"], 0.5),
        (&["never"], 0.0),
    ];
    for i in 0..w.len() {
        if let Some(f) = counted(w, i) {
            return Some(f);
        }
        for (pat, v) in FIXED {
            if starts(&w[i..], pat) {
                return Some(Ok((*v, i, pat.len())));
            }
        }
    }
    let vague = [
        "often",
        "frequently",
        "sometimes",
        "lot",
        "much",
        "regularly",
    ];
    w.iter().any(|t| vague.contains(t)).then(|| {
        Err(refuse_with(
            "how often, roughly? Say, for example, 'every day', 'twice a week' or 'rarely'",
            &[
                "I use the kettle every day",
                "I use the tea towel twice a day",
                "I rarely use the kettle",
            ],
        ))
    })
}

/// "3 times a week", "twice a day", "once daily", "a few times a month".
pub(super) fn counted(w: &[&str], i: usize) -> Option<Result<(f64, usize, usize), NotUnderstood>> {
    let mut k = i;
    if w.get(k) == Some(&"a") && w.get(k + 1) == Some(&"few") {
        k += 1;
    }
    let n = count_word(w.get(k)?)?;
    let once_twice = matches!(w[k], "once" | "twice" | "thrice");
    k += 1;
    if w.get(k) == Some(&"times") {
        k += 1;
    } else if !once_twice {
        return None;
    }
    if matches!(w.get(k), Some(&("a" | "per" | "each" | "every" | "an"))) {
        k += 1;
    }
    let per = period(w.get(k)?)?;
    let v = n * per;
    let len = k + 1 - i;
    if !(0.0..=MAX_PER_WEEK).contains(&v) {
        return Some(Err(refuse(format!(
            "{v} uses a week is more than I can take seriously (at most {MAX_PER_WEEK})"
        ))));
    }
    Some(Ok((v, i, len)))
}

pub(super) fn usage(w: &[&str], scene: &Scene, original: &str) -> Option<Parsed> {
    let u = w.iter().position(|t| USE_WORDS.contains(t))?;
    let negated = u >= 2 && w[u - 2..u] == ["do", "not"] || u >= 1 && w[u - 1] == "not";
    let (per_week, start, len) = match frequency(w) {
        Some(Ok(f)) => f,
        Some(Err(e)) if negated => {
            let _ = e;
            (0.25, w.len(), 0)
        }
        Some(Err(e)) => return Some(Err(e)),
        None if negated => (0.0, w.len(), 0),
        None => {
            return Some(Err(refuse_with(
                "how often do you use it? Say, for example, 'every day', 'twice a week' or 'rarely'",
                &["I use the tea towel every day", "I rarely use the kettle"],
            )));
        }
    };
    let rest: Vec<&str> = w
        .iter()
        .enumerate()
        .filter(|&(k, t)| (k < start || k >= start + len) && !USE_WORDS.contains(t))
        .map(|(_, t)| *t)
        .collect();
    let after: Vec<&str> = rest[u.min(rest.len())..].to_vec();
    let span = if content_names(&after).is_empty() {
        rest[..u.min(rest.len())].to_vec()
    } else {
        after
    };
    let span = content_names(&span);
    let object = match object_of(scene, &span) {
        Ok(o) => o,
        Err(e) => return Some(Err(e)),
    };
    let words = crate::text::sanitize(original.trim());
    Some(Ok(Intent::Usage {
        object,
        per_week,
        words,
    }))
}

pub(super) fn content_names<'a>(w: &[&'a str]) -> Vec<&'a str> {
    const SKIP: &[&str] = &[
        "i", "we", "get", "gets", "am", "really", "only", "actually", "probably", "usually",
        "maybe", "just", "much", "lot", "often", "a", "times", "time",
    ];
    content(w)
        .into_iter()
        .filter(|t| !SKIP.contains(t))
        .collect()
}
