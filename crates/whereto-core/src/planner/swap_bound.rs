//! An upper bound on the gain of swapping two objects, for the polish's swap scan at
//! scale: O(1) per pair once the cache is warm, where pricing the swap costs four gains
//! (O(partners) each).
//!
//! With i at sᵢ (receptacle rᵢ) and j at sⱼ (rⱼ), the swap's gain is
//! `[gᵢ(sⱼ | −i,−j) − gᵢ(sᵢ | −i,−j)] + [gⱼ(sᵢ | i at sⱼ) − gⱼ(sⱼ | i at sᵢ)]`. Each new
//! gain is at most the slot's unary term less the object's pair floor in that receptacle
//! (`Evaluator::pair_floor`, taken with everything where it is), plus c·|σᵢⱼ| for the one
//! pair the swap itself moves (a pair's penalty is at most c·|σ|). The old gains are
//! exact: the gain of each object where it is, cached. The floors depend only on where
//! an object's partners are, so a change invalidates the entries of the partners of what
//! moved; the cache is emptied at the start of every sweep, so that nothing else that
//! moves objects (re-seating, compound moves) can leave it stale.

use super::problem::Problem;
use std::cell::RefCell;

const UNKNOWN: f64 = f64::NAN;

/// The cached gains and floors (see the module's notes).
pub(super) struct SwapBound {
    cache: RefCell<Cache>,
}

struct Cache {
    m: usize,
    /// Per object, its gain where it is.
    here: Vec<f64>,
    /// Per (object, receptacle), its pair floor.
    floor: Vec<f64>,
}

impl SwapBound {
    pub fn new(p: &Problem) -> SwapBound {
        let (n, m) = (p.n(), p.scene.n_receptacles());
        SwapBound {
            cache: RefCell::new(Cache {
                m,
                here: vec![UNKNOWN; n],
                floor: vec![UNKNOWN; n * m],
            }),
        }
    }

    /// Forget everything (the start of a sweep).
    pub fn clear(&self) {
        let mut c = self.cache.borrow_mut();
        c.here.fill(UNKNOWN);
        c.floor.fill(UNKNOWN);
    }

    /// `moved` changed slots: forget what depended on where they were.
    pub fn moved(&self, p: &Problem, moved: &[usize]) {
        let mut c = self.cache.borrow_mut();
        let m = c.m;
        for &a in moved {
            c.here[a] = UNKNOWN;
            for &(k, _) in p.eval.partners(a) {
                c.here[k] = UNKNOWN;
                c.floor[k * m..(k + 1) * m].fill(UNKNOWN);
            }
        }
    }

    /// Object k's gain where it is in `arr` (every object placed), cached: what the swap's
    /// price takes away too (`polish::swap_delta`).
    pub fn here(&self, p: &Problem, arr: &[usize], k: usize) -> f64 {
        let mut c = self.cache.borrow_mut();
        if c.here[k].is_nan() {
            c.here[k] = p.eval.gain(k, arr[k], arr);
        }
        c.here[k]
    }

    /// An upper bound on `swap_delta(p, arr, i, j)` (a margin for rounding included).
    pub fn swap_gain_at_most(&self, p: &Problem, arr: &[usize], i: usize, j: usize) -> f64 {
        let e = &p.eval;
        let (si, sj) = (arr[i], arr[j]);
        let (ri, rj) = (e.slot_receptacle[si], e.slot_receptacle[sj]);
        let (here_i, here_j) = (self.here(p, arr, i), self.here(p, arr, j));
        let mut c = self.cache.borrow_mut();
        let m = c.m;
        let mut floor = |k: usize, r: usize| {
            let x = &mut c.floor[k * m + r];
            if x.is_nan() {
                *x = e.pair_floor(k, r, arr);
            }
            *x
        };
        let (floor_i, floor_j) = (floor(i, rj), floor(j, ri));
        let sigma = e.sigma(i, j);
        let own = e.pair_coef * sigma.abs();
        let old_i = here_i
            + if sigma == 0.0 {
                0.0
            } else {
                e.pair_sigma(sigma, si, sj)
            };
        let old_j = here_j;
        let new_i = e.unary(i, sj) - floor_i + own;
        let new_j = e.unary(j, si) - floor_j + own;
        (new_i + new_j) - (old_i + old_j) + 1e-15
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constructs::Weights;
    use crate::planner::{Constraints, greedy};
    use rand::{RngExt, SeedableRng};

    /// The bound is never below what a swap really gains (R after it less R before),
    /// with the cache kept across swaps that were made, as a sweep keeps it.
    #[test]
    fn a_swap_never_gains_more_than_its_bound() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut checked = 0usize;
        for id in ["kitchen", "living_room"] {
            let scene = crate::scene::loaded_reference(id);
            for _ in 0..10 {
                let mut raw = [0.0; 4];
                for x in &mut raw {
                    *x = rng.random_range(0.01..1.0);
                }
                let p = Problem::new(
                    &scene,
                    Weights::new(raw).expect("weights"),
                    Constraints::default(),
                )
                .expect("satisfiable");
                let mut arr = greedy(&p).arrangement;
                let bound = SwapBound::new(&p);
                for step in 0..60 {
                    let (i, j) = (rng.random_range(0..p.n()), rng.random_range(0..p.n()));
                    if i == j || !(p.allowed(i, arr[j]) && p.allowed(j, arr[i])) {
                        continue;
                    }
                    let before = p.eval.reward(&arr);
                    let at_most = bound.swap_gain_at_most(&p, &arr, i, j);
                    let mut swapped = arr.clone();
                    swapped.swap(i, j);
                    let gain = p.eval.reward(&swapped) - before;
                    assert!(
                        gain <= at_most + 1e-12,
                        "{id}: {i} ↔ {j}: {gain} > {at_most}"
                    );
                    checked += 1;
                    // Make every third swap, and tell the cache, as a sweep does.
                    if step % 3 == 0 {
                        arr = swapped;
                        bound.moved(&p, &[i, j]);
                    }
                }
            }
        }
        assert!(checked > 500, "{checked}");
    }
}
