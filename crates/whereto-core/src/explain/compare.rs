//! The numbers of one comparison X vs X': the weighted construct differences, and the
//! primary, secondary and trade-off constructs named from them.

use super::types::{AGAINST_RATIO, Alternative, EPS, SECONDARY_RATIO};
use crate::constructs::{Construct, Decomposed, Weights};
use crate::scene::Scene;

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
    pub(super) fn none(
        base: &Decomposed,
        weights: &Weights,
        arrangement: &[usize],
        object: usize,
    ) -> Self {
        let terms = base.terms[object];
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

/// Exact comparison of X with X' (the object moved to `alt`, its occupant swapped back);
/// `base` is X decomposed.
pub(super) fn compare(
    scene: &Scene,
    weights: &Weights,
    base: &Decomposed,
    arrangement: &[usize],
    object: usize,
    alt: &Alternative,
) -> Comparison {
    let moved = apply(arrangement, object, alt);
    let changed: Vec<usize> = std::iter::once(object).chain(alt.swap_with).collect();
    let (fx, fy) = (base.scores.0, base.scores_after(scene, &moved, &changed).0);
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
