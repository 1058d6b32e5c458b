//! The paper's four construct scores f1–f4 (section 3.3), the weighted reward
//! R = Σ wₖ fₖ, and the per-object decomposition explanations stand on.
//!
//! An arrangement is one slot index per object (see [`crate::scene`]); the placement
//! position vᵢ is that slot's centre on its surface.

mod evaluator;
mod incremental;
mod score;
pub(crate) mod terms;
mod weights;

pub use evaluator::{Evaluator, Floors};
pub use incremental::Incremental;
pub use score::{Arrangement, Decomposed, Scores, decompose, reward, scores};
pub use terms::{Box3, NEUTRAL_SPATIAL, habitual_term, pair_penalty, spatial_term};
pub use weights::{Construct, Weights, WeightsError};

#[cfg(test)]
mod tests;
