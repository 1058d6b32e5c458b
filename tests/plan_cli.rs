//! The `plan --json` / `scene show --json` contracts, checked against an independent
//! implementation of the paper's formulas, and the CLI's answers to bad input.

use assert_cmd::cargo::cargo_bin_cmd;
use serde_json::Value;
use std::collections::HashMap;

fn json_of(args: &[&str]) -> Value {
    let out = cargo_bin_cmd!("whereto")
        .args(args)
        .env("WHERETO_DB", "/nonexistent/never-opened.db")
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn arr3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("array");
    [
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    ]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// f1–f4 recomputed from the scene dump and the plan's reported positions.
fn recompute(scene: &Value, plan: &Value) -> [f64; 4] {
    let objects = scene["objects"].as_array().unwrap();
    let n = objects.len() as f64;
    let prior: HashMap<&str, [f64; 3]> = objects
        .iter()
        .map(|o| (o["id"].as_str().unwrap(), arr3(&o["spatial_prior"])))
        .collect();
    let usage: HashMap<&str, f64> = objects
        .iter()
        .map(|o| (o["id"].as_str().unwrap(), o["usage"].as_f64().unwrap()))
        .collect();
    let umax = usage.values().cloned().fold(0.0, f64::max);
    let access: HashMap<&str, f64> = scene["receptacles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["id"].as_str().unwrap(),
                r["accessibility"].as_f64().unwrap(),
            )
        })
        .collect();
    let mut sigma: HashMap<(&str, &str), f64> = HashMap::new();
    for a in scene["affinities"].as_array().unwrap() {
        let (x, y, v) = (
            a["a"].as_str().unwrap(),
            a["b"].as_str().unwrap(),
            a["value"].as_f64().unwrap(),
        );
        sigma.insert((x, y), v);
        sigma.insert((y, x), v);
    }
    let cs: HashMap<(&str, &str), f64> = scene["commonsense"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                (
                    c["object"].as_str().unwrap(),
                    c["receptacle"].as_str().unwrap(),
                ),
                c["score"].as_f64().unwrap(),
            )
        })
        .collect();
    let placements = plan["placements"].as_array().unwrap();
    let mut f = [0.0; 4];
    for p in placements {
        let (o, r, v) = (
            p["object"].as_str().unwrap(),
            p["receptacle"].as_str().unwrap(),
            arr3(&p["position"]),
        );
        f[0] += 1.0 / (1.0 + dist(v, prior[o]));
        f[1] += 1.0 - (usage[o] / umax - access[r]).powi(2);
        f[3] += cs[&(o, r)];
    }
    let mut pen = 0.0;
    for p in placements {
        for q in placements {
            let (a, b) = (p["object"].as_str().unwrap(), q["object"].as_str().unwrap());
            if a == b {
                continue;
            }
            let d = dist(arr3(&p["position"]), arr3(&q["position"]));
            let s = sigma.get(&(a, b)).copied().unwrap_or(0.0);
            pen += if s > 0.0 {
                s * d / (1.0 + d)
            } else if s < 0.0 {
                -s * (1.0 - d / (1.0 + d))
            } else {
                0.0
            };
        }
    }
    [f[0] / n, f[1] / n, 1.0 - pen / (n * (n - 1.0)), f[3] / n]
}

#[test]
fn plan_json_scores_equal_the_formulas_on_the_dumped_priors() {
    for scene_id in ["kitchen", "living_room"] {
        for profile in ["spatial-dominant", "semantic-dominant"] {
            let plan = json_of(&["plan", "--scene", scene_id, "--profile", profile, "--json"]);
            let scene = json_of(&["scene", "show", scene_id, "--json"]);
            for key in [
                "scene",
                "weights",
                "placements",
                "scores",
                "reward",
                "trajectory",
                "planner",
            ] {
                assert!(plan.get(key).is_some(), "plan --json lacks '{key}'");
            }
            let f = recompute(&scene, &plan);
            let names = ["spatial", "habitual", "semantic", "commonsense"];
            let w: Vec<f64> = names
                .iter()
                .map(|k| plan["weights"][k].as_f64().unwrap())
                .collect();
            assert!(
                (w.iter().sum::<f64>() - 1.0).abs() < 1e-9,
                "weights are normalised"
            );
            let mut r = 0.0;
            for k in 0..4 {
                let reported = plan["scores"][names[k]].as_f64().unwrap();
                assert!(
                    (reported - f[k]).abs() < 1e-9,
                    "{scene_id} {profile} {}: reported {reported} vs formula {}",
                    names[k],
                    f[k]
                );
                r += w[k] * f[k];
            }
            assert!((plan["reward"].as_f64().unwrap() - r).abs() < 1e-9);
            // Every placement carries a faithful explanation block.
            for p in plan["placements"].as_array().unwrap() {
                let c = &p["contributions"];
                let contributions: Vec<f64> =
                    names.iter().map(|k| c[k].as_f64().unwrap()).collect();
                let primary = p["primary_construct"].as_str().unwrap();
                if let Some(ru) = p["runner_up"].as_object() {
                    let margin = ru["margin"].as_f64().unwrap();
                    assert!((contributions.iter().sum::<f64>() - margin).abs() < 1e-9);
                    let best = (0..4)
                        .max_by(|&a, &b| contributions[a].total_cmp(&contributions[b]))
                        .unwrap();
                    assert_eq!(primary, names[best], "{}", p["object"]);
                }
                assert!(!p["explanation"].as_str().unwrap().is_empty());
            }
            assert_eq!(plan["planner"]["name"], "mcts");
            assert_eq!(plan["planner"]["seed"], 7);
        }
    }
}

