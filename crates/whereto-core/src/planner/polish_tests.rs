//! The polish's prices at scale, where they come from kept gains (`SwapBound::here`) and
//! a focused polish sums its changes' prices instead of computing R twice: each must be
//! what R really does.

use super::*;
use crate::constructs::Weights;
use crate::planner::{Constraints, greedy};
use crate::scene::{from_scene_file, synthetic::synthetic};
use rand::{RngExt, SeedableRng};

fn large_problem(scene: &crate::scene::Scene) -> Problem<'_> {
    let p = Problem::new(scene, Weights::uniform(), Constraints::default()).expect("satisfiable");
    assert_eq!(Level::affordable(&p), Level::Light, "not a large problem");
    p
}

#[test]
fn a_swap_priced_from_kept_gains_is_what_it_does_to_r() {
    let scene = from_scene_file(synthetic(70, 10, 11), "synthetic").expect("valid");
    let p = large_problem(&scene);
    let cx = Ctx::new(&p, None, EPS);
    assert!(cx.swaps.is_some(), "no kept gains to price from");
    let mut arr = greedy(&p).arrangement;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut priced = 0;
    for step in 0..400 {
        let (i, j) = (rng.random_range(0..p.n()), rng.random_range(0..p.n()));
        if i == j || !(p.allowed(i, arr[j]) && p.allowed(j, arr[i])) {
            continue;
        }
        let before = p.eval.reward(&arr);
        let d = swap_delta(&cx, &mut arr, i, j);
        let mut swapped = arr.clone();
        swapped.swap(i, j);
        let real = p.eval.reward(&swapped) - before;
        assert!(
            (d - real).abs() < 1e-12,
            "{i} ↔ {j}: priced {d}, R moved {real}"
        );
        priced += 1;
        // Make some of them, telling the kept gains, as a sweep does.
        if step % 4 == 0 {
            arr = swapped;
            if let Some(b) = &cx.swaps {
                b.moved(&p, &[i, j]);
            }
        }
    }
    assert!(priced > 100, "{priced}");
}

#[test]
fn a_focused_polish_reports_the_gain_r_made() {
    let scene = from_scene_file(synthetic(70, 10, 12), "synthetic").expect("valid");
    let p = large_problem(&scene);
    let base = greedy(&p).arrangement;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let mut improved = 0;
    for _ in 0..20 {
        // A few swaps away from the greedy plan, then polished around them.
        let mut arr = base.clone();
        let mut focus = Vec::new();
        for _ in 0..4 {
            let (i, j) = (rng.random_range(0..p.n()), rng.random_range(0..p.n()));
            if i != j && p.allowed(i, arr[j]) && p.allowed(j, arr[i]) {
                arr.swap(i, j);
                focus.extend([i, j]);
            }
        }
        let before = p.eval.reward(&arr);
        let stats = polish_focus(&p, &mut arr, focus, None);
        let after = p.eval.reward(&arr);
        assert!(p.is_feasible(&arr));
        assert!(
            (stats.gain - (after - before)).abs() < 1e-9,
            "reported {}, R moved {}",
            stats.gain,
            after - before
        );
        assert!(after >= before - 1e-12);
        improved += usize::from(stats.moves > 0);
    }
    assert!(
        improved > 5,
        "only {improved} of 20 polishes changed anything"
    );
}
