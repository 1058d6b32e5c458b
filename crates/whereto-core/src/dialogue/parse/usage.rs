//! Usage facts: "I use the tea towel every day", "I barely ever use the kettle", "like 5
//! times a day", "every evening", "once a month", "every day, many times".

use super::reading_types::{Context, NotUnderstood, Reading, refuse, refuse_with};
use super::spans::{content, with_object};
use super::words::starts;
use crate::dialogue::intent::{Intent, MAX_PER_WEEK};

/// Verbs of using something; a frequency without one of these is not a usage fact
/// unless the utterance is nothing but an object and a frequency.
const USE_WORDS: &[&str] = &[
    "use", "uses", "used", "using", "need", "needs", "grab", "grabs", "take", "takes", "open",
    "opens", "make", "makes", "drink", "eat", "eats", "wear", "wears", "play", "plays", "read",
    "reads", "cook", "touch", "touches", "touched", "pick", "picks", "wash", "light", "lights",
    "charge", "wipe", "boil", "boils", "have", "has", "flick", "browse", "wrap", "listen", "write",
    "fetch", "reach",
];

/// Words of a time of day or week: not the object ("twice a day, morning and night").
const TIMES: &[&str] = &[
    "morning",
    "mornings",
    "night",
    "nights",
    "evening",
    "evenings",
    "afternoon",
    "breakfast",
    "lunch",
    "dinner",
    "weekend",
    "weekends",
    "weekday",
    "weekdays",
    "day",
    "week",
    "month",
];

/// Counted frequencies ("3 times a week").
fn count_word(t: &str) -> Option<f64> {
    let n = match t {
        "one" | "once" | "a" | "an" => 1.0,
        "two" | "twice" | "couple" => 2.0,
        "three" | "thrice" => 3.0,
        "four" => 4.0,
        "five" => 5.0,
        "six" => 6.0,
        "seven" => 7.0,
        "eight" => 8.0,
        "nine" => 9.0,
        "ten" => 10.0,
        "twelve" | "dozen" => 12.0,
        "twenty" => 20.0,
        "several" | "few" | "multiple" => 3.0,
        "many" | "lots" => 5.0,
        _ => {
            let digits = t.strip_suffix('x').unwrap_or(t);
            return digits.parse::<f64>().ok().filter(|v| v.is_finite());
        }
    };
    Some(n)
}

/// Uses per week of one period word.
fn period(t: &str) -> Option<f64> {
    match t {
        "day" | "days" | "daily" => Some(7.0),
        "week" | "weeks" | "weekly" => Some(1.0),
        "fortnight" => Some(0.5),
        "month" | "months" | "monthly" => Some(0.25),
        "year" | "years" | "yearly" => Some(1.0 / 52.0),
        "morning" | "evening" | "night" | "afternoon" => Some(7.0),
        "hour" => Some(7.0 * 12.0),
        _ => None,
    }
}

/// A frequency phrase: (uses per week, start, length).
type Frequency = Result<(f64, usize, usize), NotUnderstood>;

