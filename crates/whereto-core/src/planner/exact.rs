//! Exact branch-and-bound over the same action space as MCTS. When the search finishes
//! the returned arrangement is a certified optimum of R over the feasible set; when its
//! time runs out it returns its incumbent and the best upper bound it knows.
//!
//! Upper bound at a node (objects placed: P, value so far V):
//!   UB = V + Σ_{j∉P} max_{s free} [U(j,s) − Σ_{i∈P} pen(i,j)] − Σ_{j<k ∉P} pen_min(j,k)
//! where pen_min is the smallest pair penalty over any two distinct allowed slots. Both
//! relaxations (ignoring conflicts between unplaced objects, and minimising each pair
//! independently) can only overestimate R, so pruning on UB ≤ incumbent is safe.

use super::greedy::greedy_until;
use super::mcts::{MctsConfig, mcts_from};
use super::occupancy::Occupancy;
use super::problem::Problem;
use super::types::{Budget, Plan, PlanStats, PlannerKind};
use crate::constructs::pair_penalty;
use std::time::{Duration, Instant};

const UNPLACED: usize = usize::MAX;
const EPS: f64 = 1e-12;
/// Above this many objects the pair bounds are kept per partner, not in an N×N table.
const DENSE_MAX: usize = 200;
/// Largest Σ over pairs of |slots(j)|·|slots(k)| for exact pair minima.
const PEN_MIN_WORK: usize = 5_000_000;

struct Bnb<'p, 'a> {
    p: &'p Problem<'a>,
    slot_of: Vec<usize>,
    occ: Occupancy,
    /// Lower bound on the R-weighted penalty of each unordered pair.
    pen_min: PenMin,
    /// Position of each object in the placement order.
    rank: Vec<usize>,
    best: f64,
    best_arrangement: Vec<usize>,
    nodes: u64,
    deadline: Option<Instant>,
    check_every: u64,
    timed_out: bool,
    scratch: Vec<Vec<(f64, usize)>>,
}

enum PenMin {
    /// N × N (small problems; the historical summation order).
    Dense(Vec<f64>),
    /// Aligned with `eval.partners(i)`.
    Sparse(Vec<Vec<f64>>),
}

/// Solve exactly (within an optional time limit).
pub fn solve_exact(p: &Problem, time_limit: Option<Duration>) -> Plan {
    solve_exact_from(p, time_limit, None)
}

/// [`solve_exact`] that also takes `warm` (a feasible arrangement, e.g. the previous plan)
/// as a candidate incumbent.
pub fn solve_exact_from(p: &Problem, time_limit: Option<Duration>, warm: Option<&[usize]>) -> Plan {
    let start = Instant::now();
    let n = p.n();
    let at = |f: f64| time_limit.map(|t| start + t.mul_f64(f));
    // Incumbent: the better of greedy and a short MCTS run (each with a share of the time).
    let g = greedy_until(p, at(0.15));
    let m = mcts_from(
        p,
        &MctsConfig {
            budget: Budget {
                iterations: Some(2000),
                time: time_limit.map(|t| t.mul_f64(0.35)),
            },
            ..MctsConfig::default()
        },
        None,
        warm,
    );
    let best_arrangement = if m.reward > g.reward {
        m.arrangement
    } else {
        g.arrangement
    };
    let best = p.eval.reward(&best_arrangement);
    let n_slots = p.eval.n_slots;
    let mut rank = vec![0; n];
    for (d, &i) in p.order.iter().enumerate() {
        rank[i] = d;
    }
    let mut b = Bnb {
        p,
        slot_of: vec![UNPLACED; n],
        occ: Occupancy::new(p.layout(), n_slots),
        pen_min: pen_min_table(p),
        rank,
        best,
        best_arrangement,
        nodes: 0,
        deadline: at(0.97),
        check_every: if n * n_slots > 5_000 { 1 } else { 1024 },
        timed_out: false,
        scratch: vec![Vec::new(); n + 1],
    };
    // One node's bound costs about Σ|allowed slots|·(1 + partners) steps: with less time
    // left than a few of those, the search cannot get anywhere; skip it.
    let node_cost = Duration::from_nanos(
        2 * p
            .candidates
            .iter()
            .enumerate()
            .map(|(i, c)| (c.len() * (1 + p.eval.degree(i))) as u64)
            .sum::<u64>(),
    );
    if b.deadline
        .is_some_and(|d| Instant::now() + 4 * node_cost > d)
    {
        b.timed_out = true;
    } else {
        b.dfs(0, p.eval.base);
    }
    let certified = !b.timed_out;
    let bound = if certified {
        b.best
    } else {
        // The root bound and the relaxation, whichever is tighter (both valid).
        // (With the rest of the time, when one node's bound fits in it.)
        b.deadline = at(0.97);
        let fits = b.deadline.is_none_or(|d| Instant::now() + node_cost < d);
        let root = if fits {
            b.upper_bound_rest_clean(0)
                .map_or(f64::INFINITY, |u| p.eval.base + u)
        } else {
            f64::INFINITY
        };
        let relaxed = p.relaxation(at(0.9)).map_or(f64::INFINITY, |r| r.bound);
        if root.is_finite() {
            root.min(relaxed)
        } else {
            relaxed
        }
    };
    let stats = PlanStats {
        planner: PlannerKind::Exact,
        seed: None,
        iterations: b.nodes,
        elapsed: start.elapsed(),
        certified: Some(certified),
        extraction: None,
        nodes: b.nodes,
        polish: None,
        settled: None,
        bound: bound.is_finite().then_some(bound),
    };
    Plan::new(p, b.best_arrangement, p.order.clone(), stats)
}

