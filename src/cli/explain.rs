//! `whereto explain`: "why here?" and, with `--versus`, "why not there?".

use super::common::Target;
use anyhow::{Result, anyhow};
use clap::Args;
use std::path::Path;
use whereto::dialogue::names::{resolve_object, resolve_receptacle};
use whereto::text::sanitize_snippet;

#[derive(Args, Debug)]
pub struct ExplainArgs {
    #[command(flatten)]
    pub target: Target,
    /// The object to explain (id or name).
    #[arg(long)]
    pub object: String,
    /// Why not this receptacle instead? (id or name)
    #[arg(long)]
    pub versus: Option<String>,
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &ExplainArgs, db: &Path) -> Result<()> {
    let session = args.target.session(db)?;
    for n in &session.notices {
        eprintln!("note: {n}");
    }
    let scene = session.scene();
    // The name given and the resolver's message may be long: quote both cut.
    let cut = |s: &str| sanitize_snippet(s, 80);
    let object = resolve_object(scene, &args.object).map_err(|e| {
        anyhow!(
            "--object '{}': {}",
            cut(&args.object),
            sanitize_snippet(&e.to_string(), 400)
        )
    })?;
    let versus = match &args.versus {
        Some(r) => Some(resolve_receptacle(scene, r).map_err(|e| {
            anyhow!(
                "--versus '{}': {}",
                cut(r),
                sanitize_snippet(&e.to_string(), 400)
            )
        })?),
        None => None,
    };
    let outcome = session.plan(None)?;
    let arrangement = &outcome.plan.arrangement;
    let e = match versus {
        None => outcome.explanations[object].clone(),
        Some(r) => whereto::explain::explain_versus(
            scene,
            &session.weights(),
            arrangement,
            object,
            r,
            session.constraints(),
        )?,
    };
    if args.json {
        let mut v = e.to_json(scene);
        v["scene"] = serde_json::json!(scene.id);
        v["weights"] = session.weights().to_json();
        v["margin"] = serde_json::json!(e.margin);
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("{}", whereto::text::sanitize(&e.text));
        let c = e.contributions;
        println!(
            "weighted difference against {}: spatial {:+.4}  habitual {:+.4}  semantic {:+.4}  commonsense {:+.4}  (margin {:+.4})",
            e.runner_up
                .as_ref()
                .map(|a| scene.receptacles[a.receptacle].id.as_str())
                .unwrap_or("no alternative"),
            c[0],
            c[1],
            c[2],
            c[3],
            e.margin
        );
    }
    Ok(())
}
