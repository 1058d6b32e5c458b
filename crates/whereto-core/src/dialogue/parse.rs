//! The deterministic rule-based parser of `whereto chat` (used with `--llm off`, and as
//! the fallback when an LLM reply is invalid).
//!
//! Stages, first match wins: commands ("help", "undo", "show weights", "reset to my
//! questionnaire"), questions ("why …", "where is …", "what about …"), placement rules
//! (unpin, unban, ban, pin), usage facts ("I use the X every day"), re-weighting
//! (construct synonyms, intensifiers, negation, numbers). Object and receptacle names are
//! resolved by [`super::names`]; an unknown or ambiguous name, an out-of-range number, a
//! contradiction or anything else unclear is refused with a reason and suggestions —
//! never guessed.

use super::intent::{Direction, Intent, MAX_PER_WEEK, WeightChange};
use super::names::{Kind, NameError, resolve};
use crate::constructs::Construct;
use crate::scene::Scene;

/// Why an utterance was not understood, with things the person could say instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{reason}")]
pub struct NotUnderstood {
    pub reason: String,
    pub suggestions: Vec<String>,
}

/// Example utterances shown by "help" and when nothing was understood.
pub const EXAMPLES: &[&str] = &[
    "convenience matters more to me",
    "I don't care what other people would expect",
    "group related things together much more",
    "a bit less about layout",
    "make spatial 0.5",
    "reset to my questionnaire",
    "I use the tea towel every day",
    "keep the kettle on the island",
    "never put the cleaner in the upper cupboards",
    "why is the kettle on the countertop?",
    "why not the drawers?",
    "show weights",
    "what changed?",
    "undo",
    "replan",
    "quit",
];

fn refuse(reason: impl Into<String>) -> NotUnderstood {
    NotUnderstood {
        reason: reason.into(),
        suggestions: EXAMPLES.iter().map(|s| s.to_string()).collect(),
    }
}

fn refuse_with(reason: impl Into<String>, suggestions: &[&str]) -> NotUnderstood {
    NotUnderstood {
        reason: reason.into(),
        suggestions: suggestions.iter().map(|s| s.to_string()).collect(),
    }
}

impl From<NameError> for NotUnderstood {
    fn from(e: NameError) -> Self {
        NotUnderstood {
            reason: e.to_string(),
            suggestions: e.suggestions(),
        }
    }
}

type Parsed = Result<Intent, NotUnderstood>;

/// Parse one utterance with the rules.
pub fn parse(text: &str, scene: &Scene) -> Parsed {
    let owned = normalize(text);
    let w: Vec<&str> = owned.iter().map(String::as_str).collect();
    if w.iter().all(|x| *x == ",") {
        return Err(refuse("say something, for example one of these"));
    }
    if let Some(i) = command(&w) {
        return Ok(i);
    }
    let w = strip_politeness(&w);
    if let Some(r) = question(w, scene) {
        return r;
    }
    if let Some(r) = placement(w, scene) {
        return r;
    }
    if let Some(r) = usage(w, scene, text) {
        return r;
    }
    if let Some(r) = weights(w) {
        return r;
    }
    Err(refuse(
        "I didn't understand that; I can change how much each construct matters, note how often you use things, pin or ban places, and explain the plan",
    ))
}

// ---------------------------------------------------------------- normalisation

/// Lower-case words; contractions expanded ("don't" → "do not"); commas and semicolons
/// kept as "," tokens (clause breaks); numbers keep their sign, decimal point and `%`.
pub fn normalize(text: &str) -> Vec<String> {
    let mut s = super::sanitize(text)
        .to_lowercase()
        .replace(['’', '‘', '`'], "'");
    for (a, b) in [
        ("can't", "can not"),
        ("cannot", "can not"),
        ("won't", "will not"),
        ("n't", " not"),
        ("'m", " am"),
        ("'re", " are"),
        ("'d", " would"),
        ("'ll", " will"),
        ("'ve", " have"),
        ("what's", "what is"),
        ("where's", "where is"),
        ("it's", "it is"),
        ("that's", "that is"),
    ] {
        s = s.replace(a, b);
    }
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len());
    for (k, &c) in chars.iter().enumerate() {
        let next_digit = chars.get(k + 1).is_some_and(|n| n.is_ascii_digit());
        let keep = c.is_alphanumeric() || c == '%' || ((c == '.' || c == '-') && next_digit);
        if keep {
            out.push(c);
        } else if c == ',' || c == ';' {
            out.push_str(" , ");
        } else {
            out.push(' ');
        }
    }
    out.split_whitespace().map(str::to_string).collect()
}