#[test]
fn trajectory_moves_from_the_initial_arrangement() {
    let plan = json_of(&[
        "plan",
        "--scene",
        "kitchen",
        "--profile",
        "balanced",
        "--json",
    ]);
    let scene = json_of(&["scene", "show", "kitchen", "--json"]);
    let initial = scene["initial"]
        .as_object()
        .expect("the kitchen has an initial arrangement");
    let mut at: HashMap<String, String> = initial
        .iter()
        .map(|(k, v)| (k.clone(), v.as_str().unwrap().to_string()))
        .collect();
    for (k, step) in plan["trajectory"].as_array().unwrap().iter().enumerate() {
        assert_eq!(step["step"].as_u64().unwrap(), k as u64 + 1);
        let o = step["object"].as_str().unwrap();
        assert_eq!(
            step["from"].as_str(),
            Some(at[o].as_str()),
            "step {k} picks {o} where it is"
        );
        at.insert(o.to_string(), step["to"].as_str().unwrap().to_string());
    }
    for p in plan["placements"].as_array().unwrap() {
        assert_eq!(
            at[p["object"].as_str().unwrap()],
            p["receptacle"].as_str().unwrap()
        );
    }
}

#[test]
fn planners_agree_and_seeds_are_reproducible() {
    let a = json_of(&[
        "plan",
        "--scene",
        "living_room",
        "--weights",
        "1,1,1,1",
        "--seed",
        "3",
        "--json",
    ]);
    let b = json_of(&[
        "plan",
        "--scene",
        "living_room",
        "--weights",
        "1,1,1,1",
        "--seed",
        "3",
        "--json",
    ]);
    assert_eq!(a["placements"], b["placements"]);
    let exact = json_of(&[
        "plan",
        "--scene",
        "living_room",
        "--weights",
        "1,1,1,1",
        "--planner",
        "exact",
        "--json",
    ]);
    assert_eq!(exact["planner"]["certified_optimal"], true);
    assert!((exact["reward"].as_f64().unwrap() - a["reward"].as_f64().unwrap()).abs() < 1e-9);
    let greedy = json_of(&[
        "plan",
        "--scene",
        "living_room",
        "--weights",
        "1,1,1,1",
        "--planner",
        "greedy",
        "--json",
    ]);
    assert!(greedy["reward"].as_f64().unwrap() <= exact["reward"].as_f64().unwrap() + 1e-12);
}

fn fails_with(args: &[&str], needles: &[&str]) {
    let out = cargo_bin_cmd!("whereto")
        .args(args)
        .env("WHERETO_DB", "/nonexistent/x.db")
        .output()
        .expect("runs");
    assert!(!out.status.success(), "{args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: stderr lacks '{n}': {err}");
    }
}

#[test]
fn bad_input_gets_a_clear_error() {
    fails_with(
        &["plan", "--scene", "garage", "--weights", "1,1,1,1"],
        &["no scene named 'garage'", "kitchen"],
    );
    fails_with(
        &["plan", "--scene", "kitchen", "--weights", "1,1,1"],
        &["expected 4 weights"],
    );
    fails_with(
        &["plan", "--scene", "kitchen", "--weights", "0,0,0,0"],
        &["all weights are zero"],
    );
    fails_with(
        &["plan", "--scene", "kitchen", "--weights", "1,NaN,1,1"],
        &["habitual", "not a number"],
    );
    fails_with(
        &["plan", "--scene", "kitchen", "--profile", "nope"],
        &["no profile named 'nope'"],
    );
    fails_with(
        &[
            "plan",
            "--scene",
            "kitchen",
            "--weights",
            "1,1,1,1",
            "--iterations",
            "0",
        ],
        &["at least 1"],
    );
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("room.json");
    let mut v: Value =
        serde_json::from_str(&std::fs::read_to_string("scenes/kitchen.json").unwrap()).unwrap();
    v["objects"][2]["usage"] = serde_json::json!(-3);
    std::fs::write(&bad, v.to_string()).unwrap();
    fails_with(
        &[
            "plan",
            "--scene",
            bad.to_str().unwrap(),
            "--weights",
            "1,1,1,1",
        ],
        &["room.json", "usage", "-3"],
    );
    std::fs::write(&bad, "{ not json").unwrap();
    fails_with(
        &["scene", "show", bad.to_str().unwrap()],
        &["room.json", "not a valid scene file"],
    );
}