/// Fixed phrases, longest first within a shared start.
const FIXED: &[(&[&str], f64)] = &[
    (&["every", "day", ",", "many", "times"], 21.0),
    (&["every", "day", "many", "times"], 21.0),
    (&["every", "day", ",", "several", "times"], 21.0),
    (&["every", "day", "several", "times"], 21.0),
    (&["many", "times", "every", "day"], 21.0),
    (&["many", "times", "a", "day"], 21.0),
    (&["lots", "of", "times", "a", "day"], 21.0),
    (&["more", "than", "once", "a", "day"], 14.0),
    (&["several", "times", "a", "day"], 21.0),
    (&["all", "day", "long"], 35.0),
    (&["all", "day"], 35.0),
    (&["at", "every", "meal"], 21.0),
    (&["with", "every", "meal"], 21.0),
    (&["every", "meal"], 21.0),
    (&["every", "other", "day"], 3.5),
    (&["every", "couple", "of", "days"], 3.5),
    (&["every", "few", "days"], 2.0),
    (&["every", "two", "days"], 3.5),
    (&["every", "2", "days"], 3.5),
    (&["every", "two", "weeks"], 0.5),
    (&["every", "2", "weeks"], 0.5),
    (&["every", "other", "week"], 0.5),
    (&["once", "or", "twice", "a", "week"], 1.5),
    (&["once", "or", "twice", "a", "day"], 10.5),
    (&["a", "couple", "of", "times", "a", "week"], 2.0),
    (&["a", "couple", "of", "times", "a", "day"], 14.0),
    (&["a", "couple", "of", "times", "a", "month"], 0.5),
    (&["a", "few", "times", "a", "week"], 3.0),
    (&["a", "few", "times", "a", "day"], 21.0),
    (&["a", "few", "times", "a", "month"], 0.75),
    (&["a", "few", "times", "a", "year"], 0.06),
    (&["almost", "every", "day"], 6.0),
    (&["nearly", "every", "day"], 6.0),
    (&["most", "days"], 5.0),
    (&["all", "the", "time"], 14.0),
    (&["every", "single", "day"], 7.0),
    (&["every", "day"], 7.0),
    (&["each", "day"], 7.0),
    (&["every", "morning"], 7.0),
    (&["each", "morning"], 7.0),
    (&["every", "evening"], 7.0),
    (&["each", "evening"], 7.0),
    (&["every", "night"], 7.0),
    (&["each", "night"], 7.0),
    (&["every", "afternoon"], 7.0),
    (&["nightly"], 7.0),
    (&["everyday"], 7.0),
    (&["daily"], 7.0),
    (&["on", "weekends"], 2.0),
    (&["at", "weekends"], 2.0),
    (&["every", "weekend"], 1.0),
    (&["every", "week"], 1.0),
    (&["each", "week"], 1.0),
    (&["weekly"], 1.0),
    (&["fortnightly"], 0.5),
    (&["every", "month"], 0.25),
    (&["each", "month"], 0.25),
    (&["monthly"], 0.25),
    (&["every", "year"], 1.0 / 52.0),
    (&["yearly"], 1.0 / 52.0),
    (&["constantly"], 14.0),
    (&["barely", "ever"], 0.25),
    (&["hardly", "ever"], 0.25),
    (&["almost", "never"], 0.25),
    (&["nearly", "never"], 0.25),
    (&["very", "rarely"], 0.25),
    (&["rarely"], 0.25),
    (&["seldom"], 0.25),
    (&["barely"], 0.25),
    (&["hardly"], 0.25),
    (&["once", "in", "a", "while"], 0.5),
    (&["now", "and", "then"], 0.5),
    (&["now", "and", "again"], 0.5),
    (&["from", "time", "to", "time"], 0.5),
    (&["every", "so", "often"], 0.5),
    (&["occasionally"], 0.5),
    (&["sometimes"], 1.0),
    (&["nobody", "ever"], 0.0),
    (&["no", "one", "ever"], 0.0),
    (&["never", "ever"], 0.0),
    (&["never"], 0.0),
];

fn frequency(w: &[&str]) -> Option<Frequency> {
    for i in 0..w.len() {
        for (pat, v) in FIXED {
            if starts(&w[i..], pat) {
                return Some(Ok((*v, i, pat.len())));
            }
        }
        if let Some(f) = counted(w, i) {
            return Some(f);
        }
    }
    let vague = ["often", "frequently", "lot", "much", "regularly"];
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

/// "3 times a week", "twice a day", "once daily", "5x a week", "like 5 times a day".
fn counted(w: &[&str], i: usize) -> Option<Frequency> {
    let mut k = i;
    if w.get(k) == Some(&"a") && matches!(w.get(k + 1), Some(&("few" | "couple"))) {
        k += 1;
    }
    let n = count_word(w.get(k)?)?;
    let once_twice = matches!(w[k], "once" | "twice" | "thrice") || w[k].ends_with('x');
    k += 1;
    if w.get(k) == Some(&"of") {
        k += 1;
    }
    if matches!(w.get(k), Some(&("times" | "time"))) {
        k += 1;
    } else if !once_twice {
        return None;
    }
    if matches!(
        w.get(k),
        Some(&("a" | "per" | "each" | "every" | "an" | "in" | "a,"))
    ) {
        k += 1;
    }
    let per = period(w.get(k)?)?;
    let v = n * per;
    let len = k + 1 - i;
    if v < 0.0 {
        return Some(Err(refuse_with(
            "how often something is used can't be negative; say, for example, 'twice a week' or 'never'",
            &[
                "I use the kettle twice a week",
                "I never use the cracker box",
            ],
        )));
    }
    if v > MAX_PER_WEEK {
        return Some(Err(refuse(format!(
            "{} uses a week is more than I can take seriously (at most {MAX_PER_WEEK})",
            super::words::format_count(v)
        ))));
    }
    Some(Ok((v, i, len)))
}

/// Words that are neither the object nor the frequency.
const SKIP: &[&str] = &[
    "i",
    "we",
    "you",
    "they",
    "get",
    "gets",
    "am",
    "really",
    "only",
    "actually",
    "probably",
    "usually",
    "maybe",
    "just",
    "much",
    "lot",
    "often",
    "a",
    "times",
    "time",
    "like",
    "about",
    "around",
    "roughly",
    "approximately",
    "almost",
    "say",
    "at",
    "least",
    "most",
    "with",
    "for",
    "honestly",
    "from",
    "out",
    "up",
];

fn names_of<'a>(w: &[&'a str]) -> Vec<&'a str> {
    content(w)
        .into_iter()
        .filter(|t| {
            !SKIP.contains(t)
                && !USE_WORDS.contains(t)
                && !TIMES.contains(t)
                && !matches!(
                    *t,
                    "nobody"
                        | "everyone"
                        | "ever"
                        | "kids"
                        | "family"
                        | "my"
                        | "our"
                        | "through"
                        | "and"
                        | "or"
                        | "on"
                        | "in"
                        | "the"
                )
        })
        .collect()
}

