//! The trajectory π*: the ordered pick-and-place steps that turn the initial arrangement
//! into the planned one. Only objects that move appear; steps are ordered so that each
//! target slot is free when the object arrives (a blocked cycle is broken by parking one
//! object in a free slot first). "Free" is about cells: a slot is free for an object when
//! no other object holds any of its cells.

use super::types::Plan;
use crate::scene::Scene;
use crate::scene::matching::{ARRANGE_NODES, Arranged, arrange, perfect_matching};

#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    pub object: usize,
    /// Receptacle it is picked from (None: not yet placed anywhere).
    pub from: Option<usize>,
    pub to: usize,
    pub to_slot: usize,
    /// A parking move that breaks a cycle; the object moves again later.
    pub temporary: bool,
    /// The object was picked up earlier and held while the others moved (a full room).
    pub held: bool,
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
        let mut r = vec![false; scene.cells.len()];
        for i in (0..n).filter(|&i| keep[i]) {
            for &c in &scene.slots[plan.arrangement[i]].cells {
                r[c] = true;
            }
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
                    .filter(|&s| {
                        scene.slots[s].receptacle == init[i]
                            && scene.slots[s].cells.iter().all(|&c| !reserved[c])
                    })
                    .collect()
            }
        })
        .collect();
    if let Some(m) = complete(scene, &preferred) {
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
    complete(scene, &plain)
}

/// A slot per object from its candidates, no two sharing a cell: bipartite matching when
/// every candidate is one cell, the block search otherwise.
fn complete(scene: &Scene, candidates: &[Vec<usize>]) -> Option<Vec<usize>> {
    let single = candidates
        .iter()
        .flatten()
        .all(|&s| scene.slots[s].cells.len() == 1);
    if single {
        return perfect_matching(candidates, scene.slots.len()).ok();
    }
    match arrange(
        candidates,
        &scene.slots,
        scene.cells.len(),
        &[],
        ARRANGE_NODES,
    ) {
        Arranged::Found(m) => Some(m),
        _ => None,
    }
}

/// Compute π* for a plan.
pub fn trajectory(scene: &Scene, plan: &Plan) -> Vec<Step> {
    let target = |i: usize| plan.arrangement[i];
    let step = |i: usize, from: Option<usize>, to_slot: usize, temporary: bool, held: bool| Step {
        object: i,
        from,
        to: scene.slots[to_slot].receptacle,
        to_slot,
        temporary,
        held,
    };
    let Some(start) = initial_slots(scene, plan) else {
        return plan
            .order
            .iter()
            .map(|&i| step(i, None, target(i), false, false))
            .collect();
    };
    let mut at = start;
    // Which object holds each cell.
    let mut owner: Vec<Option<usize>> = vec![None; scene.cells.len()];
    let cells = |s: usize| scene.slots[s].cells.as_slice();
    for (i, &s) in at.iter().enumerate() {
        for &c in cells(s) {
            owner[c] = Some(i);
        }
    }
    let mut pending: Vec<usize> = plan
        .order
        .iter()
        .copied()
        .filter(|&i| at[i] != target(i))
        .collect();
    let mut steps = Vec::new();
    let mut in_hand: Vec<usize> = Vec::new();
    let set = |owner: &mut Vec<Option<usize>>, s: usize, who: Option<usize>| {
        for &c in cells(s) {
            owner[c] = who;
        }
    };
    while !pending.is_empty() {
        // A target is free for i when no other object holds a cell of it.
        let free_for = |owner: &[Option<usize>], i: usize, s: usize| {
            cells(s).iter().all(|&c| owner[c].is_none_or(|o| o == i))
        };
        if let Some(k) = pending.iter().position(|&i| free_for(&owner, i, target(i))) {
            let i = pending.remove(k);
            steps.push(step(
                i,
                Some(scene.slots[at[i]].receptacle),
                target(i),
                false,
                false,
            ));
            set(&mut owner, at[i], None);
            set(&mut owner, target(i), Some(i));
            at[i] = target(i);
            continue;
        }
        // Every pending target is occupied by another pending object: park one in a free
        // slot (preferring one nobody needs), or, when the room is full, hold it.
        let i = pending[0];
        let free = |s: &usize| cells(*s).iter().all(|&c| owner[c].is_none());
        let needed = |s: &usize| pending.iter().any(|&j| scene.slots_overlap(target(j), *s));
        let park = scene.fits[i]
            .iter()
            .copied()
            .find(|s| free(s) && !needed(s))
            .or_else(|| scene.fits[i].iter().copied().find(free));
        match park {
            Some(s) => {
                steps.push(step(i, Some(scene.slots[at[i]].receptacle), s, true, false));
                set(&mut owner, at[i], None);
                set(&mut owner, s, Some(i));
                at[i] = s;
            }
            None => {
                // The robot picks it up and holds it: its slot frees the cycle, and it is
                // put down once its own target is free (at the end).
                pending.remove(0);
                set(&mut owner, at[i], None);
                in_hand.push(i);
            }
        }
    }
    for i in in_hand {
        steps.push(step(
            i,
            Some(scene.slots[at[i]].receptacle),
            target(i),
            false,
            true,
        ));
    }
    steps
}
