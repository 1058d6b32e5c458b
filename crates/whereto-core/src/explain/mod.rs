//! Explanations: why each object goes where the plan puts it, and why not elsewhere.
//!
//! For a placement of object i in arrangement X, the *runner-up* X' moves i alone to the
//! best (by R) free slot of a different receptacle that the constraints allow (a pin on
//! i itself is ignored there, so a pinned object still gets the numbers of its best
//! unpinned alternative). The margin R(X) − R(X') splits exactly into the weighted
//! construct differences wₖ·(fₖ(X) − fₖ(X')), computed with [`constructs::scores`] on
//! both arrangements. The *primary* construct is the largest of them; a *secondary* one
//! is named when it is close ([`SECONDARY_RATIO`]), and the construct that favoured the
//! alternative most is the trade-off ([`AGAINST_RATIO`]).
//!
//! The wording comes from `prompts/explain.md`; which template and which evidence
//! (usage, accessibility, neighbours, commonsense notes, distances) are computed from
//! the scene's priors in [`evidence`]. Nothing here does IO.

mod evidence;
pub use evidence::{NEXT_TO_DISTANCE, capitalise, is_plural, preposition, usage_words};
pub mod templates;

use crate::constructs::{Construct, Weights, pair_penalty, scores};
use crate::planner::Constraints;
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
    "usage.several_daily",
    "usage.daily",
    "usage.several_weekly",
    "usage.weekly",
    "usage.rarely",
    "usage.never",
    "but.weight",
    "but.difference",
    "evidence.habitual.away_frequent",
];

/// Check that an arrangement places every object of the scene in an existing slot.
pub fn check_arrangement(scene: &Scene, arrangement: &[usize]) -> Result<(), ExplainError> {
    if arrangement.len() != scene.n_objects() {
        return Err(ExplainError::BadArrangement(format!(
            "{} placements for {} objects",
            arrangement.len(),
            scene.n_objects()
        )));
    }
    if let Some(&s) = arrangement.iter().find(|&&s| s >= scene.slots.len()) {
        return Err(ExplainError::BadArrangement(format!(
            "slot {s} does not exist (the scene has {})",
            scene.slots.len()
        )));
    }
    Ok(())
}

/// Explain every placement of an arrangement (see [`explain_placement`]).
///
/// # Panics
/// If the arrangement does not fit the scene (use [`check_arrangement`] on untrusted input).
pub fn explain_all(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    constraints: &Constraints,
) -> Vec<Explanation> {
    (0..scene.n_objects())
        .map(|i| explain_placement(scene, weights, arrangement, i, constraints))
        .collect()
}

/// "Why here?": explain object `object`'s placement against its runner-up — the best (by
/// R) free slot of another receptacle the constraints allow, everything else fixed.
///
/// # Panics
/// If the arrangement does not fit the scene or `object` is out of range (use
/// [`check_arrangement`] on untrusted input).
pub fn explain_placement(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    constraints: &Constraints,
) -> Explanation {
    let slot = arrangement[object];
    let receptacle = scene.slots[slot].receptacle;
    let pinned = constraints.pinned(object) == Some(receptacle);
    let alternative = best_alternative(scene, weights, arrangement, object, constraints);
    let cmp = match &alternative {
        Some(alt) => compare(scene, weights, arrangement, object, alt),
        None => Comparison::none(scene, weights, arrangement, object),
    };
    let banned = |r: usize| constraints.banned(object, r);
    let words = evidence::placement_text(
        scene,
        arrangement,
        object,
        alternative.as_ref(),
        &cmp,
        pinned,
        &banned,
    );
    finish(scene, arrangement, object, alternative, cmp, words, pinned)
}

