//! `whereto priors`: derive the commonsense priors (f4) of a scene with an LLM, show them
//! beside the curated ones, store them in the cache, and optionally write an updated
//! scene file with provenance `llm:<model>`.

use super::llm_args::LlmArgs;
use anyhow::Context;
use serde_json::{Value, json};
use std::io::Write;
use std::path::PathBuf;
use whereto::llm::{
    PriorCache, PriorSource, PriorsOptions, PriorsOutcome, build_backend, derive_priors,
};
use whereto::scene::{self, Scene};
use whereto::text::sanitize_snippet;

#[derive(clap::Args, Debug, Clone)]
pub struct PriorsArgs {
    /// A reference scene id (kitchen, living_room) or a scene file.
    #[arg(long, value_name = "ID|PATH")]
    pub scene: String,
    #[command(flatten)]
    pub llm: LlmArgs,
    /// Ask the LLM again even when the cache has an answer.
    #[arg(long)]
    pub refresh: bool,
    /// Print JSON: {scene, model, source, commonsense: [{object, receptacle, score}], ...}.
    #[arg(long)]
    pub json: bool,
    /// Write the scene, with the derived priors and provenance llm:<model>, to FILE.
    #[arg(long, value_name = "FILE")]
    pub write: Option<PathBuf>,
}

/// Run `priors`, printing to stdout/stderr.
pub fn run(args: &PriorsArgs, cache: &dyn PriorCache) -> anyhow::Result<()> {
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    run_to(args, cache, &mut stdout.lock(), &mut stderr.lock())
}