fn find(w: &[&str], pat: &[&str]) -> Option<usize> {
    if pat.is_empty() || pat.len() > w.len() {
        return None;
    }
    (0..=w.len() - pat.len()).find(|&i| w[i..i + pat.len()] == *pat)
}

fn has(w: &[&str], pat: &[&str]) -> bool {
    find(w, pat).is_some()
}

fn starts(w: &[&str], pat: &[&str]) -> bool {
    w.len() >= pat.len() && w[..pat.len()] == *pat
}

fn join(w: &[&str]) -> String {
    w.join(" ")
}

const POLITE_LEADS: &[&[&str]] = &[
    &["please"],
    &["ok"],
    &["okay"],
    &["so"],
    &["well"],
    &["hey"],
    &["now"],
    &["also"],
    &["and"],
    &["can", "you"],
    &["could", "you"],
    &["would", "you"],
    &["i", "want", "you", "to"],
    &["i", "would", "like", "you", "to"],
    &["make", "sure", "you"],
    &["make", "sure", "to"],
    &["from", "now", "on"],
    &["you", "should"],
    &["always"],
];

fn strip_politeness<'a, 'b>(mut w: &'b [&'a str]) -> &'b [&'a str] {
    loop {
        let before = w.len();
        for lead in POLITE_LEADS {
            if starts(w, lead) && w.len() > lead.len() {
                w = &w[lead.len()..];
            }
        }
        while let Some(last) = w.last() {
            if matches!(*last, "please" | "thanks" | "now" | "," | "ok") && w.len() > 1 {
                w = &w[..w.len() - 1];
            } else {
                break;
            }
        }
        if w.len() == before {
            return w;
        }
    }
}

// ---------------------------------------------------------------- commands

fn command(w: &[&str]) -> Option<Intent> {
    let w = strip_politeness(w);
    let t = join(w);
    let is = |list: &[&str]| list.contains(&t.as_str());
    if (has(w, &["reset"]) || has(w, &["questionnaire"]))
        && !has(w, &["not"])
        && (w.len() <= 8)
        && (has(w, &["reset"])
            || ["back", "restore", "return", "use"]
                .iter()
                .any(|x| w.contains(x)))
    {
        return Some(Intent::ResetWeights);
    }
    if is(&[
        "help",
        "h",
        "what can i say",
        "what can you do",
        "commands",
        "examples",
        "how does this work",
    ]) {
        return Some(Intent::Help);
    }
    if is(&[
        "quit",
        "exit",
        "bye",
        "goodbye",
        "q",
        "i am done",
        "stop",
        "bye bye",
    ]) {
        return Some(Intent::Quit);
    }
    if is(&[
        "undo",
        "undo that",
        "undo the last change",
        "undo last change",
        "go back",
        "take that back",
        "revert",
        "revert that",
    ]) {
        return Some(Intent::Undo);
    }
    if is(&[
        "replan",
        "plan",
        "plan again",
        "re plan",
        "make a new plan",
        "redo the plan",
        "recompute",
        "update the plan",
        "new plan",
    ]) {
        return Some(Intent::Replan);
    }
    if is(&[
        "show weights",
        "show my weights",
        "show the weights",
        "weights",
        "my weights",
        "what are my weights",
        "what are the weights",
        "current weights",
        "show preferences",
        "show my preferences",
    ]) {
        return Some(Intent::ShowWeights);
    }
    if is(&[
        "what changed",
        "what has changed",
        "what did you change",
        "what moved",
        "what is different",
        "changes",
        "diff",
        "what did change",
    ]) {
        return Some(Intent::WhatChanged);
    }
    None
}

