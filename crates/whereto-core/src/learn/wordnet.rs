//! The kinship of object names from WordNet's noun hierarchy (WordNet 3.0, Princeton
//! University, 2006; its licence is in the table's header): a wok is a pan, a pan a
//! cooking utensil, and so is a frying pan, so the two are kin although all-MiniLM-L6-v2
//! puts their names at a cosine of 0.18.
//!
//! A name's **features** are the hypernyms of its first three senses (most frequent
//! first, as WordNet orders them) up to `entity`, each weighted by its information
//! content: ln(N / the number of kept synsets under it), so that "artifact" counts for
//! little and "pan" for much. The second sense counts half, the third a quarter (the
//! largest weight wins where senses share a hypernym). Two names' **kinship** is the
//! cosine of their features: 0.65 for "wok" and "frying pan", 0.53 for "sandals" and
//! "sneakers", 0.05 for "sandals" and "socks".
//!
//! In a room ([`Kinship::of`]) the other names tell which sense a name has: each sense
//! counts by its prior weight times its kinship with the nearest sense of another of the
//! room's names, so a highlighter among pencils is the marker, not the cosmetic.
//!
//! A name is read as WordNet reads compounds: the longest run of its last words that is
//! a lemma ("frying pan", "alarm clock"; "dark purple shirt" → "shirt"), plural or not.
//! "X of Y" is read as "Y X" ("bag of potatoes" → "potato bag"). A container named by
//! what it holds is kin to what it holds: when the head is a container ("spice jar",
//! "shoe box"), the words before it that are lemmas give the features, and the
//! container's own count half.
//!
//! The table (`scenes/wordnet_nouns.tsv`, by `scenes/derive_wordnet_table.py`) keeps the
//! synsets under artifact, food, plant part, natural object and substance, so a name's
//! senses as a person or an animal are not read ("trainer" is the flight simulator, not
//! the coach; "rubber duck" is not a bird). A compound WordNet has only outside them is
//! not read at all: "video game" is an activity there, and reading it as its last word
//! would make it the meat.

use std::collections::{HashMap, HashSet};
use std::sync::OnceLock;

const TABLE: &str = include_str!("../../../../scenes/wordnet_nouns.tsv");

/// The senses of a lemma read, and their prior weights (WordNet's order: most frequent
/// first).
const PRIOR: [f64; 3] = [1.0, 0.5, 0.25];
/// The weight of a sense with no kin in the room, beside its kinship with the best.
const CONTEXT_FLOOR: f64 = 0.05;
/// What the container's own features count when it is named by its content.
const CONTAINER_WEIGHT: f64 = 0.5;

/// The compiled-in hierarchy.
#[derive(Debug, Default)]
pub struct WordNet {
    names: Vec<String>,
    hypernyms: Vec<Vec<u32>>,
    lemmas: HashMap<String, Vec<u32>>,
    plurals: HashMap<String, String>,
    /// Compounds WordNet has only outside the kept roots ("video_game").
    other: HashSet<String>,
    /// Information content of each synset, ln(N / |synsets under it, itself included|).
    ic: Vec<f64>,
    container: Option<u32>,
}

/// A name's features: (synset, weight), sorted by synset, and their norm.
#[derive(Debug, Clone, PartialEq)]
pub struct Features {
    /// The lemma the name was read as ("frying_pan"), and the content's when the head
    /// is a container named by it ("spice", for "spice jar").
    pub lemma: String,
    weights: Vec<(u32, f64)>,
    norm: f64,
}

/// WordNet's rules for the singular of a regular plural (suffix, replacement), in the
/// order they are tried.
const PLURAL_RULES: [(&str, &str); 8] = [
    ("ses", "s"),
    ("xes", "x"),
    ("zes", "z"),
    ("ches", "ch"),
    ("shes", "sh"),
    ("men", "man"),
    ("ies", "y"),
    ("s", ""),
];

/// The table, read once.
pub fn wordnet() -> &'static WordNet {
    static W: OnceLock<WordNet> = OnceLock::new();
    W.get_or_init(|| WordNet::parse(TABLE))
}

