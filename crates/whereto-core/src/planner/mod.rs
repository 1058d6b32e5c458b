//! Planners over the paper's action space: MCTS (UCT, c = 1/√2, horizon T = N), an exact
//! branch-and-bound solver that certifies the optimum, and a greedy baseline.
//!
//! Action space: at depth t the next object in a fixed canonical order (most constrained
//! first) is placed in one of its free, allowed slots. Every complete arrangement is
//! reachable by exactly one action sequence, so the tree has no transpositions; the set
//! of reachable arrangements is exactly the feasible set F of the paper.

pub mod bound;
mod exact;
mod greedy;
pub mod mcts;
mod occupancy;
mod polish;
mod problem;
pub mod trajectory;
mod witness;

pub use bound::Relaxation;
pub use exact::{solve_exact, solve_exact_from};
pub use greedy::{greedy, greedy_until};
pub use mcts::{MctsConfig, mcts, mcts_from};
pub use polish::{Level as PolishLevel, PolishStats, polish, polish_with};
pub use problem::{Constraints, PlanError, Problem};
pub use trajectory::{Step, trajectory};

use crate::constructs::{Scores, scores};
use std::time::Duration;

/// Which planner to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlannerKind {
    Mcts,
    Exact,
    Greedy,
}

impl PlannerKind {
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Mcts => "mcts",
            PlannerKind::Exact => "exact",
            PlannerKind::Greedy => "greedy",
        }
    }
}

/// A search budget: stop at whichever limit comes first. `None` means no limit of that
/// kind (so `Some(u64::MAX)` iterations really is that many); with neither limit, MCTS
/// runs one iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    pub iterations: Option<u64>,
    pub time: Option<Duration>,
}

impl Budget {
    pub fn iterations(n: u64) -> Budget {
        Budget {
            iterations: Some(n),
            time: None,
        }
    }
    pub fn time(d: Duration) -> Budget {
        Budget {
            iterations: None,
            time: Some(d),
        }
    }
}

/// Progress of a long run, reported about every 50 ms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    pub iterations: u64,
    pub elapsed: Duration,
    pub best_reward: f64,
    /// Fraction of the budget used, in [0,1].
    pub fraction: f64,
}

/// What a planner ran and how.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanStats {
    pub planner: PlannerKind,
    pub seed: Option<u64>,
    pub iterations: u64,
    pub elapsed: Duration,
    /// For the exact solver: whether the search finished (the optimum is certified).
    pub certified: Option<bool>,
    /// For MCTS: whether the result came from the mean-reward walk or the best rollout.
    pub extraction: Option<&'static str>,
    /// Nodes in the tree (MCTS) or visited (exact).
    pub nodes: u64,
    /// For MCTS: what the final hill-climbing polish changed (None when disabled).
    pub polish: Option<PolishStats>,
    /// An upper bound on R over every feasible arrangement, when known (see
    /// [`bound`]): the optimum lies in [reward, bound].
    pub bound: Option<f64>,
}

impl PlanStats {
    /// The certified relative gap (bound − R) / bound of a plan with reward `reward`.
    pub fn gap(&self, reward: f64) -> Option<f64> {
        self.bound
            .map(|b| ((b - reward) / b.abs().max(1e-12)).max(0.0))
    }
}

/// A complete, feasible arrangement with its scores.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Slot per object (indexed like `scene.objects`).
    pub arrangement: Vec<usize>,
    /// The order in which the planner placed the objects (π*).
    pub order: Vec<usize>,
    pub scores: Scores,
    pub reward: f64,
    pub stats: PlanStats,
}

impl Plan {
    pub(crate) fn new(
        problem: &Problem,
        arrangement: Vec<usize>,
        order: Vec<usize>,
        stats: PlanStats,
    ) -> Plan {
        let scores = scores(problem.scene, &arrangement);
        let reward = scores.reward(&problem.weights);
        Plan {
            arrangement,
            order,
            scores,
            reward,
            stats,
        }
    }

    /// Receptacle index per object.
    pub fn receptacles(&self, scene: &crate::scene::Scene) -> Vec<usize> {
        self.arrangement
            .iter()
            .map(|&s| scene.slots[s].receptacle)
            .collect()
    }
}

/// Options for [`plan`].
pub struct PlanOptions<'a> {
    pub kind: PlannerKind,
    pub seed: u64,
    pub budget: Budget,
    pub progress: Option<&'a mut dyn FnMut(Progress)>,
}

/// Default MCTS budget: enough to reach the certified optimum on the reference scenes
/// (see `whereto bench`).
pub const DEFAULT_ITERATIONS: u64 = 2000;

/// Run the chosen planner. With a time budget every planner returns within it (the
/// search, its polish and the bound all watch the deadline).
pub fn plan(problem: &Problem, opts: PlanOptions<'_>) -> Plan {
    run(problem, opts, None)
}

/// Plan again from a previous arrangement (e.g. after a re-weight, with
/// [`Problem::with_weights`]): MCTS and the exact solver start from `previous` when it is
/// feasible, so the plan is never worse than it; greedy ignores it.
pub fn replan(problem: &Problem, opts: PlanOptions<'_>, previous: &[usize]) -> Plan {
    run(problem, opts, Some(previous))
}

fn run(problem: &Problem, opts: PlanOptions<'_>, warm: Option<&[usize]>) -> Plan {
    let start = std::time::Instant::now();
    let deadline = opts.budget.time.map(|t| start + t);
    let mut plan = match opts.kind {
        PlannerKind::Mcts => {
            let cfg = MctsConfig {
                seed: opts.seed,
                budget: opts.budget,
                ..MctsConfig::default()
            };
            mcts_from(problem, &cfg, opts.progress, warm)
        }
        PlannerKind::Exact => solve_exact_from(problem, opts.budget.time, warm),
        PlannerKind::Greedy => greedy_until(problem, deadline),
    };
    // The bound with what is left of a time budget (it stops at the deadline and is valid
    // wherever it stops), when the planner has none and time is left.
    let left = opts.budget.time.map(|t| start + t.mul_f64(0.9));
    if plan.stats.bound.is_none() && left.is_none_or(|d| std::time::Instant::now() < d) {
        plan.stats.bound = problem.relaxation(left).map(|r| r.bound);
    }
    plan
}

#[cfg(test)]
mod tests;
