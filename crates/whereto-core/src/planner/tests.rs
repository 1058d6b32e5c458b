use super::*;
use crate::constructs::Weights;
use crate::scene::{Scene, from_scene_file, synthetic::synthetic};

fn small_scene(n: usize, m: usize, seed: u64) -> Scene {
    from_scene_file(synthetic(n, m, seed), "synthetic").expect("synthetic scene is valid")
}

/// Enumerate every feasible arrangement (tiny scenes only).
fn brute_force(p: &Problem) -> f64 {
    fn rec(p: &Problem, d: usize, slot_of: &mut Vec<usize>, used: &mut Vec<bool>, best: &mut f64) {
        if d == p.n() {
            *best = best.max(p.eval.reward(slot_of));
            return;
        }
        let i = p.order[d];
        for &s in &p.candidates[i] {
            if !used[s] {
                used[s] = true;
                slot_of[i] = s;
                rec(p, d + 1, slot_of, used, best);
                used[s] = false;
                slot_of[i] = usize::MAX;
            }
        }
    }
    let mut best = f64::NEG_INFINITY;
    rec(
        p,
        0,
        &mut vec![usize::MAX; p.n()],
        &mut vec![false; p.eval.n_slots],
        &mut best,
    );
    best
}

fn assert_feasible(p: &Problem, plan: &Plan) {
    let mut used = vec![false; p.eval.n_slots];
    for (i, &s) in plan.arrangement.iter().enumerate() {
        assert!(
            p.candidates[i].contains(&s),
            "object {i} in a slot it may not use"
        );
        assert!(!used[s], "slot {s} used twice");
        used[s] = true;
    }
}

#[test]
fn exact_matches_brute_force_on_small_scenes() {
    for seed in 0..6 {
        let scene = small_scene(5, 3, seed);
        for w in [[0.25; 4], [0.37, 0.29, 0.17, 0.17], [0.1, 0.1, 0.7, 0.1]] {
            let p = Problem::new(&scene, Weights::new(w).unwrap(), Constraints::default()).unwrap();
            let exact = solve_exact(&p, None);
            assert_eq!(exact.stats.certified, Some(true));
            assert_feasible(&p, &exact);
            let bf = brute_force(&p);
            assert!(
                (exact.reward - bf).abs() < 1e-9,
                "seed {seed}: exact {} vs brute force {bf}",
                exact.reward
            );
        }
    }
}

#[test]
fn mcts_is_deterministic_per_seed_and_feasible() {
    let scene = small_scene(15, 6, 11);
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).unwrap();
    let cfg = MctsConfig {
        seed: 42,
        budget: Budget::iterations(3000),
        ..MctsConfig::default()
    };
    let a = mcts(&p, &cfg, None);
    let b = mcts(&p, &cfg, None);
    assert_eq!(a.arrangement, b.arrangement);
    assert_eq!(a.reward, b.reward);
    assert_feasible(&p, &a);
    let g = greedy(&p);
    assert_feasible(&p, &g);
    assert!(
        a.reward >= g.reward - 0.02,
        "mcts {} much worse than greedy {}",
        a.reward,
        g.reward
    );
}

#[test]
fn mcts_reaches_optimum_on_small_scenes() {
    for seed in 0..4 {
        let scene = small_scene(6, 4, seed);
        let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).unwrap();
        let exact = solve_exact(&p, None);
        let m = mcts(&p, &MctsConfig::default(), None);
        assert!(
            (m.reward - exact.reward).abs() < 1e-9,
            "seed {seed}: mcts {} exact {}",
            m.reward,
            exact.reward
        );
    }
}