#[test]
fn eval_reports_accuracy_and_jaccard() {
    let dir = tempfile::tempdir().unwrap();
    let plan = json_of(&[
        "plan",
        "--scene",
        "kitchen",
        "--profile",
        "balanced",
        "--json",
    ]);
    // Ground truth = the plan itself with two objects changed: accuracy 8/10, Jaccard 8/12.
    let mut truth = serde_json::Map::new();
    for (k, p) in plan["placements"].as_array().unwrap().iter().enumerate() {
        let r = if k < 2 {
            if p["receptacle"] == "countertop" {
                "drawers"
            } else {
                "countertop"
            }
        } else {
            p["receptacle"].as_str().unwrap()
        };
        truth.insert(p["object"].as_str().unwrap().into(), Value::from(r));
    }
    let f = dir.path().join("truth.json");
    std::fs::write(&f, Value::Object(truth).to_string()).unwrap();
    let v = json_of(&[
        "eval",
        "--scene",
        "kitchen",
        "--profile",
        "balanced",
        "--truth",
        f.to_str().unwrap(),
        "--json",
    ]);
    assert!((v["accuracy"].as_f64().unwrap() - 0.8).abs() < 1e-12);
    assert!((v["jaccard"].as_f64().unwrap() - 8.0 / 12.0).abs() < 1e-12);
    std::fs::write(&f, r#"{"apples": "garage"}"#).unwrap();
    fails_with(
        &[
            "eval",
            "--scene",
            "kitchen",
            "--profile",
            "balanced",
            "--truth",
            f.to_str().unwrap(),
        ],
        &["truth.json", "garage"],
    );
}

/// A tea towel hangs on the oven bar (0.4 m tall) and folds flat into a drawer (the
/// scene's `folded` size): shown in the drawers (v* there, spatial weights), the plan
/// puts it there folded, and says
/// so with the folded footprint; everything else stands as it is.
#[test]
fn soft_goods_fold_into_drawers() {
    let dir = tempfile::tempdir().unwrap();
    let demo = dir.path().join("towel.json");
    std::fs::write(
        &demo,
        r#"{"scene": "kitchen", "placements": [{"object": "tea towel", "receptacle": "drawers"}]}"#,
    )
    .unwrap();
    let demo = demo.to_string_lossy().into_owned();
    let plan = json_of(&[
        "plan",
        "--scene",
        "kitchen",
        "--demo",
        &demo,
        "--weights",
        "0.7,0.1,0.1,0.1",
        "--json",
    ]);
    let scene = json_of(&["scene", "show", "kitchen", "--json"]);
    let towel = scene["objects"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["id"] == "tea_towel")
        .expect("a tea towel");
    assert_eq!(towel["size"], serde_json::json!([0.25, 0.03, 0.4]));
    assert_eq!(towel["folded"], serde_json::json!([0.25, 0.18, 0.03]));
    for p in plan["placements"].as_array().unwrap() {
        if p["object"] == "tea_towel" {
            assert_eq!(p["receptacle"], "drawers", "{p}");
            assert_eq!(p["folded"], true, "{p}");
            let fp: Vec<f64> = serde_json::from_value(p["footprint"].clone()).unwrap();
            let mut sorted = fp.clone();
            sorted.sort_by(f64::total_cmp);
            assert_eq!(sorted, vec![0.18, 0.25], "the folded footprint: {p}");
            let why = p["explanation"].as_str().unwrap();
            assert!(why.starts_with("Tea towel → drawers (folded)"), "{why}");
        } else {
            assert_eq!(p["folded"], false, "{p}");
            assert!(
                !p["explanation"].as_str().unwrap().contains("folded"),
                "{p}"
            );
        }
    }
    // Why not on the fridge's shelves, folded? It fits there; the reason is another.
    let out = cargo_bin_cmd!("whereto")
        .args([
            "explain",
            "--scene",
            "kitchen",
            "--object",
            "tea_towel",
            "--versus",
            "fridge_interior",
            "--json",
        ])
        .env("WHERETO_DB", "/nonexistent/never-opened.db")
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["feasible"], true, "{v}");
}
