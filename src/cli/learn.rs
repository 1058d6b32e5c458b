//! `whereto learn --user U --scene S [--json]`: what whereto learned from a person's
//! stored demonstrations of a room — the weights under which their arrangement is
//! closest to optimal (with a confidence) beside their questionnaire's and their stored
//! weights, how many objects they showed, and what the demonstrations taught the priors.
//! It reads only; "use what you learned" in `whereto chat` (or `profile set-weights`)
//! adopts the weights.

use anyhow::{Result, bail};
use clap::Args;
use serde_json::{Value, json};
use std::io::Write;
use std::path::Path;
use whereto::constructs::{Construct, Weights};
use whereto::questionnaire::weights_from_answers;
use whereto::session::{Session, WeightsOrigin, stored_demonstrations};
use whereto::store::Store;
use whereto::text::sanitize_line;

#[derive(Args, Debug)]
pub struct LearnArgs {
    /// The person whose stored demonstrations to learn from.
    #[arg(long, value_name = "NAME")]
    pub user: String,
    /// A reference scene (kitchen, living_room) or the path of a scene file.
    #[arg(long)]
    pub scene: String,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// What was learned, for both outputs.
struct Report {
    user: String,
    scene: String,
    /// The `--scene` argument, for the commands it suggests.
    scene_hint: String,
    n_objects: usize,
    sources: String,
    shown: usize,
    inferred: Option<whereto::learn::Inferred>,
    questionnaire: Option<Weights>,
    stored: Option<Weights>,
    stored_source: String,
    provenance: Vec<String>,
    /// `learn --json`'s `colour_rule` (null when the examples could say nothing of it).
    colour_rule: Value,
    notices: Vec<String>,
}

pub fn run(args: &LearnArgs, db: &Path) -> Result<()> {
    let store = super::common::open_store_for_reading(db)?;
    let report = learn(&store, &args.user, &args.scene);
    super::common::print_store_warnings(&store);
    let report = report?;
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

fn learn(store: &Store, user: &str, scene_arg: &str) -> Result<Report> {
    store.require_user(user)?;
    let scene = whereto::scenes::load_scene(scene_arg)?;
    let state = store.state(user, Some(&scene.id))?;
    let (demos, left_out) = stored_demonstrations(&scene, &state.demonstrations);
    if demos.is_empty() {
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
    let questionnaire = weights_from_answers(state.answers().0).ok();
    // A session of the person's, planning nothing: it learns exactly as `plan --user`.
    let mut session = Session::new(scene, state.weights.unwrap_or_else(Weights::uniform));
    session.user = Some(user.to_string());
    session.weights_origin = WeightsOrigin::User;
    session.demonstrations = demos;
    session.learn(Some(store));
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
        user: user.to_string(),
        scene: scene_id,
        scene_hint: super::common::scene_for_hint(scene_arg),
        n_objects,
        sources,
        shown,
        inferred,
        questionnaire,
        stored: state.weights,
        stored_source: state.weights_source.to_string(),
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
    let user = sanitize_line(&r.user);
    writeln!(
        out,
        "What whereto learned from {user}'s demonstrations of {}: {}",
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
    writeln!(out, "  (stored: from {})", sanitize_line(&r.stored_source))?;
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
    if let Some(i) = &r.inferred {
        let [s, h, se, c] = i.weights.as_array();
        writeln!(
            out,
            "\nto plan with the learned weights: say \"use what you learned\" in `whereto chat --user {user} --scene {}`, or `whereto profile set-weights {user} {s:.2},{h:.2},{se:.2},{c:.2} --scene {}`",
            r.scene_hint, r.scene
        )?;
    }
    Ok(())
}
