//! Explaining placements: "why here?" against the runner-up, and "why not there?"
//! against a named receptacle.

use super::alternative::{at_place, best_alternative, position, versus_alternative};
use super::compare::{Comparison, compare};
use super::evidence::{self, is_plural};
use super::types::{Alternative, ExplainError, Explanation};
use crate::constructs::{Decomposed, Weights};
use crate::planner::Constraints;
use crate::scene::Scene;

/// Check that an arrangement places every object of the scene in an existing slot.
pub fn check_arrangement(scene: &Scene, arrangement: &[usize]) -> Result<(), ExplainError> {
    if arrangement.len() != scene.n_objects() {
        return Err(ExplainError::BadArrangement(format!(
            "{} placements for {} objects",
            arrangement.len(),
            scene.n_objects()
        )));
    }
    if let Some(&s) = arrangement.iter().find(|&&s| s >= scene.slots.len()) {
        return Err(ExplainError::BadArrangement(format!(
            "slot {s} does not exist (the scene has {})",
            scene.slots.len()
        )));
    }
    Ok(())
}

/// Explain every placement of an arrangement (see [`explain_placement`]).
///
/// # Panics
/// If the arrangement does not fit the scene (use [`check_arrangement`] on untrusted input).
pub fn explain_all(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    constraints: &Constraints,
) -> Vec<Explanation> {
    let base = Decomposed::of(scene, arrangement);
    (0..scene.n_objects())
        .map(|i| explain_with(scene, weights, &base, arrangement, i, constraints))
        .collect()
}

/// "Why here?": explain object `object`'s placement against its runner-up — the best (by
/// R) free slot of another receptacle the constraints allow, everything else fixed.
///
/// # Panics
/// If the arrangement does not fit the scene or `object` is out of range (use
/// [`check_arrangement`] on untrusted input).
pub fn explain_placement(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    constraints: &Constraints,
) -> Explanation {
    let base = Decomposed::of(scene, arrangement);
    explain_with(scene, weights, &base, arrangement, object, constraints)
}

/// [`explain_placement`] with the arrangement already decomposed.
fn explain_with(
    scene: &Scene,
    weights: &Weights,
    base: &Decomposed,
    arrangement: &[usize],
    object: usize,
    constraints: &Constraints,
) -> Explanation {
    let slot = arrangement[object];
    let receptacle = scene.slots[slot].receptacle;
    let pinned = constraints.pinned(object) == Some(receptacle);
    let alternative = best_alternative(scene, weights, arrangement, object, constraints);
    let cmp = match &alternative {
        Some(alt) => compare(scene, weights, base, arrangement, object, alt),
        None => Comparison::none(base, weights, arrangement, object),
    };
    let banned = |r: usize| constraints.banned(object, r);
    let words = evidence::placement_text(
        scene,
        arrangement,
        object,
        alternative.as_ref(),
        &cmp,
        pinned,
        &banned,
    );
    finish(scene, arrangement, object, alternative, cmp, words, pinned)
}

/// "Why not there?": the same decomposition against the best slot of `receptacle` for
/// the object (a free one if any; otherwise swapping with the occupant of the best slot
/// whose occupant fits where the object is now).
pub fn explain_versus(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    receptacle: usize,
    constraints: &Constraints,
) -> Result<Explanation, ExplainError> {
    check_arrangement(scene, arrangement)?;
    if object >= scene.n_objects() {
        return Err(ExplainError::NoSuchObject(object));
    }
    if receptacle >= scene.n_receptacles() {
        return Err(ExplainError::NoSuchReceptacle(receptacle));
    }
    let slot = arrangement[object];
    let current = scene.slots[slot].receptacle;
    if current == receptacle {
        return Err(ExplainError::AlreadyThere {
            object: scene.objects[object].name.clone(),
            receptacle: scene.receptacles[receptacle].name.clone(),
            at: at_place(scene, receptacle),
            plural: is_plural(&scene.objects[object]),
        });
    }
    let alt = versus_alternative(scene, weights, arrangement, object, receptacle)?;
    let pinned = constraints.pinned(object) == Some(current);
    let banned = constraints.banned(object, receptacle);
    let base = Decomposed::of(scene, arrangement);
    let cmp = compare(scene, weights, &base, arrangement, object, &alt);
    let words = evidence::versus_text(scene, arrangement, object, &alt, &cmp, pinned, banned);
    Ok(finish(
        scene,
        arrangement,
        object,
        Some(alt),
        cmp,
        words,
        pinned,
    ))
}

fn finish(
    scene: &Scene,
    arrangement: &[usize],
    object: usize,
    runner_up: Option<Alternative>,
    cmp: Comparison,
    words: evidence::Words,
    pinned: bool,
) -> Explanation {
    let slot = arrangement[object];
    Explanation {
        object,
        receptacle: scene.slots[slot].receptacle,
        slot,
        position: position(scene, slot),
        runner_up,
        contributions: cmp.contributions,
        margin: cmp.margin,
        primary: cmp.primary,
        secondary: cmp.secondary,
        against: cmp.against,
        evidence: crate::text::sanitize(&words.evidence),
        text: crate::text::sanitize(&words.text),
        pinned,
    }
}