/// "Why not there?": the same decomposition against the best slot of `receptacle` for
/// the object (a free one if any; otherwise swapping with the occupant of the best slot
/// whose occupant fits where the object is now).
pub fn explain_versus(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    receptacle: usize,
    constraints: &Constraints,
) -> Result<Explanation, ExplainError> {
    check_arrangement(scene, arrangement)?;
    if object >= scene.n_objects() {
        return Err(ExplainError::NoSuchObject(object));
    }
    if receptacle >= scene.n_receptacles() {
        return Err(ExplainError::NoSuchReceptacle(receptacle));
    }
    let slot = arrangement[object];
    let current = scene.slots[slot].receptacle;
    if current == receptacle {
        return Err(ExplainError::AlreadyThere {
            object: scene.objects[object].name.clone(),
            receptacle: scene.receptacles[receptacle].name.clone(),
            at: at_place(scene, receptacle),
            plural: is_plural(&scene.objects[object]),
        });
    }
    let alt = versus_alternative(scene, weights, arrangement, object, receptacle)?;
    let pinned = constraints.pinned(object) == Some(current);
    let banned = constraints.banned(object, receptacle);
    let cmp = compare(scene, weights, arrangement, object, &alt);
    let words = evidence::versus_text(scene, arrangement, object, &alt, &cmp, pinned, banned);
    Ok(finish(
        scene,
        arrangement,
        object,
        Some(alt),
        cmp,
        words,
        pinned,
    ))
}

fn finish(
    scene: &Scene,
    arrangement: &[usize],
    object: usize,
    runner_up: Option<Alternative>,
    cmp: Comparison,
    words: evidence::Words,
    pinned: bool,
) -> Explanation {
    let slot = arrangement[object];
    Explanation {
        object,
        receptacle: scene.slots[slot].receptacle,
        slot,
        position: position(scene, slot),
        runner_up,
        contributions: cmp.contributions,
        margin: cmp.margin,
        primary: cmp.primary,
        secondary: cmp.secondary,
        against: cmp.against,
        evidence: crate::text::sanitize(&words.evidence),
        text: crate::text::sanitize(&words.text),
        pinned,
    }
}

/// A slot's placement point as an array.
pub fn position(scene: &Scene, slot: usize) -> [f64; 3] {
    let p = &scene.slots[slot].position;
    [p.x, p.y, p.z]
}

/// The numbers of one comparison X vs X'.
#[derive(Debug, Clone)]
pub(crate) struct Comparison {
    pub contributions: [f64; 4],
    pub margin: f64,
    pub primary: Construct,
    pub secondary: Option<Construct>,
    pub against: Option<Construct>,
    /// X' (the arrangement with the move applied).
    pub moved: Vec<usize>,
    /// The weights compared with (normalised).
    pub weights: [f64; 4],
}

impl Comparison {
    /// No alternative: zero contributions; the primary is the construct with the largest
    /// weighted share of the object's own terms.
    fn none(scene: &Scene, weights: &Weights, arrangement: &[usize], object: usize) -> Self {
        let terms = crate::constructs::decompose(scene, arrangement)[object];
        let w = weights.as_array();
        let weighted = [0, 1, 2, 3].map(|k| w[k] * terms[k]);
        Comparison {
            contributions: [0.0; 4],
            margin: 0.0,
            primary: argmax(&weighted),
            secondary: None,
            against: None,
            moved: arrangement.to_vec(),
            weights: w,
        }
    }
}

/// Exact comparison of X with X' (the object moved to `alt`, its occupant swapped back).
fn compare(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    alt: &Alternative,
) -> Comparison {
    let moved = apply(arrangement, object, alt);
    let (fx, fy) = (scores(scene, arrangement).0, scores(scene, &moved).0);
    let w = weights.as_array();
    let contributions = [0, 1, 2, 3].map(|k| w[k] * (fx[k] - fy[k]));
    let margin = contributions.iter().sum();
    let primary = argmax(&contributions);
    let c1 = contributions[primary.index()];
    let secondary = Construct::ALL
        .into_iter()
        .filter(|&c| c != primary)
        .map(|c| (c, contributions[c.index()]))
        .filter(|&(_, v)| v > EPS && v >= SECONDARY_RATIO * c1)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(c, _)| c);
    let lowest = argmin(&contributions);
    let cl = contributions[lowest.index()];
    let against = (cl < -EPS && -cl >= AGAINST_RATIO * c1.max(0.0)).then_some(lowest);
    Comparison {
        contributions,
        margin,
        primary,
        secondary,
        against,
        moved,
        weights: w,
    }
}

