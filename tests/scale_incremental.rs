//! Incremental evaluation agrees with full recomputation from the published formulas, to
//! 1e-12, over long random sequences of insertions, removals, moves and swaps.

use whereto::constructs::{Evaluator, Incremental, Weights, reward};
use whereto::scene::{Scene, from_scene_file, synthetic::synthetic, synthetic::synthetic_with};

/// A small deterministic generator (no test depends on a crate's RNG stream).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

const UNPLACED: usize = usize::MAX;

/// Check one scene: random changes that keep every object in a slot it fits and no two
/// objects sharing a cell; compare after every change.
fn check(scene: &Scene, weights: Weights, steps: usize, seed: u64) {
    let eval = Evaluator::new(scene, &weights);
    let n = scene.n_objects();
    let mut rng = Lcg(seed);
    let mut owner: Vec<Option<usize>> = vec![None; scene.cells.len()];
    let free = |owner: &[Option<usize>], s: usize, me: usize| {
        scene.slots[s]
            .cells
            .iter()
            .all(|&c| owner[c].is_none_or(|o| o == me))
    };
    let set = |owner: &mut Vec<Option<usize>>, s: usize, who: Option<usize>| {
        for &c in &scene.slots[s].cells {
            owner[c] = who;
        }
    };
    let mut inc = Incremental::empty(&eval);
    let mut worst = 0.0f64;
    for step in 0..steps {
        let i = rng.below(n);
        let here = inc.slot_of()[i];
        let kind = rng.below(4);
        if here == UNPLACED || kind == 0 {
            // Insert (or re-insert elsewhere after a removal).
            if here != UNPLACED {
                let d = inc.delta_remove(i);
                let before = inc.value();
                inc.remove(i);
                set(&mut owner, here, None);
                assert!((inc.value() - (before + d)).abs() < 1e-15);
            }
            let fits = &scene.fits[i];
            let s = fits[rng.below(fits.len())];
            if free(&owner, s, i) {
                let d = inc.delta_insert(i, s);
                let before = inc.value();
                inc.insert(i, s);
                set(&mut owner, s, Some(i));
                assert!((inc.value() - (before + d)).abs() < 1e-15);
            }
        } else if kind == 1 {
            let fits = &scene.fits[i];
            let t = fits[rng.below(fits.len())];
            if t != here && free(&owner, t, i) {
                inc.move_to(i, t);
                set(&mut owner, here, None);
                set(&mut owner, t, Some(i));
            }
        } else if kind == 2 {
            let j = rng.below(n);
            let sj = inc.slot_of()[j];
            if j != i
                && sj != UNPLACED
                && scene.fits[i].binary_search(&sj).is_ok()
                && scene.fits[j].binary_search(&here).is_ok()
            {
                inc.swap(i, j);
                set(&mut owner, here, Some(j));
                set(&mut owner, sj, Some(i));
            }
        } else {
            inc.remove(i);
            set(&mut owner, here, None);
        }
        let full = eval.reward(inc.slot_of());
        worst = worst.max((inc.value() - full).abs());
        assert!(
            (inc.value() - full).abs() < 1e-12,
            "{}: step {step}: incremental {} vs recomputed {full}",
            scene.id,
            inc.value()
        );
        if inc.slot_of().iter().all(|&s| s != UNPLACED) {
            // A complete arrangement: also the published formulas, and it is feasible.
            let published = reward(scene, &weights, inc.slot_of());
            assert!(
                (inc.value() - published).abs() < 1e-12,
                "{}: step {step}: incremental {} vs published formulas {published}",
                scene.id,
                inc.value()
            );
            scene
                .check_arrangement(inc.slot_of())
                .expect("the sequence keeps the arrangement feasible");
        }
    }
    assert!(worst < 1e-12);
}

#[test]
fn incremental_matches_recomputation_on_synthetic_scenes() {
    for (n, m, seed) in [(12, 4, 1), (60, 12, 2), (150, 30, 3)] {
        let scene = from_scene_file(synthetic(n, m, seed), "synthetic").expect("valid");
        for w in [[0.25; 4], [0.1, 0.1, 0.7, 0.1], [0.37, 0.29, 0.17, 0.17]] {
            check(
                &scene,
                Weights::new(w).expect("valid"),
                20_000,
                seed * 7 + 1,
            );
        }
    }
}

#[test]
fn incremental_matches_recomputation_with_blocks_and_reference_scenes() {
    let big = from_scene_file(synthetic_with(40, 8, 5, 0.2), "synthetic").expect("valid");
    assert!(
        big.slots.iter().any(|s| s.cells.len() > 1),
        "the scene has block slots"
    );
    check(&big, Weights::uniform(), 20_000, 11);
    for id in ["kitchen", "living_room"] {
        let scene = whereto::scenes::load_scene(id).expect("reference scene");
        check(
            &scene,
            Weights::new([0.34, 0.40, 0.18, 0.08]).expect("valid"),
            10_000,
            5,
        );
    }
}
