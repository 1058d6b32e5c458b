//! Running evaluation of R under moves, swaps, insertions and removals. Every change
//! costs O(affinity degree + 1): f1, f2 and f4 are sums over objects (one table look-up
//! each), and f3 is a sum over pairs of which only those with σ ≠ 0 cost anything.

use super::evaluator::Evaluator;

const UNPLACED: usize = usize::MAX;

/// A (partial) arrangement with its R kept up to date.
#[derive(Debug, Clone)]
pub struct Incremental<'e> {
    eval: &'e Evaluator,
    slot_of: Vec<usize>,
    value: f64,
}

impl<'e> Incremental<'e> {
    /// Nothing placed: R is the constant part (w₃).
    pub fn empty(eval: &'e Evaluator) -> Incremental<'e> {
        Incremental {
            eval,
            slot_of: vec![UNPLACED; eval.n],
            value: eval.base,
        }
    }

    /// Start from an arrangement (`usize::MAX` = unplaced).
    pub fn new(eval: &'e Evaluator, arrangement: &[usize]) -> Incremental<'e> {
        Incremental {
            eval,
            slot_of: arrangement.to_vec(),
            value: eval.reward(arrangement),
        }
    }

    /// R of the placed objects (the full R when all are placed).
    pub fn value(&self) -> f64 {
        self.value
    }

    pub fn slot_of(&self) -> &[usize] {
        &self.slot_of
    }

    pub fn into_arrangement(self) -> Vec<usize> {
        self.slot_of
    }

    /// ΔR of placing unplaced object i at s.
    pub fn delta_insert(&self, i: usize, s: usize) -> f64 {
        self.eval.gain(i, s, &self.slot_of)
    }

    /// ΔR of taking placed object i out.
    pub fn delta_remove(&self, i: usize) -> f64 {
        -self.eval.gain(i, self.slot_of[i], &self.slot_of)
    }

    /// ΔR of moving placed object i to slot t.
    pub fn delta_move(&self, i: usize, t: usize) -> f64 {
        let s = self.slot_of[i];
        let e = self.eval;
        let mut d = e.unary(i, t) - e.unary(i, s);
        for &(j, sigma) in e.partners(i) {
            let u = self.slot_of[j];
            if u != UNPLACED {
                d -= e.pair_sigma(sigma, t, u) - e.pair_sigma(sigma, s, u);
            }
        }
        d
    }

    /// ΔR of exchanging the slots of placed objects i and j (their own pair keeps its
    /// distance).
    pub fn delta_swap(&self, i: usize, j: usize) -> f64 {
        let (si, sj) = (self.slot_of[i], self.slot_of[j]);
        let e = self.eval;
        let mut d = e.unary(i, sj) + e.unary(j, si) - e.unary(i, si) - e.unary(j, sj);
        for &(k, sigma) in e.partners(i) {
            let u = self.slot_of[k];
            if k != j && u != UNPLACED {
                d -= e.pair_sigma(sigma, sj, u) - e.pair_sigma(sigma, si, u);
            }
        }
        for &(k, sigma) in e.partners(j) {
            let u = self.slot_of[k];
            if k != i && u != UNPLACED {
                d -= e.pair_sigma(sigma, si, u) - e.pair_sigma(sigma, sj, u);
            }
        }
        d
    }

    pub fn insert(&mut self, i: usize, s: usize) {
        self.value += self.delta_insert(i, s);
        self.slot_of[i] = s;
    }

    pub fn remove(&mut self, i: usize) {
        self.value += self.delta_remove(i);
        self.slot_of[i] = UNPLACED;
    }

    pub fn move_to(&mut self, i: usize, t: usize) {
        self.value += self.delta_move(i, t);
        self.slot_of[i] = t;
    }

    pub fn swap(&mut self, i: usize, j: usize) {
        self.value += self.delta_swap(i, j);
        self.slot_of.swap(i, j);
    }
}