pub(super) fn usage(w: &[&str], cx: &Context, original: &str) -> Option<Reading> {
    // "the things I use every day should be within reach": about things in general.
    if w.iter()
        .any(|t| matches!(*t, "things" | "everything" | "stuff" | "items" | "whatever"))
    {
        return None;
    }
    let verb = w.iter().position(|t| USE_WORDS.contains(t));
    // Saying what is not done ("doesn't have a fixed place") is a usage of 0 only with a
    // verb of using.
    let real_verb = verb.is_some_and(|u| {
        matches!(
            w[u],
            "use" | "uses" | "used" | "using" | "need" | "needs" | "touch" | "touches" | "touched"
        )
    });
    let negated = real_verb
        && verb.is_some_and(|u| {
            u >= 2 && w[u - 2..u] == ["do", "not"]
                || u >= 1 && matches!(w[u - 1], "not" | "never")
                || u >= 2 && w[u - 2..u] == ["no", "longer"]
        });
    let found = frequency(w);
    let (per_week, start, len) = match (found, verb) {
        (Some(Ok(f)), _) => f,
        (Some(Err(_)), Some(_)) if negated => (0.25, w.len(), 0),
        (Some(Err(e)), Some(u)) if matches!(w[u], "use" | "uses" | "used" | "using") => {
            return Some(Reading::Refuse(e));
        }
        (Some(Err(_)), _) => return None,
        (None, Some(_)) if negated => (0.0, w.len(), 0),
        (None, Some(_)) if real_verb && w.iter().any(|t| matches!(*t, "anymore" | "longer")) => {
            (0.0, w.len(), 0)
        }
        (None, Some(u))
            if (starts(w, &["i"]) || starts(w, &["we"]))
                && matches!(w[u], "use" | "uses" | "used" | "using") =>
        {
            return Some(Reading::Refuse(refuse_with(
                "how often do you use it? Say, for example, 'every day', 'twice a week' or 'rarely'",
                &["I use the tea towel every day", "I rarely use the kettle"],
            )));
        }
        _ => return None,
    };
    let rest: Vec<&str> = w
        .iter()
        .enumerate()
        .filter(|&(k, _)| k < start || k >= start + len)
        .map(|(_, t)| *t)
        .collect();
    // A place named: a rule about where it goes, not how often it is used.
    if !real_verb
        && let Some((_, _, y)) = super::spans::split_prep(&rest)
        && matches!(super::spans::place_of(cx, y), super::spans::Found::One(_))
    {
        return None;
    }
    // A construct named and no verb of using: a wish about the plan, not a usage fact.
    let mut used = vec![false; rest.len()];
    let wish = !super::constructs::mentions(&rest, &mut used).is_empty();
    if verb.is_none() && wish {
        return None;
    }
    // "I read it once a week, when the new one comes": the reason is not the object.
    let cut = rest
        .iter()
        .position(|t| {
            matches!(
                *t,
                "when" | "because" | "since" | "as" | "so" | "while" | "regular"
            )
        })
        .unwrap_or(rest.len());
    let rest = &rest[..cut];
    let u = verb.map_or(0, |u| u.min(rest.len()));
    // "the knives get used twice a day": passive, the object comes first.
    let passive = verb.is_some_and(|v| {
        v > 0
            && matches!(
                w[v - 1],
                "get" | "gets" | "got" | "is" | "are" | "was" | "were" | "been"
            )
    });
    // The object after the verb ("I use the kettle"), else before it ("the kettle gets
    // used"); with no verb, the words around the frequency ("the crackers? once a month").
    let spans: Vec<Vec<&str>> = if passive {
        vec![names_of(&rest[..u]), names_of(&rest[u..])]
    } else if verb.is_some() {
        vec![names_of(&rest[u..]), names_of(&rest[..u])]
    } else {
        vec![names_of(rest)]
    };
    let spans: Vec<Vec<&str>> = spans.into_iter().filter(|s| !s.is_empty()).collect();
    let first = spans.first()?;
    let span = spans
        .iter()
        .find(|s| !matches!(super::spans::object_of(cx, s), super::spans::Found::No(_)))
        .unwrap_or(first)
        .clone();
    // No object named: with no verb of using, or a construct named ("convenience matters
    // less, I have all day"), it is not a usage fact for the rules to refuse.
    if (verb.is_none() || wish || !real_verb)
        && matches!(
            super::spans::object_of(cx, &span),
            super::spans::Found::No(_)
        )
    {
        return None;
    }
    let words = crate::text::sanitize(original.trim());
    Some(with_object(cx, &span, &|object| Intent::Usage {
        object,
        per_week,
        words: words.clone(),
    }))
}
