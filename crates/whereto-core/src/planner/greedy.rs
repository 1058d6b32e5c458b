//! Greedy baseline: repeatedly make the single placement (any unplaced object, any free
//! allowed slot) with the largest immediate gain in R — ties by object, then slot — never
//! one that would leave the remaining objects without room.
//!
//! Fast at scale without changing that definition: a lazy max-heap holds one entry per
//! unplaced object (its best option when computed). Gains only fall as objects are placed
//! (every pair penalty is ≥ 0, slots only fill), so a stale entry over-estimates and the
//! first valid entry popped is the true best. An object's best slot is found on its
//! shortlist (best slots by the unary term, an upper bound on the gain) with a full scan
//! only when the shortlist cannot decide. "Leaves room" is kept by a completion witness
//! ([`super::witness`]), exact for one-cell slots.

use super::problem::Problem;
use super::types::{Plan, PlanStats, PlannerKind};
use super::witness::Witness;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::{Duration, Instant};

const UNPLACED: usize = usize::MAX;

#[derive(Debug, Clone, Copy)]
struct Entry {
    gain: f64,
    object: usize,
    slot: usize,
    version: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    /// Larger gain first, then smaller object, then smaller slot.
    fn cmp(&self, other: &Self) -> Ordering {
        self.gain
            .total_cmp(&other.gain)
            .then(other.object.cmp(&self.object))
            .then(other.slot.cmp(&self.slot))
    }
}

/// The placement state greedy and MCTS extraction share.
pub(crate) struct Builder<'p, 'a> {
    p: &'p Problem<'a>,
    pub slot_of: Vec<usize>,
    occ: super::occupancy::Occupancy,
    witness: Witness,
    /// Slots refused for an object (placing it there leaves no room for the rest).
    refused: Vec<Vec<usize>>,
}

impl<'p, 'a> Builder<'p, 'a> {
    pub fn new(p: &'p Problem<'a>) -> Self {
        Builder {
            p,
            slot_of: vec![UNPLACED; p.n()],
            occ: super::occupancy::Occupancy::new(p.layout(), p.eval.n_slots),
            witness: Witness::new(p),
            refused: vec![Vec::new(); p.n()],
        }
    }

    pub fn is_free(&self, s: usize) -> bool {
        self.occ.is_free(s)
    }

    /// Place i at s if the rest stays completable; returns whether it was placed.
    pub fn try_place(&mut self, i: usize, s: usize) -> bool {
        if !self.occ.is_free(s) || self.refused[i].contains(&s) {
            return false;
        }
        if !self.witness.try_commit(self.p, i, s) {
            self.refused[i].push(s);
            return false;
        }
        self.slot_of[i] = s;
        self.occ.occupy(self.p.layout(), s, i);
        true
    }

    /// Object i's best free, not refused slot by immediate gain (ties: smaller slot).
    pub fn best_slot(&self, i: usize) -> Option<(f64, usize)> {
        let p = self.p;
        let e = &p.eval;
        let ok = |s: usize| self.occ.is_free(s) && !self.refused[i].contains(&s);
        let better = |g: f64, s: usize, best: &Option<(f64, usize)>| {
            best.is_none_or(|(bg, bs)| g > bg || (g == bg && s < bs))
        };
        // gain(s) ≤ unary(s) − the least i's placed partners can cost anywhere in s's
        // receptacle (`Evaluator::pair_floor`): a slot whose bound is below the best gain
        // found cannot be better. In a names-only room every slot of a receptacle (and of
        // receptacles named only by where they are) has the same unary term, and only
        // that floor keeps the scan from pricing every slot's pairs.
        let mut floors = crate::constructs::Floors::new(i, p.scene.n_receptacles());
        let mut hopeless = |s: usize, best: &Option<(f64, usize)>| {
            let Some((bg, _)) = *best else {
                return false;
            };
            if !p.pair_floors {
                return false;
            }
            e.unary(i, s) - floors.get(e, e.slot_receptacle[s], &self.slot_of) < bg
        };
        let short = p.shortlist();
        let mut best: Option<(f64, usize)> = None;
        for &s in short.of(i) {
            let s = s as usize;
            let u = e.unary(i, s);
            if best.is_some_and(|(bg, _)| u < bg) {
                break;
            }
            if ok(s) && !hopeless(s, &best) {
                let g = e.gain(i, s, &self.slot_of);
                if better(g, s, &best) {
                    best = Some((g, s));
                }
            }
        }
        let decided = best.is_some_and(|(bg, _)| short.cut[i] < bg);
        if !decided && short.cut[i] > f64::NEG_INFINITY {
            for &s in &p.candidates[i] {
                if ok(s) && !hopeless(s, &best) {
                    let g = e.gain(i, s, &self.slot_of);
                    if better(g, s, &best) {
                        best = Some((g, s));
                    }
                }
            }
        }
        best
    }

