//! `whereto eval`: object accuracy and Jaccard similarity against a ground truth, and —
//! with demonstrations in force (`--demo`, or a `--user`'s stored ones) — on the objects
//! the demonstrations did not show, the held-out measure of issue 11.

use super::common::Target;
use anyhow::{Context, Result, bail};
use clap::Args;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use whereto::dialogue::names::Kind;
use whereto::learn::Demonstration;
use whereto::learn::demo::resolve;
use whereto::scene::Scene;
use whereto::session::Session;

#[derive(Args, Debug)]
pub struct EvalArgs {
    #[command(flatten)]
    pub target: Target,
    #[command(flatten)]
    pub llm: super::llm_args::LlmArgs,
    /// Ground truth: a JSON object {"object": "receptacle", ...} (ids or names, as a
    /// demonstration names them), or a demonstration file of the whole arrangement
    /// ({"placements": [...]}).
    #[arg(long)]
    pub truth: PathBuf,
    /// A demonstration of the room to plan with, as for `whereto plan --demo`
    /// (repeatable). The objects it shows are scored apart from the rest.
    #[arg(long = "demo", value_name = "FILE")]
    pub demos: Vec<PathBuf>,
    /// Show this fraction of the ground truth as a demonstration (chosen at random,
    /// seeded) and score the plan on the rest: the study's measure, e.g. `--show 0.5`.
    #[arg(long, value_name = "FRACTION", value_parser = fraction)]
    pub show: Option<f64>,
    /// With --show: how many random splits (seeds --split-seed, +1, …), scored together.
    #[arg(long, default_value_t = 1, requires = "show", value_parser = clap::value_parser!(u32).range(1..=100))]
    pub splits: u32,
    /// With --show: the seed of the first split.
    #[arg(long, default_value_t = 0, requires = "show")]
    pub split_seed: u64,
    /// Print the scores as JSON (every object, the held-out part, each split).
    #[arg(long)]
    pub json: bool,
}

/// `--show`: a fraction strictly between 0 and 1.
fn fraction(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(f) if f > 0.0 && f < 1.0 => Ok(f),
        _ => Err(format!(
            "expected a fraction between 0 and 1 (exclusive), e.g. 0.5; got '{}'",
            whereto::text::sanitize_snippet(text, 40)
        )),
    }
}

/// The ground truth in `path`: (object, receptacle) pairs of `scene`.
fn read_truth(path: &Path, scene: &Scene) -> Result<Vec<(usize, usize)>> {
    let shown = path.display().to_string();
    let text = whereto::input::read_text(path, super::demo_file::MAX_DEMO_BYTES)
        .with_context(|| format!("{shown}: cannot read the ground truth"))?;
    let value: Value = serde_json::from_str(text.strip_prefix('\u{feff}').unwrap_or(&text))
        .with_context(|| format!("{shown}: not JSON"))?;
    let Some(map) = value.as_object() else {
        bail!(
            "{shown}: expected a JSON object {{\"object\": \"receptacle\", ...}} or a demonstration {{\"placements\": [...]}}"
        );
    };
    let mut truth = Vec::new();
    if map.contains_key("placements") {
        let demo = Demonstration::parse(&text, scene, &shown)?;
        truth.extend(demo.placements.iter().map(|p| (p.object, p.receptacle)));
    } else {
        let mut texts: Vec<String> = Vec::new();
        for (o_text, r_text) in map {
            let o = resolve(scene, Kind::Object, o_text)
                .map_err(|e| anyhow::anyhow!("{shown}: {e}"))?;
            let Some(r_text) = r_text.as_str() else {
                bail!(
                    "{shown}: {}: expected a receptacle (a string), got {r_text}",
                    whereto::text::sanitize_snippet(o_text, 80)
                )
            };
            let r = resolve(scene, Kind::Receptacle, r_text).map_err(|e| {
                anyhow::anyhow!(
                    "{shown}: {}: {e}",
                    whereto::text::sanitize_snippet(o_text, 80)
                )
            })?;
            if let Some(k) = truth.iter().position(|&(x, _)| x == o) {
                bail!(
                    "{shown}: {} is named twice ('{}' and '{}'); give each object once",
                    scene.objects[o].id,
                    whereto::text::sanitize_snippet(&texts[k], 80),
                    whereto::text::sanitize_snippet(o_text, 80)
                );
            }
            truth.push((o, r));
            texts.push(o_text.clone());
        }
    }
    if truth.is_empty() {
        bail!("{shown}: the ground truth names no objects");
    }
    Ok(truth)
}