// ---------------------------------------------------------------- names and spans

/// Prepositions that separate an object from a place ("the kettle | on | the island").
const PREPS: &[&[&str]] = &[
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
fn split_prep<'a, 'b>(w: &'b [&'a str]) -> Option<(&'b [&'a str], String, &'b [&'a str])> {
    for i in 0..w.len() {
        for p in PREPS {
            if starts(&w[i..], p) {
                return Some((&w[..i], p.join(" "), &w[i + p.len()..]));
            }
        }
    }
    None
}

fn object_of(scene: &Scene, w: &[&str]) -> Result<usize, NotUnderstood> {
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
fn place_of(scene: &Scene, w: &[&str]) -> Result<usize, NotUnderstood> {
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
const FILLER: &[&str] = &[
    "why", "is", "are", "was", "were", "does", "do", "did", "you", "put", "keep", "store", "place",
    "placed", "kept", "not", "there", "here", "go", "goes", "how", "come", "what", "about",
    "explain", "where", "would", "will", "should", "be", "been", "has", "have", "so", "end", "up",
    "ended", "instead", "rather", "than", "again", "it", "them", "now",
];

fn content<'a>(w: &[&'a str]) -> Vec<&'a str> {
    w.iter()
        .copied()
        .filter(|x| !FILLER.contains(x) && *x != ",")
        .collect()
}

// ---------------------------------------------------------------- questions

fn question(w: &[&str], scene: &Scene) -> Option<Parsed> {
    let why = starts(w, &["why"]) || starts(w, &["how", "come"]);
    let where_ = starts(w, &["where"]) || starts(w, &["explain"]);
    let about = starts(w, &["what", "about"]) || starts(w, &["how", "about"]);
    if !(why || where_ || about) {
        return None;
    }
    let words = content(w);
    let (x, y) = match split_prep(&words) {
        Some((x, _, y)) => (x.to_vec(), y.to_vec()),
        None => (words.clone(), Vec::new()),
    };
    let negated = w.contains(&"not") || about;
    Some(if negated {
        why_not(scene, &words, &x, &y)
    } else if x.is_empty() {
        Err(refuse_with(
            "which object? Ask, for example, 'why is the kettle on the countertop?'",
            &[
                "why is the kettle on the countertop?",
                "why not the drawers?",
            ],
        ))
    } else {
        object_of(scene, &x).map(|object| Intent::WhyHere { object })
    })
}

fn why_not(scene: &Scene, words: &[&str], x: &[&str], y: &[&str]) -> Parsed {
    // "why not the drawers?": no preposition, the words name the place.
    let (x, y) = if y.is_empty() {
        (&[][..], words)
    } else {
        (x, y)
    };
    if y.is_empty() {
        return Err(refuse_with(
            "which place? Ask, for example, 'why not the drawers?'",
            &[
                "why not the drawers?",
                "why not put the kettle in the drawers?",
            ],
        ));
    }
    let receptacle = place_of(scene, y)?;
    let object = if x.is_empty() {
        None
    } else {
        Some(object_of(scene, x)?)
    };
    Ok(Intent::WhyNot { object, receptacle })
}

// ---------------------------------------------------------------- pins and bans

#[derive(Clone, Copy, PartialEq)]
enum Rule {
    Pin,
    Ban,
    Unban,
}

