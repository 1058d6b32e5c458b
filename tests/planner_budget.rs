//! Budgets mean what they say: `Some(u64::MAX)` iterations is not "no budget", a time
//! budget ends every planner with a complete feasible plan, and `--iterations 1` on a
//! large scene returns (no wall-clock assertions here: speed lives in `whereto bench`).

use std::process::Command;
use std::time::Duration;
use whereto::constructs::Weights;
use whereto::planner::{
    Budget, Constraints, MctsConfig, PlanOptions, PlannerKind, Problem, mcts, plan,
};
use whereto::scene::{from_scene_file, synthetic::synthetic};

#[test]
fn the_largest_iteration_count_is_not_the_no_budget_marker() {
    let scene = from_scene_file(synthetic(12, 4, 1), "synthetic").expect("valid");
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("ok");
    let run = |budget| {
        mcts(
            &p,
            &MctsConfig {
                budget,
                ..MctsConfig::default()
            },
            None,
        )
        .stats
        .iterations
    };
    // u64::MAX iterations with a time limit: it runs until the time is up, not once.
    let many = run(Budget {
        iterations: Some(u64::MAX),
        time: Some(Duration::from_millis(30)),
    });
    assert!(many > 1, "{many} iterations");
    // No budget at all is documented as one iteration.
    assert_eq!(
        run(Budget {
            iterations: None,
            time: None
        }),
        1
    );
    assert_eq!(run(Budget::iterations(5)), 5);
}

#[test]
fn every_planner_returns_a_feasible_plan_with_a_time_budget() {
    for (n, m) in [(10, 2), (120, 24)] {
        let scene = from_scene_file(synthetic(n, m, 3), "synthetic").expect("valid");
        let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("ok");
        for kind in [PlannerKind::Mcts, PlannerKind::Exact, PlannerKind::Greedy] {
            for ms in [1, 25] {
                let pl = plan(
                    &p,
                    PlanOptions {
                        kind,
                        seed: 1,
                        budget: Budget::time(Duration::from_millis(ms)),
                        progress: None,
                    },
                );
                scene
                    .check_arrangement(&pl.arrangement)
                    .unwrap_or_else(|e| panic!("{kind:?} {ms} ms: {e}"));
                if let Some(b) = pl.stats.bound {
                    assert!(
                        b >= pl.reward - 1e-9,
                        "{kind:?}: bound {b} < R {}",
                        pl.reward
                    );
                }
            }
        }
    }
}

#[test]
fn one_iteration_on_four_hundred_objects_from_the_cli() {
    let dir = tempfile::tempdir().expect("temp dir");
    let db = dir.path().join("w.db");
    let path = dir.path().join("big.json");
    let file = synthetic(400, 80, 1);
    std::fs::write(&path, serde_json::to_string(&file).expect("json")).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_whereto"))
        .arg("--db")
        .arg(&db)
        .args(["plan", "--scene"])
        .arg(&path)
        .args(["--iterations", "1", "--json"])
        .output()
        .expect("run whereto");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("plan --json");
    assert_eq!(v["planner"]["iterations"], 1);
    assert_eq!(v["placements"].as_array().map(Vec::len), Some(400));
    let gap = v["planner"]["gap"].as_f64().expect("a certified gap");
    assert!((0.0..0.2).contains(&gap), "gap {gap}");
}
