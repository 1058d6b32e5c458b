//! `whereto bench`: planner quality and speed on the reference scenes and on synthetic
//! scenes of N = 10, 30, 100, 300, 1,000 objects (M = N/5 receptacles). Figures are
//! measured in one run, so compare them as ratios (these machines are noisy).
//!
//! Per synthetic N: the time to the first feasible plan (building the problem finds one),
//! MCTS R at 10 ms / 100 ms / 1 s as a fraction of the best R known (the best of every run
//! here), the upper bound on R and the certified gap (bound − R) / bound, iterations per
//! second, greedy time and ratio, the exact solver with a time limit, a replan after a
//! re-weight, how far each time-budgeted run went over its budget, and the peak resident
//! memory of this process while the row ran (Linux: VmHWM after resetting it through
//! /proc/self/clear_refs; elsewhere the process's lifetime peak, ru_maxrss).

use crate::constructs::{Incremental, Weights};
use crate::planner::mcts::{Actions, MctsConfig, Rollout, mcts};
use crate::planner::{
    Budget, Constraints, Plan, PlanOptions, PlannerKind, Problem, greedy, greedy_until, replan,
    solve_exact,
};
use crate::scene::{self, Scene, synthetic::synthetic, synthetic::synthetic_with};
use serde_json::{Value, json};
use std::time::{Duration, Instant};

/// The Table 3 profiles.
pub const PROFILES: [(&str, [f64; 4]); 4] = [
    ("spatial-dominant", [0.37, 0.29, 0.17, 0.17]),
    ("balanced", [0.25, 0.25, 0.25, 0.25]),
    ("habitual-dominant", [0.34, 0.40, 0.18, 0.08]),
    ("semantic-dominant", [0.26, 0.21, 0.30, 0.23]),
];

/// Options: `quick` shrinks budgets and sizes (for CI smoke runs).
#[derive(Debug, Clone, Copy)]
pub struct BenchOptions {
    pub quick: bool,
    pub seeds: u64,
    /// Only the synthetic row of this N (M = N/5), nothing else.
    pub only: Option<usize>,
    /// Only the whole home given as names (`bench_home`), nothing else.
    pub home: bool,
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

/// Peak resident memory of this process.
mod memory {
    /// Reset the peak (Linux: writing 5 to clear_refs resets VmHWM). Whether it worked.
    pub fn reset() -> bool {
        std::fs::write("/proc/self/clear_refs", "5").is_ok()
    }

