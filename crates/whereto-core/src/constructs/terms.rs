//! The per-object f1 and f2 terms and the f3 pair penalty, shared by the scores, the
//! evaluator and the scene (an object's f1 term).

use nalgebra::Vector3;

/// The f3 penalty of one ordered pair at distance `d` with affinity `sigma`.
#[inline]
pub fn pair_penalty(sigma: f64, d: f64) -> f64 {
    if sigma > 0.0 {
        sigma * d / (1.0 + d)
    } else if sigma < 0.0 {
        -sigma * (1.0 - d / (1.0 + d))
    } else {
        0.0
    }
}

/// The f1 term of an object without a spatial prior: every placement is as natural as
/// any other (names-only scenes, until a demonstration says where it goes).
pub const NEUTRAL_SPATIAL: f64 = 1.0;

/// f1 term of one object: 1 / (1 + ‖v − v*‖).
#[inline]
pub fn spatial_term(position: &Vector3<f64>, prior: &Vector3<f64>) -> f64 {
    1.0 / (1.0 + (position - prior).norm())
}

/// f2 term of one object: 1 − (u/u_max − α)².
#[inline]
pub fn habitual_term(usage: f64, usage_max: f64, accessibility: f64) -> f64 {
    let x = usage / usage_max - accessibility;
    1.0 - x * x
}
