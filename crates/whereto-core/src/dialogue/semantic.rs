//! Meaning by similarity. The parser's grammar finds the structure of an utterance ("A
//! more than B", "keep X on Y", "I use X every day"); the words in its slots are matched
//! against the scene's names and the constructs' descriptions by cosine similarity of
//! sentence embeddings. The core computes no embeddings: the driver embeds the texts the
//! parser asks for (`Embeddings::missing`) with whatever backend it has (the local
//! MiniLM model, a server, or the lexical fallback) and hands them in, so the parser
//! stays a pure function of its inputs.
//!
//! Every decision has a floor and a margin ([`Thresholds`]): the best match must be
//! similar enough, and clearly better than the second best; when it is similar enough
//! but not clearly better, the conversation asks which one was meant. Misreading is
//! worse than asking, and asking is better than refusing.

use crate::constructs::Construct;
use crate::scene::Scene;
use std::cell::RefCell;
use std::collections::{BTreeSet, HashMap};

/// Where the vectors come from, which decides how far they can be trusted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VectorKind {
    /// No vectors: the grammar and the lexical name matcher only.
    #[default]
    None,
    /// Shared words and a synonym table, hashed (no model).
    Lexical,
    /// A sentence-embedding model (all-MiniLM-L6-v2 or a server's model).
    Model,
}

/// Floors and margins of the similarity decisions, per kind of vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// A name (object or place) is accepted at this cosine or more…
    pub name_floor: f32,
    /// …when it beats the second best by this much; else the person is asked.
    pub name_margin: f32,
    /// A construct is read from a description at this cosine or more…
    pub construct_floor: f32,
    /// …when it beats the second best construct by this much; else the person is asked.
    pub construct_margin: f32,
}

impl VectorKind {
    /// Calibrated on the phrasing corpus (`tests/corpus/`); see `docs/understanding.md`.
    pub fn thresholds(self) -> Thresholds {
        match self {
            VectorKind::Model => Thresholds {
                name_floor: 0.55,
                name_margin: 0.10,
                construct_floor: 0.55,
                construct_margin: 0.08,
            },
            VectorKind::Lexical | VectorKind::None => Thresholds {
                name_floor: 0.50,
                name_margin: 0.15,
                construct_floor: 0.60,
                construct_margin: 0.15,
            },
        }
    }
}

/// The canonical form of a text as a key: lower case, single spaces, trimmed.
pub fn key(text: &str) -> String {
    text.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .to_lowercase()
}

/// Cosine similarity of two vectors (0 for mismatched or empty ones).
pub fn cosine(a: &[f32], b: &[f32]) -> f32 {
    if a.len() != b.len() || a.is_empty() {
        return 0.0;
    }
    let (mut dot, mut na, mut nb) = (0.0f32, 0.0f32, 0.0f32);
    for (x, y) in a.iter().zip(b) {
        dot += x * y;
        na += x * x;
        nb += y * y;
    }
    if na <= 0.0 || nb <= 0.0 {
        0.0
    } else {
        dot / (na.sqrt() * nb.sqrt())
    }
}

/// Vectors of texts, by [`key`], and which texts the parser wanted but did not have.
#[derive(Debug, Clone, Default)]
pub struct Embeddings {
    kind: VectorKind,
    vectors: HashMap<String, Vec<f32>>,
    missing: RefCell<BTreeSet<String>>,
}

impl Embeddings {
    /// No vectors at all.
    pub fn none() -> Embeddings {
        Embeddings::default()
    }

    /// An empty set of vectors of this kind (filled with [`Embeddings::insert`]).
    pub fn new(kind: VectorKind) -> Embeddings {
        Embeddings {
            kind,
            ..Embeddings::default()
        }
    }

    pub fn kind(&self) -> VectorKind {
        self.kind
    }

    pub fn thresholds(&self) -> Thresholds {
        self.kind.thresholds()
    }

    /// Add the vector of `text` (a vector with a non-finite component is ignored).
    pub fn insert(&mut self, text: &str, vector: Vec<f32>) {
        if vector.iter().all(|x| x.is_finite()) {
            self.missing.borrow_mut().remove(&key(text));
            self.vectors.insert(key(text), vector);
        }
    }

    pub fn contains(&self, text: &str) -> bool {
        self.vectors.contains_key(&key(text))
    }

    /// The vector of `text`; when there is none (and vectors are in use), the text is
    /// remembered as missing.
    pub fn get(&self, text: &str) -> Option<&[f32]> {
        let k = key(text);
        match self.vectors.get(&k) {
            Some(v) => Some(v),
            None => {
                if self.kind != VectorKind::None && !k.is_empty() {
                    self.missing.borrow_mut().insert(k);
                }
                None
            }
        }
    }

    /// Cosine similarity of two texts, when both have vectors.
    pub fn similarity(&self, a: &str, b: &str) -> Option<f32> {
        let (va, vb) = (self.get(a), self.get(b));
        Some(cosine(va?, vb?))
    }

    /// The texts asked for since the last call, and forget them.
    pub fn take_missing(&self) -> Vec<String> {
        std::mem::take(&mut *self.missing.borrow_mut())
            .into_iter()
            .collect()
    }
}

