//! `whereto eval`: object accuracy and Jaccard similarity against a ground truth.

use super::common::Target;
use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct EvalArgs {
    #[command(flatten)]
    pub target: Target,
    /// Ground truth: a JSON object {"object_id": "receptacle_id", ...}.
    #[arg(long)]
    pub truth: PathBuf,
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &EvalArgs, db: &Path) -> Result<()> {
    let session = args.target.session(db)?;
    for n in &session.notices {
        eprintln!("note: {}", whereto::text::sanitize(n));
    }
    let shown = args.truth.display().to_string();
    let text = whereto::input::read_text(&args.truth, whereto::input::MAX_PROFILE_BYTES)
        .with_context(|| format!("{shown}: cannot read the ground truth"))?;
    let value: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{shown}: not JSON"))?;
    let Some(map) = value.as_object() else {
        bail!("{shown}: expected a JSON object {{\"object_id\": \"receptacle_id\", ...}}");
    };
    let scene = session.scene();
    let mut truth = Vec::new();
    for (oid, rid) in map {
        let o = scene
            .object_index(oid)
            .with_context(|| format!("{shown}: '{oid}' is not an object of {}", scene.id))?;
        let Some(rid) = rid.as_str() else {
            bail!("{shown}: {oid}: expected a receptacle id string, got {rid}")
        };
        let r = scene.receptacle_index(rid).with_context(|| {
            format!(
                "{shown}: {oid}: '{rid}' is not a receptacle of {}",
                scene.id
            )
        })?;
        truth.push((o, r));
    }
    if truth.is_empty() {
        bail!("{shown}: the ground truth names no objects");
    }
    let outcome = session.plan(None)?;
    let recs = outcome.plan.receptacles(scene);
    let (accuracy, jaccard) = whereto::report::agreement(&recs, &truth);
    let missing: Vec<&str> = (0..scene.n_objects())
        .filter(|i| !truth.iter().any(|(o, _)| o == i))
        .map(|i| scene.objects[i].id.as_str())
        .collect();
    if args.json {
        let per: Vec<_> = truth
            .iter()
            .map(|&(o, r)| serde_json::json!({"object": scene.objects[o].id, "truth": scene.receptacles[r].id, "plan": scene.receptacles[recs[o]].id, "match": recs[o] == r}))
            .collect();
        println!(
            "{}",
            whereto::output::json_pretty(&serde_json::json!({
                "scene": scene.id, "weights": session.weights().to_json(), "accuracy": accuracy, "jaccard": jaccard,
                "objects": truth.len(), "not_in_truth": missing, "per_object": per, "reward": outcome.plan.reward,
            }))
        );
    } else {
        for &(o, r) in &truth {
            let ok = recs[o] == r;
            println!(
                "  {} {:<24} plan {:<24} truth {}",
                if ok { "✓" } else { "✗" },
                scene.objects[o].id,
                scene.receptacles[recs[o]].id,
                scene.receptacles[r].id
            );
        }
        println!(
            "object accuracy {accuracy:.3}  Jaccard {jaccard:.3}  over {} objects",
            truth.len()
        );
        if !missing.is_empty() {
            println!("note: not in the ground truth: {}", missing.join(", "));
        }
    }
    Ok(())
}
