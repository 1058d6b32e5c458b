//! Turning what the person asked for into a [`Change`] of their preferences: the
//! re-weighting arithmetic, and the checks that come before a change is applied.
//!
//! Re-weighting rules (then renormalised with [`Weights::new`]):
//! - "more" multiplies the weight by `1 + 0.5·strength` (×1.5 plain, ×2 "much", ×1.25
//!   "a bit"); a weight at 0 is first raised to `0.1·strength`;
//! - "less" multiplies it by `max(1 − 0.5·strength, 0.25)` (×0.5 plain, ×0.75 "a bit",
//!   ×0.25 "much" — floored so that only "don't care at all"/"ignore" reach 0);
//! - zero sets it to 0; a number sets it and scales the others so the total stays 1.

use crate::constructs::{Construct, Weights};
use crate::dialogue::intent::{Direction, WeightChange};

/// New weights after relative changes (see the module docs for the factors).
pub fn reweight(w: &Weights, changes: &[WeightChange]) -> Result<Weights, String> {
    let mut raw = w.as_array();
    for ch in changes {
        let k = ch.construct.index();
        let s = ch.strength.clamp(0.0, 4.0);
        raw[k] = if ch.zero {
            0.0
        } else {
            match ch.direction {
                Direction::More if raw[k] < 1e-9 => 0.1 * s,
                Direction::More => raw[k] * (1.0 + 0.5 * s),
                Direction::Less => raw[k] * (1.0 - 0.5 * s).max(0.25),
            }
        };
    }
    finish_weights(raw)
}

/// Set one weight to `value` and scale the others so the total is 1.
pub fn set_weight(w: &Weights, c: Construct, value: f64) -> Result<Weights, String> {
    if !(0.0..=1.0).contains(&value) {
        return Err(format!(
            "a weight must be between 0 and 1 (0% to 100%), not {value}"
        ));
    }
    let mut raw = w.as_array();
    let k = c.index();
    let others: f64 = (0..4).filter(|&j| j != k).map(|j| raw[j]).sum();
    for (j, x) in raw.iter_mut().enumerate() {
        if j != k {
            *x = if others > 1e-12 {
                *x * (1.0 - value) / others
            } else {
                (1.0 - value) / 3.0
            };
        }
    }
    raw[k] = value;
    finish_weights(raw)
}

fn finish_weights(raw: [f64; 4]) -> Result<Weights, String> {
    if raw.iter().all(|&x| x <= 0.0) {
        return Err(
            "that would make every weight zero, and at least one construct has to matter".into(),
        );
    }
    Weights::new(raw).map_err(|e| e.to_string())
}

/// `c` becomes the most important construct (`top`: at least 1.5 × the largest other
/// weight) or the least (at most half the smallest other weight).
pub fn rank(w: &Weights, c: Construct, top: bool) -> Result<Weights, String> {
    let mut raw = w.as_array();
    let k = c.index();
    let others = (0..4).filter(|&j| j != k).map(|j| raw[j]);
    raw[k] = if top {
        raw[k].max(1.5 * others.fold(0.0, f64::max))
    } else {
        raw[k].min(0.5 * others.fold(f64::INFINITY, f64::min))
    };
    finish_weights(raw)
}

/// `c`'s weight becomes `factor` × `to`'s (the others keep theirs, then all are
/// renormalised).
pub fn relate(w: &Weights, c: Construct, to: Construct, factor: f64) -> Result<Weights, String> {
    let mut raw = w.as_array();
    if raw[to.index()] <= 0.0 {
        return Err(format!(
            "{} has no weight at the moment, so I can't set {} relative to it",
            to.title(),
            c.title()
        ));
    }
    if !(factor.is_finite() && factor > 0.0 && factor <= 10.0) {
        return Err(format!("a factor of {factor} is out of range"));
    }
    raw[c.index()] = factor * raw[to.index()];
    finish_weights(raw)
}

/// "Habitual convenience matters most to you (0.40), then …": the constructs by weight,
/// with ties named together.
pub fn what_matters(w: &Weights) -> String {
    let mut order: Vec<Construct> = Construct::ALL.to_vec();
    order.sort_by(|a, b| w.get(*b).total_cmp(&w.get(*a)));
    let mut groups: Vec<Vec<Construct>> = Vec::new();
    for c in order {
        match groups.last_mut() {
            Some(g) if (w.get(g[0]) - w.get(c)).abs() < 0.005 => g.push(c),
            _ => groups.push(vec![c]),
        }
    }
    let named = |g: &[Construct]| -> String {
        let titles: Vec<&str> = g.iter().map(|c| c.title()).collect();
        let list = match titles.as_slice() {
            [one] => one.to_string(),
            [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
            [] => String::new(),
        };
        if g.len() == 1 {
            format!("{list} ({:.2})", w.get(g[0]))
        } else {
            format!("{list} ({:.2} each)", w.get(g[0]))
        }
    };
    if groups.len() == 1 {
        return format!(
            "All four constructs matter equally to you ({:.2} each).",
            w.get(Construct::Spatial)
        );
    }
    let verb = if groups[0].len() > 1 {
        "matter"
    } else {
        "matters"
    };
    let rest: Vec<String> = groups[1..].iter().map(|g| named(g)).collect();
    format!(
        "{} {verb} most to you, then {}.",
        crate::explain::capitalise(&named(&groups[0])),
        rest.join(", then ")
    )
}

/// The constructs that `after` turns off although they mattered in `before`.
pub fn zeroed(before: &Weights, after: &Weights) -> Vec<Construct> {
    Construct::ALL
        .into_iter()
        .filter(|c| before.get(*c) > 0.0 && after.get(*c) <= 0.0)
        .collect()
}
