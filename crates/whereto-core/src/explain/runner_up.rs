//! The best slot by R among an object's candidate slots, everything else fixed — exact,
//! but without reading every slot of a whole home.
//!
//! An explanation compares a placement with its runner-up, the best free slot of
//! another receptacle. Read slot by slot, that is every fitting slot times the object's
//! σ partners, for every object: at 1,000 objects in 40 receptacles, about 60 % of a
//! greedy plan's time went there. Within one receptacle f2 and f4 do not change, and f1
//! and each f3 pair penalty are monotone in a distance, so the box around a
//! receptacle's candidate slots bounds the object's local reward there from above
//! (the nearest point of the box to v* for f1; for each partner, the nearest point for
//! an attraction and the farthest corner for a repulsion). Receptacles are read in the
//! order of their bounds, and one whose bound is below the best slot found so far is not
//! read at all. The answer is the one reading every slot gives, first slot (in the
//! candidates' order) on ties.

use crate::constructs::{Box3, Weights, pair_penalty};
use crate::scene::Scene;
use nalgebra::Vector3;

/// The change in R (up to a constant) of object `object` at slot `s`, others fixed:
/// its unary terms plus its full share of the f3 pair penalties.
pub(super) fn local_reward(
    scene: &Scene,
    w: &[f64; 4],
    arrangement: &[usize],
    object: usize,
    s: usize,
) -> f64 {
    let slot = &scene.slots[s];
    let f1 = scene.objects[object].spatial_term(&slot.position);
    combine(
        scene,
        w,
        arrangement,
        object,
        slot.receptacle,
        f1,
        |sigma, q| pair_penalty(sigma, (slot.position - q).norm()),
    )
}

/// An upper bound on [`local_reward`] over the slots inside `b` of receptacle `r`.
fn bound(
    scene: &Scene,
    w: &[f64; 4],
    arrangement: &[usize],
    object: usize,
    r: usize,
    b: &Box3,
) -> f64 {
    let f1 = match &scene.objects[object].spatial_prior {
        Some(prior) => 1.0 / (1.0 + b.nearest(prior)),
        None => crate::constructs::NEUTRAL_SPATIAL,
    };
    combine(scene, w, arrangement, object, r, f1, |sigma, q| {
        b.least_penalty(sigma, q)
    })
}

/// The object's weighted unary terms in receptacle `r` with f1 = `f1`, less its share of
/// the pairs, each priced by `penalty(σ, where the partner is)`.
fn combine(
    scene: &Scene,
    w: &[f64; 4],
    arrangement: &[usize],
    object: usize,
    r: usize,
    f1: f64,
    penalty: impl Fn(f64, &Vector3<f64>) -> f64,
) -> f64 {
    let n = scene.n_objects() as f64;
    let o = &scene.objects[object];
    let f2 = crate::constructs::habitual_term(
        o.usage,
        scene.usage_max(),
        scene.receptacles[r].accessibility,
    );
    let f4 = scene.commonsense_score(object, r);
    let mut pen = 0.0;
    if n >= 2.0 {
        for &(j, sigma) in scene.partners(object) {
            pen += penalty(sigma, &scene.slots[arrangement[j]].position);
        }
        pen *= 2.0 / (n * (n - 1.0));
    }
    (w[0] * f1 + w[1] * f2 + w[3] * f4) / n - w[2] * pen
}

/// A candidate slot: (its receptacle, its place in the candidates' order, the slot).
type Candidate = (usize, usize, usize);

/// The best slot by R among `candidates` (first on ties), or `None` when there are none.
pub(super) fn best_by_reward(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    candidates: impl Iterator<Item = usize>,
) -> Option<usize> {
    let w = weights.as_array();
    // (receptacle, order among the candidates, slot), grouped by receptacle.
    let mut cands: Vec<Candidate> = candidates
        .enumerate()
        .map(|(k, s)| (scene.slots[s].receptacle, k, s))
        .collect();
    cands.sort_unstable();
    let mut groups: Vec<(f64, &[Candidate])> = cands
        .chunk_by(|a, b| a.0 == b.0)
        .map(|g| {
            let b = Box3::around(g.iter().map(|&(_, _, s)| scene.slots[s].position));
            (bound(scene, &w, arrangement, object, g[0].0, &b), g)
        })
        .collect();
    groups.sort_by(|a, b| b.0.total_cmp(&a.0));
    // (reward, order, slot)
    let mut best: Option<(f64, usize, usize)> = None;
    for (ub, g) in groups {
        if let Some((r, _, _)) = best {
            // A margin for rounding: the bound and the reward sum the same terms in a
            // different order.
            if ub + 1e-9 * (1.0 + r.abs()) < r {
                break;
            }
        }
        for &(_, k, s) in g {
            let r = local_reward(scene, &w, arrangement, object, s);
            let better = match best {
                None => true,
                Some((b, bk, _)) => r > b || (r == b && k < bk),
            };
            if better {
                best = Some((r, k, s));
            }
        }
    }
    best.map(|(_, _, s)| s)
}

/// The same answer as [`best_by_reward`], reading every slot (what the bounded search
/// must agree with; `whereto bench` times both).
pub(super) fn best_by_reward_every_slot(
    scene: &Scene,
    weights: &Weights,
    arrangement: &[usize],
    object: usize,
    candidates: impl Iterator<Item = usize>,
) -> Option<usize> {
    let w = weights.as_array();
    let mut best: Option<(usize, f64)> = None;
    for s in candidates {
        let r = local_reward(scene, &w, arrangement, object, s);
        if best.is_none_or(|(_, b)| r > b) {
            best = Some((s, r));
        }
    }
    best.map(|(s, _)| s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_bounded_search_finds_what_reading_every_slot_finds() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut checked = 0;
        for id in ["kitchen", "living_room"] {
            let scene = crate::scene::loaded_reference(id);
            for trial in 0..60 {
                let mut raw = [0.0; 4];
                for x in &mut raw {
                    *x = rng.random_range(0.01..1.0);
                }
                let weights = Weights::new(raw).expect("weights");
                // A random feasible arrangement: each object to a random free fitting slot.
                let mut arrangement = vec![usize::MAX; scene.n_objects()];
                let mut used = vec![false; scene.cells.len()];
                for (i, at) in arrangement.iter_mut().enumerate() {
                    let free: Vec<usize> = scene.fits[i]
                        .iter()
                        .copied()
                        .filter(|&s| scene.slots[s].cells.iter().all(|&c| !used[c]))
                        .collect();
                    let s = free[rng.random_range(0..free.len())];
                    for &c in &scene.slots[s].cells {
                        used[c] = true;
                    }
                    *at = s;
                }
                for object in 0..scene.n_objects() {
                    // Every fitting slot, in the scene's order (the search does not
                    // care whether a slot is free; the callers filter).
                    let cands: Vec<usize> = scene.fits[object]
                        .iter()
                        .copied()
                        .filter(|&s| trial % 2 == 0 || s % 3 != 0)
                        .collect();
                    let fast = best_by_reward(
                        &scene,
                        &weights,
                        &arrangement,
                        object,
                        cands.iter().copied(),
                    );
                    assert_eq!(
                        fast,
                        best_by_reward_every_slot(
                            &scene,
                            &weights,
                            &arrangement,
                            object,
                            cands.iter().copied()
                        ),
                        "{id}, trial {trial}, object {object}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{checked}");
        assert_eq!(
            best_by_reward(
                &crate::scene::loaded_reference("kitchen"),
                &Weights::new([0.25; 4]).expect("weights"),
                &[],
                0,
                std::iter::empty()
            ),
            None
        );
    }
}
