//! Housekeep's human votes (Kant et al., "Housekeep: Tidying Virtual Households using
//! Commonsense Reasoning", ECCV 2022, MIT licence), pooled over rooms per (object
//! category, kind of receptacle) by `scenes/derive_housekeep_table.py` and compiled in:
//! the commonsense evidence for names that map onto Housekeep's categories.

use crate::dialogue::semantic::Embeddings;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

/// The pooled table (`scenes/housekeep_priors.tsv`).
const TABLE: &str = include_str!("../../../../scenes/housekeep_priors.tsv");

/// A name must be at least this similar to a category (or kind) to use its votes.
pub const MATCH_FLOOR: f32 = 0.72;

/// The table: (category, kind) → (score, annotator votes).
#[derive(Debug, Default)]
pub struct Table {
    scores: BTreeMap<(String, String), (f64, u32)>,
    categories: BTreeSet<String>,
    kinds: BTreeSet<String>,
}

/// The compiled-in table, read once.
pub fn table() -> &'static Table {
    static T: OnceLock<Table> = OnceLock::new();
    T.get_or_init(|| Table::parse(TABLE))
}

/// How a Housekeep category or kind is said ("electronic_cable" → "electronic cable").
fn spoken(id: &str) -> String {
    id.replace('_', " ")
}

impl Table {
    /// Read the TSV (comment lines start with `#`; malformed lines are skipped).
    pub fn parse(text: &str) -> Table {
        let mut t = Table::default();
        for line in text.lines().filter(|l| !l.starts_with('#')) {
            let cols: Vec<&str> = line.split('\t').collect();
            let [cat, kind, score, n] = cols.as_slice() else {
                continue;
            };
            let (Ok(score), Ok(n)) = (score.parse::<f64>(), n.parse::<u32>()) else {
                continue;
            };
            if !(0.0..=1.0).contains(&score) {
                continue;
            }
            t.categories.insert(cat.to_string());
            t.kinds.insert(kind.to_string());
            t.scores
                .insert((cat.to_string(), kind.to_string()), (score, n));
        }
        t
    }

    pub fn len(&self) -> usize {
        self.scores.len()
    }

    pub fn is_empty(&self) -> bool {
        self.scores.is_empty()
    }

    /// The categories as texts to embed ("action figure", …).
    pub fn category_names(&self) -> Vec<String> {
        self.categories.iter().map(|c| spoken(c)).collect()
    }

    /// The kinds of receptacle as texts to embed ("top cabinet", …).
    pub fn receptacle_names(&self) -> Vec<String> {
        self.kinds.iter().cloned().collect()
    }

    /// The score of a category on a kind of receptacle.
    pub fn score(&self, category: &str, kind: &str) -> Option<f64> {
        self.scores
            .get(&(category.to_string(), kind.to_string()))
            .map(|(s, _)| *s)
    }

    fn best<'a>(
        e: &Embeddings,
        text: &str,
        names: impl Iterator<Item = &'a String>,
        say: impl Fn(&str) -> String,
    ) -> Option<(String, f32)> {
        let lower = text.to_lowercase();
        let mut best: Option<(String, f32)> = None;
        for id in names {
            let s = if say(id) == lower {
                1.0
            } else {
                match e.similarity(text, &say(id)) {
                    Some(s) => s,
                    None => continue,
                }
            };
            if best.as_ref().is_none_or(|(_, b)| s > *b) {
                best = Some((id.clone(), s));
            }
        }
        best.filter(|(_, s)| *s >= MATCH_FLOOR)
    }

    /// The Housekeep category an object's name maps onto, with the similarity.
    pub fn category_of(&self, e: &Embeddings, name: &str) -> Option<(String, f32)> {
        Self::best(e, name, self.categories.iter(), spoken)
    }

    /// The kind of receptacle a receptacle's name maps onto, with the similarity.
    pub fn kind_of(&self, e: &Embeddings, name: &str) -> Option<(String, f32)> {
        Self::best(e, name, self.kinds.iter(), |k| k.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_compiled_table_is_whole() {
        let t = table();
        assert!(t.len() > 8000, "{} rows", t.len());
        assert!(t.category_names().contains(&"electronic cable".to_string()));
        let s = t.score("apple", "fridge").expect("apple in the fridge was voted on");
        assert!((0.0..=1.0).contains(&s));
        // Without vectors only exact names map.
        let none = Embeddings::none();
        assert_eq!(t.category_of(&none, "Apple").map(|c| c.0), Some("apple".into()));
        assert!(t.category_of(&none, "granny smith").is_none());
    }
}