#[test]
fn pins_and_bans_are_hard_constraints() {
    let scene = small_scene(8, 4, 5);
    let plain = Problem::new(&scene, Weights::uniform(), Constraints::default()).unwrap();
    let best = solve_exact(&plain, None);
    let r0 = scene.slots[best.arrangement[0]].receptacle;
    let other = (0..scene.n_receptacles())
        .find(|&r| {
            r != r0
                && scene.fits[0]
                    .iter()
                    .any(|&s| scene.slots[s].receptacle == r)
        })
        .unwrap();
    let pinned = Problem::new(
        &scene,
        Weights::uniform(),
        Constraints {
            pins: vec![(0, other)],
            bans: vec![],
        },
    )
    .unwrap();
    for plan in [
        mcts(&pinned, &MctsConfig::default(), None),
        solve_exact(&pinned, None),
        greedy(&pinned),
    ] {
        assert_eq!(scene.slots[plan.arrangement[0]].receptacle, other);
    }
    let banned = Problem::new(
        &scene,
        Weights::uniform(),
        Constraints {
            pins: vec![],
            bans: vec![(0, r0)],
        },
    )
    .unwrap();
    for plan in [
        mcts(&banned, &MctsConfig::default(), None),
        solve_exact(&banned, None),
        greedy(&banned),
    ] {
        assert_ne!(scene.slots[plan.arrangement[0]].receptacle, r0);
    }
}

#[test]
fn impossible_constraints_are_clear_errors() {
    let scene = small_scene(6, 3, 2);
    let all: Vec<(usize, usize)> = (0..3).map(|r| (0, r)).collect();
    let err = Problem::new(
        &scene,
        Weights::uniform(),
        Constraints {
            pins: vec![],
            bans: all,
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("nowhere left to go"), "{err}");
    let err = Problem::new(
        &scene,
        Weights::uniform(),
        Constraints {
            pins: vec![(0, 1)],
            bans: vec![(0, 1)],
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("banned"), "{err}");
}

#[test]
fn trajectory_moves_only_what_changes_and_ends_in_the_plan() {
    let mut file = synthetic(8, 4, 9);
    let init: std::collections::BTreeMap<String, String> = file
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| (o.id.clone(), file.receptacles[i % 4].id.clone()))
        .collect();
    file.initial = Some(init);
    let scene = from_scene_file(file, "synthetic").unwrap();
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).unwrap();
    let plan = solve_exact(&p, None);
    let steps = trajectory(&scene, &plan);
    let start = trajectory::initial_slots(&scene, &plan).unwrap();
    let mut at = start.clone();
    for st in &steps {
        assert!(
            at.iter().all(|&s| s != st.to_slot)
                || st.temporary
                || steps.iter().any(|x| x.temporary),
            "target occupied"
        );
        at[st.object] = st.to_slot;
    }
    assert_eq!(at, plan.arrangement);
    for (i, &s) in start.iter().enumerate() {
        if s == plan.arrangement[i] {
            assert!(
                steps.iter().all(|st| st.object != i),
                "object {i} did not need to move"
            );
        }
    }
}

#[test]
fn a_full_room_swap_is_done_by_holding_one_object() {
    // Two objects, two one-slot receptacles, each object starts in the other's best place.
    let text = r#"{"id": "swap",
        "objects": [
          {"id": "a", "size": [0.1, 0.1, 0.1], "usage": 1, "spatial_prior": [0, 0, 1]},
          {"id": "b", "size": [0.1, 0.1, 0.1], "usage": 1, "spatial_prior": [3, 0, 1]}],
        "receptacles": [
          {"id": "left", "accessibility": 1, "surfaces": [{"center": [0, 0, 1], "extent": [0.3, 0.3]}]},
          {"id": "right", "accessibility": 1, "surfaces": [{"center": [3, 0, 1], "extent": [0.3, 0.3]}]}],
        "commonsense": [
          {"object": "a", "receptacle": "left", "score": 1}, {"object": "a", "receptacle": "right", "score": 0},
          {"object": "b", "receptacle": "left", "score": 0}, {"object": "b", "receptacle": "right", "score": 1}],
        "initial": {"a": "right", "b": "left"}}"#;
    let scene = crate::scene::from_json_str(text, "swap.json").unwrap();
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).unwrap();
    let plan = solve_exact(&p, None);
    assert_eq!(plan.receptacles(&scene), vec![0, 1]);
    let steps = trajectory(&scene, &plan);
    assert_eq!(steps.len(), 2);
    // One object moves into the slot the held one freed; the held one is put down last.
    assert!(!steps[0].held && steps[1].held);
    let mut at: Vec<usize> = trajectory::initial_slots(&scene, &plan).unwrap();
    for s in &steps {
        at[s.object] = s.to_slot;
    }
    assert_eq!(at, plan.arrangement);
}