const BAN_LEADS: &[&[&str]] = &[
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

const BAN_VERBS: &[&[&str]] = &[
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

const PIN_LEADS: &[&[&str]] = &[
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

const PIN_VERBS: &[&[&str]] = &[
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

const UNBAN_VERBS: &[&[&str]] = &[
    &["can", "go"],
    &["may", "go"],
    &["can", "be"],
    &["may", "be"],
    &["is", "allowed"],
    &["are", "allowed"],
];

const UNBAN_LEADS: &[&[&str]] = &[
    &["allow"],
    &["unban"],
    &["you", "can", "put"],
    &["you", "may", "put"],
    &["it", "is", "ok", "to", "put"],
    &["it", "is", "fine", "to", "put"],
];

fn placement(w: &[&str], scene: &Scene) -> Option<Parsed> {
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
fn lead<'a, 'b>(w: &'b [&'a str], leads: &[&[&str]]) -> Option<&'b [&'a str]> {
    leads.iter().find(|l| starts(w, l)).map(|l| &w[l.len()..])
}

/// "X <prep> Y" after a lead verb. None when there is no preposition (not a rule).
fn split_rule(rest: &[&str], scene: &Scene, kind: Rule) -> Option<Parsed> {
    let (x, _, y) = split_prep(rest)?;
    Some(rule(scene, x, y, kind))
}

/// "X <verb> <prep> Y" (e.g. "the kettle goes on the island").
fn verb_rule(w: &[&str], scene: &Scene, verbs: &[&[&str]], kind: Rule) -> Option<Parsed> {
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

fn rule(scene: &Scene, x: &[&str], y: &[&str], kind: Rule) -> Parsed {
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

fn unpin(w: &[&str], scene: &Scene) -> Option<Parsed> {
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

// ---------------------------------------------------------------- usage facts

const USE_WORDS: &[&str] = &["use", "uses", "used", "using", "need", "needs"];

fn count_word(t: &str) -> Option<f64> {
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
fn period(t: &str) -> Option<f64> {
    match t {
        "day" | "days" | "daily" => Some(7.0),
        "week" | "weeks" | "weekly" => Some(1.0),
        "month" | "months" | "monthly" => Some(0.25),
        "year" | "years" | "yearly" => Some(1.0 / 52.0),
        _ => None,
    }
}

/// A frequency phrase: (uses per week, start, length).
fn frequency(w: &[&str]) -> Option<Result<(f64, usize, usize), NotUnderstood>> {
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
fn counted(w: &[&str], i: usize) -> Option<Result<(f64, usize, usize), NotUnderstood>> {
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

fn usage(w: &[&str], scene: &Scene, original: &str) -> Option<Parsed> {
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
    let words = super::sanitize(original.trim());
    Some(Ok(Intent::Usage {
        object,
        per_week,
        words,
    }))
}

fn content_names<'a>(w: &[&'a str]) -> Vec<&'a str> {
    const SKIP: &[&str] = &[
        "i", "we", "get", "gets", "am", "really", "only", "actually", "probably", "usually",
        "maybe", "just", "much", "lot", "often", "a", "times", "time",
    ];
    content(w)
        .into_iter()
        .filter(|t| !SKIP.contains(t))
        .collect()
}

// ---------------------------------------------------------------- weights

const SYNONYMS: &[(Construct, &[&[&str]])] = &[
    (
        Construct::Spatial,
        &[
            &["spatial"],
            &["space"],
            &["layout"],
            &["fit"],
            &["fits"],
            &["practical"],
            &["practicality"],
            &["natural", "spot"],
            &["natural", "spots"],
            &["where", "it", "fits"],
            &["where", "they", "fit"],
            &["where", "things", "fit"],
            &["position"],
            &["positions"],
            &["location"],
            &["locations"],
            &["distance"],
            &["distances"],
            &["s"],
        ],
    ),
    (
        Construct::Habitual,
        &[
            &["habitual"],
            &["habit"],
            &["habits"],
            &["convenience"],
            &["convenient"],
            &["handy"],
            &["handiness"],
            &["routine"],
            &["routines"],
            &["reach"],
            &["reachable"],
            &["easy", "to", "grab"],
            &["accessible"],
            &["accessibility"],
            &["use", "often"],
            &["usage"],
            &["h"],
        ],
    ),
    (
        Construct::Semantic,
        &[
            &["semantic"],
            &["semantics"],
            &["coherence"],
            &["group"],
            &["grouping"],
            &["grouped"],
            &["together"],
            &["related"],
            &["similar"],
            &["categories"],
            &["category"],
            &["belong", "together"],
            &["like", "with", "like"],
            &["se"],
        ],
    ),
    (
        Construct::Commonsense,
        &[
            &["commonsense"],
            &["common", "sense"],
            &["other", "people"],
            &["people"],
            &["expect"],
            &["expected"],
            &["expects"],
            &["expectations"],
            &["normal"],
            &["usual"],
            &["conventional"],
            &["convention"],
            &["conventions"],
            &["typical"],
            &["what", "most", "people"],
            &["appropriate"],
            &["appropriateness"],
            &["everyone"],
            &["others"],
            &["c"],
        ],
    ),
];

const ZERO: &[&[&str]] = &[
    &["do", "not", "care", "at", "all"],
    &["do", "not", "care"],
    &["does", "not", "matter"],
    &["do", "not", "matter"],
    &["not", "matter"],
    &["ignore"],
    &["irrelevant"],
    &["forget", "about"],
    &["not", "important"],
    &["not", "at", "all"],
    &["no", "weight"],
];

const LESS: &[&[&str]] = &[
    &["do", "not", "care", "much"],
    &["do", "not", "care", "so", "much"],
    &["do", "not", "care", "too", "much"],
    &["do", "not", "care", "as", "much"],
    &["not", "so", "much"],
    &["not", "as", "much"],
    &["not", "that", "important"],
    &["not", "so", "important"],
    &["not", "very", "important"],
    &["care", "less"],
    &["less"],
    &["lower"],
    &["decrease"],
    &["reduce"],
    &["deprioritise"],
    &["deprioritize"],
    &["down"],
];

const MORE: &[&[&str]] = &[
    &["more"],
    &["higher"],
    &["increase"],
    &["raise"],
    &["boost"],
    &["prioritise"],
    &["prioritize"],
    &["focus", "on"],
    &["emphasise"],
    &["emphasize"],
    &["most"],
    &["important"],
    &["care"],
    &["up"],
];

const STRONG: &[&str] = &[
    "much",
    "lot",
    "lots",
    "far",
    "way",
    "really",
    "significantly",
    "hugely",
    "greatly",
    "considerably",
    "very",
];
const WEAK: &[&str] = &[
    "bit",
    "slightly",
    "little",
    "somewhat",
    "tad",
    "marginally",
    "touch",
];

/// Mark the first match of each pattern as consumed; whether any matched.
fn consume(w: &[&str], used: &mut [bool], patterns: &[&[&str]]) -> bool {
    let mut any = false;
    for p in patterns {
        if p.len() > w.len() {
            continue;
        }
        for i in 0..=w.len() - p.len() {
            if w[i..i + p.len()] == **p && !used[i..i + p.len()].iter().any(|&u| u) {
                used[i..i + p.len()].iter_mut().for_each(|u| *u = true);
                any = true;
            }
        }
    }
    any
}

/// Constructs named in a clause (single-letter codes only as whole clauses' subjects).
fn constructs(w: &[&str], used: &mut [bool]) -> Vec<Construct> {
    let mut out = Vec::new();
    for (c, pats) in SYNONYMS {
        let pats: Vec<&[&str]> = pats
            .iter()
            .copied()
            .filter(|p| p.len() > 1 || p[0].len() > 2)
            .collect();
        if consume(w, used, &pats) && !out.contains(c) {
            out.push(*c);
        }
    }
    out
}

/// A number in the clause: Some(Ok(value in [0,1])) or an out-of-range refusal.
fn number(w: &[&str]) -> Option<Result<f64, NotUnderstood>> {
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
            format!("weights go from 0 to 1 (or 0% to 100%); {v} is out of range"),
            &["make spatial 0.5", "set convenience to 40%"],
        ))),
        _ => Some(Err(refuse_with(
            "give one number for one construct at a time, e.g. 'make spatial 0.5'",
            &["make spatial 0.5"],
        ))),
    }
}

fn clauses<'a, 'b>(w: &'b [&'a str]) -> Vec<&'b [&'a str]> {
    w.split(|t| matches!(*t, "," | "and" | "but" | "while" | "whereas" | "plus"))
        .filter(|c| !c.is_empty())
        .collect()
}

