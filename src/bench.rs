//! `whereto bench`: planner quality and speed on the reference scenes and on synthetic
//! scenes of N = 10, 20, 50, 100 objects. Figures are measured in one run, so compare
//! them as ratios (these machines are noisy).

use crate::constructs::Weights;
use crate::planner::mcts::{Actions, MctsConfig, Rollout, mcts};
use crate::planner::{Budget, Constraints, Problem, greedy, solve_exact};
use crate::scene::{self, Scene, synthetic::synthetic};
use serde_json::{Value, json};
use std::time::{Duration, Instant};

/// The Table 3 profiles.
pub const PROFILES: [(&str, [f64; 4]); 4] = [
    ("spatial-dominant", [0.37, 0.29, 0.17, 0.17]),
    ("balanced", [0.25, 0.25, 0.25, 0.25]),
    ("habitual-dominant", [0.34, 0.40, 0.18, 0.08]),
    ("semantic-dominant", [0.26, 0.21, 0.30, 0.23]),
];

/// Options: `quick` shrinks budgets (for CI smoke runs).
#[derive(Debug, Clone, Copy)]
pub struct BenchOptions {
    pub quick: bool,
    pub seeds: u64,
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

/// One reference-scene × profile row.
fn reference_row(scene: &Scene, profile: &str, w: [f64; 4], seeds: u64) -> Value {
    let weights = Weights::new(w).expect("table 3 weights are valid");
    let p = Problem::new(scene, weights, Constraints::default())
        .expect("reference scenes are satisfiable");
    let t = Instant::now();
    let exact = solve_exact(&p, Some(Duration::from_secs(120)));
    let exact_ms = ms(t.elapsed());
    let mut hits = 0;
    let mut worst_gap: f64 = 0.0;
    let mut times = Vec::new();
    for seed in 0..seeds {
        let cfg = MctsConfig {
            seed,
            ..MctsConfig::default()
        };
        let t = Instant::now();
        let m = mcts(&p, &cfg, None);
        times.push(ms(t.elapsed()));
        let gap = exact.reward - m.reward;
        if gap.abs() < 1e-9 {
            hits += 1;
        }
        worst_gap = worst_gap.max(gap);
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    let g = greedy(&p);
    json!({
        "scene": scene.id, "profile": profile,
        "exact": {"reward": exact.reward, "ms": exact_ms, "certified": exact.stats.certified, "nodes": exact.stats.nodes},
        "mcts": {"iterations": crate::planner::DEFAULT_ITERATIONS, "median_ms": median, "optimal_runs": hits, "runs": seeds, "worst_gap": worst_gap},
        "greedy": {"reward": g.reward, "gap": exact.reward - g.reward},
        "exact_over_mcts_time": exact_ms / median,
    })
}

/// Iterations per second of MCTS variants on a scene (no polish, so the loop itself is measured).
fn throughput(p: &Problem, iterations: u64) -> Value {
    let mut out = serde_json::Map::new();
    for (name, rollout, actions) in [
        ("uct-random-rollout", Rollout::Random, Actions::Slot),
        (
            "default-rollout",
            Rollout::EpsilonGreedy(0.5),
            Actions::Receptacle,
        ),
    ] {
        let cfg = MctsConfig {
            seed: 1,
            budget: Budget::iterations(iterations),
            rollout,
            actions,
            polish: false,
            ..MctsConfig::default()
        };
        let t = Instant::now();
        let m = mcts(p, &cfg, None);
        let secs = t.elapsed().as_secs_f64();
        out.insert(name.into(), json!({"iterations": m.stats.iterations, "seconds": secs, "per_second": m.stats.iterations as f64 / secs, "reward": m.reward}));
    }
    Value::Object(out)
}

/// A synthetic-scene row: MCTS at several time budgets against the best known R.
fn synthetic_row(n: usize, m: usize, opts: BenchOptions) -> Value {
    let scene = scene::from_scene_file(synthetic(n, m, 1), "synthetic")
        .expect("synthetic scenes are valid");
    let weights = Weights::uniform();
    let p = Problem::new(&scene, weights, Constraints::default())
        .expect("synthetic scenes are satisfiable");
    let budgets: &[u64] = if opts.quick {
        &[10, 100]
    } else {
        &[10, 100, 1000]
    };
    let mut runs = Vec::new();
    let mut best_known = f64::NEG_INFINITY;
    for &b in budgets {
        let cfg = MctsConfig {
            seed: 1,
            budget: Budget::time(Duration::from_millis(b)),
            ..MctsConfig::default()
        };
        let r = mcts(&p, &cfg, None);
        best_known = best_known.max(r.reward);
        runs.push((b, r.reward, r.stats.iterations));
    }
    // Exact where tractable (time-limited; certified tells whether it finished).
    let exact_limit = Duration::from_millis(if opts.quick {
        500
    } else if n <= 20 {
        20_000
    } else {
        3_000
    });
    let t = Instant::now();
    let exact = solve_exact(&p, Some(exact_limit));
    let exact_ms = ms(t.elapsed());
    best_known = best_known.max(exact.reward);
    if !opts.quick {
        let long = mcts(
            &p,
            &MctsConfig {
                seed: 2,
                budget: Budget::time(Duration::from_secs(5)),
                ..MctsConfig::default()
            },
            None,
        );
        best_known = best_known.max(long.reward);
    }
    let g = greedy(&p);
    json!({
        "n": n, "receptacles": m, "slots": scene.slots.len(),
        "mcts": runs.iter().map(|&(b, r, it)| json!({"budget_ms": b, "reward": r, "iterations": it, "ratio_to_best_known": r / best_known})).collect::<Vec<_>>(),
        "exact": {"reward": exact.reward, "ms": exact_ms, "certified": exact.stats.certified},
        "greedy": {"reward": g.reward, "ratio_to_best_known": g.reward / best_known},
        "best_known": best_known,
    })
}

/// Run the whole benchmark.
pub fn run(opts: BenchOptions) -> Value {
    let mut reference = Vec::new();
    for (id, _) in scene::REFERENCE_SCENES {
        let s = crate::input::load_scene(id).expect("reference scenes load");
        for (name, w) in PROFILES {
            reference.push(reference_row(&s, name, w, opts.seeds));
        }
    }
    let ten = scene::from_scene_file(synthetic(10, 9, 1), "synthetic").expect("valid");
    let p10 = Problem::new(&ten, Weights::uniform(), Constraints::default()).expect("satisfiable");
    let kitchen = crate::input::load_scene("kitchen").expect("loads");
    let pk =
        Problem::new(&kitchen, Weights::uniform(), Constraints::default()).expect("satisfiable");
    let iters = if opts.quick { 20_000 } else { 200_000 };
    let sizes: &[(usize, usize)] = &[(10, 9), (20, 12), (50, 20), (100, 30)];
    let synthetic_rows: Vec<Value> = sizes
        .iter()
        .map(|&(n, m)| synthetic_row(n, m, opts))
        .collect();
    json!({
        "reference": reference,
        "throughput": {"synthetic_n10": throughput(&p10, iters), "kitchen": throughput(&pk, iters)},
        "synthetic": synthetic_rows,
        "quick": opts.quick,
    })
}

/// Render the benchmark as text tables.
pub fn render(v: &Value) -> String {
    let mut s = String::new();
    s += "Reference scenes: exact optimum vs MCTS (default budget)\n";
    s += "scene        profile             exact R    exact ms  cert  MCTS ms  optimal  worst gap   exact/MCTS time  greedy gap\n";
    for r in v["reference"].as_array().into_iter().flatten() {
        s += &format!(
            "{:<12} {:<19} {:.6}  {:>8.1}  {:<5} {:>7.1}  {:>3}/{:<3}  {:>9.2e}   {:>8.1}×        {:.2e}\n",
            r["scene"].as_str().unwrap_or(""),
            r["profile"].as_str().unwrap_or(""),
            r["exact"]["reward"].as_f64().unwrap_or(0.0),
            r["exact"]["ms"].as_f64().unwrap_or(0.0),
            r["exact"]["certified"].as_bool().unwrap_or(false),
            r["mcts"]["median_ms"].as_f64().unwrap_or(0.0),
            r["mcts"]["optimal_runs"].as_u64().unwrap_or(0),
            r["mcts"]["runs"].as_u64().unwrap_or(0),
            r["mcts"]["worst_gap"].as_f64().unwrap_or(0.0),
            r["exact_over_mcts_time"].as_f64().unwrap_or(0.0),
            r["greedy"]["gap"].as_f64().unwrap_or(0.0),
        );
    }
    s += "\nThroughput (no polish):\n";
    for (scene, t) in v["throughput"].as_object().into_iter().flatten() {
        for (name, x) in t.as_object().into_iter().flatten() {
            s += &format!(
                "  {:<14} {:<20} {:>10.0} iterations/s\n",
                scene,
                name,
                x["per_second"].as_f64().unwrap_or(0.0)
            );
        }
    }
    s += "\nSynthetic scenes (uniform weights): MCTS R / best known R\n";
    s += "  N    M  slots  budgets (ms → ratio)                       exact (ms, certified)    greedy ratio\n";
    for r in v["synthetic"].as_array().into_iter().flatten() {
        let budgets: Vec<String> = r["mcts"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|b| {
                format!(
                    "{}→{:.4}",
                    b["budget_ms"],
                    b["ratio_to_best_known"].as_f64().unwrap_or(0.0)
                )
            })
            .collect();
        s += &format!(
            "  {:<4} {:<2} {:<5}  {:<42} {:.6} ({:.0} ms, {})   {:.4}\n",
            r["n"],
            r["receptacles"],
            r["slots"],
            budgets.join("  "),
            r["exact"]["reward"].as_f64().unwrap_or(0.0),
            r["exact"]["ms"].as_f64().unwrap_or(0.0),
            r["exact"]["certified"].as_bool().unwrap_or(false),
            r["greedy"]["ratio_to_best_known"].as_f64().unwrap_or(0.0),
        );
    }
    s
}
