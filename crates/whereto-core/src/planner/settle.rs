//! A replan that moves only what is worth moving.
//!
//! After a pin, a fact or a re-weight the planner searches again, and a search can find an
//! arrangement a hair better than the previous one that differs from it everywhere: in a
//! whole home of 1,000 things, pinning one mug used to move 357 others, each for a gain
//! of about 10⁻⁷ in R (f3 divides every pair by N(N − 1)). A robot would move them all.
//!
//! So a replan weighs two candidates:
//! - **the stable one**: the previous arrangement, made feasible for the new problem with
//!   as few changes as possible (`repair`), then improved only by single moves and swaps
//!   that gain more than [`SETTLE_TOLERANCE`]/N of R for each object they move;
//! - **the fresh one**: the planner's own result, which starts from the stable one's
//!   start.
//!
//! The fresh plan wins only when it scores more than [`SETTLE_TOLERANCE`] higher. So a
//! replan gives up at most half the last digit of R as whereto prints it (three
//! decimals) to keep things where they were, and says how many it kept
//! ([`Settled`]).

use super::greedy::Builder;
use super::polish::{Level, polish_at_least};
use super::problem::Problem;
use super::types::{Plan, Settled};
use std::time::Instant;

/// The most R a replan gives up to keep things where they were: half the last digit of
/// R as whereto prints it.
pub const SETTLE_TOLERANCE: f64 = 5e-4;

/// `previous` made feasible for `p` with as few changes as possible: every object keeps
/// its previous slot when that slot is still allowed, still free and leaves the rest
/// completable (most constrained objects first); the others take their best free slots.
/// `previous` itself when it is feasible.
pub(crate) fn repair(p: &Problem, previous: &[usize]) -> Vec<usize> {
    if p.is_feasible(previous) {
        return previous.to_vec();
    }
    let mut b = Builder::new(p);
    for &i in &p.order {
        if let Some(&s) = previous.get(i)
            && s < p.eval.n_slots
            && p.allowed(i, s)
        {
            b.try_place(i, s);
        }
    }
    for &i in &p.order {
        if b.slot_of[i] == usize::MAX {
            b.place_best(i);
        }
    }
    b.slot_of
}

