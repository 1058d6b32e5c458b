//! A completion witness: a complete feasible arrangement that agrees with every placement
//! committed so far. Committing object i to slot s keeps the witness valid by moving the
//! uncommitted objects in s's way along augmenting paths (Kuhn-style, over objects whose
//! slot a cell of the target holds alone). With one-cell slots this is exact — a
//! placement is refused only when no completion exists (Berge) — and costs O(1) when the
//! room has slack. With blocks it is sound: a refusal falls back to the block search
//! ([`crate::scene::matching::arrange`]) before it is final.

use super::occupancy::Occupancy;
use super::problem::Problem;
use crate::scene::matching::{Arranged, arrange};

/// Node limit of the block search behind a refused commit.
const FALLBACK_NODES: u64 = 20_000;

#[derive(Debug, Clone)]
pub(crate) struct Witness {
    slot: Vec<usize>,
    occ: Occupancy,
    committed: Vec<bool>,
    /// Undo log of (object, previous witness slot) for a refused commit.
    log: Vec<(usize, usize)>,
    seen: Vec<u32>,
    stamp: u32,
}

impl Witness {
    pub fn new(p: &Problem) -> Witness {
        let slot = p.feasible().to_vec();
        Witness {
            occ: Occupancy::of(p.layout(), p.eval.n_slots, &slot),
            committed: vec![false; slot.len()],
            slot,
            log: Vec::new(),
            seen: vec![0; p.eval.n_slots],
            stamp: 0,
        }
    }

    /// The witness slot of object i (its committed slot once committed).
    pub fn slot(&self, i: usize) -> usize {
        self.slot[i]
    }

    /// Commit object i to slot s (free with respect to the committed objects) if the
    /// uncommitted objects can still all be placed; returns whether it was committed.
    pub fn try_commit(&mut self, p: &Problem, i: usize, s: usize) -> bool {
        debug_assert!(!self.committed[i]);
        if self.slot[i] == s {
            self.committed[i] = true;
            return true;
        }
        self.log.clear();
        self.move_to(p, i, None);
        let mut evicted: Vec<usize> = Vec::new();
        for &c in p.layout().cells(s) {
            if let Some(k) = self.occ.owner(c as usize)
                && !evicted.contains(&k)
            {
                evicted.push(k);
            }
        }
        if evicted.iter().any(|&k| self.committed[k]) {
            self.rollback(p);
            return false;
        }
        for &k in &evicted {
            self.move_to(p, k, None);
        }
        self.move_to(p, i, Some(s));
        self.committed[i] = true;
        let mut ok = true;
        for &k in &evicted {
            self.next_stamp();
            if !self.relocate(p, k, 0) {
                ok = false;
                break;
            }
        }
        if ok {
            return true;
        }
        self.rollback(p);
        self.committed[i] = false;
        if !p.layout().single && self.search_fallback(p, i, s) {
            self.committed[i] = true;
            return true;
        }
        false
    }

    fn next_stamp(&mut self) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.seen.iter_mut().for_each(|x| *x = 0);
            self.stamp = 1;
        }
    }

    /// Move object k's witness slot (None = take it out), logging the change.
    fn move_to(&mut self, p: &Problem, k: usize, to: Option<usize>) {
        let from = self.slot[k];
        self.log.push((k, from));
        if from != usize::MAX {
            self.occ.release(p.layout(), from);
        }
        match to {
            Some(t) => {
                self.occ.occupy(p.layout(), t, k);
                self.slot[k] = t;
            }
            None => self.slot[k] = usize::MAX,
        }
    }

    fn rollback(&mut self, p: &Problem) {
        while let Some((k, from)) = self.log.pop() {
            let now = self.slot[k];
            if now != usize::MAX {
                self.occ.release(p.layout(), now);
            }
            if from != usize::MAX {
                self.occ.occupy(p.layout(), from, k);
            }
            self.slot[k] = from;
        }
    }

    /// Find object k (out of the witness) a slot, moving uncommitted objects along an
    /// augmenting path. Changes the witness only when it succeeds.
    fn relocate(&mut self, p: &Problem, k: usize, depth: usize) -> bool {
        if depth > p.n() {
            return false;
        }
        let cands = &p.candidates[k];
        // A free slot first.
        if let Some(&t) = cands.iter().find(|&&t| self.occ.is_free(t)) {
            self.move_to(p, k, Some(t));
            return true;
        }
        for idx in 0..cands.len() {
            let t = p.candidates[k][idx];
            if self.seen[t] == self.stamp {
                continue;
            }
            self.seen[t] = self.stamp;
            // The single uncommitted object in t's way, if there is exactly one.
            let mut owner = None;
            let mut several = false;
            for &c in p.layout().cells(t) {
                if let Some(o) = self.occ.owner(c as usize) {
                    match owner {
                        None => owner = Some(o),
                        Some(x) if x == o => {}
                        Some(_) => several = true,
                    }
                }
            }
            let Some(o) = owner else { continue };
            if several || self.committed[o] || o == k {
                continue;
            }
            // o keeps its slot while it looks for another (t is marked seen).
            // If o moves but t is still blocked (never for one-cell slots), the move stays
            // logged and is undone if the commit is refused.
            if self.relocate(p, o, depth + 1) && self.occ.is_free(t) {
                self.move_to(p, k, Some(t));
                return true;
            }
        }
        false
    }

    /// The block search over the uncommitted objects, with i at s and the committed
    /// objects fixed; adopts its answer as the new witness.
    fn search_fallback(&mut self, p: &Problem, i: usize, s: usize) -> bool {
        let n = p.n();
        let mut fixed = Occupancy::new(p.layout(), p.eval.n_slots);
        for k in (0..n).filter(|&k| self.committed[k]) {
            fixed.occupy(p.layout(), self.slot[k], k);
        }
        if !fixed.is_free(s) {
            return false;
        }
        fixed.occupy(p.layout(), s, i);
        let rest: Vec<usize> = (0..n).filter(|&k| !self.committed[k] && k != i).collect();
        let cands: Vec<Vec<usize>> = rest
            .iter()
            .map(|&k| {
                p.candidates[k]
                    .iter()
                    .copied()
                    .filter(|&t| fixed.is_free(t))
                    .collect()
            })
            .collect();
        let found = arrange(
            &cands,
            &p.scene.slots,
            p.layout().n_cells,
            &fixed.taken_cells(),
            FALLBACK_NODES,
        );
        let Arranged::Found(slots) = found else {
            return false;
        };
        for &k in &rest {
            let from = self.slot[k];
            if from != usize::MAX {
                self.occ.release(p.layout(), from);
            }
            self.slot[k] = usize::MAX;
        }
        let from = self.slot[i];
        if from != usize::MAX {
            self.occ.release(p.layout(), from);
        }
        self.occ.occupy(p.layout(), s, i);
        self.slot[i] = s;
        for (&k, &t) in rest.iter().zip(&slots) {
            self.occ.occupy(p.layout(), t, k);
            self.slot[k] = t;
        }
        true
    }
}
