//! The evaluator: precomputed tables for evaluating R inside the planners.

use super::terms::{Box3, habitual_term, pair_penalty};
use super::weights::Weights;
use crate::scene::Scene;
use nalgebra::Vector3;

/// Precomputed tables for fast, allocation-free evaluation inside the planners.
///
/// `R(X) = w₃ + Σᵢ U[i][sᵢ] − (2 w₃ / (N(N−1))) Σ_{i<j} pen(σᵢⱼ, ‖p(sᵢ) − p(sⱼ)‖)`, where
/// `U[i][s] = (w₁ f1ᵢ(s) + w₂ f2ᵢ(s) + w₄ f4ᵢ(s)) / N`. Only pairs with σ ≠ 0 are stored
/// (adjacency lists), so a change of one object's slot costs O(its partners + 1).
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
    /// Per receptacle, the box around its slots' positions.
    pub receptacle_box: Vec<Box3>,
    /// 2 w₃ / (N(N−1)) — the weight of one unordered pair's penalty in R.
    pub pair_coef: f64,
    /// w₃ (the constant part of w₃·f3).
    pub base: f64,
    /// Adjacency (partner, σ) of object i: `adj[adj_off[i]..adj_off[i + 1]]`, ascending.
    adj_off: Vec<usize>,
    adj: Vec<(usize, f64)>,
}

impl Evaluator {
    pub fn new(scene: &Scene, weights: &Weights) -> Evaluator {
        let n = scene.n_objects();
        let mut adj_off = Vec::with_capacity(n + 1);
        let mut adj = Vec::with_capacity(2 * scene.affinity.n_pairs());
        adj_off.push(0);
        for i in 0..n {
            adj.extend_from_slice(scene.partners(i));
            adj_off.push(adj.len());
        }
        let mut e = Evaluator {
            n,
            n_slots: scene.slots.len(),
            unary: Vec::new(),
            pos: scene
                .slots
                .iter()
                .map(|s| [s.position.x, s.position.y, s.position.z])
                .collect(),
            slot_receptacle: scene.slots.iter().map(|s| s.receptacle).collect(),
            receptacle_box: (0..scene.n_receptacles())
                .map(|r| {
                    Box3::around(
                        scene
                            .slots
                            .iter()
                            .filter(|s| s.receptacle == r)
                            .map(|s| s.position),
                    )
                })
                .collect(),
            pair_coef: 0.0,
            base: 0.0,
            adj_off,
            adj,
        };
        e.reweight(scene, weights);
        e
    }

    /// Recompute the weight-dependent tables for new weights (the slot geometry and the
    /// adjacency are kept).
    pub fn reweight(&mut self, scene: &Scene, weights: &Weights) {
        let n = self.n;
        let s_count = self.n_slots;
        let m = scene.n_receptacles();
        let w = weights.as_array();
        let nf = n as f64;
        let umax = scene.usage_max();
        self.unary.clear();
        self.unary.resize(n * s_count, 0.0);
        let mut per_rec = vec![(0.0, 0.0); m];
        for i in 0..n {
            let o = &scene.objects[i];
            for (r, v) in per_rec.iter_mut().enumerate() {
                let f2 = habitual_term(o.usage, umax, scene.receptacles[r].accessibility);
                *v = (f2, scene.commonsense_score(i, r));
            }
            let row = &mut self.unary[i * s_count..(i + 1) * s_count];
            for (s, slot) in scene.slots.iter().enumerate() {
                let f1 = o.spatial_term(&slot.position);
                let (f2, f4) = per_rec[slot.receptacle];
                // The same operation order as the published formula (see `decompose`).
                row[s] = (w[0] * f1 + w[1] * f2 + w[3] * f4) / nf;
            }
        }
        (self.pair_coef, self.base) = if n < 2 {
            (0.0, w[2])
        } else {
            (2.0 * w[2] / (nf * (nf - 1.0)), w[2])
        };
    }

    #[inline]
    pub fn unary(&self, i: usize, s: usize) -> f64 {
        self.unary[i * self.n_slots + s]
    }

    /// Object i's partners (j, σᵢⱼ), ascending in j.
    #[inline]
    pub fn partners(&self, i: usize) -> &[(usize, f64)] {
        &self.adj[self.adj_off[i]..self.adj_off[i + 1]]
    }

