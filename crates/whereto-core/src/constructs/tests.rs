//! Hand-computed checks of f1–f4 and R on a two-object scene.
//!
//! Scene: a (usage 4, prior (0,0,1)), b (usage 2, prior (1,0,1)); r1 has one slot at
//! (0,0,1) with α = 0.8, r2 one slot at (3,4,1) with α = 0.2. Arrangement a→r1, b→r2:
//!   f1 = (1/(1+0) + 1/(1+√20)) / 2                = 0.591372…
//!   f2 = 1 − ((1 − 0.8)² + (0.5 − 0.2)²) / 2       = 0.935
//!   f3 = 1 − (2 · σ·d/(1+d)) / (2·1), σ=0.5, d=5   = 1 − 0.5·5/6 = 0.583333…
//!   f4 = (0.9 + 0.6) / 2                           = 0.75

use super::*;
use crate::scene::from_json_str;

fn scene(sigma: f64) -> crate::scene::Scene {
    let text = format!(
        r#"{{"id": "t",
        "objects": [
          {{"id": "a", "size": [0.1, 0.1, 0.1], "usage": 4, "spatial_prior": [0, 0, 1]}},
          {{"id": "b", "size": [0.1, 0.1, 0.1], "usage": 2, "spatial_prior": [1, 0, 1]}}],
        "receptacles": [
          {{"id": "r1", "accessibility": 0.8, "surfaces": [{{"center": [0, 0, 1], "extent": [0.3, 0.3]}}]}},
          {{"id": "r2", "accessibility": 0.2, "surfaces": [{{"center": [3, 4, 1], "extent": [0.3, 0.3]}}]}}],
        "affinities": [{{"a": "a", "b": "b", "value": {sigma}}}],
        "commonsense": [
          {{"object": "a", "receptacle": "r1", "score": 0.9}}, {{"object": "a", "receptacle": "r2", "score": 0.1}},
          {{"object": "b", "receptacle": "r1", "score": 0.4}}, {{"object": "b", "receptacle": "r2", "score": 0.6}}]}}"#
    );
    from_json_str(&text, "test.json").expect("test scene is valid")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn f1_to_f4_match_hand_computation() {
    let s = scene(0.5);
    let arr = vec![0, 1];
    let sc = scores(&s, &arr);
    assert!(
        close(sc.0[0], (1.0 + 1.0 / (1.0 + 20f64.sqrt())) / 2.0),
        "f1 {}",
        sc.0[0]
    );
    assert!(close(sc.0[1], 0.935), "f2 {}", sc.0[1]);
    assert!(close(sc.0[2], 1.0 - 0.5 * 5.0 / 6.0), "f3 {}", sc.0[2]);
    assert!(close(sc.0[3], 0.75), "f4 {}", sc.0[3]);
    let w = Weights::new([1.0, 1.0, 1.0, 1.0]).unwrap();
    let expected = 0.25 * (sc.0[0] + 0.935 + (1.0 - 0.5 * 5.0 / 6.0) + 0.75);
    assert!(close(reward(&s, &w, &arr), expected));
    assert!(
        close(
            sc.reward(&w),
            0.25 * (0.591_372_2 + 0.935 + 0.583_333_3 + 0.75)
        ) || (sc.reward(&w) - 0.714_926).abs() < 1e-6
    );
}

#[test]
fn negative_affinity_penalises_closeness() {
    let s = scene(-0.5);
    let sc = scores(&s, &[0, 1]);
    // |σ|·(1 − d/(1+d)) = 0.5/6 per ordered pair, two ordered pairs over N(N−1) = 2.
    assert!(close(sc.0[2], 1.0 - 0.5 / 6.0), "f3 {}", sc.0[2]);
    // Swapping the two objects does not change the distance, so f3 is unchanged.
    assert!(close(scores(&s, &[1, 0]).0[2], sc.0[2]));
}

#[test]
fn swapped_arrangement_changes_f1_f2_f4() {
    let s = scene(0.5);
    let sc = scores(&s, &[1, 0]);
    // a at (3,4,1): distance to (0,0,1) is 5; b at (0,0,1): distance 1.
    assert!(close(sc.0[0], (1.0 / 6.0 + 0.5) / 2.0));
    // a: (1 − 0.2)² = 0.64; b: (0.5 − 0.8)² = 0.09.
    assert!(close(sc.0[1], 1.0 - (0.64 + 0.09) / 2.0));
    assert!(close(sc.0[3], (0.1 + 0.4) / 2.0));
}

