//! Resolving what a person calls an object or a receptacle ("the cleaner", "island",
//! "fruit bowl") to a scene index, by ids, names and words of names with fuzzy word
//! matching. The best match wins: an exact name, then the most words matched, then a
//! match of the head noun ("island" → kitchen island, not bowl on the kitchen island),
//! then exact over fuzzy words; ties and unknown names are reported with the candidates,
//! never guessed.

use crate::scene::Scene;
use strsim::{jaro_winkler, normalized_damerau_levenshtein};

/// Words ignored when matching names.
const STOPWORDS: &[&str] = &[
    "the", "a", "an", "my", "our", "your", "this", "that", "these", "those", "of", "some", "on",
    "in", "at", "to", "into", "onto", "it", "its", "i", "we", "me", "please", "and", "for", "with",
    "from", "all", "any", "thing", "things", "one", "stuff", "again",
];

/// The most content words a span may have and still be read as one name.
pub const MAX_NAME_WORDS: usize = 24;

/// Minimum Jaro–Winkler similarity for a fuzzy word match (words of ≥ 4 letters).
pub const FUZZY_JARO_WINKLER: f64 = 0.88;
/// Minimum normalised Damerau–Levenshtein similarity for a fuzzy word match.
pub const FUZZY_EDIT: f64 = 0.75;

/// What kind of thing a name refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Object,
    Receptacle,
}

impl Kind {
    pub fn noun(self) -> &'static str {
        match self {
            Kind::Object => "object",
            Kind::Receptacle => "place",
        }
    }
}

/// A name that could not be resolved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NameError {
    #[error("I don't know which {} you mean by \"{text}\"", kind.noun())]
    Unknown {
        kind: Kind,
        text: String,
        known: Vec<String>,
    },
    #[error("\"{text}\" could be more than one {}: {}", kind.noun(), candidates.join(", "))]
    Ambiguous {
        kind: Kind,
        text: String,
        candidates: Vec<String>,
    },
}

impl NameError {
    /// Names to suggest to the person.
    pub fn suggestions(&self) -> Vec<String> {
        match self {
            NameError::Unknown { known, .. } => known.clone(),
            NameError::Ambiguous { candidates, .. } => candidates.clone(),
        }
    }
}

/// Lower-case words of a text (split on anything not alphanumeric), without stopwords.
pub fn content_words(text: &str) -> Vec<String> {
    text.to_lowercase()
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty() && !STOPWORDS.contains(w))
        .map(str::to_string)
        .collect()
}

/// Same word, allowing a plural `s`/`es`.
pub fn word_eq(a: &str, b: &str) -> bool {
    a == b || plural_of(a, b) || plural_of(b, a)
}

fn plural_of(singular: &str, plural: &str) -> bool {
    plural
        .strip_prefix(singular)
        .is_some_and(|rest| rest == "s" || rest == "es")
}

/// Words people use for the same household thing ("counter" for a countertop, "couch"
/// for a sofa, "spuds" for potatoes): a match as good as a typo's, never an exact one.
const SYNONYMS: &[&[&str]] = &[
    &[
        "cupboard",
        "cupboards",
        "cabinet",
        "cabinets",
        "closet",
        "pantry",
    ],
    &["shelf", "shelves", "shelving", "rack", "racks"],
    &[
        "counter",
        "counters",
        "countertop",
        "countertops",
        "worktop",
        "worktops",
        "benchtop",
    ],
    &["sofa", "couch", "settee"],
    &["table", "desk"],
    &["drawer", "drawers"],
    &["fridge", "refrigerator", "freezer"],
    &[
        "mantle",
        "mantel",
        "mantelpiece",
        "mantlepiece",
        "fireplace",
    ],
    &["bag", "bags", "sack"],
    &[
        "cutlery",
        "silverware",
        "knives",
        "forks",
        "spoons",
        "utensils",
    ],
    &["potatoes", "potato", "spuds", "spud"],
    &["crackers", "cracker", "biscuits"],
    &["towel", "dishcloth", "cloth", "dishtowel"],
    &["cleaner", "spray", "detergent", "disinfectant"],
    &["charger", "charging", "cable", "lead"],
    &["pillow", "cushion", "cushions"],
    &["headphones", "earphones", "headset", "earbuds"],
    &["glasses", "specs", "spectacles"],
    &["notebook", "notepad", "journal"],
    &["legos", "lego", "bricks"],
    &["upper", "top", "high", "higher"],
    &["lower", "bottom", "low", "base"],
    &["kettle", "teakettle"],
    &["oven", "stove", "cooker"],
    &["puzzle", "jigsaw", "jigsaws"],
    &["magazine", "mag", "magazines"],
];

