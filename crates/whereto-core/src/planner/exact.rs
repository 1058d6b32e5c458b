//! Exact branch-and-bound over the same action space as MCTS. When the search finishes
//! the returned arrangement is a certified optimum of R over the feasible set.
//!
//! Upper bound at a node (objects placed: P, value so far V):
//!   UB = V + Σ_{j∉P} max_{s free} [U(j,s) − Σ_{i∈P} pen(i,j)] − Σ_{j<k ∉P} pen_min(j,k)
//! where pen_min is the smallest pair penalty over any two distinct allowed slots. Both
//! relaxations (ignoring conflicts between unplaced objects, and minimising each pair
//! independently) can only overestimate R, so pruning on UB ≤ incumbent is safe.

use super::mcts::{MctsConfig, mcts};
use super::{Budget, Plan, PlanStats, PlannerKind, Problem, greedy};
use crate::constructs::pair_penalty;
use std::time::{Duration, Instant};

const UNPLACED: usize = usize::MAX;
const EPS: f64 = 1e-12;

struct Bnb<'p, 'a> {
    p: &'p Problem<'a>,
    slot_of: Vec<usize>,
    occupied: Vec<bool>,
    /// Lower bound on the R-weighted penalty of each unordered pair (N×N).
    pen_min: Vec<f64>,
    best: f64,
    best_arrangement: Vec<usize>,
    nodes: u64,
    deadline: Option<Instant>,
    timed_out: bool,
    scratch: Vec<Vec<(f64, usize)>>,
}

/// Solve exactly (within an optional time limit).
pub fn solve_exact(p: &Problem, time_limit: Option<Duration>) -> Plan {
    let start = Instant::now();
    let n = p.n();
    // Incumbent: the better of greedy and a short MCTS run.
    let g = greedy(p);
    let m = mcts(
        p,
        &MctsConfig {
            budget: Budget::iterations(2000),
            ..MctsConfig::default()
        },
        None,
    );
    let best_arrangement = if m.reward > g.reward {
        m.arrangement
    } else {
        g.arrangement
    };
    let best = p.eval.reward(&best_arrangement);
    let mut b = Bnb {
        p,
        slot_of: vec![UNPLACED; n],
        occupied: vec![false; p.eval.n_slots],
        pen_min: pen_min_table(p),
        best,
        best_arrangement,
        nodes: 0,
        deadline: time_limit.map(|t| start + t),
        timed_out: false,
        scratch: vec![Vec::new(); n + 1],
    };
    b.dfs(0, p.eval.base);
    let stats = PlanStats {
        planner: PlannerKind::Exact,
        seed: None,
        iterations: b.nodes,
        elapsed: start.elapsed(),
        certified: Some(!b.timed_out),
        extraction: None,
        nodes: b.nodes,
        polish: None,
    };
    Plan::new(p, b.best_arrangement, p.order.clone(), stats)
}

fn pen_min_table(p: &Problem) -> Vec<f64> {
    let n = p.n();
    let e = &p.eval;
    let mut t = vec![0.0; n * n];
    for j in 0..n {
        for &k in &e.partners[j] {
            if k <= j {
                continue;
            }
            let sigma = e.sigma[j * n + k];
            let (mut dmin, mut dmax) = (f64::INFINITY, 0.0f64);
            for &s in &p.candidates[j] {
                for &u in &p.candidates[k] {
                    if s != u {
                        let d = e.dist(s, u);
                        dmin = dmin.min(d);
                        dmax = dmax.max(d);
                    }
                }
            }
            let d = if sigma > 0.0 { dmin } else { dmax };
            let v = if d.is_finite() {
                e.pair_coef * pair_penalty(sigma, d)
            } else {
                0.0
            };
            t[j * n + k] = v;
            t[k * n + j] = v;
        }
    }
    t
}

impl Bnb<'_, '_> {
    fn upper_bound_rest(&self, depth: usize) -> f64 {
        let p = self.p;
        let n = p.n();
        let mut ub = 0.0;
        for d in depth..n {
            let j = p.order[d];
            let mut best = f64::NEG_INFINITY;
            for &s in &p.candidates[j] {
                if !self.occupied[s] {
                    best = best.max(p.eval.gain(j, s, &self.slot_of));
                }
            }
            if best == f64::NEG_INFINITY {
                return f64::NEG_INFINITY; // dead end: nothing fits
            }
            ub += best;
            for d2 in d + 1..n {
                ub -= self.pen_min[j * n + p.order[d2]];
            }
        }
        ub
    }

    fn dfs(&mut self, depth: usize, value: f64) {
        if self.timed_out {
            return;
        }
        self.nodes += 1;
        if self.nodes.is_multiple_of(1024) && self.deadline.is_some_and(|t| Instant::now() >= t) {
            self.timed_out = true;
            return;
        }
        let p = self.p;
        let n = p.n();
        if depth == n {
            if value > self.best + EPS {
                self.best = value;
                self.best_arrangement.clone_from(&self.slot_of);
            }
            return;
        }
        if value + self.upper_bound_rest(depth) <= self.best + EPS {
            return;
        }
        let i = p.order[depth];
        let mut options = std::mem::take(&mut self.scratch[depth]);
        options.clear();
        for &s in &p.candidates[i] {
            if !self.occupied[s] {
                options.push((p.eval.gain(i, s, &self.slot_of), s));
            }
        }
        options.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for &(g, s) in &options {
            self.slot_of[i] = s;
            self.occupied[s] = true;
            self.dfs(depth + 1, value + g);
            self.occupied[s] = false;
            self.slot_of[i] = UNPLACED;
            if self.timed_out {
                break;
            }
        }
        self.scratch[depth] = options;
    }
}