    /// σᵢⱼ (0 when the pair has none).
    pub fn sigma(&self, i: usize, j: usize) -> f64 {
        let row = self.partners(i);
        row.binary_search_by_key(&j, |e| e.0)
            .map_or(0.0, |k| row[k].1)
    }

    /// Number of (ordered) partner entries of object i.
    #[inline]
    pub fn degree(&self, i: usize) -> usize {
        self.adj_off[i + 1] - self.adj_off[i]
    }

    #[inline]
    pub fn dist(&self, s: usize, t: usize) -> f64 {
        let (a, b) = (&self.pos[s], &self.pos[t]);
        let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
        (dx * dx + dy * dy + dz * dz).sqrt()
    }

    /// Penalty (weighted into R units) of a pair with affinity `sigma` at slots s and t.
    #[inline]
    pub fn pair_sigma(&self, sigma: f64, s: usize, t: usize) -> f64 {
        self.pair_coef * pair_penalty(sigma, self.dist(s, t))
    }

    /// Penalty (already weighted into R units) of objects i at s and j at t.
    #[inline]
    pub fn pair(&self, i: usize, s: usize, j: usize, t: usize) -> f64 {
        let sigma = self.sigma(i, j);
        if sigma == 0.0 {
            0.0
        } else {
            self.pair_sigma(sigma, s, t)
        }
    }

    /// The change in R from placing object i at slot s, given the slots of already placed
    /// objects (`slot_of[j] == usize::MAX` means unplaced). Object i's own entry is not
    /// read, so this is also its share when it is placed.
    #[inline]
    pub fn gain(&self, i: usize, s: usize, slot_of: &[usize]) -> f64 {
        let mut g = self.unary(i, s);
        for &(j, sigma) in self.partners(i) {
            let t = slot_of[j];
            if t != usize::MAX {
                g -= self.pair_sigma(sigma, s, t);
            }
        }
        g
    }

    /// A lower bound on what object i's placed partners cost it at any slot of receptacle
    /// r (so `gain(i, s, slot_of) ≤ unary(i, s) − pair_floor(i, r, slot_of)` for every
    /// slot s of r): each pair's least penalty with the partner where it is and i in r's
    /// box ([`Box3::least_penalty`]), less a relative margin of 10⁻⁹ for rounding (the
    /// gain sums the same terms in another order).
    pub fn pair_floor(&self, i: usize, r: usize, slot_of: &[usize]) -> f64 {
        let b = &self.receptacle_box[r];
        let mut floor = 0.0;
        for &(j, sigma) in self.partners(i) {
            let t = slot_of[j];
            if t != usize::MAX {
                floor += self.pair_coef * b.least_penalty(sigma, &Vector3::from(self.pos[t]));
            }
        }
        floor * (1.0 - 1e-9)
    }

    /// R of a complete arrangement (or of the placed part of a partial one).
    pub fn reward(&self, slot_of: &[usize]) -> f64 {
        let mut r = self.base;
        for i in 0..self.n {
            let s = slot_of[i];
            if s == usize::MAX {
                continue;
            }
            r += self.unary(i, s);
            for &(j, sigma) in self.partners(i) {
                if j > i && slot_of[j] != usize::MAX {
                    r -= self.pair_sigma(sigma, s, slot_of[j]);
                }
            }
        }
        r
    }
}

/// One object's pair floors ([`Evaluator::pair_floor`]) per receptacle, each computed
/// the first time it is asked for: greedy's and the polish's scans of one object.
pub struct Floors {
    object: usize,
    floor: Vec<f64>,
}

impl Floors {
    pub fn new(object: usize, n_receptacles: usize) -> Floors {
        Floors {
            object,
            floor: vec![f64::NAN; n_receptacles],
        }
    }

    /// The object's pair floor in receptacle `r`, with the others at `slot_of`.
    pub fn get(&mut self, e: &Evaluator, r: usize, slot_of: &[usize]) -> f64 {
        if self.floor[r].is_nan() {
            self.floor[r] = e.pair_floor(self.object, r, slot_of);
        }
        self.floor[r]
    }
}