/// X with the object moved to the alternative (and the occupant, if any, to its slot).
pub(crate) fn apply(arrangement: &[usize], object: usize, alt: &Alternative) -> Vec<usize> {
    let mut moved = arrangement.to_vec();
    if let Some(o) = alt.swap_with {
        moved[o] = arrangement[object];
    }
    moved[object] = alt.slot;
    moved
}

/// First index of the largest value (canonical order on ties).
pub fn argmax(v: &[f64; 4]) -> Construct {
    let mut best = 0;
    for k in 1..4 {
        if v[k] > v[best] {
            best = k;
        }
    }
    Construct::ALL[best]
}

fn argmin(v: &[f64; 4]) -> Construct {
    let mut best = 0;
    for k in 1..4 {
        if v[k] < v[best] {
            best = k;
        }
    }
    Construct::ALL[best]
}

/// The change in R (up to a constant) of object `object` at slot `s`, others fixed:
/// its unary terms plus its full share of the f3 pair penalties.
fn local_reward(
    scene: &Scene,
    w: &[f64; 4],
    arrangement: &[usize],
    object: usize,
    s: usize,
) -> f64 {
    let n = scene.n_objects() as f64;
    let o = &scene.objects[object];
    let slot = &scene.slots[s];
    let rec = &scene.receptacles[slot.receptacle];
    let f1 = o.spatial_term(&slot.position);
    let f2 = crate::constructs::habitual_term(o.usage, scene.usage_max(), rec.accessibility);
    let f4 = scene.commonsense_score(object, slot.receptacle);
    let mut pen = 0.0;
    if n >= 2.0 {
        for &(j, sigma) in scene.partners(object) {
            let d = (slot.position - scene.slots[arrangement[j]].position).norm();
            pen += pair_penalty(sigma, d);
        }
        pen *= 2.0 / (n * (n - 1.0));
    }
    (w[0] * f1 + w[1] * f2 + w[3] * f4) / n - w[2] * pen
}

/// Free slots the object fits, outside receptacle `exclude`, passing `keep`.
fn free_slots<'a>(
    scene: &'a Scene,
    arrangement: &'a [usize],
    object: usize,
    keep: impl Fn(usize) -> bool + 'a,
) -> impl Iterator<Item = usize> + 'a {
    // Free: no cell of the slot is taken by another object.
    let mut taken = vec![false; scene.cells.len()];
    for (j, &s) in arrangement.iter().enumerate() {
        if j != object {
            for &c in &scene.slots[s].cells {
                taken[c] = true;
            }
        }
    }
    scene.fits[object].iter().copied().filter(move |s| {
        scene.slots[*s].cells.iter().all(|&c| !taken[c]) && keep(scene.slots[*s].receptacle)
    })
}

/// The best free slot by R among `candidates` (first on ties).
fn best_by_reward(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    candidates: impl Iterator<Item = usize>,
) -> Option<usize> {
    let w = weights.as_array();
    let mut best: Option<(usize, f64)> = None;
    for s in candidates {
        let r = local_reward(scene, &w, arrangement, object, s);
        if best.is_none_or(|(_, b)| r > b) {
            best = Some((s, r));
        }
    }
    best.map(|(s, _)| s)
}

fn alternative_at(scene: &Scene, slot: usize, swap_with: Option<usize>) -> Alternative {
    Alternative {
        receptacle: scene.slots[slot].receptacle,
        slot,
        position: position(scene, slot),
        swap_with,
    }
}

