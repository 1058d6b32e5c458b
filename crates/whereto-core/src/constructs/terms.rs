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

    /// The distance from `q` to the nearest point of the box. Written out per axis: the
    /// planners' pair floors ask it for every placed partner of every object they scan.
    #[inline]
    pub fn nearest(&self, q: &Vector3<f64>) -> f64 {
        let axis = |k: usize| (self.lo[k] - q[k]).max(q[k] - self.hi[k]).max(0.0);
        let (x, y, z) = (axis(0), axis(1), axis(2));
        (x * x + y * y + z * z).sqrt()
    }

    /// The distance from `q` to the farthest corner of the box.
    #[inline]
    pub fn farthest(&self, q: &Vector3<f64>) -> f64 {
        let axis = |k: usize| (q[k] - self.lo[k]).abs().max((self.hi[k] - q[k]).abs());
        let (x, y, z) = (axis(0), axis(1), axis(2));
        (x * x + y * y + z * z).sqrt()
    }

    /// The least a pair with affinity `sigma` can cost with one member at `q` and the
    /// other anywhere in the box: an attraction at the nearest point, a repulsion at the
    /// farthest corner.
    #[inline]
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The nearest and farthest distances agree with a fine sampling of the box (the
    /// nearest at most that close, the farthest a corner), inside it and out.
    #[test]
    fn nearest_and_farthest_bound_every_point_of_the_box() {
        let b =
            Box3::around([Vector3::new(0.2, -1.0, 0.5), Vector3::new(1.4, 0.3, 0.9)].into_iter());
        let queries = [
            Vector3::new(0.5, 0.0, 0.7),
            Vector3::new(-2.0, 0.1, 0.6),
            Vector3::new(3.0, 2.0, -1.0),
            Vector3::new(1.4, -1.0, 0.9),
        ];
        for q in &queries {
            let mut least = f64::INFINITY;
            let mut most: f64 = 0.0;
            for a in 0..=10 {
                for c in 0..=10 {
                    for e in 0..=10 {
                        let t = Vector3::new(a as f64, c as f64, e as f64) / 10.0;
                        let p = b.lo + (b.hi - b.lo).component_mul(&t);
                        least = least.min((p - q).norm());
                        most = most.max((p - q).norm());
                    }
                }
            }
            let (near, far) = (b.nearest(q), b.farthest(q));
            assert!(
                near <= least + 1e-12,
                "{q:?}: nearest {near} > sampled {least}"
            );
            assert!(
                least - near < 0.1,
                "{q:?}: nearest {near} far below {least}"
            );
            assert!(
                (far - most).abs() < 1e-12,
                "{q:?}: farthest {far} ≠ corner {most}"
            );
        }
        let inside = Vector3::new(0.5, 0.0, 0.7);
        assert_eq!(b.nearest(&inside), 0.0);
    }
}
