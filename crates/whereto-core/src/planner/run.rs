//! Running the chosen planner (and the bound with what is left of its budget).

use super::exact::solve_exact_from;
use super::greedy::greedy_until;
use super::mcts::{MctsConfig, mcts_from};
use super::problem::Problem;
use super::types::{Budget, Plan, PlannerKind, Progress};

/// Options for [`plan`].
pub struct PlanOptions<'a> {
    pub kind: PlannerKind,
    pub seed: u64,
    pub budget: Budget,
    pub progress: Option<&'a mut dyn FnMut(Progress)>,
}

/// Run the chosen planner. With a time budget every planner returns within it (the
/// search, its polish and the bound all watch the deadline).
pub fn plan(problem: &Problem, opts: PlanOptions<'_>) -> Plan {
    run(problem, opts, None)
}

/// Plan again from a previous arrangement (e.g. after a re-weight, with
/// [`Problem::with_weights`], or a pin): `previous` is made feasible with as few changes
/// as possible, MCTS and the exact solver start from it (greedy plans afresh), and the
/// result is the planner's unless keeping things where they were costs at most
/// [`super::SETTLE_TOLERANCE`] of R (`planner::settle`). Never worse than `previous`
/// when `previous` is feasible.
pub fn replan(problem: &Problem, opts: PlanOptions<'_>, previous: &[usize]) -> Plan {
    run(problem, opts, Some(previous))
}

fn run(problem: &Problem, opts: PlanOptions<'_>, warm: Option<&[usize]>) -> Plan {
    let start = std::time::Instant::now();
    let deadline = opts.budget.time.map(|t| start + t);
    let warm = warm.map(|w| super::settle::repair(problem, w));
    let warm_ref = warm.as_deref();
    let mut plan = match opts.kind {
        PlannerKind::Mcts => {
            let cfg = MctsConfig {
                seed: opts.seed,
                budget: opts.budget,
                ..MctsConfig::default()
            };
            mcts_from(problem, &cfg, opts.progress, warm_ref)
        }
        PlannerKind::Exact => solve_exact_from(problem, opts.budget.time, warm_ref),
        PlannerKind::Greedy => greedy_until(problem, deadline),
    };
    if let Some(stay) = warm {
        plan = super::settle::settle(problem, plan, stay, deadline);
    }
    // The bound with what is left of a time budget (it stops at the deadline and is valid
    // wherever it stops), when the planner has none and time is left.
    let left = opts.budget.time.map(|t| start + t.mul_f64(0.9));
    if plan.stats.bound.is_none() && left.is_none_or(|d| std::time::Instant::now() < d) {
        plan.stats.bound = problem.relaxation(left).map(|r| r.bound);
    }
    plan
}