/// The runner-up of a placement: best free, allowed slot in another receptacle (the
/// object's own pin is ignored; its bans are not).
pub fn best_alternative(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    constraints: &Constraints,
) -> Option<Alternative> {
    let current = scene.slots[arrangement[object]].receptacle;
    let keep = move |r: usize| r != current && !constraints.banned(object, r);
    let candidates = free_slots(scene, arrangement, object, keep);
    best_by_reward(scene, weights, arrangement, object, candidates)
        .map(|s| alternative_at(scene, s, None))
}

/// The best placement of the object in `receptacle`: a free slot, else a swap.
fn versus_alternative(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    receptacle: usize,
) -> Result<Alternative, ExplainError> {
    let fitting: Vec<usize> = scene.fits[object]
        .iter()
        .copied()
        .filter(|&s| scene.slots[s].receptacle == receptacle)
        .collect();
    if fitting.is_empty() {
        return Err(ExplainError::DoesNotFit {
            object: scene.objects[object].name.clone(),
            receptacle: scene.receptacles[receptacle].name.clone(),
            at: at_place(scene, receptacle),
            why: why_not_fit(scene, object, receptacle),
        });
    }
    let free = free_slots(scene, arrangement, object, move |r| r == receptacle);
    if let Some(s) = best_by_reward(scene, weights, arrangement, object, free) {
        return Ok(alternative_at(scene, s, None));
    }
    best_swap(scene, weights, arrangement, object, &fitting).ok_or_else(|| ExplainError::NoRoom {
        object: scene.objects[object].name.clone(),
        receptacle: scene.receptacles[receptacle].name.clone(),
        at: at_place(scene, receptacle),
        plural: is_plural(&scene.objects[object]),
    })
}

/// The best swap with an occupant of one of `fitting` that fits the object's slot.
fn best_swap(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    fitting: &[usize],
) -> Option<Alternative> {
    let here = arrangement[object];
    let mut best: Option<(Alternative, f64)> = None;
    for &s in fitting {
        let Some(occupant) = arrangement.iter().position(|&t| t == s) else {
            continue;
        };
        if !scene.fits[occupant].contains(&here) {
            continue;
        }
        let alt = alternative_at(scene, s, Some(occupant));
        let r = scores(scene, &apply(arrangement, object, &alt)).reward(weights);
        if best.as_ref().is_none_or(|(_, b)| r > *b) {
            best = Some((alt, r));
        }
    }
    best.map(|(a, _)| a)
}

/// "in the drawers", "on the countertop": a receptacle with its preposition.
pub fn at_place(scene: &Scene, receptacle: usize) -> String {
    let r = &scene.receptacles[receptacle];
    format!("{} the {}", preposition(r), r.name)
}

/// Why an object fits no slot of a receptacle: too tall, or too big.
fn why_not_fit(scene: &Scene, object: usize, receptacle: usize) -> String {
    let it_is = if is_plural(&scene.objects[object]) {
        "they are"
    } else {
        "it is"
    };
    let [w, d, h] = scene.objects[object].size;
    let rec = &scene.receptacles[receptacle];
    let footprint_fits = |cell: [f64; 2]| {
        const E: f64 = 1e-9;
        (w <= cell[0] + E && d <= cell[1] + E) || (d <= cell[0] + E && w <= cell[1] + E)
    };
    let slots: Vec<_> = scene
        .slots
        .iter()
        .filter(|s| s.receptacle == receptacle && footprint_fits(s.cell))
        .collect();
    if slots.is_empty() {
        return format!("{it_is} too big ({w:.2} × {d:.2} m) for any spot there");
    }
    let room = slots
        .iter()
        .filter_map(|s| rec.surfaces[s.surface].clearance)
        .fold(0.0, f64::max);
    format!("{it_is} too tall ({h:.2} m; there is {room:.2} m of room)")
}
