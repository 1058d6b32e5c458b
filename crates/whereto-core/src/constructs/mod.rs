//! The paper's four construct scores f1–f4 (section 3.3), the weighted reward
//! R = Σ wₖ fₖ, and the per-object decomposition explanations stand on.
//!
//! An arrangement is one slot index per object (see [`crate::scene`]); the placement
//! position vᵢ is that slot's centre on its surface.

mod weights;

pub use weights::{Construct, Weights, WeightsError};

use crate::scene::Scene;
use nalgebra::Vector3;

/// One slot per object, indexed like `scene.objects`.
pub type Arrangement = Vec<usize>;

/// f1..f4 of an arrangement, each in [0,1].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Scores(pub [f64; 4]);

impl Scores {
    pub fn get(&self, c: Construct) -> f64 {
        self.0[c.index()]
    }
    pub fn reward(&self, w: &Weights) -> f64 {
        let w = w.as_array();
        (0..4).map(|k| w[k] * self.0[k]).sum()
    }
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({"spatial": self.0[0], "habitual": self.0[1], "semantic": self.0[2], "commonsense": self.0[3]})
    }
}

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

/// Per-object contributions to each fₖ: `terms[i][k]`, with Σᵢ terms[i][k] = fₖ exactly.
/// For f3 object i carries 1/N − (1/(N(N−1))) Σ_{j≠i} penalty(i, j), so the ordered-pair
/// sum splits evenly between the two members of each pair.
pub fn decompose(scene: &Scene, arrangement: &[usize]) -> Vec<[f64; 4]> {
    let n = scene.n_objects();
    assert_eq!(arrangement.len(), n, "arrangement must place every object");
    let nf = n as f64;
    let umax = scene.usage_max();
    let pos: Vec<&Vector3<f64>> = arrangement
        .iter()
        .map(|&s| &scene.slots[s].position)
        .collect();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let o = &scene.objects[i];
        let rec = scene.slots[arrangement[i]].receptacle;
        let f1 = spatial_term(pos[i], &o.spatial_prior) / nf;
        let f2 = habitual_term(o.usage, umax, scene.receptacles[rec].accessibility) / nf;
        let f3 = if n < 2 {
            1.0
        } else {
            let pen: f64 = (0..n)
                .filter(|&j| j != i)
                .map(|j| pair_penalty(scene.sigma(i, j), (pos[i] - pos[j]).norm()))
                .sum();
            1.0 / nf - pen / (nf * (nf - 1.0))
        };
        let f4 = scene.commonsense_score(i, rec) / nf;
        out.push([f1, f2, f3, f4]);
    }
    out
}

/// f1..f4 of a complete arrangement, straight from the published formulas.
pub fn scores(scene: &Scene, arrangement: &[usize]) -> Scores {
    let mut s = [0.0; 4];
    for t in decompose(scene, arrangement) {
        for k in 0..4 {
            s[k] += t[k];
        }
    }
    Scores(s)
}

/// R = Σ wₖ fₖ.
pub fn reward(scene: &Scene, weights: &Weights, arrangement: &[usize]) -> f64 {
    scores(scene, arrangement).reward(weights)
}

/// Precomputed tables for fast, allocation-free evaluation inside the planners.
///
/// R(X) = w₃ + Σᵢ U[i][sᵢ] − (2 w₃ / (N(N−1))) Σ_{i<j} pen(σᵢⱼ, ‖p(sᵢ) − p(sⱼ)‖), where
/// U[i][s] = (w₁ f1ᵢ(s) + w₂ f2ᵢ(s) + w₄ f4ᵢ(s)) / N.
#[derive(Debug, Clone)]
pub struct Evaluator {
    pub n: usize,
    pub n_slots: usize,
    /// Unary weighted term, N × S (object-major).
    pub unary: Vec<f64>,
    /// Slot positions.
    pub pos: Vec<[f64; 3]>,
    /// Slot → receptacle.
    pub slot_receptacle: Vec<usize>,
    /// σ, N × N.
    pub sigma: Vec<f64>,
    /// 2 w₃ / (N(N−1)) — the weight of one unordered pair's penalty in R.
    pub pair_coef: f64,
    /// w₃ (the constant part of w₃·f3).
    pub base: f64,
    /// Objects with any non-zero affinity to object i (to skip zero pairs).
    pub partners: Vec<Vec<usize>>,
}

impl Evaluator {
    pub fn new(scene: &Scene, weights: &Weights) -> Evaluator {
        let n = scene.n_objects();
        let s_count = scene.slots.len();
        let w = weights.as_array();
        let nf = n as f64;
        let umax = scene.usage_max();
        let mut unary = vec![0.0; n * s_count];
        for i in 0..n {
            let o = &scene.objects[i];
            for (s, slot) in scene.slots.iter().enumerate() {
                let r = slot.receptacle;
                let f1 = spatial_term(&slot.position, &o.spatial_prior);
                let f2 = habitual_term(o.usage, umax, scene.receptacles[r].accessibility);
                let f4 = scene.commonsense_score(i, r);
                unary[i * s_count + s] = (w[0] * f1 + w[1] * f2 + w[3] * f4) / nf;
            }
        }
        let (pair_coef, base) = if n < 2 {
            (0.0, w[2])
        } else {
            (2.0 * w[2] / (nf * (nf - 1.0)), w[2])
        };
        let partners = (0..n)
            .map(|i| {
                (0..n)
                    .filter(|&j| j != i && scene.sigma(i, j) != 0.0)
                    .collect()
            })
            .collect();
        Evaluator {
            n,
            n_slots: s_count,
            unary,
            pos: scene
                .slots
                .iter()
                .map(|s| [s.position.x, s.position.y, s.position.z])
                .collect(),
            slot_receptacle: scene.slots.iter().map(|s| s.receptacle).collect(),
            sigma: scene.affinity.clone(),
            pair_coef,
            base,
            partners,
        }
    }

    #[inline]
    pub fn unary(&self, i: usize, s: usize) -> f64 {
        self.unary[i * self.n_slots + s]
    }

    #[inline]
    pub fn dist(&self, s: usize, t: usize) -> f64 {
        let (a, b) = (&self.pos[s], &self.pos[t]);
        let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
        (dx * dx + dy * dy + dz * dz).sqrt()
    }

    /// Penalty (already weighted into R units) of objects i at s and j at t.
    #[inline]
    pub fn pair(&self, i: usize, s: usize, j: usize, t: usize) -> f64 {
        let sigma = self.sigma[i * self.n + j];
        if sigma == 0.0 {
            0.0
        } else {
            self.pair_coef * pair_penalty(sigma, self.dist(s, t))
        }
    }

    /// The change in R from placing object i at slot s, given the slots of already placed
    /// objects (`slot_of[j] == usize::MAX` means unplaced).
    #[inline]
    pub fn gain(&self, i: usize, s: usize, slot_of: &[usize]) -> f64 {
        let mut g = self.unary(i, s);
        for &j in &self.partners[i] {
            let t = slot_of[j];
            if t != usize::MAX {
                g -= self.pair(i, s, j, t);
            }
        }
        g
    }

    /// R of a complete arrangement.
    pub fn reward(&self, slot_of: &[usize]) -> f64 {
        let mut r = self.base;
        for i in 0..self.n {
            r += self.unary(i, slot_of[i]);
            for &j in &self.partners[i] {
                if j > i {
                    r -= self.pair(i, slot_of[i], j, slot_of[j]);
                }
            }
        }
        r
    }
}

#[cfg(test)]
mod tests;
