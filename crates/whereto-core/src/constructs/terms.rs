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

/// An axis-aligned box around some slot positions: the least and the most distance from
/// a point to any point inside it bound the penalties of the pairs placed there (each
/// penalty is monotone in the distance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Box3 {
    pub lo: Vector3<f64>,
    pub hi: Vector3<f64>,
}

impl Box3 {
    /// The box around `points` (inverted, lo above hi, when there are none).
    pub fn around(points: impl Iterator<Item = Vector3<f64>>) -> Box3 {
        let mut b = Box3 {
            lo: Vector3::repeat(f64::INFINITY),
            hi: Vector3::repeat(f64::NEG_INFINITY),
        };
        for p in points {
            b.lo = b.lo.inf(&p);
            b.hi = b.hi.sup(&p);
        }
        b
    }

    /// The distance from `q` to the nearest point of the box.
    pub fn nearest(&self, q: &Vector3<f64>) -> f64 {
        (self.lo - q)
            .sup(&(q - self.hi))
            .sup(&Vector3::zeros())
            .norm()
    }

    /// The distance from `q` to the farthest corner of the box.
    pub fn farthest(&self, q: &Vector3<f64>) -> f64 {
        (q - self.lo).abs().sup(&(self.hi - q).abs()).norm()
    }

    /// The least a pair with affinity `sigma` can cost with one member at `q` and the
    /// other anywhere in the box: an attraction at the nearest point, a repulsion at the
    /// farthest corner.
    pub fn least_penalty(&self, sigma: f64, q: &Vector3<f64>) -> f64 {
        let d = if sigma > 0.0 {
            self.nearest(q)
        } else {
            self.farthest(q)
        };
        pair_penalty(sigma, d)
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
