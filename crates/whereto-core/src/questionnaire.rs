//! The paper's 12-item questionnaire (Table 1) and its mapping to construct weights.
//!
//! Pure: no IO. The CLI asks the items in [`order_for`] order, stores each answer as it
//! comes, and turns a complete set of [`Answers`] into [`Weights`] with
//! [`weights_from_answers`]: the mean of each construct's three items on the 1–5 scale,
//! normalised to sum 1.

use crate::constructs::{Construct, Weights};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use sha2::{Digest, Sha256};
use std::fmt;

/// Number of questionnaire items.
pub const N_ITEMS: usize = 12;

/// One questionnaire statement, rated on the 5-point [`LIKERT`] scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Item {
    /// Stable id, e.g. `habitual_2`; used in the database and in profile files.
    pub id: &'static str,
    /// The construct the item measures (never shown while the person answers).
    pub construct: Construct,
    /// The statement, verbatim from the paper's Table 1.
    pub text: &'static str,
}

const fn item(id: &'static str, construct: Construct, text: &'static str) -> Item {
    Item {
        id,
        construct,
        text,
    }
}

/// The 12 items in canonical order: `spatial_1..3, habitual_1..3, semantic_1..3,
/// commonsense_1..3`, Table 1 order within each construct.
pub const ITEMS: [Item; N_ITEMS] = [
    item(
        "spatial_1",
        Construct::Spatial,
        "I had a clear spot in mind for each item.",
    ),
    item(
        "spatial_2",
        Construct::Spatial,
        "I avoided placements that felt awkward or out of place.",
    ),
    item(
        "spatial_3",
        Construct::Spatial,
        "I tried to place items as close as possible to their ideal spot.",
    ),
    item(
        "habitual_1",
        Construct::Habitual,
        "I placed each item based on my everyday routine.",
    ),
    item(
        "habitual_2",
        Construct::Habitual,
        "I made sure the items I use most often were easier to grab.",
    ),
    item(
        "habitual_3",
        Construct::Habitual,
        "I considered how often I use each item when deciding placement.",
    ),
    item(
        "semantic_1",
        Construct::Semantic,
        "I placed items near each other if they are usually used together.",
    ),
    item(
        "semantic_2",
        Construct::Semantic,
        "I placed items together if they served a similar purpose.",
    ),
    item(
        "semantic_3",
        Construct::Semantic,
        "I avoided grouping items that do not belong near each other.",
    ),
    item(
        "commonsense_1",
        Construct::Commonsense,
        "I placed items where most people would expect to find them.",
    ),
    item(
        "commonsense_2",
        Construct::Commonsense,
        "I used what I\u{2019}ve generally learned about how rooms are organized.",
    ),
    item(
        "commonsense_3",
        Construct::Commonsense,
        "I avoided placements that would look messy or unusual to others.",
    ),
];

/// The 5-point Likert labels; `LIKERT[v - 1]` is the label of answer `v`.
pub const LIKERT: [&str; 5] = [
    "Strongly disagree",
    "Disagree",
    "Neither agree nor disagree",
    "Agree",
    "Strongly agree",
];

/// Errors of answer parsing and the answers-to-weights mapping.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum QuestionnaireError {
    #[error("no answer given; type a number from 1 (strongly disagree) to 5 (strongly agree)")]
    Empty,
    #[error("'{}' is not a number; answer with 1 (strongly disagree) to 5 (strongly agree)", snip(.0))]
    NotANumber(String),
    #[error("{} is outside the scale; answer with 1 (strongly disagree) to 5 (strongly agree)", snip(.0))]
    OutOfRange(String),
    #[error(
        "expected {expected} answers (one per item, in the order spatial_1..3, habitual_1..3, semantic_1..3, commonsense_1..3), got {got}"
    )]
    WrongCount { expected: usize, got: usize },
    #[error("answer {position} ('{}'): {reason}", snip(value))]
    AtPosition {
        position: usize,
        value: String,
        reason: Box<QuestionnaireError>,
    },
    #[error(
        "unknown questionnaire item '{}' (expected one of spatial_1..3, habitual_1..3, semantic_1..3, commonsense_1..3)",
        snip(.0)
    )]
    UnknownItem(String),
    #[error("questionnaire incomplete: {answered} of {N_ITEMS} items answered")]
    Incomplete { answered: usize },
}

/// Untrusted text quoted in an error: sanitised, cut to 80 characters.
fn snip(s: &str) -> String {
    crate::text::sanitize_snippet(s, 80)
}

