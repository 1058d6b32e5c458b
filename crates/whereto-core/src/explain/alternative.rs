//! The alternative an explanation compares against: the runner-up of a placement, or
//! the best placement of the object in a named receptacle (a free slot, else a swap).

use super::compare::apply;
use super::evidence::{is_plural, preposition};
use super::runner_up::{best_by_reward, best_by_reward_every_slot};
use super::types::{Alternative, ExplainError};
use crate::constructs::{Weights, scores};
use crate::planner::Constraints;
use crate::scene::Scene;

/// A slot's placement point as an array.
pub fn position(scene: &Scene, slot: usize) -> [f64; 3] {
    let p = &scene.slots[slot].position;
    [p.x, p.y, p.z]
}

/// Free slots the object fits, outside receptacle `exclude`, passing `keep`.
fn free_slots<'a>(
    scene: &'a Scene,
    arrangement: &'a [usize],
    object: usize,
    keep: impl Fn(usize) -> bool + 'a,
) -> impl Iterator<Item = usize> + 'a {
    // Free: no cell of the slot is taken by another object.
    let mut taken = vec![false; scene.cells.len()];
    for (j, &s) in arrangement.iter().enumerate() {
        if j != object {
            for &c in &scene.slots[s].cells {
                taken[c] = true;
            }
        }
    }
    scene.fits[object].iter().copied().filter(move |s| {
        scene.slots[*s].cells.iter().all(|&c| !taken[c]) && keep(scene.slots[*s].receptacle)
    })
}

fn alternative_at(scene: &Scene, slot: usize, swap_with: Option<usize>) -> Alternative {
    Alternative {
        receptacle: scene.slots[slot].receptacle,
        slot,
        position: position(scene, slot),
        swap_with,
    }
}

/// The runner-up of a placement: best free, allowed slot in another receptacle (the
/// object's own pin is ignored; its bans are not).
pub fn best_alternative(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    constraints: &Constraints,
) -> Option<Alternative> {
    runner_up(
        scene,
        weights,
        arrangement,
        object,
        constraints,
        best_by_reward,
    )
}

/// [`best_alternative`], reading every slot instead of bounding whole receptacles
/// (`explain::runner_up`): the same answer, for `whereto bench` to time beside it.
#[doc(hidden)]
pub fn best_alternative_every_slot(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    constraints: &Constraints,
) -> Option<Alternative> {
    let every = best_by_reward_every_slot;
    runner_up(scene, weights, arrangement, object, constraints, every)
}

/// The free, allowed slots of other receptacles, and the best of them by `best`.
fn runner_up<'a>(
    scene: &'a Scene,
    weights: &Weights,
    arrangement: &'a [usize],
    object: usize,
    constraints: &'a Constraints,
    best: impl FnOnce(&Scene, &Weights, &[usize], usize, Candidates<'a>) -> Option<usize>,
) -> Option<Alternative> {
    let current = scene.slots[arrangement[object]].receptacle;
    let keep = move |r: usize| r != current && !constraints.banned(object, r);
    let candidates = free_slots(scene, arrangement, object, keep);
    best(scene, weights, arrangement, object, Box::new(candidates))
        .map(|s| alternative_at(scene, s, None))
}

/// The candidate slots of a runner-up search.
type Candidates<'a> = Box<dyn Iterator<Item = usize> + 'a>;

/// The best placement of the object in `receptacle`: a free slot, else a swap.
pub(super) fn versus_alternative(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    receptacle: usize,
) -> Result<Alternative, ExplainError> {
    let fitting: Vec<usize> = scene.fits[object]
        .iter()
        .copied()
        .filter(|&s| scene.slots[s].receptacle == receptacle)
        .collect();
    if fitting.is_empty() {
        return Err(ExplainError::DoesNotFit {
            object: scene.objects[object].name.clone(),
            receptacle: scene.receptacles[receptacle].name.clone(),
            at: at_place(scene, receptacle),
            why: why_not_fit(scene, object, receptacle),
        });
    }
    let free = free_slots(scene, arrangement, object, move |r| r == receptacle);
    if let Some(s) = best_by_reward(scene, weights, arrangement, object, free) {
        return Ok(alternative_at(scene, s, None));
    }
    best_swap(scene, weights, arrangement, object, &fitting).ok_or_else(|| ExplainError::NoRoom {
        object: scene.objects[object].name.clone(),
        receptacle: scene.receptacles[receptacle].name.clone(),
        at: at_place(scene, receptacle),
        plural: is_plural(&scene.objects[object]),
    })
}

/// The best swap with an occupant of one of `fitting` that fits the object's slot.
fn best_swap(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    fitting: &[usize],
) -> Option<Alternative> {
    let here = arrangement[object];
    let mut best: Option<(Alternative, f64)> = None;
    for &s in fitting {
        let Some(occupant) = arrangement.iter().position(|&t| t == s) else {
            continue;
        };
        if !scene.fits[occupant].contains(&here) {
            continue;
        }
        let alt = alternative_at(scene, s, Some(occupant));
        let r = scores(scene, &apply(arrangement, object, &alt)).reward(weights);
        if best.as_ref().is_none_or(|(_, b)| r > *b) {
            best = Some((alt, r));
        }
    }
    best.map(|(a, _)| a)
}

/// "in the drawers", "on the countertop": a receptacle with its preposition.
pub fn at_place(scene: &Scene, receptacle: usize) -> String {
    let r = &scene.receptacles[receptacle];
    format!("{} the {}", preposition(r), r.name)
}

/// Why an object fits no slot of a receptacle: too tall, or too big.
fn why_not_fit(scene: &Scene, object: usize, receptacle: usize) -> String {
    let it_is = if is_plural(&scene.objects[object]) {
        "they are"
    } else {
        "it is"
    };
    let o = &scene.objects[object];
    let [w, d, _] = o.size;
    let rec = &scene.receptacles[receptacle];
    // The shapes it can take: as it is, and folded (soft goods).
    let shapes: Vec<[f64; 3]> = std::iter::once(o.size).chain(o.folded).collect();
    // The lowest height among the shapes whose footprint fits some spot there.
    let lowest = shapes
        .iter()
        .filter(|&&size| {
            scene.slots.iter().any(|s| {
                s.receptacle == receptacle && crate::scene::orientation(size, s.cell).is_some()
            })
        })
        .map(|size| size[2])
        .fold(None, |acc: Option<f64>, h| {
            Some(acc.map_or(h, |a| a.min(h)))
        });
    let Some(h) = lowest else {
        return format!("{it_is} too big ({w:.2} × {d:.2} m) for any spot there");
    };
    let room = scene
        .slots
        .iter()
        .filter(|s| s.receptacle == receptacle)
        .filter_map(|s| rec.surfaces[s.surface].clearance)
        .fold(0.0, f64::max);
    let folded = if o.folded.is_some() {
        ", even folded"
    } else {
        ""
    };
    format!("{it_is} too tall ({h:.2} m{folded}; there is {room:.2} m of room)")
}
