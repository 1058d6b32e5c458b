//! What an explanation is: its thresholds, the alternative it compares against, the
//! explanation itself, why a question has no answer, and the template keys it uses.

use crate::constructs::Construct;
use crate::scene::Scene;
use serde_json::{Value, json};

/// A secondary construct is mentioned when its contribution is at least this share of
/// the primary's.
pub const SECONDARY_RATIO: f64 = 0.6;
/// A construct that favoured the alternative is mentioned as the trade-off when its
/// (negative) contribution is at least this share of the primary's in size.
pub const AGAINST_RATIO: f64 = 0.1;
/// Contributions smaller than this in size count as zero (floating-point noise).
pub const EPS: f64 = 1e-12;
/// A trade-off "mattered less to you" only when its construct's weight is lower than
/// the primary's by more than this; otherwise the difference it made was smaller.
pub const WEIGHT_TOLERANCE: f64 = 0.005;

/// The alternative placement an explanation compares against.
#[derive(Debug, Clone, PartialEq)]
pub struct Alternative {
    pub receptacle: usize,
    pub slot: usize,
    pub position: [f64; 3],
    /// When the receptacle was full: the object that would swap places with this one.
    pub swap_with: Option<usize>,
}

/// Why an object is where it is, against its runner-up (or a named receptacle).
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    pub object: usize,
    pub receptacle: usize,
    pub slot: usize,
    pub position: [f64; 3],
    pub runner_up: Option<Alternative>,
    /// wₖ·(fₖ(X) − fₖ(X')) per construct (canonical order); zeros without an alternative.
    pub contributions: [f64; 4],
    /// R(X) − R(X') = Σ contributions.
    pub margin: f64,
    pub primary: Construct,
    pub secondary: Option<Construct>,
    /// The construct that favoured the alternative most (the trade-off), if any.
    pub against: Option<Construct>,
    /// The evidence phrase for the primary construct ("you use it every day, …").
    pub evidence: String,
    /// The full explanation (1–3 short sentences).
    pub text: String,
    /// The person pinned the object to this receptacle.
    pub pinned: bool,
}

impl Explanation {
    /// The JSON form used by `plan --json` and `explain --json`.
    pub fn to_json(&self, scene: &Scene) -> Value {
        let c = self.contributions;
        json!({
            "object": scene.objects[self.object].id,
            "receptacle": scene.receptacles[self.receptacle].id,
            "position": self.position,
            "explanation": self.text,
            "primary_construct": self.primary.key(),
            "secondary_construct": self.secondary.map(Construct::key),
            "against_construct": self.against.map(Construct::key),
            "pinned": self.pinned,
            "runner_up": self.runner_up.as_ref().map(|a| json!({
                "receptacle": scene.receptacles[a.receptacle].id,
                "position": a.position,
                "margin": self.margin,
                "swap_with": a.swap_with.map(|o| scene.objects[o].id.clone()),
            })),
            "contributions": {
                "spatial": c[0], "habitual": c[1], "semantic": c[2], "commonsense": c[3],
            },
        })
    }
}

/// Why a "why not there?" question has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExplainError {
    #[error("there is no object number {0} in this scene")]
    NoSuchObject(usize),
    #[error("there is no receptacle number {0} in this scene")]
    NoSuchReceptacle(usize),
    #[error("the arrangement does not match the scene: {0}")]
    BadArrangement(String),
    /// `object` and `receptacle` are names; `at` is the receptacle with its in/on ("on
    /// the countertop"); `plural` says whether the object reads as a plural.
    #[error("the {object} {} already {at}", if *plural { "are" } else { "is" })]
    AlreadyThere {
        object: String,
        receptacle: String,
        at: String,
        plural: bool,
    },
    #[error("the {object} cannot go {at}: {why}")]
    DoesNotFit {
        object: String,
        receptacle: String,
        at: String,
        why: String,
    },
    #[error(
        "there is no room for the {object} {at}: every spot is taken by things that could not swap with {}",
        if *plural { "them" } else { "it" }
    )]
    NoRoom {
        object: String,
        receptacle: String,
        at: String,
        plural: bool,
    },
}

/// Template keys the code uses (checked against `prompts/explain.md` by a unit test).
pub const TEMPLATE_KEYS: &[&str] = &[
    "headline",
    "headline.secondary",
    "headline.pinned",
    "pinned.agrees",
    "pinned.disagrees",
    "headline.only",
    "headline.full",
    "headline.banned_elsewhere",
    "headline.tie",
    "headline.worse",
    "versus.headline",
    "versus.worse",
    "versus.tie",
    "versus.swap",
    "versus.banned",
    "tradeoff.spatial",
    "tradeoff.habitual.handier",
    "tradeoff.habitual.away",
    "tradeoff.semantic.nearer",
    "tradeoff.semantic.further",
    "tradeoff.commonsense",
    "evidence.spatial.natural",
    "evidence.spatial.natural_anchor",
    "evidence.spatial.closer",
    "evidence.spatial.closer_anchor",
    "evidence.habitual.easiest",
    "evidence.habitual.easier",
    "evidence.habitual.away",
    "evidence.semantic.next_to",
    "evidence.semantic.next_to_reason",
    "evidence.semantic.nearer",
    "evidence.semantic.nearer_reason",
    "evidence.semantic.away",
    "evidence.semantic.away_reason",
    "evidence.semantic.general",
    "tradeoff.semantic.general",
    "evidence.commonsense.note",
    "evidence.commonsense.expected",
    "evidence.commonsense.more_usual",
    "evidence.commonsense.expected.by_names",
    "evidence.commonsense.more_usual.by_names",
    "tradeoff.commonsense.by_names",
    "evidence.commonsense.expected.learned",
    "evidence.commonsense.more_usual.learned",
    "tradeoff.commonsense.learned",
    "commonsense.whose.people",
    "commonsense.whose.names",
    "tradeoff.commonsense.note",
    "usage.several_daily",
    "usage.daily",
    "usage.several_weekly",
    "usage.weekly",
    "usage.rarely",
    "usage.never",
    "usage.learned",
    "but.weight",
    "but.difference",
    "evidence.habitual.away_frequent",
];