/// Canonical index (0..12) of the item with this id.
pub fn item_index(id: &str) -> Option<usize> {
    ITEMS.iter().position(|it| it.id == id)
}

/// The item with this id.
pub fn item_by_id(id: &str) -> Option<&'static Item> {
    ITEMS.iter().find(|it| it.id == id)
}

/// The per-person, per-scope order in which the items are asked: a permutation of
/// `0..12` (canonical indices), shuffled with a ChaCha8 generator seeded by the SHA-256 of
/// user and scope. The same (user, scope) always gets the same order, on any machine and
/// with any version of `rand` (the shuffle below uses only the raw ChaCha8 stream).
pub fn order_for(user: &str, scope: Option<&str>) -> [usize; N_ITEMS] {
    let mut hasher = Sha256::new();
    hasher.update(b"whereto/questionnaire-order/v1\0");
    hasher.update(user.as_bytes());
    hasher.update(b"\0");
    match scope {
        Some(s) => {
            hasher.update(b"scene\0");
            hasher.update(s.as_bytes());
        }
        None => hasher.update(b"all-rooms"),
    }
    let seed: [u8; 32] = hasher.finalize().into();
    let mut rng = ChaCha8Rng::from_seed(seed);
    let mut order: [usize; N_ITEMS] = std::array::from_fn(|i| i);
    crate::seeded::shuffle(&mut order, &mut rng);
    order
}

/// A (possibly partial) set of answers: item id → 1..=5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Answers([Option<u8>; N_ITEMS]);

impl Answers {
    /// No answers yet.
    pub fn new() -> Answers {
        Answers::default()
    }

    /// All 12 answers in canonical order (each validated to 1..=5).
    pub fn from_canonical(values: [u8; N_ITEMS]) -> Result<Answers, QuestionnaireError> {
        let mut a = Answers::new();
        for (it, v) in ITEMS.iter().zip(values) {
            a.set(it.id, v)?;
        }
        Ok(a)
    }

    /// Record (or change) the answer to item `id`.
    pub fn set(&mut self, id: &str, value: u8) -> Result<(), QuestionnaireError> {
        let k = item_index(id).ok_or_else(|| QuestionnaireError::UnknownItem(id.to_string()))?;
        check_value(value)?;
        self.0[k] = Some(value);
        Ok(())
    }

    /// The answer to item `id`, if given.
    pub fn get(&self, id: &str) -> Option<u8> {
        item_index(id).and_then(|k| self.0[k])
    }

    /// Forget every answer.
    pub fn clear(&mut self) {
        self.0 = [None; N_ITEMS];
    }

    /// How many items are answered.
    pub fn answered(&self) -> usize {
        self.0.iter().filter(|v| v.is_some()).count()
    }

    /// No item answered.
    pub fn is_empty(&self) -> bool {
        self.answered() == 0
    }

    /// All 12 items answered.
    pub fn complete(&self) -> bool {
        self.answered() == N_ITEMS
    }

    /// Position (0-based, within `order`) of the first item of `order` not yet answered;
    /// `None` when complete. The item is `ITEMS[order[pos]]`.
    pub fn first_unanswered(&self, order: &[usize; N_ITEMS]) -> Option<usize> {
        order.iter().position(|&k| self.0[k].is_none())
    }

    /// `(item id, answer)` for the answered items, in canonical order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, u8)> + '_ {
        ITEMS
            .iter()
            .zip(self.0.iter())
            .filter_map(|(it, v)| v.map(|v| (it.id, v)))
    }

    /// `{"spatial_1": 4, ...}` with the answered items only.
    pub fn to_json(&self) -> serde_json::Value {
        let map: serde_json::Map<String, serde_json::Value> = self
            .iter()
            .map(|(id, v)| (id.to_string(), v.into()))
            .collect();
        serde_json::Value::Object(map)
    }
}

fn check_value(value: u8) -> Result<(), QuestionnaireError> {
    if (1..=5).contains(&value) {
        Ok(())
    } else {
        Err(QuestionnaireError::OutOfRange(value.to_string()))
    }
}

/// Weights from a complete answer set: per construct the mean of its three items
/// (1–5), normalised so the four weights sum to 1.
pub fn weights_from_answers(answers: &Answers) -> Result<Weights, QuestionnaireError> {
    if !answers.complete() {
        return Err(QuestionnaireError::Incomplete {
            answered: answers.answered(),
        });
    }
    let means = construct_means(answers);
    // Means are ≥ 1, so `Weights::new` cannot fail; map defensively anyway.
    Weights::new(means).map_err(|_| QuestionnaireError::Incomplete {
        answered: answers.answered(),
    })
}