/// The replan's result: `fresh`, or the stable candidate grown from `start` (the repaired
/// previous arrangement) when `fresh` is no more than [`SETTLE_TOLERANCE`] better.
pub(crate) fn settle(
    p: &Problem,
    fresh: Plan,
    start: Vec<usize>,
    deadline: Option<Instant>,
) -> Plan {
    let mut stable = start.clone();
    let per_object = SETTLE_TOLERANCE / p.n().max(1) as f64;
    polish_at_least(p, &mut stable, Level::Light, per_object, deadline);
    let rec = |x: &[usize], i: usize| p.scene.slots[x[i]].receptacle;
    let kept_objects: Vec<(usize, usize)> = (0..p.n())
        .filter(|&i| {
            rec(&stable, i) == rec(&start, i) && rec(&fresh.arrangement, i) != rec(&start, i)
        })
        .map(|i| (i, rec(&fresh.arrangement, i)))
        .collect();
    if stable == fresh.arrangement {
        return fresh;
    }
    let candidate = Plan::new(p, stable, fresh.order.clone(), fresh.stats.clone());
    if fresh.reward - candidate.reward > SETTLE_TOLERANCE {
        return fresh;
    }
    let mut plan = candidate;
    plan.stats.settled = Some(Settled {
        kept_objects,
        given_up: (fresh.reward - plan.reward).max(0.0),
    });
    plan
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constructs::Weights;
    use crate::planner::{Constraints, greedy};
    use crate::scene::{from_scene_file, synthetic::synthetic};

    #[test]
    fn repair_keeps_everything_the_new_problem_still_allows() {
        for seed in 0..8 {
            let scene = from_scene_file(synthetic(24, 6, seed), "synthetic").expect("valid");
            let free = Problem::new(&scene, Weights::uniform(), Constraints::default()).unwrap();
            let before = greedy(&free).arrangement;
            let rec = |x: &[usize], i: usize| scene.slots[x[i]].receptacle;
            // Pin object 3 to another receptacle it fits in, and ban object 5 from its own.
            let Some(target) = (0..scene.n_receptacles()).find(|&r| {
                r != rec(&before, 3)
                    && scene.fits[3]
                        .iter()
                        .any(|&s| scene.slots[s].receptacle == r)
            }) else {
                continue;
            };
            let c = Constraints {
                pins: vec![(3, target)],
                bans: vec![(5, rec(&before, 5))],
            };
            let Ok(p) = Problem::new(&scene, Weights::uniform(), c) else {
                continue;
            };
            let fixed = repair(&p, &before);
            assert!(p.is_feasible(&fixed), "seed {seed}: the repair is feasible");
            assert_eq!(rec(&fixed, 3), target);
            assert_ne!(rec(&fixed, 5), rec(&before, 5));
            // Everyone else keeps their slot but for those the two displaced.
            let changed = (0..p.n())
                .filter(|&i| i != 3 && i != 5 && fixed[i] != before[i])
                .count();
            assert!(changed <= 2, "seed {seed}: {changed} others moved");
            // A feasible previous arrangement is kept as it is.
            assert_eq!(repair(&free, &before), before);
        }
    }

    /// A locally optimal plan of a synthetic room (greedy, polished) and that plan with two
    /// objects swapped whose swap loses in (lo, hi] of R.
    fn swapped(seed: u64, lo: f64, hi: f64) -> Option<(Problem<'static>, Plan, Vec<usize>)> {
        let scene = Box::leak(Box::new(
            from_scene_file(synthetic(20, 5, seed), "synthetic").expect("valid"),
        ));
        let p = Problem::new(scene, Weights::uniform(), Constraints::default()).ok()?;
        let mut x = greedy(&p).arrangement;
        crate::planner::polish(&p, &mut x);
        let best = Plan::new(&p, x, Vec::new(), greedy(&p).stats);
        let x = &best.arrangement;
        let (i, j) = (0..p.n())
            .flat_map(|i| (i + 1..p.n()).map(move |j| (i, j)))
            .find(|&(i, j)| {
                p.allowed(i, x[j]) && p.allowed(j, x[i]) && {
                    let mut y = x.clone();
                    y.swap(i, j);
                    let loss = best.reward - p.eval.reward(&y);
                    loss > lo && loss <= hi
                }
            })?;
        let mut start = x.clone();
        start.swap(i, j);
        Some((p, best, start))
    }

    #[test]
    fn settle_keeps_a_start_that_loses_less_than_the_tolerance() {
        let (p, fresh, start) = (0..20)
            // Below what a swap must gain for the stable candidate to make it (two objects,
            // each SETTLE_TOLERANCE / N).
            .find_map(|seed| swapped(seed, 1e-9, 2.0 * SETTLE_TOLERANCE / 20.0))
            .expect("a swap that loses a little");
        let settled = settle(&p, fresh.clone(), start.clone(), None);
        assert_eq!(settled.arrangement, start);
        let s = settled.stats.settled.expect("settled");
        assert!(s.given_up > 0.0 && s.given_up <= SETTLE_TOLERANCE, "{s:?}");
    }

    #[test]
    fn settle_makes_a_change_worth_making() {
        let (p, fresh, start) = (0..20)
            .find_map(|seed| swapped(seed, 4.0 * SETTLE_TOLERANCE, 1.0))
            .expect("a swap that loses a lot");
        let settled = settle(&p, fresh.clone(), start.clone(), None);
        assert_ne!(settled.arrangement, start);
        assert!(settled.reward >= fresh.reward - SETTLE_TOLERANCE);
        assert!(p.is_feasible(&settled.arrangement));
    }
}