#[test]
fn decomposition_sums_to_scores_and_evaluator_matches() {
    let s =
        crate::scene::from_scene_file(crate::scene::synthetic::synthetic(12, 5, 3), "synthetic")
            .unwrap();
    let w = Weights::new([0.37, 0.29, 0.17, 0.17]).unwrap();
    // A feasible arrangement: the matching computed by validation.
    let arr = crate::scene::matching::perfect_matching(&s.fits, s.slots.len()).unwrap();
    let terms = decompose(&s, &arr);
    let sc = scores(&s, &arr);
    for k in 0..4 {
        let sum: f64 = terms.iter().map(|t| t[k]).sum();
        assert!(close(sum, sc.0[k]));
        assert!((0.0..=1.0).contains(&sc.0[k]));
    }
    let ev = Evaluator::new(&s, &w);
    assert!((ev.reward(&arr) - sc.reward(&w)).abs() < 1e-12);
    // Incremental gains add up to R as well.
    let mut slot_of = vec![usize::MAX; arr.len()];
    let mut r = ev.base;
    for (i, &slot) in arr.iter().enumerate() {
        r += ev.gain(i, slot, &slot_of);
        slot_of[i] = slot;
    }
    assert!((r - sc.reward(&w)).abs() < 1e-12);
}

#[test]
fn pair_penalty_cases() {
    assert!(close(pair_penalty(0.5, 1.0), 0.25));
    assert!(close(pair_penalty(-0.5, 1.0), 0.25));
    assert!(close(pair_penalty(0.0, 3.0), 0.0));
    assert!(close(pair_penalty(-1.0, 0.0), 1.0));
}

/// `Evaluator::pair_floor` is what the planners prune by: at every slot of a receptacle,
/// what an object's placed partners cost it is at least the floor (attractions and
/// repulsions, partners in the receptacle and outside it, some unplaced).
#[test]
fn the_pair_floor_is_below_every_slot_of_its_receptacle() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut checked = 0usize;
    for id in ["kitchen", "living_room"] {
        let scene = crate::scene::loaded_reference(id);
        let e = Evaluator::new(&scene, &Weights::uniform());
        for _ in 0..30 {
            // A random placement of each object (feasibility does not matter here), a
            // fifth of them unplaced.
            let slot_of: Vec<usize> = (0..scene.n_objects())
                .map(|i| {
                    let fits = &scene.fits[i];
                    if rng.random_range(0..5) == 0 {
                        usize::MAX
                    } else {
                        fits[rng.random_range(0..fits.len())]
                    }
                })
                .collect();
            for i in 0..scene.n_objects() {
                for r in 0..scene.n_receptacles() {
                    let floor = e.pair_floor(i, r, &slot_of);
                    assert!(floor >= 0.0);
                    for s in (0..scene.slots.len()).filter(|&s| e.slot_receptacle[s] == r) {
                        let cost = e.unary(i, s) - e.gain(i, s, &slot_of);
                        assert!(
                            cost >= floor - 1e-15,
                            "{id}: object {i} at slot {s} of receptacle {r}: {cost} < {floor}"
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 10_000, "{checked}");
}

/// `Decomposed::scores_after` gives the very numbers `scores` gives for the moved
/// arrangement (explanations compare with it, one object at a time).
#[test]
fn scores_after_a_move_are_the_scores_of_the_moved_arrangement() {
    for id in ["kitchen", "living_room"] {
        let scene = crate::scene::loaded_reference(id);
        let p = crate::planner::Problem::new(
            &scene,
            Weights::uniform(),
            crate::planner::Constraints::default(),
        )
        .expect("satisfiable");
        let x = crate::planner::greedy(&p).arrangement;
        let base = Decomposed::of(&scene, &x);
        assert_eq!(base.scores, scores(&scene, &x));
        let mut checked = 0;
        for i in 0..scene.n_objects() {
            for j in 0..scene.n_objects() {
                // i and j swap slots (i == j: nothing moves).
                let mut moved = x.clone();
                moved.swap(i, j);
                assert_eq!(
                    base.scores_after(&scene, &moved, &[i, j]),
                    scores(&scene, &moved),
                    "{id}: {i} ↔ {j}"
                );
                checked += 1;
            }
        }
        assert!(checked >= 64);
    }
}