/// Mean answer of each construct's answered items (0 where none is answered), in
/// canonical construct order.
pub fn construct_means(answers: &Answers) -> [f64; 4] {
    let mut sum = [0.0; 4];
    let mut n = [0.0; 4];
    for (it, v) in ITEMS.iter().zip(answers.0.iter()) {
        if let Some(v) = v {
            sum[it.construct.index()] += f64::from(*v);
            n[it.construct.index()] += 1.0;
        }
    }
    std::array::from_fn(|k| if n[k] > 0.0 { sum[k] / n[k] } else { 0.0 })
}

/// Parse one typed answer: a number 1–5 (surrounding blanks ignored) or a label of
/// [`LIKERT`] (case-insensitive).
pub fn parse_answer_line(line: &str) -> Result<u8, QuestionnaireError> {
    let t = line.trim();
    if t.is_empty() {
        return Err(QuestionnaireError::Empty);
    }
    if let Some(k) = LIKERT.iter().position(|l| l.eq_ignore_ascii_case(t)) {
        return Ok(k as u8 + 1);
    }
    let n: i64 = t
        .parse()
        .map_err(|_| QuestionnaireError::NotANumber(t.to_string()))?;
    match u8::try_from(n) {
        Ok(v) if (1..=5).contains(&v) => Ok(v),
        _ => Err(QuestionnaireError::OutOfRange(t.to_string())),
    }
}

/// Parse all 12 answers at once, comma-separated, in canonical order
/// (`4,4,5,5,5,5,2,2,3,1,1,1`). Errors name the 1-based position and the value, or
/// say how many answers are needed.
pub fn parse_answers_csv(s: &str) -> Result<[u8; N_ITEMS], QuestionnaireError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != N_ITEMS {
        let got = if s.trim().is_empty() { 0 } else { parts.len() };
        return Err(QuestionnaireError::WrongCount {
            expected: N_ITEMS,
            got,
        });
    }
    let mut out = [0u8; N_ITEMS];
    for (k, p) in parts.iter().enumerate() {
        out[k] = parse_answer_line(p).map_err(|reason| QuestionnaireError::AtPosition {
            position: k + 1,
            value: (*p).to_string(),
            reason: Box::new(reason),
        })?;
    }
    Ok(out)
}

/// `n Label` pairs for display: `1 Strongly disagree   2 Disagree ...`.
pub struct ScaleLegend;

impl fmt::Display for ScaleLegend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, l) in LIKERT.iter().enumerate() {
            if k > 0 {
                f.write_str("   ")?;
            }
            write!(f, "{} {}", k + 1, l)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P24: [u8; 12] = [4, 4, 5, 5, 5, 5, 2, 2, 3, 1, 1, 1];

    fn round3(x: f64) -> f64 {
        (x * 1000.0).round() / 1000.0
    }

    #[test]
    fn p24_answers_give_the_papers_profile() {
        let a = Answers::from_canonical(P24).unwrap();
        let means = construct_means(&a);
        assert_eq!(
            means.map(|m| (m * 100.0).round() / 100.0),
            [4.33, 5.0, 2.33, 1.0]
        );
        let w = weights_from_answers(&a).unwrap();
        assert_eq!(w.as_array().map(round3), [0.342, 0.395, 0.184, 0.079]);
        // Table 3's [0.34, 0.40, 0.18, 0.08] is these rounded again (0.395 → 0.40).
    }

    #[test]
    fn uniform_answers_give_uniform_weights() {
        let w = weights_from_answers(&Answers::from_canonical([3; 12]).unwrap()).unwrap();
        assert_eq!(w.as_array().map(round3), [0.25; 4]);
    }

    #[test]
    fn items_are_canonical_and_grouped_by_construct() {
        let ids: Vec<&str> = ITEMS.iter().map(|i| i.id).collect();
        assert_eq!(
            ids,
            [
                "spatial_1",
                "spatial_2",
                "spatial_3",
                "habitual_1",
                "habitual_2",
                "habitual_3",
                "semantic_1",
                "semantic_2",
                "semantic_3",
                "commonsense_1",
                "commonsense_2",
                "commonsense_3"
            ]
        );
        for (k, it) in ITEMS.iter().enumerate() {
            assert_eq!(it.construct, Construct::ALL[k / 3]);
            assert!(it.id.starts_with(it.construct.key()));
        }
        assert_eq!(
            ITEMS[4].text,
            "I made sure the items I use most often were easier to grab."
        );
    }

