//! Explanations: why each object goes where the plan puts it, and why not elsewhere.
//!
//! For a placement of object i in arrangement X, the *runner-up* X' moves i alone to the
//! best (by R) free slot of a different receptacle that the constraints allow (a pin on
//! i itself is ignored there, so a pinned object still gets the numbers of its best
//! unpinned alternative). The margin R(X) − R(X') splits exactly into the weighted
//! construct differences wₖ·(fₖ(X) − fₖ(X')), computed with [`crate::constructs::scores`] on
//! both arrangements. The *primary* construct is the largest of them; a *secondary* one
//! is named when it is close ([`SECONDARY_RATIO`]), and the construct that favoured the
//! alternative most is the trade-off ([`AGAINST_RATIO`]).
//!
//! The wording comes from `prompts/explain.md`; which template and which evidence
//! (usage, accessibility, neighbours, commonsense notes, distances) are computed from
//! the scene's priors in `evidence`. Nothing here does IO.

mod alternative;
mod compare;
mod evidence;
mod placement;
mod runner_up;
pub mod templates;
mod types;

pub use alternative::{at_place, best_alternative, best_alternative_every_slot, position};
pub use compare::argmax;
pub use evidence::{NEXT_TO_DISTANCE, capitalise, is_plural, preposition, usage_words};
pub use placement::{check_arrangement, explain_all, explain_placement, explain_versus};
pub use types::{
    AGAINST_RATIO, Alternative, EPS, ExplainError, Explanation, SECONDARY_RATIO, TEMPLATE_KEYS,
    WEIGHT_TOLERANCE,
};
