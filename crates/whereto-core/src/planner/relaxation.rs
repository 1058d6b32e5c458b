//! The relaxation's result: an upper bound on R and the prices behind it (computed by
//! [`super::bound`], kept by the problem).

use std::time::Duration;

/// An upper bound on R and the prices behind it.
#[derive(Debug, Clone)]
pub struct Relaxation {
    /// Upper bound on R over every feasible arrangement.
    pub bound: f64,
    /// The bound without prices (each object at its own best slot).
    pub bound_unpriced: f64,
    /// Price of each slot (the sum of its cells' prices), in R units.
    pub prices: Vec<f64>,
    /// The auction's assignment when it placed every object (a feasible arrangement).
    pub assignment: Option<Vec<usize>>,
    /// Whether the auction reached its final ε (otherwise the deadline stopped it).
    pub converged: bool,
    pub phases: u32,
    pub elapsed: Duration,
}
