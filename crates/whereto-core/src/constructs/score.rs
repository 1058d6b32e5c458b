//! f1..f4 of an arrangement straight from the published formulas, their per-object
//! decomposition, and R.

use super::terms::{habitual_term, pair_penalty};
use super::weights::{Construct, Weights};
use crate::scene::Scene;
use nalgebra::Vector3;

/// One slot per object, indexed like `scene.objects`.
pub type Arrangement = Vec<usize>;

/// f1..f4 of an arrangement, each in [0, 1].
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

/// Per-object contributions to each fₖ: `terms[i][k]`, with `Σᵢ terms[i][k] = fₖ` exactly.
/// For f3 object i carries 1/N − (1/(N(N−1))) Σ_{j≠i} penalty(i, j), so the ordered-pair
/// sum splits evenly between the two members of each pair. Costs O(N + pairs): only
/// pairs with σ ≠ 0 have a penalty.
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
        let f1 = o.spatial_term(pos[i]) / nf;
        let f2 = habitual_term(o.usage, umax, scene.receptacles[rec].accessibility) / nf;
        let f3 = if n < 2 {
            1.0
        } else {
            let pen: f64 = scene
                .partners(i)
                .iter()
                .map(|&(j, sigma)| pair_penalty(sigma, (pos[i] - pos[j]).norm()))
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
