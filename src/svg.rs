//! The SVG picture of a session's plan ([`whereto_core::picture::svg`] draws it; this
//! gathers what it shows from a [`Session`] and a [`PlanOutcome`]).

use crate::picture::{Picture, svg};
use crate::session::{PlanOutcome, Session};

/// The last replan's moves: where every object was before (a slot per object) and which
/// objects changed receptacle.
#[derive(Debug, Clone, Copy)]
pub struct Moves<'a> {
    pub previous: &'a [usize],
    pub moved: &'a [usize],
}

/// The SVG document of `outcome`, planned in `session` (moves, if given, drawn as arrows).
pub fn plan_svg(session: &Session, outcome: &PlanOutcome, moves: Option<Moves>) -> String {
    let scene = session.scene();
    let plan = &outcome.plan;
    let mut picture = Picture::new(scene, &plan.arrangement);
    if let Some(m) = moves {
        picture = picture.with_moves(scene, m.previous, m.moved);
    }
    svg::render(&svg::SvgPlan {
        scene,
        picture: &picture,
        weights: &session.weights(),
        scores: plan.scores.0,
        reward: plan.reward,
        explanations: &outcome.explanations,
        person: session.user.as_deref(),
    })
}
