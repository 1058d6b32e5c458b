//! The person's receptacles as prototypes, for the objects not shown
//! ([`super::generalise`]): receptacle r is the sum of the embedding of its name and those
//! of the shown objects put in it, and an object is compared with each prototype by its
//! cosine. Everything is computed from the cosine tables alone:
//! cos(o, proto_r) = (cos(o, r) + Σ_j cos(o, j)) / |v_r + Σ_j v_j|, with
//! |v_r + Σ_j v_j|² = 1 + 2·Σ_j cos(j, r) + Σ_jk cos(j, k) over the shown j in r.
//!
//! **Two geometries.** Sentence embeddings share a common direction (all of MiniLM's
//! short names sit at cosines of 0.2 to 0.5 from each other), so a sum of several
//! examples points toward that common direction and is nearer to *everything* than one
//! example is: a receptacle with two examples draws an object away from one with a single
//! example of its own kind. Measured: of the sorting rooms' misses, two in five went to
//! a receptacle with more examples than the right one, one in twenty to one with fewer.
//! Removing the room's mean from every vector (centring the cosine table as a kernel:
//! K − row means − column means + the grand mean; the receptacles' names by the objects'
//! mean) takes that direction out, so that only what an object shares with a
//! receptacle's examples *beyond* what all the room's things share counts. That is right
//! when the person sorts things by kind. When the receptacles hold mixed things (the
//! person's own kitchen, where the countertop has the kettle, the fruit and the
//! spices), the centred examples cancel each other out, and the common direction is
//! what tells a used receptacle from an unused one.
//!
//! So the person's own examples choose, as they choose whether colour is the rule
//! ([`super::colour`]): each shown object whose receptacle holds another shown object is
//! predicted from the others, under each geometry, with the expert's own floor,
//! P(r_j) = (0.1 + Q(r_j)) / Σ_r (0.1 + Q(r)); the posterior of the centred geometry,
//! from the prior [`PRIOR_BY_KIND`], is π ([`Prototypes::by_kind`]), and the prototype
//! expert is π·Q_centred + (1 − π)·Q_raw. With nothing to predict, or where both
//! geometries predict the examples alike, π stays at the prior.

use super::similarity::Similarity;

/// The prototype expert's floor in [`super::generalise`]'s product of experts, and its
/// softmax temperature (over cosines).
pub const FLOOR_PROTOTYPE: f64 = 0.1;
pub const PROTOTYPE_TEMPERATURE: f64 = 0.005;

/// The prior of the centred geometry: the raw one is what every other part of the model
/// was built and measured with, so the centred one has to earn its place on the
/// person's examples (chosen on the development set among ½, 0.2 and 0.05:
/// `docs/learning.md`).
pub const PRIOR_BY_KIND: f64 = 0.05;

/// The two ways of comparing an object with a prototype.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Geometry {
    /// The cosines as the embeddings give them.
    Raw,
    /// With the room's mean vector taken out of every vector.
    Centred,
}

impl Geometry {
    fn index(self) -> usize {
        match self {
            Geometry::Raw => 0,
            Geometry::Centred => 1,
        }
    }
}

/// The receptacles as prototypes, and how sure the examples make it that the person sorts
/// by kind.
#[derive(Debug, Clone, PartialEq)]
pub struct Prototypes {
    /// The shown objects put in each receptacle.
    members: Vec<Vec<usize>>,
    /// Each object's mean cosine to the room's objects (itself included), each
    /// receptacle name's mean cosine to them, and the mean over all pairs.
    row: Vec<f64>,
    rec: Vec<f64>,
    grand: f64,
    /// π, the posterior of the centred geometry.
    by_kind: f64,
    /// Each prototype's length under each geometry ([`Geometry::index`]), every shown
    /// object counted: what every object not shown is compared with.
    lengths: [Vec<f64>; 2],
}

impl Prototypes {
    /// `None` without receptacle cosines.
    pub fn new(sim: &Similarity, shown: &[Option<usize>], m_r: usize) -> Option<Prototypes> {
        if !sim.has_receptacles() {
            return None;
        }
        let n = shown.len();
        let mut members = vec![Vec::new(); m_r];
        for (j, r) in shown.iter().enumerate() {
            if let Some(r) = *r
                && r < m_r
            {
                members[r].push(j);
            }
        }
        let raw = |a: usize, b: usize| {
            if a == b {
                1.0
            } else {
                f64::from(sim.get(a, b).0)
            }
        };
        let per = n.max(1) as f64;
        let row: Vec<f64> = (0..n)
            .map(|a| (0..n).map(|b| raw(a, b)).sum::<f64>() / per)
            .collect();
        let rec: Vec<f64> = (0..m_r)
            .map(|r| {
                (0..n)
                    .map(|a| f64::from(sim.receptacle(a, r).unwrap_or(0.0)))
                    .sum::<f64>()
                    / per
            })
            .collect();
        let grand = row.iter().sum::<f64>() / per;
        let mut p = Prototypes {
            members,
            row,
            rec,
            grand,
            by_kind: PRIOR_BY_KIND,
            lengths: [Vec::new(), Vec::new()],
        };
        p.lengths = [Geometry::Raw, Geometry::Centred]
            .map(|g| (0..m_r).map(|r| p.length(sim, g, r, None)).collect());
        p.by_kind = p.posterior_by_kind(sim, shown);
        Some(p)
    }