    #[test]
    fn incomplete_answers_have_no_weights() {
        let mut a = Answers::new();
        a.set("spatial_1", 5).unwrap();
        assert_eq!(
            weights_from_answers(&a),
            Err(QuestionnaireError::Incomplete { answered: 1 })
        );
        assert_eq!(
            a.set("spatial_1", 6),
            Err(QuestionnaireError::OutOfRange("6".into()))
        );
        assert_eq!(
            a.set("spatial_9", 3),
            Err(QuestionnaireError::UnknownItem("spatial_9".into()))
        );
    }

    #[test]
    fn order_is_a_deterministic_permutation() {
        let o = order_for("alice", None);
        assert_eq!(o, order_for("alice", None));
        let mut sorted = o;
        sorted.sort_unstable();
        assert_eq!(sorted, std::array::from_fn(|i| i));
        assert_ne!(o, std::array::from_fn(|i| i), "shuffled");
        // Different users / scopes get different orders (for these seeds).
        assert_ne!(o, order_for("bob", None));
        assert_ne!(o, order_for("alice", Some("kitchen")));
        assert_ne!(
            order_for("alice", Some("")),
            o,
            "empty scene is not the general scope"
        );
    }

    #[test]
    fn order_is_stable_across_versions() {
        // Pinned: a change here would reshuffle every resumed session.
        assert_eq!(order_for("alice", None), PINNED_ALICE);
    }

    const PINNED_ALICE: [usize; 12] = [6, 7, 4, 9, 0, 10, 1, 11, 2, 3, 8, 5];

    #[test]
    fn first_unanswered_follows_the_order() {
        let order = order_for("carol", Some("kitchen"));
        let mut a = Answers::new();
        assert_eq!(a.first_unanswered(&order), Some(0));
        a.set(ITEMS[order[0]].id, 3).unwrap();
        a.set(ITEMS[order[2]].id, 3).unwrap();
        assert_eq!(a.first_unanswered(&order), Some(1));
        let full = Answers::from_canonical([2; 12]).unwrap();
        assert_eq!(full.first_unanswered(&order), None);
    }

    #[test]
    fn parses_answer_lines() {
        assert_eq!(parse_answer_line(" 4 \n"), Ok(4));
        assert_eq!(parse_answer_line("strongly AGREE"), Ok(5));
        assert_eq!(parse_answer_line(""), Err(QuestionnaireError::Empty));
        assert_eq!(
            parse_answer_line("0"),
            Err(QuestionnaireError::OutOfRange("0".into()))
        );
        assert_eq!(
            parse_answer_line("300"),
            Err(QuestionnaireError::OutOfRange("300".into()))
        );
        assert_eq!(
            parse_answer_line("-1"),
            Err(QuestionnaireError::OutOfRange("-1".into()))
        );
        assert_eq!(
            parse_answer_line("four"),
            Err(QuestionnaireError::NotANumber("four".into()))
        );
        assert_eq!(
            parse_answer_line("3.5"),
            Err(QuestionnaireError::NotANumber("3.5".into()))
        );
    }

    #[test]
    fn parses_answer_csv_with_position_errors() {
        assert_eq!(parse_answers_csv("4,4,5,5,5,5,2,2,3,1,1,1"), Ok(P24));
        assert_eq!(
            parse_answers_csv("1,2,3"),
            Err(QuestionnaireError::WrongCount {
                expected: 12,
                got: 3
            })
        );
        assert_eq!(
            parse_answers_csv(""),
            Err(QuestionnaireError::WrongCount {
                expected: 12,
                got: 0
            })
        );
        let e = parse_answers_csv("4,4,5,5,5,5,2,9,3,1,1,1").unwrap_err();
        assert!(
            matches!(&e, QuestionnaireError::AtPosition { position: 8, value, .. } if value == "9")
        );
        assert!(e.to_string().starts_with("answer 8 ('9'):"), "{e}");
        let e = parse_answers_csv("4,4,5,5,5,5,2,2,3,1,1,x").unwrap_err();
        assert!(e.to_string().contains("answer 12 ('x')"), "{e}");
    }

    #[test]
    fn answers_json_lists_answered_items() {
        let mut a = Answers::new();
        a.set("semantic_2", 2).unwrap();
        assert_eq!(a.to_json(), serde_json::json!({"semantic_2": 2}));
    }

    #[test]
    fn legend_shows_numbers_and_labels() {
        assert_eq!(
            ScaleLegend.to_string(),
            "1 Strongly disagree   2 Disagree   3 Neither agree nor disagree   4 Agree   5 Strongly agree"
        );
    }
}
