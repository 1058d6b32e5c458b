//! `whereto learn --user U --scene S [--demo FILE…] [--json]`: what whereto learned from a
//! person's stored demonstrations of a room (and from demonstration files, or from files
//! alone without `--user`) — the weights under which their arrangement is closest to
//! optimal (with a confidence) beside their questionnaire's and their stored weights, how
//! many objects they showed, and what the demonstrations taught the priors. It reads
//! only; "use what you learned" in `whereto chat` (or `profile set-weights`) adopts the
//! weights.

use anyhow::{Result, bail};
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;
use std::path::{Path, PathBuf};
use whereto::constructs::{Construct, Weights};
use whereto::questionnaire::weights_from_answers;
use whereto::session::{Session, WeightsOrigin, stored_demonstrations};
use whereto::store::Store;
use whereto::text::sanitize_line;

#[derive(Args, Debug)]
pub struct LearnArgs {
    /// The person whose stored demonstrations to learn from.
    #[arg(long, value_name = "NAME")]
    pub user: Option<String>,
    /// A demonstration file, as `plan --demo` takes it (repeatable): learned from after
    /// the person's stored ones, or alone without `--user`. Read, never stored.
    #[arg(long = "demo", value_name = "FILE")]
    pub demos: Vec<std::path::PathBuf>,
    /// A reference scene (kitchen, living_room) or the path of a scene file.
    #[arg(long)]
    pub scene: String,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// What was learned, for both outputs.
struct Report {
    user: Option<String>,
    scene: String,
    /// The `--scene` argument, for the commands it suggests.
    scene_hint: String,
    n_objects: usize,
    sources: String,
    shown: usize,
    inferred: Option<whereto::learn::Inferred>,
    questionnaire: Option<Weights>,
    stored: Option<Weights>,
    /// Where the stored weights came from (`None` without a person).
    stored_source: Option<String>,
    /// The `--demo` files as arguments, for the command it suggests.
    demo_hint: String,
    provenance: Vec<String>,
    /// `learn --json`'s `colour_rule` (null when the examples could say nothing of it).
    colour_rule: Value,
    notices: Vec<String>,
}

pub fn run(args: &LearnArgs, db: &Path) -> Result<()> {
    let report = match &args.user {
        Some(user) => {
            let store = super::common::open_store_for_reading(db)?;
            let report = learn(Some((&store, user)), &args.scene, &args.demos);
            super::common::print_store_warnings(&store);
            report?
        }
        None if args.demos.is_empty() => bail!(
            "learn from what? --user NAME (their stored demonstrations of the room) and/or --demo FILE"
        ),
        // Files alone: nobody's store is opened (or created).
        None => learn(None, &args.scene, &args.demos)?,
    };
    let stdout = std::io::stdout();
    let out = &mut stdout.lock();
    if args.json {
        writeln!(out, "{}", whereto::output::json_pretty(&to_json(&report)))?;
    } else {
        for n in &report.notices {
            eprintln!("note: {}", whereto::text::sanitize(n));
        }
        print(&report, out)?;
    }
    Ok(())
}

/// Learn from `person`'s stored demonstrations (when given), then from the `files`.
fn learn(person: Option<(&Store, &str)>, scene_arg: &str, files: &[PathBuf]) -> Result<Report> {
    if let Some((store, user)) = person {
        store.require_user(user)?;
    }
    let scene = whereto::scenes::load_scene(scene_arg)?;
    let state = match person {
        Some((store, user)) => Some(store.state(user, Some(&scene.id))?),
        None => None,
    };
    let (mut demos, mut left_out) = match &state {
        Some(state) => stored_demonstrations(&scene, &state.demonstrations),
        None => (Vec::new(), Vec::new()),
    };
    for path in files {
        demos.push(super::demo_file::read_demo_file(path, &scene)?);
    }
    if let (true, Some((_, user))) = (demos.is_empty(), person) {
        let user = sanitize_line(user);
        let mut msg = format!(
            "no demonstrations for {user} in {}; add one with `whereto demo add --user {user} --scene {} FILE`",
            scene.id,
            sanitize_line(scene_arg)
        );
        if !left_out.is_empty() {
            msg.push_str(&format!(
                " ({} stored one(s) no longer fit the room: {})",
                left_out.len(),
                left_out.join("; ")
            ));
        }
        bail!(msg);
    }
    let n_objects = scene.n_objects();
    let scene_id = scene.id.clone();
    let questionnaire = state
        .as_ref()
        .and_then(|s| weights_from_answers(s.answers().0).ok());
    let stored = state.as_ref().and_then(|s| s.weights);
    // A session of the person's (their facts too: a usage they stated is not overruled
    // by where they put the thing) or nobody's, planning nothing: it learns exactly as
    // `plan --user` (or `plan --demo`) does. The weights in force are not replaced by
    // the learned ones; the report shows both.
    let mut session = match person {
        Some((store, user)) => {
            // Its notices already say which stored demonstrations no longer fit.
            left_out.clear();
            Session::for_user(scene, store, user)?
        }
        None => Session::new(scene, stored.unwrap_or_else(Weights::uniform)),
    };
    session.weights_origin = WeightsOrigin::User;
    session.demonstrations = demos;
    session.learn(person.map(|(store, _)| store));
    let inferred = session.inferred_weights();
    let colour_rule = session
        .learned
        .as_ref()
        .and_then(|l| l.colour.as_ref())
        .map_or(Value::Null, whereto::report::colour_rule_json);
    let (sources, shown, provenance) = match &session.learned {
        Some(l) => (l.sources.clone(), l.objects_shown(), l.provenance.clone()),
        None => (String::new(), 0, Vec::new()),
    };
    let mut notices = left_out;
    notices.extend(session.notices);
    Ok(Report {
        user: person.map(|(_, user)| user.to_string()),
        scene: scene_id,
        scene_hint: super::common::arg_for_hint(scene_arg),
        n_objects,
        sources,
        shown,
        inferred,
        questionnaire,
        stored,
        stored_source: state.as_ref().map(|s| s.weights_source.to_string()),
        demo_hint: files
            .iter()
            .map(|f| {
                format!(
                    " --demo {}",
                    super::common::arg_for_hint(&f.display().to_string())
                )
            })
            .collect(),
        provenance,
        colour_rule,
        notices,
    })
}

fn to_json(r: &Report) -> Value {
    json!({
        "user": r.user,
        "scene": r.scene,
        "demonstrations": r.sources,
        "objects_demonstrated": r.shown,
        "objects": r.n_objects,
        "learned_weights": r.inferred.as_ref().map(|i| i.weights.to_json()),
        "confidence": r.inferred.as_ref().map(|i| i.confidence),
        "choices": r.inferred.as_ref().map_or(0, |i| i.choices),
        "questionnaire_weights": r.questionnaire.map(|w| w.to_json()),
        "stored_weights": r.stored.map(|w| w.to_json()),
        "stored_weights_source": r.stored_source,
        "provenance": r.provenance,
        "colour_rule": r.colour_rule,
        "notices": r.notices,
    })
}

fn cell(w: Option<Weights>, c: Construct) -> String {
    w.map_or_else(|| "-".to_string(), |w| format!("{:.3}", w.get(c)))
}

fn print(r: &Report, out: &mut dyn Write) -> Result<()> {
    let whose = match &r.user {
        Some(user) => format!("{}'s demonstrations", sanitize_line(user)),
        None => "the demonstration".to_string(),
    };
    writeln!(
        out,
        "What whereto learned from {whose} of {}: {}",
        r.scene,
        sanitize_line(&r.sources)
    )?;
    writeln!(out, "objects demonstrated: {} of {}", r.shown, r.n_objects)?;
    let learned = r.inferred.as_ref().map(|i| i.weights);
    writeln!(
        out,
        "\n  {:<28} {:>8} {:>14} {:>8}",
        "", "learned", "questionnaire", "stored"
    )?;
    for c in Construct::ALL {
        writeln!(
            out,
            "  {:<28} {:>8} {:>14} {:>8}",
            c.title(),
            cell(learned, c),
            cell(r.questionnaire, c),
            cell(r.stored, c)
        )?;
    }
    match (&r.stored_source, r.stored) {
        (Some(source), Some(_)) => writeln!(out, "  (stored: from {})", sanitize_line(source))?,
        (Some(_), None) => writeln!(out, "  (stored: none yet)")?,
        (None, _) => {}
    }
    match &r.inferred {
        Some(i) => writeln!(
            out,
            "\nconfidence {:.2} (from {} demonstrated choice(s) between receptacles)",
            i.confidence, i.choices
        )?,
        None => writeln!(
            out,
            "\nno learned weights: no demonstrated object had a choice of receptacle, so the demonstration says nothing about what matters"
        )?,
    }
    writeln!(out, "\nwhat the demonstrations taught the priors:")?;
    for p in &r.provenance {
        writeln!(out, "  {}", sanitize_line(p))?;
    }
    let whose = r.user.as_deref().map_or_else(String::new, |u| {
        format!(" --user {}", super::common::arg_for_hint(u))
    });
    writeln!(
        out,
        "\nwhat to show next, to teach it most: `whereto demo next --scene {}{whose}{}`",
        r.scene_hint, r.demo_hint
    )?;
    if let (Some(_), None) = (&r.inferred, &r.user) {
        writeln!(
            out,
            "\nto plan with them: `whereto plan --scene {}{}` (with no weights given, the demonstration's are used)",
            r.scene_hint, r.demo_hint
        )?;
    }
    if let (Some(i), Some(user)) = (&r.inferred, &r.user) {
        let user = sanitize_line(user);
        let [s, h, se, c] = i.weights.as_array();
        writeln!(
            out,
            "\nto plan with the learned weights: say \"use what you learned\" in `whereto chat --user {user} --scene {}`, or `whereto profile set-weights {user} {s:.2},{h:.2},{se:.2},{c:.2} --scene {}`",
            r.scene_hint, r.scene
        )?;
    }
    Ok(())
}
