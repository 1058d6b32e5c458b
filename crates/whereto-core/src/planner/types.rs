//! What the planners take and give: which planner, its budget and progress, and the plan
//! with its statistics.

use super::polish::PolishStats;
use super::problem::Problem;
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
    /// Fraction of the budget used, in [0, 1].
    pub fraction: f64,
}

/// What keeping things where they were cost a replan.
#[derive(Debug, Clone, PartialEq)]
pub struct Settled {
    /// Objects left in the receptacle they were in (after the repair) that the fresh plan
    /// would have put in another, each with the receptacle the fresh plan had for it.
    pub kept_objects: Vec<(usize, usize)>,
    /// How much higher the fresh plan scored (≤ [`super::SETTLE_TOLERANCE`]; 0 when it scored
    /// no higher).
    pub given_up: f64,
}

impl Settled {
    /// How many objects were kept where they were.
    pub fn kept(&self) -> usize {
        self.kept_objects.len()
    }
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
    /// [`bound`](super::bound)): the optimum lies in [reward, bound].
    pub bound: Option<f64>,
    /// For a replan: the things it kept where they were although the fresh plan would
    /// have moved them (see `planner::settle`); None when it kept the fresh plan.
    pub settled: Option<Settled>,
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

/// Default MCTS budget: enough to reach the certified optimum on the reference scenes
/// (see `whereto bench`).
pub const DEFAULT_ITERATIONS: u64 = 2000;