impl WordNet {
    /// Read the table (lines starting `#` are comments; malformed lines and references
    /// to synsets that are not in it are skipped).
    pub fn parse(text: &str) -> WordNet {
        let mut w = WordNet::default();
        let mut senses_of: Vec<(String, Vec<u32>)> = Vec::new();
        for line in text.lines().filter(|l| !l.starts_with('#')) {
            let cols: Vec<&str> = line.split('\t').collect();
            let ids = |s: &str| -> Vec<u32> {
                s.split(',').filter_map(|x| x.parse::<u32>().ok()).collect()
            };
            match cols.as_slice() {
                ["S", name, hyper] => {
                    w.names.push(name.to_string());
                    w.hypernyms.push(ids(hyper));
                }
                ["L", lemma, senses] => senses_of.push((lemma.to_string(), ids(senses))),
                ["N", compound] => {
                    w.other.insert(compound.to_string());
                }
                ["X", plural, lemma] => {
                    w.plurals.insert(plural.to_string(), lemma.to_string());
                }
                _ => {}
            }
        }
        let n = w.names.len() as u32;
        for h in &mut w.hypernyms {
            h.retain(|&p| p < n);
        }
        for (lemma, mut senses) in senses_of {
            senses.retain(|&s| s < n);
            if !senses.is_empty() {
                w.lemmas.insert(lemma, senses);
            }
        }
        let mut under = vec![0u32; w.names.len()];
        for s in 0..n {
            for a in w.ancestors(s) {
                under[a as usize] += 1;
            }
        }
        let total = f64::from(n.max(1));
        w.ic = under
            .iter()
            .map(|&u| (total / f64::from(u.max(1))).ln())
            .collect();
        w.container = w.lemmas.get("container").and_then(|s| s.first().copied());
        w
    }

    /// How many synsets the table holds.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// A synset and all its hypernyms up to the root (each once).
    fn ancestors(&self, s: u32) -> Vec<u32> {
        let mut seen = vec![s];
        let mut stack = vec![s];
        while let Some(x) = stack.pop() {
            for &p in self.hypernyms.get(x as usize).into_iter().flatten() {
                if !seen.contains(&p) {
                    seen.push(p);
                    stack.push(p);
                }
            }
        }
        seen
    }

    /// The lemma a word or compound is, as written or by WordNet's rules for plurals
    /// ("knives" → "knife", "boxes" → "box", "potatoes" → "potato").
    fn lemma(&self, word: &str) -> Option<&str> {
        self.singular(word, |w| {
            self.lemmas.get_key_value(w).map(|(l, _)| l.as_str())
        })
    }

    /// Whether `word` is a noun of the table as written whose plural-looking end is its
    /// own ("atlas", "canvas", "lens"): no singular of it by WordNet's rules is a noun.
    /// False for "apples" ("apple" is one) and for words the table does not have.
    pub fn is_own_lemma_ending_in_s(&self, word: &str) -> bool {
        let word = word.to_lowercase();
        word.ends_with('s')
            && self.lemmas.contains_key(&word)
            && !self.plurals.contains_key(&word)
            && !PLURAL_RULES.iter().any(|(suffix, with)| {
                word.strip_suffix(suffix)
                    .is_some_and(|stem| self.lemmas.contains_key(&format!("{stem}{with}")))
            })
    }

    /// `find` of the word as written, else of its singular by WordNet's rules.
    fn singular<T>(&self, word: &str, find: impl Fn(&str) -> Option<T>) -> Option<T> {
        if let Some(x) = find(word) {
            return Some(x);
        }
        if let Some(x) = self.plurals.get(word).and_then(|l| find(l)) {
            return Some(x);
        }
        PLURAL_RULES.iter().find_map(|(suffix, with)| {
            let stem = word.strip_suffix(suffix)?;
            find(&format!("{stem}{with}"))
        })
    }

    /// A word written closed that WordNet writes as a compound of two: "cornflakes" →
    /// "corn_flake", "sweetcorn" → "sweet_corn", "hairspray" → "hair_spray" (each part at
    /// least two letters; the first split, from the left, that is a lemma).
    fn closed_compound(&self, word: &str) -> Option<&str> {
        word.char_indices()
            .map(|(k, _)| k)
            .filter(|&k| k >= 2 && word.len() - k >= 2)
            .find_map(|k| self.lemma(&format!("{}_{}", &word[..k], &word[k..])))
    }