    /// π: how much better the centred geometry predicts the person's own examples, each
    /// from the others, as a posterior from [`PRIOR_BY_KIND`] (the prior itself with
    /// nothing to predict).
    fn posterior_by_kind(&self, sim: &Similarity, shown: &[Option<usize>]) -> f64 {
        let mut log = [0.0f64; 2];
        for (j, r) in shown.iter().enumerate() {
            let Some(r) = *r else { continue };
            if self.members.get(r).is_none_or(|m| m.len() < 2) {
                continue;
            }
            for (l, g) in log.iter_mut().zip([Geometry::Raw, Geometry::Centred]) {
                let q = softmax(&self.cosines(sim, g, j, Some(j)));
                let z: f64 = q.iter().map(|x| FLOOR_PROTOTYPE + x).sum();
                *l += ((FLOOR_PROTOTYPE + q[r]) / z).ln();
            }
        }
        let odds = (1.0 - PRIOR_BY_KIND) / PRIOR_BY_KIND;
        1.0 / (1.0 + odds * (log[0] - log[1]).exp())
    }

    /// π, the posterior that the person sorts by kind (the centred geometry).
    pub fn by_kind(&self) -> f64 {
        self.by_kind
    }

    /// The cosine of vectors a and b (objects) under geometry g.
    fn k(&self, sim: &Similarity, g: Geometry, a: usize, b: usize) -> f64 {
        let c = if a == b {
            1.0
        } else {
            f64::from(sim.get(a, b).0)
        };
        match g {
            Geometry::Raw => c,
            Geometry::Centred => c - self.row[a] - self.row[b] + self.grand,
        }
    }

    /// The same for object a and receptacle r's name.
    fn named(&self, sim: &Similarity, g: Geometry, a: usize, r: usize) -> f64 {
        let c = f64::from(sim.receptacle(a, r).unwrap_or(0.0));
        match g {
            Geometry::Raw => c,
            Geometry::Centred => c - self.row[a] - self.rec[r] + self.grand,
        }
    }

    /// The squared length of receptacle r's name vector under g.
    fn name_length(&self, g: Geometry, r: usize) -> f64 {
        match g {
            Geometry::Raw => 1.0,
            Geometry::Centred => 1.0 - 2.0 * self.rec[r] + self.grand,
        }
    }

    /// The length of receptacle r's prototype under g, leaving shown object `without`
    /// out: |v_r + Σ_j v_j|.
    fn length(&self, sim: &Similarity, g: Geometry, r: usize, without: Option<usize>) -> f64 {
        let js = || {
            self.members[r]
                .iter()
                .copied()
                .filter(move |&j| Some(j) != without)
        };
        let with_name: f64 = js().map(|j| self.named(sim, g, j, r)).sum();
        let among: f64 = js()
            .flat_map(|j| js().map(move |k| (j, k)))
            .map(|(j, k)| self.k(sim, g, j, k))
            .sum();
        (self.name_length(g, r) + 2.0 * with_name + among)
            .max(1e-9)
            .sqrt()
    }

    /// o's cosine to every prototype under g, leaving shown object `without` out of its
    /// receptacle's prototype (the other prototypes keep their cached lengths).
    fn cosines(&self, sim: &Similarity, g: Geometry, o: usize, without: Option<usize>) -> Vec<f64> {
        let own = self.k(sim, g, o, o).max(1e-9).sqrt();
        self.members
            .iter()
            .enumerate()
            .map(|(r, js)| {
                let length = match without {
                    Some(w) if js.contains(&w) => self.length(sim, g, r, without),
                    _ => self.lengths[g.index()][r],
                };
                let shown: f64 = js
                    .iter()
                    .filter(|&&j| Some(j) != without)
                    .map(|&j| self.k(sim, g, o, j))
                    .sum();
                (self.named(sim, g, o, r) + shown) / (length * own)
            })
            .collect()
    }

