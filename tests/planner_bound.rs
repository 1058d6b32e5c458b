//! The upper bound is a bound: never below the optimum (brute force on small scenes, the
//! certified optimum on the reference scenes), reported in `plan --json` with the gap;
//! placements say how the object is put down. A replan starts from the previous plan.

use assert_cmd::cargo::cargo_bin_cmd;
use whereto::constructs::Weights;
use whereto::planner::bound::relax;
use whereto::planner::{
    Budget, Constraints, PlanOptions, PlannerKind, Problem, plan, replan, solve_exact,
};
use whereto::scene::{from_scene_file, synthetic::synthetic, synthetic::synthetic_with};

/// The best R over every feasible arrangement, by enumeration (tiny scenes only).
fn brute_force(p: &Problem) -> f64 {
    fn rec(p: &Problem, i: usize, x: &mut Vec<usize>, used: &mut Vec<bool>, best: &mut f64) {
        if i == p.n() {
            *best = best.max(p.eval.reward(x));
            return;
        }
        for &s in &p.candidates[i] {
            let cells = &p.scene.slots[s].cells;
            if cells.iter().all(|&c| !used[c]) {
                cells.iter().for_each(|&c| used[c] = true);
                x[i] = s;
                rec(p, i + 1, x, used, best);
                cells.iter().for_each(|&c| used[c] = false);
                x[i] = usize::MAX;
            }
        }
    }
    let mut best = f64::NEG_INFINITY;
    rec(
        p,
        0,
        &mut vec![usize::MAX; p.n()],
        &mut vec![false; p.scene.cells.len()],
        &mut best,
    );
    best
}

