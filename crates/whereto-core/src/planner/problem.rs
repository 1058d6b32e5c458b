//! A planning problem: scene + weights + hard constraints, with precomputed tables.

use crate::constructs::{Evaluator, Weights};
use crate::scene::Scene;
use crate::scene::matching::perfect_matching;

/// Hard constraints a person stated: pins (object must go in receptacle) and bans
/// (object must not go in receptacle). Indices into the scene.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Constraints {
    pub pins: Vec<(usize, usize)>,
    pub bans: Vec<(usize, usize)>,
}

impl Constraints {
    pub fn is_empty(&self) -> bool {
        self.pins.is_empty() && self.bans.is_empty()
    }
    pub fn pinned(&self, object: usize) -> Option<usize> {
        self.pins
            .iter()
            .rev()
            .find(|(o, _)| *o == object)
            .map(|(_, r)| *r)
    }
    pub fn banned(&self, object: usize, receptacle: usize) -> bool {
        self.bans.contains(&(object, receptacle))
    }
    pub fn allows(&self, object: usize, receptacle: usize) -> bool {
        !self.banned(object, receptacle) && self.pinned(object).is_none_or(|r| r == receptacle)
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("{object} cannot go in {receptacle}: {why}")]
    PinImpossible {
        object: String,
        receptacle: String,
        why: String,
    },
    #[error("{object} has nowhere left to go: every receptacle it fits in is banned{}", if *.pinned { " or ruled out by a pin" } else { "" })]
    NowhereToGo { object: String, pinned: bool },
    #[error(
        "no arrangement satisfies all the constraints together: {objects} cannot all be placed (too little room where they are allowed)"
    )]
    Unsatisfiable { objects: String },
}

/// Scene + weights + constraints, ready for the planners.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    pub scene: &'a Scene,
    pub weights: Weights,
    pub constraints: Constraints,
    pub eval: Evaluator,
    /// Allowed slots per object (fits ∧ constraints), ascending.
    pub candidates: Vec<Vec<usize>>,
    /// Canonical placement order (object indices): see `placement_order`.
    pub order: Vec<usize>,
    /// `allowed[i * n_slots + s]`: object i may use slot s (the same facts as `candidates`).
    allowed: Vec<bool>,
}

impl<'a> Problem<'a> {
    pub fn new(
        scene: &'a Scene,
        weights: Weights,
        constraints: Constraints,
    ) -> Result<Problem<'a>, PlanError> {
        let n = scene.n_objects();
        for &(o, r) in &constraints.pins {
            let fits_there = scene.fits[o]
                .iter()
                .any(|&s| scene.slots[s].receptacle == r);
            if !fits_there {
                return Err(PlanError::PinImpossible {
                    object: scene.objects[o].name.clone(),
                    receptacle: scene.receptacles[r].name.clone(),
                    why: "it does not fit there".into(),
                });
            }
            if constraints.banned(o, r) {
                return Err(PlanError::PinImpossible {
                    object: scene.objects[o].name.clone(),
                    receptacle: scene.receptacles[r].name.clone(),
                    why: "you also banned it from there".into(),
                });
            }
        }
        let candidates: Vec<Vec<usize>> = (0..n)
            .map(|i| {
                scene.fits[i]
                    .iter()
                    .copied()
                    .filter(|&s| constraints.allows(i, scene.slots[s].receptacle))
                    .collect()
            })
            .collect();
        if let Some(i) = candidates.iter().position(Vec::is_empty) {
            return Err(PlanError::NowhereToGo {
                object: scene.objects[i].name.clone(),
                pinned: constraints.pinned(i).is_some(),
            });
        }
        if let Err(unmatched) = perfect_matching(&candidates, scene.slots.len()) {
            let names: Vec<&str> = unmatched
                .iter()
                .map(|&i| scene.objects[i].name.as_str())
                .collect();
            return Err(PlanError::Unsatisfiable {
                objects: names.join(", "),
            });
        }
        let eval = Evaluator::new(scene, &weights);
        let order = placement_order(scene, &eval, &candidates);
        let mut allowed = vec![false; n * scene.slots.len()];
        for (i, c) in candidates.iter().enumerate() {
            for &s in c {
                allowed[i * scene.slots.len() + s] = true;
            }
        }
        Ok(Problem {
            scene,
            weights,
            constraints,
            eval,
            candidates,
            order,
            allowed,
        })
    }

    pub fn n(&self) -> usize {
        self.order.len()
    }

    /// May object `i` use slot `s`? (O(1) form of `candidates[i].contains(&s)`.)
    #[inline]
    pub fn allowed(&self, i: usize, s: usize) -> bool {
        self.allowed[i * self.eval.n_slots + s]
    }

    /// Can the objects not yet placed still all be given free allowed slots?
    pub fn completable(&self, slot_of: &[usize], occupied: &[bool]) -> bool {
        let rest: Vec<Vec<usize>> = (0..self.n())
            .filter(|&i| slot_of[i] == usize::MAX)
            .map(|i| {
                self.candidates[i]
                    .iter()
                    .copied()
                    .filter(|&s| !occupied[s])
                    .collect()
            })
            .collect();
        perfect_matching(&rest, occupied.len()).is_ok()
    }
}

/// The canonical placement order: objects whose choice matters most go first — the
/// largest spread of the unary term over their allowed slots plus their total coupling
/// Σⱼ |σᵢⱼ| in R units — so the tree decides the consequential placements and rollouts
/// fill in the rest. Ties by id, so the order is deterministic.
fn placement_order(scene: &Scene, eval: &Evaluator, candidates: &[Vec<usize>]) -> Vec<usize> {
    let n = scene.n_objects();
    let key: Vec<f64> = (0..n)
        .map(|i| {
            let (lo, hi) = candidates[i]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &s| {
                    (lo.min(eval.unary(i, s)), hi.max(eval.unary(i, s)))
                });
            let coupling: f64 = eval.partners[i]
                .iter()
                .map(|&j| eval.sigma[i * n + j].abs())
                .sum::<f64>()
                * eval.pair_coef;
            (hi - lo) + coupling
        })
        .collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        key[b]
            .total_cmp(&key[a])
            .then_with(|| scene.objects[a].id.cmp(&scene.objects[b].id))
    });
    order
}