/// Names people use for a whole thing ("bags for life" are reusable shopping bags).
const PHRASES: &[(&str, &str)] = &[
    ("bags for life", "reusable shopping bags"),
    ("bag for life", "reusable shopping bags"),
    ("knives and forks", "cutlery"),
    ("knives forks", "cutlery"),
    ("pots and pans", "cookware"),
    ("tea towels", "tea towel"),
    ("dish towel", "tea towel"),
    ("phone charger", "charging cable"),
];

/// `text` with the whole-thing names of [`PHRASES`] replaced.
fn with_phrases(text: &str) -> String {
    let mut t = format!(
        " {} ",
        text.to_lowercase()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    );
    for (from, to) in PHRASES {
        t = t.replace(&format!(" {from} "), &format!(" {to} "));
    }
    t.trim().to_string()
}

/// Same word by the synonym table.
pub fn word_synonym(a: &str, b: &str) -> bool {
    a != b && SYNONYMS.iter().any(|g| g.contains(&a) && g.contains(&b))
}

/// Fuzzy word match for typos ("kettel", "towl"): both words of ≥ 4 letters and similar.
pub fn word_fuzzy(a: &str, b: &str) -> bool {
    a.chars().count() >= 4
        && b.chars().count() >= 4
        && jaro_winkler(a, b) >= FUZZY_JARO_WINKLER
        && normalized_damerau_levenshtein(a, b) >= FUZZY_EDIT
}

/// How well a span matches one alias; compared lexicographically (greater is better).
type Score = (u8, usize, bool, usize);

/// The head noun of a name: the last word before a preposition ("bowl on kitchen
/// island" → bowl, "bag of potatoes" → bag), else the last word.
fn head(name: &str) -> Option<String> {
    let lower = name.to_lowercase();
    let words: Vec<&str> = lower
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .collect();
    let cut = words
        .iter()
        .position(|w| matches!(*w, "on" | "of" | "in" | "with" | "for" | "under" | "by"))
        .unwrap_or(words.len());
    words[..cut].last().map(|w| w.to_string())
}

fn score(span: &[String], alias: &[String], head: Option<&str>) -> Option<Score> {
    if alias.is_empty() {
        return None;
    }
    let exact_full =
        span.len() == alias.len() && span.iter().zip(alias).all(|(a, b)| word_eq(a, b));
    let mut matched = 0;
    let mut exact = 0;
    for w in span {
        if alias.iter().any(|a| word_eq(w, a)) {
            matched += 1;
            exact += 1;
        } else if alias.iter().any(|a| word_fuzzy(w, a) || word_synonym(w, a)) {
            matched += 1;
        }
    }
    if matched == 0 {
        return None;
    }
    let head_matched = head.is_some_and(|h| {
        span.iter()
            .any(|w| word_eq(w, h) || word_fuzzy(w, h) || word_synonym(w, h))
    });
    Some((u8::from(exact_full), matched, head_matched, exact))
}

/// The (id, name) of every entity of a kind.
pub(crate) fn entities(scene: &Scene, kind: Kind) -> Vec<(&str, &str)> {
    match kind {
        Kind::Object => scene
            .objects
            .iter()
            .map(|o| (o.id.as_str(), o.name.as_str()))
            .collect(),
        Kind::Receptacle => scene
            .receptacles
            .iter()
            .map(|r| (r.id.as_str(), r.name.as_str()))
            .collect(),
    }
}

