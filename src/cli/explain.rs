//! `whereto explain`: "why here?" and, with `--versus`, "why not there?".

use super::common::Target;
use anyhow::{Result, anyhow};
use clap::Args;
use serde_json::json;
use std::path::Path;
use whereto::dialogue::names::{resolve_object, resolve_receptacle};
use whereto::explain::{ExplainError, capitalise};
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
    /// Print the explanation as JSON (with the weighted differences and the margin).
    #[arg(long)]
    pub json: bool,
    /// A demonstration of the room, as `plan --demo` takes it (repeatable), so that the
    /// plan explained is the one `plan` made with it.
    #[arg(long = "demo", value_name = "FILE")]
    pub demos: Vec<std::path::PathBuf>,
}

pub fn run(args: &ExplainArgs, db: &Path) -> Result<()> {
    let (session, _) = args.target.session_with(db, &args.demos, None)?;
    for n in &session.notices {
        eprintln!("note: {}", whereto::text::sanitize(n));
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
        Some(r) => match whereto::explain::explain_versus(
            scene,
            &session.weights(),
            arrangement,
            object,
            r,
            session.constraints(),
        ) {
            Ok(e) => e,
            // "It cannot go there" is an answer to "why not there?", not a failure.
            Err(
                why @ (ExplainError::DoesNotFit { .. }
                | ExplainError::NoRoom { .. }
                | ExplainError::AlreadyThere { .. }),
            ) => {
                let text = whereto::text::sanitize(&capitalise(&format!("{why}.")));
                if args.json {
                    let here = scene.slots[arrangement[object]].receptacle;
                    let v = json!({
                        "scene": scene.id,
                        "object": scene.objects[object].id,
                        "receptacle": scene.receptacles[here].id,
                        "versus": scene.receptacles[r].id,
                        "feasible": !matches!(why, ExplainError::DoesNotFit { .. } | ExplainError::NoRoom { .. }),
                        "already_there": matches!(why, ExplainError::AlreadyThere { .. }),
                        "explanation": text,
                        "weights": session.weights().to_json(),
                    });
                    println!("{}", whereto::output::json_pretty(&v));
                } else {
                    println!("{text}");
                }
                return Ok(());
            }
            Err(other) => return Err(other.into()),
        },
    };
    if args.json {
        let mut v = e.to_json(scene);
        v["scene"] = json!(scene.id);
        v["weights"] = session.weights().to_json();
        v["margin"] = json!(e.margin);
        v["feasible"] = json!(true);
        if let Some(r) = versus {
            v["versus"] = json!(scene.receptacles[r].id);
        }
        println!("{}", whereto::output::json_pretty(&v));
    } else {
        println!("{}", whereto::text::sanitize(&e.text));
        let c = e.contributions;
        let against = e.runner_up.as_ref().map_or_else(
            || "no alternative".to_string(),
            |a| format!("the {}", scene.receptacles[a.receptacle].name),
        );
        println!(
            "weighted difference against {}: spatial {:+.4}  habitual {:+.4}  semantic {:+.4}  commonsense {:+.4}  (margin {:+.4})",
            whereto::text::sanitize_line(&against),
            c[0],
            c[1],
            c[2],
            c[3],
            e.margin
        );
    }
    Ok(())
}