/// The greedy baseline as first written: every option every step, sorted, the first that
/// keeps the rest completable by bipartite matching. O(N²·S) per step.
fn naive_greedy(p: &Problem) -> Vec<usize> {
    use crate::scene::matching::perfect_matching;
    let n = p.n();
    let mut slot_of = vec![usize::MAX; n];
    let mut used = vec![false; p.eval.n_slots];
    let completable = |slot_of: &[usize], used: &[bool]| {
        let rest: Vec<Vec<usize>> = (0..n)
            .filter(|&i| slot_of[i] == usize::MAX)
            .map(|i| {
                p.candidates[i]
                    .iter()
                    .copied()
                    .filter(|&s| !used[s])
                    .collect()
            })
            .collect();
        perfect_matching(&rest, used.len()).is_ok()
    };
    for _ in 0..n {
        let mut options = Vec::new();
        for i in (0..n).filter(|&i| slot_of[i] == usize::MAX) {
            for &s in p.candidates[i].iter().filter(|&&s| !used[s]) {
                options.push((p.eval.gain(i, s, &slot_of), i, s));
            }
        }
        options.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        for (_, i, s) in options {
            slot_of[i] = s;
            used[s] = true;
            if completable(&slot_of, &used) {
                break;
            }
            slot_of[i] = usize::MAX;
            used[s] = false;
        }
    }
    slot_of
}

#[test]
fn fast_greedy_is_the_greedy_definition() {
    // Roomy scenes, and tight ones where the completion check refuses placements.
    for (n, m, seed) in [(8, 3, 1), (20, 6, 2), (60, 12, 3), (40, 5, 4)] {
        let scene = small_scene(n, m, seed);
        for bans in [0, 2] {
            let constraints = Constraints {
                pins: vec![],
                bans: (0..n)
                    .flat_map(|i| (0..bans.min(m - 1)).map(move |r| (i, (i + r) % m)))
                    .collect(),
            };
            let Ok(p) = Problem::new(&scene, Weights::uniform(), constraints) else {
                continue;
            };
            assert_eq!(
                greedy(&p).arrangement,
                naive_greedy(&p),
                "n={n} seed={seed}"
            );
        }
    }
    // A full room: as many slots as objects, so nearly every choice is forced.
    let mut file = synthetic(9, 3, 5);
    for r in &mut file.receptacles {
        r.surfaces[0].slots = Some([3, 1]);
    }
    let scene = from_scene_file(file, "full").expect("valid");
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("ok");
    assert_eq!(greedy(&p).arrangement, naive_greedy(&p));
}

#[test]
fn plans_from_problems_share_nothing_stale() {
    // with_weights gives a problem equal to a fresh one (same tables, same plans).
    let scene = small_scene(15, 5, 8);
    let w = Weights::new([0.6, 0.2, 0.1, 0.1]).expect("valid");
    let a = Problem::new(&scene, Weights::uniform(), Constraints::default())
        .expect("ok")
        .with_weights(w);
    let b = Problem::new(&scene, w, Constraints::default()).expect("ok");
    let cfg = MctsConfig::default();
    assert_eq!(
        mcts(&a, &cfg, None).arrangement,
        mcts(&b, &cfg, None).arrangement
    );
    assert_eq!(greedy(&a).arrangement, greedy(&b).arrangement);
}