    /// The longest run of the last words that is a lemma: (where it starts, the lemma);
    /// failing that, of the words before the last ("wok 2"). Runs are tried joined as
    /// WordNet writes compounds: "frying_pan", "t-shirt"; a single word also as a compound
    /// written closed ([`WordNet::closed_compound`]: "cornflakes").
    /// A compound WordNet has only as something else ("video game", an activity) ends
    /// the search: the name is not read (`Some(None)`).
    fn head<'a>(&'a self, words: &[String]) -> Option<(usize, &'a str)> {
        (1..=words.len())
            .rev()
            .find_map(|end| {
                (0..end).find_map(|i| {
                    let run = &words[i..end];
                    let found = ["_", "-", ""]
                        .iter()
                        .find_map(|sep| self.lemma(&run.join(sep)))
                        .or_else(|| match run {
                            [word] => self.closed_compound(word),
                            _ => None,
                        })
                        .map(|l| Some((i, l)));
                    let elsewhere = || {
                        self.singular(&run.join("_"), |w| self.other.contains(w).then_some(()))
                            .map(|()| None)
                    };
                    found.or_else(elsewhere)
                })
            })
            .flatten()
    }

    /// A lemma's first senses (at most [`PRIOR`]'s length), each as its hypernyms, itself
    /// included, weighted by their information content.
    fn senses(&self, lemma: &str) -> Vec<Features> {
        self.lemmas[lemma]
            .iter()
            .take(PRIOR.len())
            .map(|&s| {
                let mut weights: Vec<(u32, f64)> = self
                    .ancestors(s)
                    .into_iter()
                    .map(|a| (a, self.ic[a as usize]))
                    .filter(|(_, w)| *w > 0.0)
                    .collect();
                weights.sort_unstable_by_key(|(a, _)| *a);
                let norm = weights.iter().map(|(_, w)| w * w).sum::<f64>().sqrt();
                Features {
                    lemma: lemma.to_string(),
                    weights,
                    norm: norm.max(1e-12),
                }
            })
            .collect()
    }

    /// How a name is read: the lemma it is shown as, and the lemmas whose senses make its
    /// features, each with its scale (`None`: no run of its words is a noun of the table).
    fn reading<'a>(&'a self, name: &str) -> Option<(String, Vec<(&'a str, f64)>)> {
        let mut words = crate::text::words(name);
        if let Some(k) = words.iter().position(|w| w == "of") {
            let tail = words.split_off(k + 1);
            words.pop();
            words = tail.into_iter().chain(words).collect();
        }
        let (start, head) = self.head(&words)?;
        let is_container = self.container.is_some_and(|c| {
            self.lemmas[head]
                .first()
                .is_some_and(|&s| self.ancestors(s).contains(&c))
        });
        let contents: Vec<&str> = if is_container {
            words[..start]
                .iter()
                .filter_map(|w| self.lemma(w))
                .collect()
        } else {
            Vec::new()
        };
        if contents.is_empty() {
            return Some((head.to_string(), vec![(head, 1.0)]));
        }
        let shown = contents.join("+");
        let mut parts = vec![(head, CONTAINER_WEIGHT)];
        parts.extend(contents.into_iter().map(|c| (c, 1.0)));
        Some((shown, parts))
    }

    /// The features of a reading: each lemma's [`WordNet::senses`] and their weights,
    /// as `senses(lemma)` gives them (the largest weight wins where senses share a
    /// hypernym).
    fn combine<'a, 'b>(
        (lemma, parts): (String, Vec<(&'a str, f64)>),
        senses: impl Fn(&'a str) -> (&'b [Features], &'b [f64]),
    ) -> Option<Features> {
        let mut map: HashMap<u32, f64> = HashMap::new();
        for (part, scale) in parts {
            let (senses, weights) = senses(part);
            for (sense, w) in senses.iter().zip(weights) {
                for &(a, ic) in &sense.weights {
                    let x = scale * w * ic;
                    let e = map.entry(a).or_insert(0.0);
                    if x > *e {
                        *e = x;
                    }
                }
            }
        }
        let mut weights: Vec<(u32, f64)> = map.into_iter().filter(|(_, w)| *w > 0.0).collect();
        weights.sort_unstable_by_key(|(s, _)| *s);
        let norm = weights.iter().map(|(_, w)| w * w).sum::<f64>().sqrt();
        (norm > 0.0).then_some(Features {
            lemma,
            weights,
            norm,
        })
    }

    /// A name's features (`None`: no run of its words is a noun of the table), its
    /// senses at their prior weights (1, ½, ¼).
    pub fn features(&self, name: &str) -> Option<Features> {
        let reading = self.reading(name)?;
        let senses: HashMap<&str, Vec<Features>> = reading
            .1
            .iter()
            .map(|(l, _)| (*l, self.senses(l)))
            .collect();
        Self::combine(reading, |l| (&senses[l], &PRIOR))
    }

    /// Whether the thing `name` names is a kind of what `kind` names, by WordNet's
    /// hierarchy: "apples" of "fruit", "dark purple shirt" of "clothing", "boots" of
    /// "footwear" (and not of "shoes"). The name is read by its head as for its features
    /// ("dark purple shirt" → shirt; "bag of potatoes" → bag: a container is not what it
    /// holds, and a fruit bowl is not fruit), in any of its first senses (WordNet's first
    /// "hammer" is a gun's); `kind` must be a noun of the table as a whole ("kitchen
    /// utensil", "clothing"), also in any of its first senses.
    pub fn is_kind_of(&self, name: &str, kind: &str) -> bool {
        self.kind(kind).is_some_and(|k| self.is_under(name, &k))
    }

    /// The senses of what `kind` names as a whole (its first senses), for
    /// [`WordNet::is_under`]; `None` when it is not a noun of the table, or longer than
    /// any compound WordNet has (four words).
    pub fn kind(&self, kind: &str) -> Option<Vec<u32>> {
        let kind_words = crate::text::words(kind);
        if kind_words.is_empty() || kind_words.len() > 4 {
            return None;
        }
        let Some((0, kind_lemma)) = self.head(&kind_words) else {
            return None;
        };
        let senses = self.lemmas.get(kind_lemma)?;
        Some(senses.iter().take(PRIOR.len()).copied().collect())
    }

    /// Whether the thing `name` names lies under one of `kinds` ([`WordNet::kind`]), as
    /// [`WordNet::is_kind_of`] reads it.
    pub fn is_under(&self, name: &str, kinds: &[u32]) -> bool {
        let mut words = crate::text::words(name);
        if let Some(k) = words.iter().position(|w| w == "of") {
            words.truncate(k);
        }
        let Some((_, head)) = self.head(&words) else {
            return false;
        };
        self.lemmas.get(head).is_some_and(|senses| {
            senses
                .iter()
                .take(PRIOR.len())
                .any(|&s| self.ancestors(s).iter().any(|a| kinds.contains(a)))
        })
    }

    /// The first lemma of the most specific hypernym two names share ("pan" for "wok"
    /// and "frying pan"): what makes them kin, for a reason.
    pub fn shared(&self, a: &Features, b: &Features) -> Option<&str> {
        a.common(b)
            .map(|(s, _, _)| s)
            .max_by(|&x, &y| {
                self.ic[x as usize]
                    .total_cmp(&self.ic[y as usize])
                    .then(y.cmp(&x))
            })
            .map(|s| self.names[s as usize].as_str())
    }
}

/// The kinship of every pair of a room's names, each name read once.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinship {
    features: Vec<Option<Features>>,
}

impl Kinship {
    /// The room's names, each lemma's senses weighted by the room: a sense counts by
    /// its prior weight times its kinship with the nearest sense of another of the
    /// room's lemmas (plus `CONTEXT_FLOOR`, 0.05), so that a highlighter among pencils is the
    /// marker, not the cosmetic, and a primer among paint tins the paint, not the
    /// schoolbook (Lesk's idea, with the room for the sentence).
    pub fn of(names: &[&str]) -> Kinship {
        let wn = wordnet();
        let readings: Vec<_> = names.iter().map(|n| wn.reading(n)).collect();
        let mut lemmas: Vec<&str> = readings
            .iter()
            .flatten()
            .flat_map(|(_, parts)| parts.iter().map(|(l, _)| *l))
            .collect();
        lemmas.sort_unstable();
        lemmas.dedup();
        let senses: Vec<Vec<Features>> = lemmas.iter().map(|l| wn.senses(l)).collect();
        let weights: HashMap<&str, Vec<f64>> = lemmas
            .iter()
            .enumerate()
            .map(|(i, l)| {
                if senses[i].len() < 2 {
                    return (*l, PRIOR.to_vec());
                }
                let w: Vec<f64> = senses[i]
                    .iter()
                    .zip(PRIOR)
                    .map(|(s, prior)| {
                        let kin = (0..lemmas.len())
                            .filter(|&j| j != i)
                            .flat_map(|j| senses[j].iter().zip(PRIOR))
                            .map(|(t, p)| p * s.cosine(t))
                            .fold(0.0, f64::max);
                        prior * (CONTEXT_FLOOR + kin)
                    })
                    .collect();
                let top = w.iter().cloned().fold(0.0, f64::max);
                (*l, w.iter().map(|x| x / top).collect())
            })
            .collect();
        let index: HashMap<&str, usize> = lemmas.iter().enumerate().map(|(i, l)| (*l, i)).collect();
        Kinship {
            features: readings
                .into_iter()
                .map(|r| WordNet::combine(r?, |l| (&senses[index[l]], &weights[l])))
                .collect(),
        }
    }

    /// How many of the names WordNet read.
    pub fn read(&self) -> usize {
        self.features.iter().flatten().count()
    }

    /// The features of names i and j, when WordNet has both.
    fn pair(&self, i: usize, j: usize) -> Option<(&Features, &Features)> {
        Some((
            self.features.get(i)?.as_ref()?,
            self.features.get(j)?.as_ref()?,
        ))
    }

    /// The kinship of names i and j (`None`: WordNet does not have one of them).
    pub fn get(&self, i: usize, j: usize) -> Option<f64> {
        self.pair(i, j).map(|(a, b)| a.cosine(b))
    }

    /// The most specific kind of thing names i and j both are ("pan" for "wok" and
    /// "frying pan"; `None` when WordNet lacks one of them or reads both as one lemma).
    pub fn shared(&self, i: usize, j: usize) -> Option<String> {
        let (a, b) = self.pair(i, j)?;
        if a.lemma == b.lemma {
            return None;
        }
        Some(wordnet().shared(a, b)?.replace('_', " "))
    }

    /// Why names i and j are kin, for a provenance: "both kinds of pan in WordNet".
    pub fn reason(&self, i: usize, j: usize) -> Option<String> {
        let (a, b) = self.pair(i, j)?;
        let shared = wordnet().shared(a, b)?.replace('_', " ");
        Some(if a.lemma == b.lemma {
            format!("the same kind of thing in WordNet: {shared}")
        } else {
            format!("both kinds of {shared} in WordNet")
        })
    }
}

impl Features {
    /// The kinship of two names: the cosine of their features, in [0, 1].
    pub fn cosine(&self, other: &Features) -> f64 {
        let dot: f64 = self.common(other).map(|(_, x, y)| x * y).sum();
        (dot / (self.norm * other.norm)).clamp(0.0, 1.0)
    }

    /// The synsets both feature vectors hold, with each one's weight: one merge of the
    /// two sorted lists.
    fn common<'a>(&'a self, other: &'a Features) -> impl Iterator<Item = (u32, f64, f64)> + 'a {
        let (a, b) = (&self.weights, &other.weights);
        let (mut i, mut j) = (0, 0);
        std::iter::from_fn(move || {
            while i < a.len() && j < b.len() {
                match a[i].0.cmp(&b[j].0) {
                    std::cmp::Ordering::Equal => {
                        let hit = (a[i].0, a[i].1, b[j].1);
                        i += 1;
                        j += 1;
                        return Some(hit);
                    }
                    std::cmp::Ordering::Less => i += 1,
                    std::cmp::Ordering::Greater => j += 1,
                }
            }
            None
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin(a: &str, b: &str) -> f64 {
        let w = wordnet();
        let fa = w.features(a).unwrap_or_else(|| panic!("{a} is read"));
        let fb = w.features(b).unwrap_or_else(|| panic!("{b} is read"));
        fa.cosine(&fb)
    }

    #[test]
    fn the_compiled_table_is_whole() {
        let w = wordnet();
        assert!(w.len() > 15_000, "{} synsets", w.len());
        assert!(w.lemmas.len() > 20_000);
        assert_eq!(w.lemma("knives"), Some("knife"));
        assert_eq!(w.lemma("potatoes"), Some("potato"));
        assert_eq!(w.lemma("boxes"), Some("box"));
    }

    #[test]
    fn kinship_follows_the_hierarchy() {
        assert!(kin("wok", "frying pan") > 0.6);
        assert!(kin("wok", "frying pan") > 3.0 * kin("wok", "shirt"));
        assert!(kin("sandals", "sneakers") > 3.0 * kin("sandals", "socks"));
        assert!(kin("cheese", "milk") > 5.0 * kin("cheese", "spoon"));
        assert!((kin("kettle", "kettle") - 1.0).abs() < 1e-9);
        let w = wordnet();
        let (a, b) = (w.features("wok"), w.features("frying pan"));
        let (Some(a), Some(b)) = (a, b) else {
            panic!("both are read")
        };
        assert_eq!(w.shared(&a, &b), Some("pan"));
    }

    #[test]
    fn names_are_read_as_compounds_heads_and_contents() {
        let w = wordnet();
        let lemma = |n: &str| w.features(n).map(|f| f.lemma);
        assert_eq!(lemma("Frying Pan").as_deref(), Some("frying_pan"));
        assert_eq!(lemma("dark purple shirt").as_deref(), Some("shirt"));
        assert_eq!(lemma("light grey t-shirt").as_deref(), Some("t-shirt"));
        assert_eq!(lemma("alarm clock").as_deref(), Some("alarm_clock"));
        assert_eq!(lemma("wok 2").as_deref(), Some("wok"));
        // Compounds written closed that WordNet writes open, plural or not; a word that
        // is a lemma as written is not split.
        assert_eq!(lemma("cornflakes").as_deref(), Some("corn_flake"));
        assert_eq!(lemma("tinned sweetcorn").as_deref(), Some("sweet_corn"));
        assert_eq!(lemma("hairspray").as_deref(), Some("hair_spray"));
        assert_eq!(lemma("carpet").as_deref(), Some("carpet"));
        assert!(kin("cornflakes", "granola") > kin("cornflakes", "flour"));
        // A container named by what it holds is read as its content.
        assert_eq!(lemma("spice jar").as_deref(), Some("spice"));
        assert_eq!(lemma("bag of potatoes").as_deref(), Some("potato"));
        assert!(kin("spice jar", "pepper") > kin("spice jar", "wine bottle"));
        // Names WordNet 3.0 does not have, and no noun at all.
        assert!(w.features("hoodie").is_none());
        assert!(w.features("").is_none());
        assert!(w.features("quickly").is_none());
        // A compound that is something else in WordNet is not read as its last word.
        assert!(w.features("video games").is_none());
        assert!(w.features("tax return").is_none());
        assert_eq!(lemma("game").as_deref(), Some("game"));
    }

    #[test]
    fn kinds_follow_the_hierarchy_by_the_head() {
        let w = wordnet();
        for (name, kind) in [
            ("apples", "fruit"),
            ("bananas", "fruit"),
            ("dark purple shirt", "clothing"),
            ("jeans", "clothing"),
            ("boots", "footwear"),
            ("sneakers", "shoes"),
            ("hammer", "tools"),
            ("bag of potatoes", "bags"),
        ] {
            assert!(
                w.is_kind_of(name, kind),
                "{name} should be a kind of {kind}"
            );
        }
        for (name, kind) in [
            ("boots", "shoes"),
            ("fruit bowl", "fruit"),
            ("bag of potatoes", "food"),
            ("hammer", "clothes"),
            ("apples", "cleaning stuff"),
            ("apples", "kitchen fruit"),
        ] {
            assert!(!w.is_kind_of(name, kind), "{name} is no kind of {kind}");
        }
    }

    #[test]
    fn the_room_tells_which_sense_a_name_has() {
        // Out of context a highlighter is first the cosmetic; among pens, the marker.
        let w = wordnet();
        let alone = |a: &str, b: &str| {
            w.features(a)
                .zip(w.features(b))
                .map(|(a, b)| a.cosine(&b))
                .unwrap_or_default()
        };
        let office = Kinship::of(&["highlighter", "marker", "pencil", "stapler"]);
        let marker = office.get(0, 1).unwrap_or_default();
        assert!(marker > 0.5, "{marker}");
        assert!(marker > 1.5 * alone("highlighter", "marker"));
        let garage = Kinship::of(&["primer", "varnish", "hammer"]);
        let varnish = garage.get(0, 1).unwrap_or_default();
        assert!(varnish > 2.0 * alone("primer", "varnish"), "{varnish}");
        // A room of one name has no context: its senses keep their prior weights.
        let one = Kinship::of(&["highlighter"]);
        assert!(one.get(0, 0).is_some_and(|k| (k - 1.0).abs() < 1e-9));
        assert_eq!(Kinship::of(&["hoodie", "wok"]).get(0, 1), None);
        assert_eq!(office.read(), 4);
    }

    #[test]
    fn a_damaged_table_reads_as_far_as_it_goes() {
        let w = WordNet::parse("# c\nS\troot\t\nS\tpan\t0,99\nL\tpan\t1,7\nbad line\nL\tx\t9\n");
        assert_eq!(w.len(), 2);
        assert_eq!(w.hypernyms[1], vec![0]);
        assert_eq!(w.lemmas["pan"], vec![1]);
        assert!(!w.lemmas.contains_key("x"));
        assert!(WordNet::parse("").features("pan").is_none());
    }
}