/// Short descriptions of what each construct is about, in everyday words: what a
/// description in the person's own words is compared with.
pub const CONSTRUCT_PHRASES: &[(Construct, &[&str])] = &[
    (
        Construct::Spatial,
        &[
            "where it naturally fits",
            "close to where it is used",
            "near the place I use it",
            "its natural spot in the room",
            "a practical position",
            "the layout of the room",
            "things placed near their point of use",
            "a sensible location for each thing",
        ],
    ),
    (
        Construct::Habitual,
        &[
            "within easy reach",
            "easy to grab quickly",
            "convenient to get to",
            "the things I use often close at hand",
            "handy for my daily routine",
            "saves me effort",
            "quick access",
            "accessible without bending or stretching",
        ],
    ),
    (
        Construct::Semantic,
        &[
            "related things together",
            "grouped by kind",
            "things that belong together",
            "similar items side by side",
            "sorted into categories",
            "like with like",
            "keeping sets of things in one place",
        ],
    ),
    (
        Construct::Commonsense,
        &[
            "what guests would expect",
            "what most people would expect",
            "a normal kitchen",
            "the conventional place",
            "how other people do it",
            "appearances",
            "what the neighbours would think",
            "the usual place for it",
        ],
    ),
];

/// How the conversation names a construct when it asks which one was meant.
pub fn gloss(c: Construct) -> &'static str {
    match c {
        Construct::Spatial => "keeping things near where they are used",
        Construct::Habitual => "keeping what you use often within reach",
        Construct::Semantic => "grouping related things",
        Construct::Commonsense => "what others expect",
    }
}

/// How an object is described for similarity: its name, and its name with its tags.
pub fn object_texts(scene: &Scene, o: usize) -> Vec<String> {
    let obj = &scene.objects[o];
    let mut out = vec![obj.name.clone()];
    let tags: Vec<&str> = obj
        .tags
        .iter()
        .map(String::as_str)
        .filter(|t| !matches!(*t, "plural" | "singular"))
        .collect();
    if !tags.is_empty() {
        out.push(format!("{} ({})", obj.name, tags.join(", ")));
    }
    out
}

/// How a receptacle is described for similarity: its name.
pub fn receptacle_texts(scene: &Scene, r: usize) -> Vec<String> {
    vec![scene.receptacles[r].name.clone()]
}

/// Every text of the scene and of the constructs the parser may compare with (embed
/// these once per scene; the utterance's own spans are asked for as they come).
pub fn vocabulary(scene: &Scene) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for o in 0..scene.n_objects() {
        out.extend(object_texts(scene, o));
    }
    for r in 0..scene.n_receptacles() {
        out.extend(receptacle_texts(scene, r));
    }
    for (_, phrases) in CONSTRUCT_PHRASES {
        out.extend(phrases.iter().map(|p| p.to_string()));
    }
    out.extend(super::examples::EXAMPLES.iter().map(|e| e.to_string()));
    let mut seen = BTreeSet::new();
    out.retain(|t| seen.insert(key(t)));
    out
}

/// The best and second-best of scored candidates: (candidate, score) sorted.
pub fn ranked<T: Copy>(mut scored: Vec<(T, f32)>) -> Vec<(T, f32)> {
    scored.sort_by(|a, b| b.1.total_cmp(&a.1));
    scored
}

/// The construct a description is about, by similarity to [`CONSTRUCT_PHRASES`]:
/// each construct scores its best phrase. Returns the ranked constructs, or `None`
/// when the description has no vector.
pub fn constructs_by_similarity(e: &Embeddings, text: &str) -> Option<Vec<(Construct, f32)>> {
    e.get(text)?;
    let mut scored = Vec::new();
    for (c, phrases) in CONSTRUCT_PHRASES {
        let best = phrases
            .iter()
            .filter_map(|p| e.similarity(text, p))
            .fold(f32::NEG_INFINITY, f32::max);
        if best.is_finite() {
            scored.push((*c, best));
        }
    }
    Some(ranked(scored))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_is_scale_free_and_safe() {
        assert!((cosine(&[1.0, 0.0], &[2.0, 0.0]) - 1.0).abs() < 1e-6);
        assert_eq!(cosine(&[1.0], &[1.0, 2.0]), 0.0);
        assert_eq!(cosine(&[0.0, 0.0], &[1.0, 0.0]), 0.0);
    }

    #[test]
    fn missing_texts_are_remembered_once() {
        let mut e = Embeddings::new(VectorKind::Model);
        assert!(e.similarity("a b", "c").is_none());
        assert_eq!(e.take_missing(), vec!["a b".to_string(), "c".to_string()]);
        assert!(e.take_missing().is_empty());
        e.insert("A  B", vec![1.0, 0.0]);
        e.insert("c", vec![0.0, 1.0]);
        e.insert("bad", vec![f32::NAN]);
        assert_eq!(e.similarity("a b", "c"), Some(0.0));
        assert!(!e.contains("bad"));
        // Without vectors nothing is asked for.
        let none = Embeddings::none();
        assert!(none.get("x").is_none());
        assert!(none.take_missing().is_empty());
    }
}