fn weights(w: &[&str]) -> Option<Parsed> {
    let mut all_used = vec![false; w.len()];
    let named = constructs(w, &mut all_used);
    if named.is_empty() {
        if let Some(r) = single_letter_set(w) {
            return Some(r);
        }
        let mut used = vec![false; w.len()];
        let directed = [ZERO, LESS, MORE].iter().any(|p| consume(w, &mut used, p));
        return directed.then(|| {
            Err(refuse_with(
                "more or less of what? Name a construct: layout, convenience, grouping or what other people expect",
                &["convenience matters more to me", "a bit less about layout"],
            ))
        });
    }
    if let Some(n) = number(w) {
        return Some(match (n, named.as_slice()) {
            (Err(e), _) => Err(e),
            (Ok(value), [construct]) => Ok(Intent::SetWeight {
                construct: *construct,
                value,
            }),
            (Ok(_), _) => Err(refuse_with(
                "give one number for one construct at a time, e.g. 'make spatial 0.5'",
                &["make spatial 0.5"],
            )),
        });
    }
    let mut changes = Vec::new();
    for c in clauses(w) {
        match clause(c) {
            Ok(Some(ch)) => changes.push(ch),
            Ok(None) => {}
            Err(e) => return Some(Err(e)),
        }
    }
    if changes.is_empty() {
        return None;
    }
    Some(check_consistent(&changes).map(|()| Intent::Reweight(changes)))
}