/// Resolve a span of text to an entity of `kind`.
pub fn resolve(scene: &Scene, kind: Kind, text: &str) -> Result<usize, NameError> {
    let span = content_words(&with_phrases(text));
    let all = entities(scene, kind);
    let unknown = || NameError::Unknown {
        kind,
        text: text.trim().to_string(),
        known: nearest_names(&all, text),
    };
    // No name is this long: a span of more words is not one (and matching each of its
    // words against every name, typos and all, would take seconds in a whole home).
    if span.is_empty() || span.len() > MAX_NAME_WORDS {
        return Err(unknown());
    }
    let mut scored: Vec<(usize, Score)> = all
        .iter()
        .enumerate()
        .filter_map(|(k, (id, name))| {
            let s1 = score(
                &span,
                &content_words(id),
                head(&id.replace('_', " ")).as_deref(),
            );
            let s2 = score(&span, &content_words(name), head(name).as_deref());
            s1.max(s2).map(|s| (k, s))
        })
        .collect();
    scored.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let Some(&(best, top)) = scored.first() else {
        return Err(unknown());
    };
    let tied: Vec<usize> = scored
        .iter()
        .filter(|(_, s)| *s == top)
        .map(|(k, _)| *k)
        .collect();
    // "the cupboard" where there are upper cupboards and a lower cabinet: the words name
    // the kind of thing both are, and nothing that tells them apart.
    let rivals: Vec<usize> = scored
        .iter()
        .filter(|(k, s)| {
            *k != best && s.2 && top.2 && s.1 == top.1 && span.len() == 1 && top.0 == 0
        })
        .map(|(k, _)| *k)
        .collect();
    let tied: Vec<usize> = if tied.len() == 1 && !rivals.is_empty() {
        std::iter::once(best).chain(rivals).collect()
    } else {
        tied
    };
    if tied.len() > 1 {
        return Err(NameError::Ambiguous {
            kind,
            text: text.trim().to_string(),
            candidates: tied.iter().map(|&k| all[k].1.to_string()).collect(),
        });
    }
    Ok(best)
}

/// The entities of `kind` that `text` names best, lexically (several when tied; none
/// when no word of any name matches).
pub fn candidates(scene: &Scene, kind: Kind, text: &str) -> Vec<usize> {
    match resolve(scene, kind, text) {
        Ok(k) => vec![k],
        Err(NameError::Ambiguous { candidates, .. }) => {
            let all = entities(scene, kind);
            candidates
                .iter()
                .filter_map(|c| all.iter().position(|(_, n)| n == c))
                .collect()
        }
        Err(NameError::Unknown { .. }) => Vec::new(),
    }
}

/// The entities of `kind` carrying a tag that a word of `text` names ("the fruit" →
/// apples and bananas).
pub fn by_tag(scene: &Scene, kind: Kind, text: &str) -> Vec<usize> {
    let words = content_words(text);
    let tags = |k: usize| -> &[String] {
        match kind {
            Kind::Object => &scene.objects[k].tags,
            Kind::Receptacle => &scene.receptacles[k].tags,
        }
    };
    let n = match kind {
        Kind::Object => scene.n_objects(),
        Kind::Receptacle => scene.n_receptacles(),
    };
    (0..n)
        .filter(|&k| {
            tags(k)
                .iter()
                .any(|t| words.iter().any(|w| word_eq(w, &t.to_lowercase())))
        })
        .collect()
}

/// Up to `n` names of `kind`, most similar to `text` first.
pub fn nearest(scene: &Scene, kind: Kind, text: &str, n: usize) -> Vec<String> {
    let mut names = nearest_names(&entities(scene, kind), text);
    names.truncate(n);
    names
}

/// Resolve an object name.
pub fn resolve_object(scene: &Scene, text: &str) -> Result<usize, NameError> {
    resolve(scene, Kind::Object, text)
}

/// Resolve a receptacle name.
pub fn resolve_receptacle(scene: &Scene, text: &str) -> Result<usize, NameError> {
    resolve(scene, Kind::Receptacle, text)
}

/// Up to 8 names, most similar to `text` first (all of them when there are few).
fn nearest_names(all: &[(&str, &str)], text: &str) -> Vec<String> {
    // Suggestions compare with names, and no name is longer than this: a longer text
    // would only make Jaro–Winkler slow (it is quadratic in the lengths).
    let t: String = text.trim().to_lowercase().chars().take(80).collect();
    let mut names: Vec<(f64, &str)> = all.iter().map(|(_, n)| (jaro_winkler(&t, n), *n)).collect();
    names.sort_by(|a, b| b.0.total_cmp(&a.0));
    names
        .into_iter()
        .take(8)
        .map(|(_, n)| n.to_string())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_match_with_plurals_and_typos() {
        assert!(word_eq("drawer", "drawers"));
        assert!(word_eq("glass", "glasses"));
        assert!(!word_eq("bag", "bags2"));
        assert!(word_fuzzy("kettel", "kettle"));
        assert!(word_fuzzy("towl", "towel"));
        assert!(!word_fuzzy("table", "cable"));
        assert!(!word_fuzzy("candle", "cable"));
        assert!(!word_fuzzy("tea", "tee"));
    }
}