/// The objects the session's demonstrations show, in their order, and whether each
/// object of the room is one of them.
fn demonstrated(session: &Session) -> (Vec<usize>, Vec<bool>) {
    let order: Vec<usize> = Demonstration::merge(&session.demonstrations)
        .placements
        .iter()
        .map(|p| p.object)
        .collect();
    let mut shown = vec![false; session.scene().n_objects()];
    for &o in &order {
        shown[o] = true;
    }
    (order, shown)
}

/// One object's row of `--json`: where the truth and the plan (`recs`) put it.
fn row(scene: &Scene, recs: &[usize], (o, r): (usize, usize)) -> Value {
    json!({"object": scene.objects[o].id, "truth": scene.receptacles[r].id, "plan": scene.receptacles[recs[o]].id, "match": recs[o] == r})
}

pub fn run(args: &EvalArgs, db: &Path) -> Result<()> {
    match args.show {
        Some(fraction) => run_splits(args, db, fraction),
        None => run_once(args, db),
    }
}

/// `--show F --splits K`: K plans, each shown a seeded part of the truth, scored on the
/// objects that no demonstration showed.
fn run_splits(args: &EvalArgs, db: &Path, fraction: f64) -> Result<()> {
    let truth_file = args.truth.display().to_string();
    let (mut rows, mut right, mut total) = (Vec::new(), 0usize, 0usize);
    for k in 0..args.splits {
        let seed = args.split_seed + u64::from(k);
        let mut held = Vec::new();
        let (session, _) =
            args.target
                .session_with_extra(db, &args.demos, Some(&args.llm), |scene| {
                    let truth = read_truth(&args.truth, scene)?;
                    let source = format!("{truth_file} (shown part, split seed {seed})");
                    let (demo, rest) = Demonstration::split(&truth, fraction, seed, &source)
                        .with_context(|| {
                            format!(
                                "{truth_file}: --show needs a ground truth of two objects or more"
                            )
                        })?;
                    held = rest;
                    Ok(Some(demo))
                })?;
        if args.splits == 1 {
            for n in &session.notices {
                eprintln!("note: {}", whereto::text::sanitize(n));
            }
        }
        let scene = session.scene();
        let (order, shown) = demonstrated(&session);
        held.retain(|&(o, _)| !shown[o]);
        let outcome = session.plan(None)?;
        let recs = outcome.plan.receptacles(scene);
        let hits = held.iter().filter(|&&(o, r)| recs[o] == r).count();
        right += hits;
        total += held.len();
        let shown_ids: Vec<&str> = order
            .iter()
            .map(|&o| scene.objects[o].id.as_str())
            .collect();
        let per: Vec<Value> = held.iter().map(|&h| row(scene, &recs, h)).collect();
        if !args.json {
            println!(
                "split seed {seed}: shown {}; weights {} ({}); {hits} of {} not shown right",
                shown_ids.join(", "),
                session.weights(),
                session.weights_origin.key(),
                held.len()
            );
            for &(o, r) in held.iter().filter(|&&(o, r)| recs[o] != r) {
                println!(
                    "  ✗ {:<24} plan {:<24} truth {}",
                    scene.objects[o].id, scene.receptacles[recs[o]].id, scene.receptacles[r].id
                );
            }
        }
        rows.push(json!({
            "seed": seed, "shown": shown_ids, "weights": session.weights().to_json(),
            "weights_source": session.weights_origin.key(), "held_out": held.len(), "right": hits,
            "accuracy": (!held.is_empty()).then(|| hits as f64 / held.len() as f64),
            "per_object": per,
        }));
    }
    let accuracy = (total > 0).then(|| right as f64 / total as f64);
    if args.json {
        println!(
            "{}",
            whereto::output::json_pretty(&json!({
                "truth": truth_file, "show": fraction, "splits": rows,
                "held_out": total, "right": right, "accuracy": accuracy,
            }))
        );
    } else {
        match accuracy {
            Some(a) => println!(
                "over {} split{}: {right} of {total} not shown right (object accuracy {a:.3})",
                args.splits,
                if args.splits == 1 { "" } else { "s" }
            ),
            None => println!(
                "nothing was held out: the demonstrations showed every object of the ground truth"
            ),
        }
    }
    Ok(())
}