/// "s 0.5", "h = 0.3": single-letter construct codes with a number.
fn single_letter_set(w: &[&str]) -> Option<Parsed> {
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
    Some(n.map(|value| Intent::SetWeight {
        construct: *construct,
        value,
    }))
}

fn clause(c: &[&str]) -> Result<Option<WeightChange>, NotUnderstood> {
    let mut used = vec![false; c.len()];
    let named = constructs(c, &mut used);
    let all = consume(
        c,
        &mut used,
        &[&["do", "not", "care", "at", "all"], &["not", "at", "all"]],
    );
    let less = consume(c, &mut used, LESS);
    let zero = consume(c, &mut used, ZERO) || all;
    let more = consume(c, &mut used, MORE);
    let construct = match named.as_slice() {
        [] if zero || less || more => {
            return Err(refuse_with(
                "more or less of what? Name a construct: layout, convenience, grouping or what other people expect",
                &["convenience matters more to me", "a bit less about layout"],
            ));
        }
        [] => return Ok(None),
        [c] => *c,
        _ => {
            return Err(refuse_with(
                format!(
                    "that names {} at once; change one at a time, e.g. 'convenience matters more, layout less'",
                    named
                        .iter()
                        .map(|c| c.title())
                        .collect::<Vec<_>>()
                        .join(" and ")
                ),
                &["convenience matters more and layout less"],
            ));
        }
    };
    if more && (less || zero) {
        return Err(refuse_with(
            format!("that says both more and less about {}", construct.title()),
            &["convenience matters more to me", "a bit less about layout"],
        ));
    }
    let direction = if zero || less {
        Direction::Less
    } else if more {
        Direction::More
    } else {
        return Err(refuse_with(
            format!("should {} matter more or less?", construct.title()),
            &["convenience matters more to me", "a bit less about layout"],
        ));
    };
    let strength = intensity(c, &used);
    Ok(Some(WeightChange {
        construct,
        direction,
        strength,
        zero,
    }))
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

/// Refuse changes that contradict each other (one construct both more and less).
pub fn check_consistent(changes: &[WeightChange]) -> Result<(), NotUnderstood> {
    for (k, a) in changes.iter().enumerate() {
        for b in &changes[k + 1..] {
            if a.construct == b.construct && (a.direction != b.direction || a.zero != b.zero) {
                return Err(refuse_with(
                    format!("that says both more and less about {}", a.construct.title()),
                    &["convenience matters more to me"],
                ));
            }
        }
    }
    Ok(())
}
