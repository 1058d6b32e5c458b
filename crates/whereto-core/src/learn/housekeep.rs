//! Housekeep's human votes (Kant et al., "Housekeep: Tidying Virtual Households using
//! Commonsense Reasoning", ECCV 2022, MIT licence), pooled over rooms per (object
//! category, kind of receptacle) by `scenes/derive_housekeep_table.py` and compiled in:
//! the commonsense evidence for names that map onto Housekeep's categories.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

/// The pooled table (`scenes/housekeep_priors.tsv`).
const TABLE: &str = include_str!("../../../../scenes/housekeep_priors.tsv");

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

    /// The entry of `names` a name maps onto, by words: the whole name ("tea towel" →
    /// no; "toy vehicle" → `toy_vehicle`), else its head noun, singular or plural, naming
    /// exactly one entry ("apples" → `apple`, "top shelf" → `shelf`).
    fn by_words<'a>(name: &str, names: impl Iterator<Item = &'a String> + Clone) -> Option<String> {
        let words = crate::text::words(name);
        let same = |a: &str, b: &str| crate::dialogue::names::word_eq(a, b);
        let joined = words.join("_");
        if let Some(hit) = names.clone().find(|n| n.replace(' ', "_") == joined) {
            return Some(hit.clone());
        }
        let head = crate::text::head_noun(name);
        let hits: Vec<&String> = names
            .filter(|n| {
                let n = n.replace(' ', "_");
                same(&n, &head) || n.split('_').count() == 1 && same(&n, &head)
            })
            .collect();
        match hits.as_slice() {
            [one] => Some((*one).clone()),
            _ => None,
        }
    }

    /// The Housekeep category an object's name maps onto (by words; `None` if none or
    /// several).
    pub fn category_of(&self, name: &str) -> Option<String> {
        Self::by_words(name, self.categories.iter())
    }

    /// The kind of receptacle a receptacle's name maps onto (by words).
    pub fn kind_of(&self, name: &str) -> Option<String> {
        Self::by_words(name, self.kinds.iter())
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
        let s = t
            .score("apple", "fridge")
            .expect("apple in the fridge was voted on");
        assert!((0.0..=1.0).contains(&s));
        assert_eq!(t.category_of("Apples").as_deref(), Some("apple"));
        assert_eq!(t.category_of("toy vehicle").as_deref(), Some("toy_vehicle"));
        assert!(t.category_of("granny smith").is_none());
        assert_eq!(t.kind_of("top shelf").as_deref(), Some("shelf"));
        assert_eq!(t.kind_of("Fridge").as_deref(), Some("fridge"));
    }
}