/// One plan against the whole ground truth (and, with demonstrations, on the objects
/// they did not show).
fn run_once(args: &EvalArgs, db: &Path) -> Result<()> {
    let (session, _) = args.target.session_with(db, &args.demos, Some(&args.llm))?;
    for n in &session.notices {
        eprintln!("note: {}", whereto::text::sanitize(n));
    }
    let scene = session.scene();
    let truth = read_truth(&args.truth, scene)?;
    let outcome = session.plan(None)?;
    let recs = outcome.plan.receptacles(scene);
    let (accuracy, jaccard) = whereto::report::agreement(&recs, &truth);
    let (_, shown) = demonstrated(&session);
    let held_out: Vec<(usize, usize)> = truth.iter().copied().filter(|&(o, _)| !shown[o]).collect();
    let held = (!session.demonstrations.is_empty()).then(|| {
        let (a, j) = whereto::report::agreement(&recs, &held_out);
        (held_out.len(), a, j)
    });
    let missing: Vec<&str> = (0..scene.n_objects())
        .filter(|i| !truth.iter().any(|(o, _)| o == i))
        .map(|i| scene.objects[i].id.as_str())
        .collect();
    if args.json {
        let per: Vec<_> = truth
            .iter()
            .map(|&(o, r)| {
                let mut v = row(scene, &recs, (o, r));
                v["demonstrated"] = json!(shown[o]);
                v
            })
            .collect();
        let not_demonstrated = match held {
            Some((k, a, j)) if k > 0 => json!({"objects": k, "accuracy": a, "jaccard": j}),
            Some(_) => json!({"objects": 0, "accuracy": null, "jaccard": null}),
            None => Value::Null,
        };
        println!(
            "{}",
            whereto::output::json_pretty(&json!({
                "scene": scene.id, "weights": session.weights().to_json(), "accuracy": accuracy, "jaccard": jaccard,
                "objects": truth.len(), "not_in_truth": missing, "per_object": per, "reward": outcome.plan.reward,
                "demonstrated": truth.len() - held_out.len(), "not_demonstrated": not_demonstrated,
            }))
        );
        return Ok(());
    }
    for &(o, r) in &truth {
        println!(
            "  {} {:<24} plan {:<24} truth {}{}",
            if recs[o] == r { "✓" } else { "✗" },
            scene.objects[o].id,
            scene.receptacles[recs[o]].id,
            scene.receptacles[r].id,
            if shown[o] { "  (demonstrated)" } else { "" }
        );
    }
    println!(
        "object accuracy {accuracy:.3}  Jaccard {jaccard:.3}  over {} objects",
        truth.len()
    );
    match held {
        Some((0, _, _)) => {
            println!("note: every object of the ground truth was demonstrated: nothing held out")
        }
        Some((k, a, j)) => {
            println!("on the {k} not demonstrated: object accuracy {a:.3}  Jaccard {j:.3}")
        }
        None => {}
    }
    if !missing.is_empty() {
        println!("note: not in the ground truth: {}", missing.join(", "));
    }
    Ok(())
}