/// Run `priors` with explicit output streams. Exits with an error (after printing the
/// curated priors) when the LLM could not be used.
pub fn run_to(
    args: &PriorsArgs,
    cache: &dyn PriorCache,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> anyhow::Result<()> {
    let scene = whereto::scenes::load_scene(&args.scene)
        .with_context(|| format!("cannot load scene {:?}", args.scene))?;
    let resolved = args.llm.resolve()?;
    for w in &resolved.warnings {
        writeln!(err, "warning: {w}")?;
    }
    let backend = build_backend(&resolved)?;
    if backend.is_none() {
        writeln!(
            err,
            "note: the LLM is off (use --llm openai|ollama|replay:FILE|record:FILE); showing the curated priors"
        )?;
    }
    let opts = PriorsOptions {
        refresh: args.refresh,
        arrangement: None,
    };
    let outcome = derive_priors(&scene, backend.as_deref(), cache, &opts);
    for w in &outcome.warnings {
        writeln!(err, "warning: {w}")?;
    }
    if let Some(e) = &outcome.error {
        let fallback = match outcome.source {
            PriorSource::Cache => "the cached LLM priors",
            _ => "the curated priors",
        };
        // The error once, first; then what is shown instead, marked as the fallback.
        writeln!(err, "error: the LLM could not be used: {e}")?;
        writeln!(
            err,
            "fallback: the priors shown are {fallback}, not a new LLM answer; planning would use them too; nothing was written"
        )?;
    }
    if args.json {
        writeln!(
            out,
            "{}",
            whereto::output::json_pretty(&to_json(&scene, &outcome))
        )?;
    } else {
        print_table(&scene, &outcome, out)?;
    }
    if outcome.error.is_some() {
        // Already said above: exit 1 without repeating it.
        return Err(super::reported::Reported.into());
    }
    if let Some(path) = &args.write {
        write_scene(&scene, &outcome, path)?;
        writeln!(
            err,
            "wrote {} (commonsense provenance {})",
            path.display(),
            outcome.provenance()
        )?;
    }
    Ok(())
}

/// The `--json` document.
pub fn to_json(scene: &Scene, outcome: &PriorsOutcome) -> Value {
    let m = scene.n_receptacles();
    let entries: Vec<Value> = outcome
        .scores
        .iter()
        .filter(|(i, j, _)| *i < scene.n_objects() && *j < m)
        .map(|&(i, j, s)| {
            json!({
                "object": scene.objects[i].id,
                "receptacle": scene.receptacles[j].id,
                "score": s,
                "curated": scene.commonsense_score(i, j),
                "origin": if outcome.from_llm.contains(&(i, j)) { "llm" } else { "curated" },
            })
        })
        .collect();
    json!({
        "scene": scene.id,
        "model": outcome.model,
        "source": outcome.source.as_str(),
        "provenance": outcome.provenance(),
        "base_url": outcome.base_url,
        "prompt_hash": outcome.prompt_hash,
        "mode": outcome.mode.map(|m| m.as_str()),
        "llm_calls": outcome.llm_calls,
        "warnings": outcome.warnings,
        "error": outcome.error,
        "commonsense": entries,
    })
}

fn print_table(scene: &Scene, outcome: &PriorsOutcome, out: &mut dyn Write) -> anyhow::Result<()> {
    let src = match outcome.source {
        PriorSource::Llm => format!(
            "llm ({} at {}{})",
            outcome.model,
            outcome.base_url.as_deref().unwrap_or("?"),
            outcome.mode.map(|m| format!(", {m}")).unwrap_or_default()
        ),
        PriorSource::Curated if outcome.error.is_some() => {
            "curated (the scene's own priors) — FALLBACK, the LLM failed".into()
        }
        PriorSource::Cache if outcome.error.is_some() => format!(
            "cache (an earlier answer of {}) — FALLBACK, the LLM failed",
            outcome.model
        ),
        PriorSource::Cache => format!("cache (an earlier answer of {})", outcome.model),
        PriorSource::Curated => "curated (the scene's own priors)".into(),
    };
    writeln!(
        out,
        "Commonsense priors for {} — source: {src}",
        sanitize_snippet(&scene.id, 60)
    )?;
    let w_o = scene
        .objects
        .iter()
        .map(|o| o.id.chars().count())
        .max()
        .unwrap_or(6)
        .clamp(6, 32);
    let w_r = scene
        .receptacles
        .iter()
        .map(|r| r.id.chars().count())
        .max()
        .unwrap_or(10)
        .clamp(10, 32);
    writeln!(
        out,
        "{:<w_o$}  {:<w_r$}  curated  derived   change  from",
        "object", "receptacle"
    )?;
    for &(i, j, s) in &outcome.scores {
        let (Some(o), Some(r)) = (scene.objects.get(i), scene.receptacles.get(j)) else {
            continue;
        };
        let c = scene.commonsense_score(i, j);
        let from_llm = outcome.from_llm.contains(&(i, j));
        let change = if from_llm {
            format!("{:+.2}", s - c)
        } else {
            String::new()
        };
        writeln!(
            out,
            "{:<w_o$}  {:<w_r$}  {:>7.2}  {:>7.2}  {:>7}  {}",
            sanitize_snippet(&o.id, w_o),
            sanitize_snippet(&r.id, w_r),
            c,
            s,
            change,
            if from_llm { "llm" } else { "curated" }
        )?;
    }
    let n_llm = outcome.from_llm.len();
    writeln!(
        out,
        "{n_llm} of {} pairs from the model; {} LLM call(s) made",
        outcome.scores.len(),
        outcome.llm_calls
    )?;
    Ok(())
}

/// Write `scene` with the outcome's scores as its commonsense table and provenance
/// `llm:<model>`; the written file is re-loaded to check it is a valid scene.
pub fn write_scene(
    scene: &Scene,
    outcome: &PriorsOutcome,
    path: &std::path::Path,
) -> anyhow::Result<()> {
    let mut file = scene.file.clone();
    let old_notes: std::collections::HashMap<(String, String), Option<String>> = file
        .commonsense
        .iter()
        .map(|c| ((c.object.clone(), c.receptacle.clone()), c.note.clone()))
        .collect();
    file.commonsense = outcome
        .scores
        .iter()
        .filter_map(|&(i, j, s)| {
            let (o, r) = (scene.objects.get(i)?, scene.receptacles.get(j)?);
            let from_llm = outcome.from_llm.contains(&(i, j));
            let note = if from_llm {
                None
            } else {
                old_notes
                    .get(&(o.id.clone(), r.id.clone()))
                    .cloned()
                    .flatten()
            };
            Some(scene::model::CommonsenseFile {
                object: o.id.clone(),
                receptacle: r.id.clone(),
                score: s,
                note,
            })
        })
        .collect();
    // A scene derived from names says per pair where its commonsense came from.
    if let Some(per) = file
        .provenance
        .get_mut("values")
        .and_then(|v| v.get_mut("commonsense"))
    {
        for &(i, j) in &outcome.from_llm {
            if let (Some(o), Some(r)) = (scene.objects.get(i), scene.receptacles.get(j))
                && let Some(row) = per.get_mut(o.id.as_str())
            {
                row[r.id.as_str()] = json!(outcome.provenance());
            }
        }
    }
    file.provenance
        .insert("commonsense".into(), json!(outcome.provenance()));
    file.provenance.insert(
        "commonsense_llm".into(),
        json!({
            "model": outcome.model,
            "base_url": outcome.base_url,
            "prompt_hash": outcome.prompt_hash,
            "pairs_from_llm": outcome.from_llm.len(),
            "pairs_curated": outcome.scores.len() - outcome.from_llm.len(),
            "by": "whereto priors",
        }),
    );
    let text = serde_json::to_string_pretty(&file)? + "\n";
    whereto::output::write_file(path, text.as_bytes())?;
    whereto::scenes::scene_file(path)
        .with_context(|| format!("the written scene {} does not load", path.display()))?;
    Ok(())
}