fn pen_min_table(p: &Problem) -> PenMin {
    let n = p.n();
    let e = &p.eval;
    let work: usize = (0..n)
        .flat_map(|j| {
            e.partners(j)
                .iter()
                .filter(move |x| x.0 > j)
                .map(move |&(k, _)| p.candidates[j].len() * p.candidates[k].len())
        })
        .fold(0usize, |a, b| a.saturating_add(b));
    let exact = work <= PEN_MIN_WORK;
    let value = |j: usize, k: usize, sigma: f64| -> f64 {
        if !exact {
            return 0.0; // trivially valid
        }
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
        if d.is_finite() {
            e.pair_coef * pair_penalty(sigma, d)
        } else {
            0.0
        }
    };
    if n <= DENSE_MAX {
        let mut t = vec![0.0; n * n];
        for j in 0..n {
            for &(k, sigma) in e.partners(j) {
                if k <= j {
                    continue;
                }
                let v = value(j, k, sigma);
                t[j * n + k] = v;
                t[k * n + j] = v;
            }
        }
        PenMin::Dense(t)
    } else {
        let mut rows: Vec<Vec<f64>> = (0..n).map(|j| vec![0.0; e.degree(j)]).collect();
        for j in 0..n {
            for (a, &(k, sigma)) in e.partners(j).iter().enumerate() {
                if k > j {
                    let v = value(j, k, sigma);
                    rows[j][a] = v;
                    if let Some(b) = e.partners(k).iter().position(|x| x.0 == j) {
                        rows[k][b] = v;
                    }
                }
            }
        }
        PenMin::Sparse(rows)
    }
}

impl Bnb<'_, '_> {
    /// The bound of the objects from `depth` on; `None` when the deadline passed while it
    /// was computed (large problems check it every 32 objects).
    fn upper_bound_rest(&self, depth: usize) -> Option<f64> {
        let p = self.p;
        let n = p.n();
        let mut ub = 0.0;
        for d in depth..n {
            if self.check_every == 1
                && d % 32 == 31
                && self.deadline.is_some_and(|t| Instant::now() >= t)
            {
                return None;
            }
            let j = p.order[d];
            let mut best = f64::NEG_INFINITY;
            for &s in &p.candidates[j] {
                if self.occ.is_free(s) {
                    best = best.max(p.eval.gain(j, s, &self.slot_of));
                }
            }
            if best == f64::NEG_INFINITY {
                return Some(f64::NEG_INFINITY); // dead end: nothing fits
            }
            ub += best;
            match &self.pen_min {
                PenMin::Dense(t) => {
                    for d2 in d + 1..n {
                        ub -= t[j * n + p.order[d2]];
                    }
                }
                PenMin::Sparse(rows) => {
                    for (a, &(k, _)) in p.eval.partners(j).iter().enumerate() {
                        if self.rank[k] > d {
                            ub -= rows[j][a];
                        }
                    }
                }
            }
        }
        Some(ub)
    }

    /// The bound of the rest from a clean state (nothing placed).
    fn upper_bound_rest_clean(&mut self, depth: usize) -> Option<f64> {
        for s in self.slot_of.iter_mut() {
            *s = UNPLACED;
        }
        self.occ = Occupancy::new(self.p.layout(), self.p.eval.n_slots);
        self.upper_bound_rest(depth)
    }

    fn dfs(&mut self, depth: usize, value: f64) {
        if self.timed_out {
            return;
        }
        self.nodes += 1;
        if self.nodes.is_multiple_of(self.check_every)
            && self.deadline.is_some_and(|t| Instant::now() >= t)
        {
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
        let Some(ub) = self.upper_bound_rest(depth) else {
            self.timed_out = true;
            return;
        };
        if value + ub <= self.best + EPS {
            return;
        }
        let i = p.order[depth];
        let mut options = std::mem::take(&mut self.scratch[depth]);
        options.clear();
        for &s in &p.candidates[i] {
            if self.occ.is_free(s) {
                options.push((p.eval.gain(i, s, &self.slot_of), s));
            }
        }
        options.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for &(g, s) in &options {
            self.slot_of[i] = s;
            self.occ.occupy(p.layout(), s, i);
            self.dfs(depth + 1, value + g);
            self.occ.release(p.layout(), s);
            self.slot_of[i] = UNPLACED;
            if self.timed_out {
                break;
            }
        }
        self.scratch[depth] = options;
    }
}
