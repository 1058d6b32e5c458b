//! A planning problem: scene + weights + hard constraints, with precomputed tables.

use super::occupancy::Layout;
use super::relaxation::Relaxation;
use crate::constructs::{Evaluator, Weights};
use crate::scene::Scene;
use crate::scene::matching::{ARRANGE_NODES, Arranged, arrange};
use std::sync::{Arc, Mutex, OnceLock};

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
    #[error(
        "could not find an arrangement that gives every object room within {steps} search steps: the large objects ({objects}) need blocks of free cells and the room may be too full; free some space, unpin or unban something, or remove objects"
    )]
    Undecided { objects: String, steps: u64 },
}

/// The weight-independent part of a problem: what may go where, the cell layout and a
/// feasible arrangement. Shared by re-weighted copies ([`Problem::with_weights`]).
#[derive(Debug)]
pub(crate) struct Shared {
    /// `allowed[i * n_slots + s]`: object i may use slot s (the same facts as `candidates`).
    pub allowed: Vec<bool>,
    pub layout: Layout,
    /// A complete feasible arrangement (found when the problem was built).
    pub feasible: Vec<usize>,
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
    pub(crate) shared: Arc<Shared>,
    /// Per object, its best allowed slots by the unary term (lazily built).
    shortlist: Arc<OnceLock<Shortlist>>,
    /// The relaxation bound and its prices (lazily built, redone with more time when a
    /// deadline cut it short; weight-dependent).
    pub(super) relaxation: Arc<Mutex<Option<Arc<Relaxation>>>>,
    /// Greedy and the polish pass over slots by `Evaluator::pair_floor` (always, except
    /// for `whereto bench`, which times them without it).
    pub(crate) pair_floors: bool,
}

/// Per object the `SHORTLIST` allowed slots with the largest unary term, best first (ties
/// by slot), and the largest unary term of any allowed slot not on the list.
#[derive(Debug, Clone)]
pub(crate) struct Shortlist {
    off: Vec<u32>,
    slots: Vec<u32>,
    pub cut: Vec<f64>,
}

pub(crate) const SHORTLIST: usize = 32;

impl Shortlist {
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.slots[self.off[i] as usize..self.off[i + 1] as usize]
    }
}

impl<'a> Problem<'a> {
    pub fn new(
        scene: &'a Scene,
        weights: Weights,
        constraints: Constraints,
    ) -> Result<Problem<'a>, PlanError> {
        let n = scene.n_objects();
        for &(o, r) in &constraints.pins {
            if !scene.fits_in(o, r) {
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
                if constraints.is_empty() {
                    return scene.fits[i].clone();
                }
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
        let names = |objs: &[usize]| -> String {
            objs.iter()
                .map(|&i| scene.objects[i].name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let feasible = match arrange(
            &candidates,
            &scene.slots,
            scene.cells.len(),
            &[],
            ARRANGE_NODES,
        ) {
            Arranged::Found(arr) => arr,
            Arranged::Impossible(unmatched) => {
                return Err(PlanError::Unsatisfiable {
                    objects: names(&unmatched),
                });
            }
            Arranged::Undecided => {
                let big: Vec<usize> = (0..n)
                    .filter(|&i| {
                        candidates[i]
                            .iter()
                            .any(|&s| scene.slots[s].cells.len() > 1)
                    })
                    .collect();
                return Err(PlanError::Undecided {
                    objects: names(&big),
                    steps: ARRANGE_NODES,
                });
            }
        };
        let s_count = scene.slots.len();
        let mut allowed = vec![false; n * s_count];
        for (i, c) in candidates.iter().enumerate() {
            for &s in c {
                allowed[i * s_count + s] = true;
            }
        }
        let layout = Layout::new(scene);
        let shared = Arc::new(Shared {
            allowed,
            layout,
            feasible,
        });
        Ok(Problem::build(
            scene,
            weights,
            constraints,
            candidates,
            shared,
        ))
    }

    fn build(
        scene: &'a Scene,
        weights: Weights,
        constraints: Constraints,
        candidates: Vec<Vec<usize>>,
        shared: Arc<Shared>,
    ) -> Problem<'a> {
        let eval = Evaluator::new(scene, &weights);
        let order = placement_order(scene, &eval, &candidates);
        Problem {
            scene,
            weights,
            constraints,
            eval,
            candidates,
            order,
            shared,
            shortlist: Arc::new(OnceLock::new()),
            relaxation: Arc::new(Mutex::new(None)),
            pair_floors: true,
        }
    }

    /// The same problem with greedy and the polish reading every slot's pairs, as they
    /// did before they passed over slots by `Evaluator::pair_floor`: the same plans,
    /// slower (for `whereto bench` to time beside the problem itself).
    #[doc(hidden)]
    pub fn without_pair_floors(&self) -> Problem<'a> {
        let mut p = self.clone();
        p.pair_floors = false;
        p
    }

    /// The same problem with other weights: the weight-independent tables (what may go
    /// where, the cell layout, a feasible arrangement) are reused, the rest recomputed.
    pub fn with_weights(&self, weights: Weights) -> Problem<'a> {
        let mut p = self.clone();
        p.weights = weights;
        p.eval.reweight(self.scene, &weights);
        p.order = placement_order(self.scene, &p.eval, &p.candidates);
        p.shortlist = Arc::new(OnceLock::new());
        p.relaxation = Arc::new(Mutex::new(None));
        p
    }

