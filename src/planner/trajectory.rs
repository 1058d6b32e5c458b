//! The trajectory π*: the ordered pick-and-place steps that turn the initial arrangement
//! into the planned one. Only objects that move appear; steps are ordered so that each
//! target slot is free when the object arrives (a blocked cycle is broken by parking one
//! object in a free slot first).

use super::Plan;
use crate::scene::Scene;
use crate::scene::matching::perfect_matching;

#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    pub object: usize,
    /// Receptacle it is picked from (None: not yet placed anywhere).
    pub from: Option<usize>,
    pub to: usize,
    pub to_slot: usize,
    /// A parking move that breaks a cycle; the object moves again later.
    pub temporary: bool,
}

/// Initial slot per object: objects staying in their receptacle keep their planned slot
/// where possible, the rest are matched inside their initial receptacle.
pub fn initial_slots(scene: &Scene, plan: &Plan) -> Option<Vec<usize>> {
    let init = scene.initial.as_ref()?;
    let n = scene.n_objects();
    let keep: Vec<bool> = (0..n)
        .map(|i| scene.slots[plan.arrangement[i]].receptacle == init[i])
        .collect();
    let reserved: Vec<bool> = {
        let mut r = vec![false; scene.slots.len()];
        for i in (0..n).filter(|&i| keep[i]) {
            r[plan.arrangement[i]] = true;
        }
        r
    };
    let preferred: Vec<Vec<usize>> = (0..n)
        .map(|i| {
            if keep[i] {
                vec![plan.arrangement[i]]
            } else {
                scene.fits[i]
                    .iter()
                    .copied()
                    .filter(|&s| scene.slots[s].receptacle == init[i] && !reserved[s])
                    .collect()
            }
        })
        .collect();
    if let Ok(m) = perfect_matching(&preferred, scene.slots.len()) {
        return Some(m);
    }
    let plain: Vec<Vec<usize>> = (0..n)
        .map(|i| {
            scene.fits[i]
                .iter()
                .copied()
                .filter(|&s| scene.slots[s].receptacle == init[i])
                .collect()
        })
        .collect();
    perfect_matching(&plain, scene.slots.len()).ok()
}

/// Compute π* for a plan.
pub fn trajectory(scene: &Scene, plan: &Plan) -> Vec<Step> {
    let Some(start) = initial_slots(scene, plan) else {
        return plan
            .order
            .iter()
            .map(|&i| Step {
                object: i,
                from: None,
                to: scene.slots[plan.arrangement[i]].receptacle,
                to_slot: plan.arrangement[i],
                temporary: false,
            })
            .collect();
    };
    let mut at = start;
    let mut owner: Vec<Option<usize>> = vec![None; scene.slots.len()];
    for (i, &s) in at.iter().enumerate() {
        owner[s] = Some(i);
    }
    let mut pending: Vec<usize> = plan
        .order
        .iter()
        .copied()
        .filter(|&i| at[i] != plan.arrangement[i])
        .collect();
    let mut steps = Vec::new();
    while !pending.is_empty() {
        let ready = pending
            .iter()
            .position(|&i| owner[plan.arrangement[i]].is_none());
        match ready {
            Some(k) => {
                let i = pending.remove(k);
                let to = plan.arrangement[i];
                steps.push(Step {
                    object: i,
                    from: Some(scene.slots[at[i]].receptacle),
                    to: scene.slots[to].receptacle,
                    to_slot: to,
                    temporary: false,
                });
                owner[at[i]] = None;
                owner[to] = Some(i);
                at[i] = to;
            }
            None => {
                // Every pending target is occupied by another pending object: park one.
                let i = pending[0];
                let park = scene.fits[i].iter().copied().find(|&s| {
                    owner[s].is_none() && !pending.iter().any(|&j| plan.arrangement[j] == s)
                });
                let park =
                    park.or_else(|| scene.fits[i].iter().copied().find(|&s| owner[s].is_none()));
                match park {
                    Some(s) => {
                        steps.push(Step {
                            object: i,
                            from: Some(scene.slots[at[i]].receptacle),
                            to: scene.slots[s].receptacle,
                            to_slot: s,
                            temporary: true,
                        });
                        owner[at[i]] = None;
                        owner[s] = Some(i);
                        at[i] = s;
                    }
                    None => {
                        // No free slot anywhere: the robot holds it while the cycle resolves.
                        let to = plan.arrangement[i];
                        pending.remove(0);
                        steps.push(Step {
                            object: i,
                            from: Some(scene.slots[at[i]].receptacle),
                            to: scene.slots[to].receptacle,
                            to_slot: to,
                            temporary: false,
                        });
                        owner[at[i]] = None;
                        at[i] = to;
                        owner[to] = Some(i);
                    }
                }
            }
        }
    }
    steps
}
