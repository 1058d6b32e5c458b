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
mod relaxation;
mod run;
mod settle;
mod swap_bound;
pub mod trajectory;
mod types;
mod witness;

pub use bound::Relaxation;
pub use exact::{solve_exact, solve_exact_from};
pub use greedy::{greedy, greedy_until};
pub use mcts::{MctsConfig, mcts, mcts_from};
pub use polish::{Level as PolishLevel, PolishStats, polish, polish_with};
pub use problem::{Constraints, PlanError, Problem};
pub use run::{PlanOptions, plan, replan};
pub use settle::SETTLE_TOLERANCE;
pub use trajectory::{Step, trajectory};
pub use types::{Budget, DEFAULT_ITERATIONS, Plan, PlanStats, PlannerKind, Progress, Settled};

#[cfg(test)]
mod tests;