    /// Q: a softmax over the receptacles of o's cosine to each prototype, at temperature
    /// [`PROTOTYPE_TEMPERATURE`], each geometry weighed by its posterior.
    pub fn predict(&self, sim: &Similarity, o: usize) -> Vec<f64> {
        let raw = softmax(&self.cosines(sim, Geometry::Raw, o, None));
        let centred = softmax(&self.cosines(sim, Geometry::Centred, o, None));
        raw.iter()
            .zip(&centred)
            .map(|(r, c)| (1.0 - self.by_kind) * r + self.by_kind * c)
            .collect()
    }
}

/// A softmax of cosines at [`PROTOTYPE_TEMPERATURE`].
fn softmax(cos: &[f64]) -> Vec<f64> {
    let top = cos.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let e: Vec<f64> = cos
        .iter()
        .map(|c| ((c - top) / PROTOTYPE_TEMPERATURE).exp())
        .collect();
    let z: f64 = e.iter().sum();
    e.iter().map(|x| x / z).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cosines of unit vectors a·u + b·e_kind + c·e_own: every pair shares the common
    /// direction u (a² = 0.65), things of one kind share e_kind too (b² = 0.05), so two
    /// of a kind are at 0.7 and any other pair at 0.65; every receptacle name at 0.3.
    fn room(kinds: &[usize]) -> Similarity {
        let n = kinds.len();
        let m: Vec<Vec<f32>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| match (i == j, kinds[i] == kinds[j]) {
                        (true, _) => 1.0,
                        (false, true) => 0.7,
                        (false, false) => 0.65,
                    })
                    .collect()
            })
            .collect();
        Similarity::new(m.clone(), m)
            .and_then(|s| s.with_receptacles(vec![vec![0.3; 2]; n]))
            .expect("square")
    }

    #[test]
    fn the_examples_choose_the_centred_geometry_when_the_common_direction_misleads() {
        // Four of kind 0 shown in receptacle 0, two of kind 1 in receptacle 1; the
        // third of kind 1 is not shown.
        let kinds = [0, 0, 0, 0, 1, 1, 1];
        let sim = room(&kinds);
        let shown = [Some(0), Some(0), Some(0), Some(0), Some(1), Some(1), None];
        let p = Prototypes::new(&sim, &shown, 2).expect("receptacle cosines");
        // As the embeddings give them, the four examples' sum is nearer the unshown
        // one of kind 1 than its own kind's two examples are.
        let raw = p.cosines(&sim, Geometry::Raw, 6, None);
        assert!(raw[0] > raw[1], "{raw:?}");
        // Predicting each shown object of kind 1 from the other, only the centred
        // geometry gets it right, so the examples choose it, and it sends the unshown
        // one to its kind.
        assert!(p.by_kind() > 0.5, "{}", p.by_kind());
        let q = p.predict(&sim, 6);
        assert!(q[1] > q[0], "{q:?}");
    }

    #[test]
    fn without_a_receptacle_of_two_examples_the_prior_stands() {
        let kinds = [0, 1, 0, 1];
        let sim = room(&kinds);
        let p = Prototypes::new(&sim, &[Some(0), Some(1), None, None], 2).expect("cosines");
        assert!(
            (p.by_kind() - PRIOR_BY_KIND).abs() < 1e-12,
            "{}",
            p.by_kind()
        );
        // Both geometries send each unshown object to its kind here.
        assert!(p.predict(&sim, 2)[0] > 0.9 && p.predict(&sim, 3)[1] > 0.9);
    }

    #[test]
    fn a_prototype_is_the_receptacle_name_with_what_was_put_there() {
        // Objects 0 (boots, unshown), 1 (socks, in r0) and 2 (trainers, in r1). Boots are
        // nearer socks than trainers, but the shoe rack's name and the trainers together
        // make the nearer prototype.
        let full = vec![
            vec![1.0, 0.56, 0.34],
            vec![0.56, 1.0, 0.30],
            vec![0.34, 0.30, 1.0],
        ];
        let rec = vec![vec![0.16, 0.50], vec![0.40, 0.20], vec![0.15, 0.45]];
        let sim = Similarity::new(full.clone(), full)
            .and_then(|s| s.with_receptacles(rec))
            .expect("square tables");
        let shown = [None, Some(0), Some(1)];
        let p = Prototypes::new(&sim, &shown, 2).expect("receptacle cosines");
        let soft = p.predict(&sim, 0);
        assert!((soft.iter().sum::<f64>() - 1.0).abs() < 1e-9);
        assert!(soft[1] > 0.9, "{soft:?}");
        // Without receptacle cosines there are no prototypes.
        let bare = Similarity::new(vec![vec![1.0]], vec![vec![1.0]]).expect("square");
        assert!(Prototypes::new(&bare, &[None], 1).is_none());
        assert!(
            bare.with_receptacles(vec![vec![0.1], vec![0.2]]).is_none(),
            "not N×M"
        );
    }
}