    /// Place i at its best slot that keeps the rest completable (its witness slot at worst).
    pub fn place_best(&mut self, i: usize) -> usize {
        while let Some((_, s)) = self.best_slot(i) {
            if self.try_place(i, s) {
                return s;
            }
        }
        let s = self.witness.slot(i);
        let placed = self.try_place(i, s);
        debug_assert!(placed, "the witness slot is always free and completable");
        s
    }

    /// Complete every unplaced object with its witness slot (always feasible).
    pub fn finish_with_witness(&mut self) {
        for i in 0..self.slot_of.len() {
            if self.slot_of[i] == UNPLACED {
                let s = self.witness.slot(i);
                self.slot_of[i] = s;
                self.occ.occupy(self.p.layout(), s, i);
            }
        }
    }
}

/// Run the greedy baseline.
pub fn greedy(p: &Problem) -> Plan {
    greedy_until(p, None)
}

/// Greedy that stops choosing at `deadline` and completes the rest with a feasible
/// completion (the witness), so it always returns a complete feasible arrangement.
pub fn greedy_until(p: &Problem, deadline: Option<Instant>) -> Plan {
    let start = Instant::now();
    let n = p.n();
    let mut b = Builder::new(p);
    // The shortlists cost O(Σ|allowed slots|): with less time than that, complete with the
    // feasible arrangement at once.
    let work: usize = p.candidates.iter().map(Vec::len).sum();
    if deadline.is_some_and(|d| Instant::now() + Duration::from_nanos(8 * work as u64) > d) {
        b.finish_with_witness();
        return Plan::new(p, b.slot_of, p.order.clone(), stats_of(0, start, n));
    }
    let mut version = vec![0u32; n];
    let mut heap = BinaryHeap::with_capacity(2 * n);
    let mut order = Vec::with_capacity(n);
    let mut evaluated = 0u64;
    let push = |b: &Builder, heap: &mut BinaryHeap<Entry>, i: usize, version: u32| {
        if let Some((gain, slot)) = b.best_slot(i) {
            heap.push(Entry {
                gain,
                object: i,
                slot,
                version,
            });
        }
    };
    for i in 0..n {
        push(&b, &mut heap, i, 0);
    }
    let mut timed_out = false;
    while let Some(e) = heap.pop() {
        let i = e.object;
        if b.slot_of[i] != UNPLACED {
            continue;
        }
        evaluated += 1;
        if evaluated.is_multiple_of(64) && deadline.is_some_and(|d| Instant::now() >= d) {
            timed_out = true;
            break;
        }
        if e.version != version[i] || !b.is_free(e.slot) {
            push(&b, &mut heap, i, version[i]);
            continue;
        }
        if !b.try_place(i, e.slot) {
            push(&b, &mut heap, i, version[i]);
            continue;
        }
        order.push(i);
        for &(j, _) in p.eval.partners(i) {
            version[j] = version[j].wrapping_add(1);
        }
    }
    // Objects with no option left (or out of time) take their witness slots.
    let missing: Vec<usize> = (0..n).filter(|&i| b.slot_of[i] == UNPLACED).collect();
    if !missing.is_empty() {
        if timed_out {
            b.finish_with_witness();
        } else {
            for &i in &missing {
                b.place_best(i);
            }
        }
        order.extend(missing);
    }
    Plan::new(p, b.slot_of, order, stats_of(evaluated, start, n))
}

fn stats_of(evaluated: u64, start: Instant, n: usize) -> PlanStats {
    PlanStats {
        planner: PlannerKind::Greedy,
        seed: None,
        iterations: evaluated,
        elapsed: start.elapsed(),
        certified: None,
        extraction: None,
        nodes: n as u64,
        polish: None,
        settled: None,
        bound: None,
    }
}