    pub fn n(&self) -> usize {
        self.order.len()
    }

    /// May object `i` use slot `s`? (O(1) form of `candidates[i].contains(&s)`.)
    #[inline]
    pub fn allowed(&self, i: usize, s: usize) -> bool {
        self.shared.allowed[i * self.eval.n_slots + s]
    }

    /// A complete feasible arrangement (the one found when checking satisfiability).
    pub fn feasible(&self) -> &[usize] {
        &self.shared.feasible
    }

    /// Is `arrangement` complete and feasible for this problem (allowed slots, no shared
    /// cell)?
    pub fn is_feasible(&self, arrangement: &[usize]) -> bool {
        if arrangement.len() != self.n() {
            return false;
        }
        let layout = self.layout();
        let mut used = vec![false; layout.n_cells];
        for (i, &s) in arrangement.iter().enumerate() {
            if s >= self.eval.n_slots || !self.allowed(i, s) {
                return false;
            }
            for &c in layout.cells(s) {
                if std::mem::replace(&mut used[c as usize], true) {
                    return false;
                }
            }
        }
        true
    }

    /// Slot ↔ cell incidence.
    #[inline]
    pub(crate) fn layout(&self) -> &Layout {
        &self.shared.layout
    }

    pub(crate) fn shortlist(&self) -> &Shortlist {
        self.shortlist.get_or_init(|| build_shortlist(self))
    }

    /// The relaxation if it has been computed.
    pub(crate) fn relaxation_if_known(&self) -> Option<Arc<Relaxation>> {
        self.relaxation.lock().ok().and_then(|g| g.clone())
    }
}

fn build_shortlist(p: &Problem) -> Shortlist {
    let n = p.n();
    let mut off = Vec::with_capacity(n + 1);
    let mut slots = Vec::with_capacity(n * SHORTLIST);
    let mut cut = Vec::with_capacity(n);
    off.push(0u32);
    let mut top = TopK::new(SHORTLIST);
    for i in 0..n {
        top.clear();
        for &s in &p.candidates[i] {
            top.offer(p.eval.unary(i, s), s as u32);
        }
        cut.push(top.cut);
        slots.extend(top.sorted().iter().map(|x| x.1));
        off.push(slots.len() as u32);
    }
    Shortlist { off, slots, cut }
}

/// The k largest (value, id) pairs of a stream (ties: smaller id first), and the largest
/// value not kept.
pub(crate) struct TopK {
    k: usize,
    /// A min-heap by (value, reversed id): the root is the worst kept.
    heap: Vec<(f64, u32)>,
    pub cut: f64,
}

impl TopK {
    pub fn new(k: usize) -> TopK {
        TopK {
            k,
            heap: Vec::with_capacity(k),
            cut: f64::NEG_INFINITY,
        }
    }

    pub fn clear(&mut self) {
        self.heap.clear();
        self.cut = f64::NEG_INFINITY;
    }

    /// "a is better than b": larger value, then smaller id.
    #[inline]
    fn better(a: (f64, u32), b: (f64, u32)) -> bool {
        a.0 > b.0 || (a.0 == b.0 && a.1 < b.1)
    }

    #[inline]
    pub fn offer(&mut self, v: f64, id: u32) {
        if self.heap.len() < self.k {
            self.heap.push((v, id));
            let mut c = self.heap.len() - 1;
            while c > 0 {
                let parent = (c - 1) / 2;
                if Self::better(self.heap[parent], self.heap[c]) {
                    self.heap.swap(parent, c);
                    c = parent;
                } else {
                    break;
                }
            }
            return;
        }
        if !Self::better((v, id), self.heap[0]) {
            self.cut = self.cut.max(v);
            return;
        }
        self.cut = self.cut.max(self.heap[0].0);
        self.heap[0] = (v, id);
        let len = self.heap.len();
        let mut c = 0;
        loop {
            let (l, r) = (2 * c + 1, 2 * c + 2);
            let mut worst = c;
            if l < len && Self::better(self.heap[worst], self.heap[l]) {
                worst = l;
            }
            if r < len && Self::better(self.heap[worst], self.heap[r]) {
                worst = r;
            }
            if worst == c {
                break;
            }
            self.heap.swap(c, worst);
            c = worst;
        }
    }

    /// The kept pairs, best first.
    pub fn sorted(&mut self) -> &[(f64, u32)] {
        self.heap
            .sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        &self.heap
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
            let coupling: f64 = eval
                .partners(i)
                .iter()
                .map(|&(_, sigma)| sigma.abs())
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