#[test]
fn the_bound_is_never_below_the_optimum() {
    for seed in 0..6 {
        for (n, m, big) in [(5, 3, 0.0), (6, 2, 0.0), (5, 2, 0.4)] {
            let scene = from_scene_file(synthetic_with(n, m, seed, big), "s").expect("valid");
            for w in [[0.25; 4], [0.1, 0.1, 0.7, 0.1], [0.6, 0.2, 0.1, 0.1]] {
                let p = Problem::new(&scene, Weights::new(w).expect("ok"), Constraints::default())
                    .expect("satisfiable");
                let opt = brute_force(&p);
                let r = relax(&p, None).expect("no deadline, a bound");
                assert!(
                    r.bound >= opt - 1e-12 && r.bound_unpriced >= r.bound - 1e-12,
                    "seed {seed} {w:?}: bound {} (unpriced {}) vs optimum {opt}",
                    r.bound,
                    r.bound_unpriced
                );
                if let Some(a) = &r.assignment {
                    assert!(p.is_feasible(a));
                    assert!(p.eval.reward(a) <= opt + 1e-12);
                }
                let exact = solve_exact(&p, None);
                assert_eq!(exact.stats.certified, Some(true));
                assert!((exact.reward - opt).abs() < 1e-9);
                let b = exact.stats.bound.expect("certified bound");
                assert!((b - exact.reward).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn reference_scenes_stay_certified_and_the_bound_holds() {
    for id in ["kitchen", "living_room"] {
        let scene = whereto::scenes::load_scene(id).expect("reference scene");
        let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("ok");
        let exact = solve_exact(&p, None);
        assert_eq!(exact.stats.certified, Some(true), "{id}");
        let r = relax(&p, None).expect("bound");
        assert!(r.bound >= exact.reward - 1e-12, "{id}");
        let m = plan(
            &p,
            PlanOptions {
                kind: PlannerKind::Mcts,
                seed: 7,
                budget: Budget::iterations(2000),
                progress: None,
            },
        );
        let gap = m.stats.gap(m.reward).expect("plan reports a bound");
        assert!(gap >= 0.0 && m.stats.bound >= Some(exact.reward - 1e-12));
    }
}

#[test]
fn plan_json_reports_the_bound_and_how_things_are_put_down() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = cargo_bin_cmd!("whereto")
        .arg("--db")
        .arg(dir.path().join("w.db"))
        .args([
            "plan",
            "--scene",
            "living_room",
            "--planner",
            "exact",
            "--json",
        ])
        .args(["--weights", "0.1,0.1,0.1,0.7"])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let planner = &v["planner"];
    assert_eq!(planner["certified_optimal"], true);
    let (b, gap) = (planner["bound"].as_f64(), planner["gap"].as_f64());
    let r = v["reward"].as_f64().expect("reward");
    assert!((b.expect("bound") - r).abs() < 1e-9 && gap.expect("gap") < 1e-9);
    let scene = whereto::scenes::load_scene("living_room").expect("scene");
    for p in v["placements"].as_array().expect("placements") {
        let o = scene
            .object_index(p["object"].as_str().expect("id"))
            .expect("object");
        let s = p["slot"].as_u64().expect("slot") as usize;
        let rotated = p["rotated"].as_bool().expect("rotated");
        assert_eq!(Some(rotated), scene.rotated(o, s));
        assert_eq!(p["yaw_deg"], if rotated { 90 } else { 0 });
        let cells: Vec<[usize; 2]> =
            serde_json::from_value(p["cells"].clone()).expect("cells [[ix, iy], …]");
        let want: Vec<[usize; 2]> = scene.slots[s]
            .cells
            .iter()
            .map(|&c| scene.cells[c].index)
            .collect();
        assert_eq!(cells, want);
        assert_eq!(p["surface"], scene.slots[s].surface);
        let fp: [f64; 2] = serde_json::from_value(p["footprint"].clone()).expect("footprint");
        let [w, d, _] = scene.objects[o].size;
        assert_eq!(fp, if rotated { [d, w] } else { [w, d] });
    }
}

#[test]
fn a_replan_starts_from_the_previous_plan() {
    let scene = from_scene_file(synthetic(150, 30, 4), "s").expect("valid");
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("ok");
    let opts = |iterations| PlanOptions {
        kind: PlannerKind::Mcts,
        seed: 2,
        budget: Budget::iterations(iterations),
        progress: None,
    };
    let first = plan(&p, opts(300));
    let w2 = Weights::new([0.37, 0.29, 0.17, 0.17]).expect("ok");
    let p2 = p.with_weights(w2);
    // The re-weighted copy is the problem built from scratch with those weights.
    let direct = Problem::new(&scene, w2, Constraints::default()).expect("ok");
    assert_eq!(p2.eval.unary, direct.eval.unary);
    assert_eq!(p2.order, direct.order);
    let previous_r = p2.eval.reward(&first.arrangement);
    let again = replan(&p2, opts(1), &first.arrangement);
    assert!(again.reward >= previous_r - 1e-12);
    scene
        .check_arrangement(&again.arrangement)
        .expect("feasible");
}

#[test]
fn the_bound_holds_where_slots_tie() {
    // A names-only room: every slot of a receptacle scores the same alone, so the
    // relaxation's auction meets ties (40 slots, more than the 24 it watches per object).
    for objects in [
        vec!["red mug", "blue mug", "wool scarf"],
        vec!["tea towel", "apples", "oven glove"],
        vec!["red sock", "black sock", "book"],
    ] {
        let v = serde_json::json!({
            "id": "ties",
            "receptacles": [{"name": "kitchen drawer", "capacity": 10},
                            {"name": "top shelf", "capacity": 10},
                            {"name": "wardrobe", "capacity": 10},
                            {"name": "storage box", "capacity": 10}],
            "objects": objects,
        });
        let scene =
            whereto::scenes::scene_with_embedder(&v, "ties.json", &whereto::embed::LexicalEmbedder)
                .expect("derives");
        for w in [[0.25; 4], [0.1, 0.1, 0.7, 0.1]] {
            let p = Problem::new(&scene, Weights::new(w).expect("ok"), Constraints::default())
                .expect("satisfiable");
            let opt = brute_force(&p);
            let r = relax(&p, None).expect("no deadline, a bound");
            assert!(
                r.bound >= opt - 1e-12,
                "{objects:?} {w:?}: bound {} vs optimum {opt}",
                r.bound
            );
            if let Some(a) = &r.assignment {
                assert!(p.is_feasible(a));
                assert!(p.eval.reward(a) <= opt + 1e-12);
            }
        }
    }
}
