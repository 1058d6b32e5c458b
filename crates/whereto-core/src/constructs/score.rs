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
    (0..n)
        .map(|i| object_terms(scene, arrangement, i))
        .collect()
}

/// Object i's share of f1..f4 in `arrangement` (one row of [`decompose`]).
fn object_terms(scene: &Scene, arrangement: &[usize], i: usize) -> [f64; 4] {
    let n = scene.n_objects();
    let nf = n as f64;
    let pos = |j: usize| -> &Vector3<f64> { &scene.slots[arrangement[j]].position };
    let o = &scene.objects[i];
    let rec = scene.slots[arrangement[i]].receptacle;
    let f1 = o.spatial_term(pos(i)) / nf;
    let f2 = habitual_term(
        o.usage,
        scene.usage_max(),
        scene.receptacles[rec].accessibility,
    ) / nf;
    let f3 = if n < 2 {
        1.0
    } else {
        let pen: f64 = scene
            .partners(i)
            .iter()
            .map(|&(j, sigma)| pair_penalty(sigma, (pos(i) - pos(j)).norm()))
            .sum();
        1.0 / nf - pen / (nf * (nf - 1.0))
    };
    let f4 = scene.commonsense_score(i, rec) / nf;
    [f1, f2, f3, f4]
}

/// An arrangement's decomposition kept, so that the scores of the same arrangement with
/// a few objects moved cost only those objects and their partners: what explaining
/// every placement needs (one comparison per object). The scores are summed in the same
/// order as [`scores`], from the same per-object terms, so they are the same numbers.
#[derive(Debug, Clone)]
pub struct Decomposed {
    pub terms: Vec<[f64; 4]>,
    pub scores: Scores,
}

impl Decomposed {
    pub fn of(scene: &Scene, arrangement: &[usize]) -> Decomposed {
        let terms = decompose(scene, arrangement);
        let scores = sum_terms(terms.iter().copied());
        Decomposed { terms, scores }
    }

    /// [`scores`] of `moved`, which differs from the decomposed arrangement only in the
    /// slots of `changed`.
    pub fn scores_after(&self, scene: &Scene, moved: &[usize], changed: &[usize]) -> Scores {
        let n = self.terms.len();
        assert_eq!(moved.len(), n, "arrangement must place every object");
        let mut touched = vec![false; n];
        for &i in changed {
            touched[i] = true;
            for &(j, _) in scene.partners(i) {
                touched[j] = true;
            }
        }
        sum_terms((0..n).map(|i| {
            if touched[i] {
                object_terms(scene, moved, i)
            } else {
                self.terms[i]
            }
        }))
    }
}

fn sum_terms(terms: impl Iterator<Item = [f64; 4]>) -> Scores {
    let mut s = [0.0; 4];
    for t in terms {
        for k in 0..4 {
            s[k] += t[k];
        }
    }
    Scores(s)
}

/// f1..f4 of a complete arrangement, straight from the published formulas.
pub fn scores(scene: &Scene, arrangement: &[usize]) -> Scores {
    sum_terms(decompose(scene, arrangement).into_iter())
}

/// R = Σ wₖ fₖ.
pub fn reward(scene: &Scene, weights: &Weights, arrangement: &[usize]) -> f64 {
    scores(scene, arrangement).reward(weights)
}