    /// Peak resident set in MiB, and what was measured.
    pub fn peak(reset_worked: bool) -> (Option<f64>, &'static str) {
        if reset_worked
            && let Ok(status) = std::fs::read_to_string("/proc/self/status")
            && let Some(kib) = status
                .lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        {
            return (Some(kib / 1024.0), "VmHWM since the row began");
        }
        // SAFETY: getrusage only writes the struct it is given.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        let ok = unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut usage) } == 0;
        if ok {
            // ru_maxrss is in KiB on Linux.
            (
                Some(usage.ru_maxrss as f64 / 1024.0),
                "ru_maxrss: process lifetime peak",
            )
        } else {
            (None, "unavailable")
        }
    }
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

/// MCTS with a time budget on a fresh copy of the problem (no bound or shortlist cached
/// from an earlier run), and its wall time.
fn timed_mcts(p: &Problem, budget_ms: u64, seed: u64) -> (Plan, f64) {
    let fresh = p.with_weights(p.weights);
    let cfg = MctsConfig {
        seed,
        budget: Budget::time(Duration::from_millis(budget_ms)),
        ..MctsConfig::default()
    };
    let t = Instant::now();
    let plan = mcts(&fresh, &cfg, None);
    (plan, ms(t.elapsed()))
}

/// A synthetic-scene row (see the module comment).
fn scale_row(n: usize, m: usize, big: f64, opts: BenchOptions) -> Value {
    let reset = memory::reset();
    let scene = scene::from_scene_file(synthetic_with(n, m, 1, big), "synthetic")
        .expect("synthetic scenes are valid");
    let weights = Weights::uniform();
    let t = Instant::now();
    let p = Problem::new(&scene, weights, Constraints::default())
        .expect("synthetic scenes are satisfiable");
    let problem_ms = ms(t.elapsed());
    let mut best_known = p.eval.reward(p.feasible());
    let mut bound = f64::INFINITY;
    let note = |plan: &Plan, best_known: &mut f64, bound: &mut f64| {
        *best_known = best_known.max(plan.reward);
        if let Some(b) = plan.stats.bound {
            *bound = bound.min(b);
        }
    };
    // Greedy (and greedy held to 10 ms). Every run gets a fresh copy of the problem
    // (dropped after it), so no run profits from tables an earlier one built.
    let (g, greedy_ms) = {
        let fresh = p.with_weights(weights);
        let t = Instant::now();
        let g = greedy(&fresh);
        (g, ms(t.elapsed()))
    };
    note(&g, &mut best_known, &mut bound);
    let (g10, greedy10_ms) = {
        let fresh = p.with_weights(weights);
        let t = Instant::now();
        let g = greedy_until(&fresh, Some(Instant::now() + Duration::from_millis(10)));
        (g, ms(t.elapsed()))
    };
    note(&g10, &mut best_known, &mut bound);
    // The first complete plan from MCTS: one iteration.
    let (one, one_ms) = {
        let fresh = p.with_weights(weights);
        let t = Instant::now();
        let one = mcts(
            &fresh,
            &MctsConfig {
                seed: 1,
                budget: Budget::iterations(1),
                ..MctsConfig::default()
            },
            None,
        );
        (one, ms(t.elapsed()))
    };
    note(&one, &mut best_known, &mut bound);
    // MCTS at time budgets.
    let budgets: &[u64] = if opts.quick {
        &[10, 100]
    } else {
        &[10, 100, 1000]
    };
    let mut runs = Vec::new();
    let mut last = None;
    for &b in budgets {
        let (plan, took) = timed_mcts(&p, b, 1);
        note(&plan, &mut best_known, &mut bound);
        runs.push((
            b,
            plan.reward,
            took,
            plan.stats.iterations,
            plan.stats.bound,
        ));
        last = Some(plan);
    }
    // The exact solver with a time limit (returns its incumbent and bound when cut short).
    let exact_limit = if opts.quick { 100 } else { 1000 };
    let (exact, exact_ms) = {
        let fresh = p.with_weights(weights);
        let t = Instant::now();
        let exact = solve_exact(&fresh, Some(Duration::from_millis(exact_limit)));
        (exact, ms(t.elapsed()))
    };
    note(&exact, &mut best_known, &mut bound);
    // The relaxation on its own: its bound and its assignment's R.
    let (relax, relax_ms) = {
        let fresh = p.with_weights(weights);
        let t = Instant::now();
        let relax = crate::planner::bound::relax(&fresh, None);
        (relax, ms(t.elapsed()))
    };
    let auction_r = relax
        .as_ref()
        .and_then(|r| r.assignment.as_ref())
        .map(|a| p.eval.reward(a));
    if let Some(r) = &relax {
        bound = bound.min(r.bound);
    }
    if let Some(r) = auction_r {
        best_known = best_known.max(r);
    }
    if !opts.quick {
        let (long, _) = timed_mcts(&p, 3000, 2);
        note(&long, &mut best_known, &mut bound);
    }
    // A replan after a re-weight: the previous plan as the warm start, the default budget.
    let w2 = Weights::new(PROFILES[0].1).expect("table 3 weights are valid");
    let previous = last.map(|pl| pl.arrangement).unwrap_or_default();
    let t = Instant::now();
    let p2 = p.with_weights(w2);
    let re = replan(
        &p2,
        PlanOptions {
            kind: PlannerKind::Mcts,
            seed: 1,
            budget: Budget::iterations(crate::planner::DEFAULT_ITERATIONS),
            progress: None,
        },
        &previous,
    );
    let replan_ms = ms(t.elapsed());
    let top = *budgets.last().unwrap_or(&100);
    let (fresh2, _) = timed_mcts(&p2, top, 1);
    // Incremental ΔR of a move against a full evaluation of R (per call).
    let (delta_ns, full_ns) = {
        let x = g.arrangement.clone();
        let inc = Incremental::new(&p.eval, &x);
        let moves: Vec<(usize, usize)> = (0..20_000)
            .map(|k| {
                let i = (k * 7919) % n;
                (i, p.candidates[i][(k * 104_729) % p.candidates[i].len()])
            })
            .collect();
        let t = Instant::now();
        let sum: f64 = moves.iter().map(|&(i, t)| inc.delta_move(i, t)).sum();
        let delta = t.elapsed().as_secs_f64() * 1e9 / moves.len() as f64;
        let reps = (200_000 / n).max(3);
        let t = Instant::now();
        let total: f64 = (0..reps).map(|_| p.eval.reward(&x)).sum();
        let full = t.elapsed().as_secs_f64() * 1e9 / reps as f64;
        std::hint::black_box((sum, total));
        (delta, full)
    };
    let explain = crate::bench_explain::explain_row(&scene, weights, &g.arrangement);
    let (peak_mib, peak_what) = memory::peak(reset);
    let at_top = runs.last().map_or(0.0, |r| r.1);
    let gap = |r: f64| ((bound - r) / bound).max(0.0);
    json!({
        "n": n, "receptacles": m, "slots": scene.slots.len(), "cells": scene.cells.len(),
        "pairs": scene.affinity.n_pairs(), "big_objects": big,
        "first_feasible_ms": problem_ms,
        "first_plan": {"ms": one_ms, "reward": one.reward},
        "mcts": runs.iter().map(|&(b, r, took, it, bd)| json!({
            "budget_ms": b, "reward": r, "ms": took, "over_budget": took / b as f64,
            "iterations": it, "iterations_per_s": it as f64 / (took / 1000.0),
            "ratio_to_best_known": r / best_known, "bound": bd,
            "gap": bd.map(|x| ((x - r) / x).max(0.0)),
        })).collect::<Vec<_>>(),
        "greedy": {"reward": g.reward, "ms": greedy_ms, "ratio_to_best_known": g.reward / best_known,
                   "held_to_10ms": {"ms": greedy10_ms, "reward": g10.reward}},
        "exact": {"reward": exact.reward, "ms": exact_ms, "limit_ms": exact_limit,
                  "over_budget": exact_ms / exact_limit as f64, "certified": exact.stats.certified,
                  "bound": exact.stats.bound, "ratio_to_best_known": exact.reward / best_known},
        "relaxation": {"ms": relax_ms, "bound": relax.as_ref().map(|r| r.bound),
                       "assignment_reward": auction_r, "converged": relax.as_ref().map(|r| r.converged)},
        "best_known": best_known,
        "bound": bound,
        "gap_at_top_budget": gap(at_top),
        "replan": {"ms": replan_ms, "reward": re.reward, "fresh_reward": fresh2.reward,
                   "fresh_budget_ms": top, "ratio_to_fresh": re.reward / fresh2.reward,
                   "iterations": re.stats.iterations},
        "explain": explain,
        "incremental": {"delta_move_ns": delta_ns, "full_reward_ns": full_ns, "full_over_delta": full_ns / delta_ns},
        "peak_rss_mib": peak_mib, "peak_rss_measure": peak_what,
    })
}

/// Run the whole benchmark.
pub fn run(opts: BenchOptions) -> Value {
    if opts.home {
        return json!({
            "reference": [], "throughput": {}, "synthetic": [],
            "whole_home": crate::bench_home::row(opts.quick),
            "quick": opts.quick,
        });
    }
    if let Some(n) = opts.only {
        let n = n.clamp(1, scene::MAX_OBJECTS);
        return json!({
            "reference": [], "throughput": {},
            "synthetic": [scale_row(n, (n / 5).max(2), 0.0, opts)],
            "quick": opts.quick,
        });
    }
    let mut reference = Vec::new();
    for (id, _) in scene::REFERENCE_SCENES {
        let s = crate::scenes::load_scene(id).expect("reference scenes load");
        for (name, w) in PROFILES {
            reference.push(reference_row(&s, name, w, opts.seeds));
        }
    }
    let ten = scene::from_scene_file(synthetic(10, 9, 1), "synthetic").expect("valid");
    let p10 = Problem::new(&ten, Weights::uniform(), Constraints::default()).expect("satisfiable");
    let kitchen = crate::scenes::load_scene("kitchen").expect("loads");
    let pk =
        Problem::new(&kitchen, Weights::uniform(), Constraints::default()).expect("satisfiable");
    let iters = if opts.quick { 20_000 } else { 200_000 };
    let throughput =
        json!({"synthetic_n10": throughput(&p10, iters), "kitchen": throughput(&pk, iters)});
    let sizes: &[(usize, usize, f64)] = if opts.quick {
        &[(10, 2, 0.0), (30, 6, 0.0), (100, 20, 0.0)]
    } else {
        &[
            (10, 2, 0.0),
            (30, 6, 0.0),
            (100, 20, 0.0),
            (300, 60, 0.0),
            (300, 60, 0.05),
            (1000, 200, 0.0),
        ]
    };
    let scale_rows: Vec<Value> = sizes
        .iter()
        .map(|&(n, m, big)| scale_row(n, m, big, opts))
        .collect();
    json!({
        "reference": reference,
        "throughput": throughput,
        "synthetic": scale_rows,
        "whole_home": crate::bench_home::row(opts.quick),
        "quick": opts.quick,
    })
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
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
            f(&r["exact"]["reward"]),
            f(&r["exact"]["ms"]),
            r["exact"]["certified"].as_bool().unwrap_or(false),
            f(&r["mcts"]["median_ms"]),
            r["mcts"]["optimal_runs"].as_u64().unwrap_or(0),
            r["mcts"]["runs"].as_u64().unwrap_or(0),
            f(&r["mcts"]["worst_gap"]),
            f(&r["exact_over_mcts_time"]),
            f(&r["greedy"]["gap"]),
        );
    }
    s += "\nThroughput (no polish):\n";
    for (scene, t) in v["throughput"].as_object().into_iter().flatten() {
        for (name, x) in t.as_object().into_iter().flatten() {
            s += &format!(
                "  {:<14} {:<20} {:>10.0} iterations/s\n",
                scene,
                name,
                f(&x["per_second"])
            );
        }
    }
    s += "\nSynthetic scenes (uniform weights, M = N/5). R/best: MCTS R over the best R known at each\n";
    s += "time budget (ms actually taken); bound: upper bound on R; gap: (bound − R)/bound at the largest budget\n";
    s += "     N    M  slots  pairs  1st feasible  1st plan  MCTS R/best (ms taken) at budgets               bound     gap    it/s\n";
    let rows: Vec<&Value> = v["synthetic"].as_array().into_iter().flatten().collect();
    let label = |r: &Value| {
        let u = |k: &str| r[k].as_u64().unwrap_or(0);
        format!(
            "{:>4}{} {:>4} {:>6} {:>6}",
            u("n"),
            if f(&r["big_objects"]) > 0.0 { "b" } else { " " },
            u("receptacles"),
            u("slots"),
            u("pairs")
        )
    };
    for r in &rows {
        let budgets: Vec<String> = r["mcts"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|b| {
                format!(
                    "{}→{:.4} ({:.0})",
                    b["budget_ms"],
                    f(&b["ratio_to_best_known"]),
                    f(&b["ms"])
                )
            })
            .collect();
        let top = r["mcts"].as_array().and_then(|a| a.last()).cloned();
        s += &format!(
            "  {}  {:>9.2}ms {:>7.1}ms  {:<48} {:.5}  {:>5.2}%  {:>6.0}\n",
            label(r),
            f(&r["first_feasible_ms"]),
            f(&r["first_plan"]["ms"]),
            budgets.join("  "),
            f(&r["bound"]),
            100.0 * f(&r["gap_at_top_budget"]),
            top.as_ref().map_or(f64::NAN, |t| f(&t["iterations_per_s"])),
        );
    }
    s += "\n     N    M  slots  pairs  greedy ms  R/best  exact (ms, R/best, cert)  replan ms  R/fresh  ΔR ns  full R ns  worst ms/budget  peak MiB\n";
    for r in &rows {
        let worst = r["mcts"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|b| f(&b["over_budget"]))
            .chain([f(&r["exact"]["over_budget"])])
            .fold(0.0, f64::max);
        s += &format!(
            "  {}  {:>9.1} {:>7.4}   {:>6.0}, {:.4}, {:<5}    {:>9.1}  {:>7.4} {:>6.0} {:>10.0}  {:>15.3}  {:>8.1}\n",
            label(r),
            f(&r["greedy"]["ms"]),
            f(&r["greedy"]["ratio_to_best_known"]),
            f(&r["exact"]["ms"]),
            f(&r["exact"]["ratio_to_best_known"]),
            r["exact"]["certified"].as_bool().unwrap_or(false),
            f(&r["replan"]["ms"]),
            f(&r["replan"]["ratio_to_fresh"]),
            f(&r["incremental"]["delta_move_ns"]),
            f(&r["incremental"]["full_reward_ns"]),
            worst,
            f(&r["peak_rss_mib"]),
        );
    }
    s += "\nExplaining every placement of the greedy plan: the runner-ups found by bounding whole receptacles\n";
    s += "(explain::runner_up) against reading every slot, in the same run\n";
    s += "     N    M  slots  pairs  explain_all ms  runner-ups ms  every slot ms  every/bounded  agree\n";
    for r in &rows {
        let e = &r["explain"];
        s += &format!(
            "  {}  {:>14.1}  {:>13.1}  {:>13.1}  {:>12.1}×  {}\n",
            label(r),
            f(&e["explain_all_ms"]),
            f(&e["runner_ups_ms"]),
            f(&e["runner_ups_every_slot_ms"]),
            f(&e["every_slot_over_bounded"]),
            e["agree"].as_bool().unwrap_or(false),
        );
    }
    if let Some(r) = v["synthetic"].as_array().and_then(|a| a.first()) {
        s += &format!(
            "  (b: 5% of the objects need a block of two cells; peak memory: {})\n",
            r["peak_rss_measure"].as_str().unwrap_or("")
        );
    }
    if v["whole_home"].is_object() {
        s += &crate::bench_home::render(&v["whole_home"]);
    }
    s
}
