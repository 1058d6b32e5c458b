//! `whereto demo next --scene S [--user U] [--demo FILE…] [--count N] [--json]`: which
//! objects the person would do best to show whereto next — those whose place it is least
//! sure of, weighted by how much of the rest of the room each is like
//! ([`whereto::learn::ask`]). With no demonstration yet it says where to start; after
//! each one, ask again. It reads only.

use anyhow::Result;
use serde_json::{Value, json};
use std::io::Write;
use std::path::{Path, PathBuf};
use whereto::constructs::Weights;
use whereto::learn::ask::Question;
use whereto::scene::Scene;
use whereto::session::Session;
use whereto::store::Store;
use whereto::text::sanitize_line;

/// The objects listed when `--count` is not given.
pub const DEFAULT_COUNT: u16 = 5;

/// Arguments of `whereto demo next`.
#[derive(clap::Args, Debug, Clone)]
pub struct NextArgs {
    /// A reference scene (kitchen, living_room) or the path of a scene file.
    #[arg(long)]
    pub scene: String,
    /// The person whose stored demonstrations of the room count as shown.
    #[arg(long, value_name = "NAME")]
    pub user: Option<String>,
    /// A demonstration file whose objects count as shown too (repeatable; read, never
    /// stored).
    #[arg(long = "demo", value_name = "FILE")]
    pub demos: Vec<PathBuf>,
    /// How many objects to list, at least 1.
    #[arg(long, short = 'n', default_value_t = DEFAULT_COUNT, value_parser = clap::value_parser!(u16).range(1..))]
    pub count: u16,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// What `demo next` found, for both outputs.
struct Report {
    scene: Scene,
    scene_hint: String,
    user: Option<String>,
    shown: usize,
    questions: Vec<Question>,
    notices: Vec<String>,
}

pub fn run(args: &NextArgs, db: &Path, out: &mut dyn Write) -> Result<()> {
    let report = match &args.user {
        Some(user) => {
            let store = super::common::open_store_for_reading(db)?;
            let report = next(Some((&store, user)), args);
            super::common::print_store_warnings(&store);
            report?
        }
        // No person: nobody's store is opened (or created).
        None => next(None, args)?,
    };
    if args.json {
        writeln!(
            out,
            "{}",
            whereto::output::json_pretty(&to_json(&report, args))
        )?;
    } else {
        for n in &report.notices {
            eprintln!("note: {}", whereto::text::sanitize(n));
        }
        print(&report, args, out)?;
    }
    Ok(())
}

fn next(person: Option<(&Store, &str)>, args: &NextArgs) -> Result<Report> {
    let scene = whereto::scenes::load_scene(&args.scene)?;
    let mut session = match person {
        Some((store, user)) => {
            store.require_user(user)?;
            // With the person's stored demonstrations of the room; its notices say which
            // of them no longer fit.
            Session::for_user(scene.clone(), store, user)?
        }
        None => Session::new(scene.clone(), Weights::uniform()),
    };
    super::demo_file::add_demos(&mut session, &args.demos)?;
    let questions = session.questions(person.map(|(store, _)| store));
    Ok(Report {
        scene,
        scene_hint: super::common::arg_for_hint(&args.scene),
        user: person.map(|(_, user)| user.to_string()),
        shown: session.objects_shown().iter().filter(|&&s| s).count(),
        questions,
        notices: session.notices,
    })
}

fn to_json(r: &Report, args: &NextArgs) -> Value {
    let rec = |i: usize| {
        r.scene
            .receptacles
            .get(i)
            .map(|x| json!({"id": x.id, "name": x.name}))
    };
    json!({
        "scene": r.scene.id,
        "user": r.user,
        "objects": r.scene.n_objects(),
        "objects_shown": r.shown,
        "next": r.questions.iter().take(usize::from(args.count)).map(|q| {
            let o = &r.scene.objects[q.object];
            json!({
                "object": {"id": o.id, "name": o.name},
                "best": rec(q.best),
                "runner_up": q.runner_up.and_then(rec),
                "as_likely": q.level.iter().filter_map(|&r| rec(r)).collect::<Vec<_>>(),
                "margin": q.margin,
                "reach": q.reach,
                "value": q.value,
            })
        }).collect::<Vec<_>>(),
        "notices": r.notices,
    })
}

fn print(r: &Report, args: &NextArgs, out: &mut dyn Write) -> Result<()> {
    let n = r.scene.n_objects();
    if r.questions.is_empty() {
        writeln!(
            out,
            "Nothing left to show in {}: {} of {n} objects shown.",
            r.scene.id, r.shown
        )?;
        return Ok(());
    }
    writeln!(
        out,
        "What to show whereto next in {} ({} of {n} objects shown): the objects it is least sure of, those most like the rest first",
        r.scene.id, r.shown
    )?;
    let name = |i: usize| {
        r.scene
            .receptacles
            .get(i)
            .map_or_else(String::new, |x| sanitize_line(&x.name))
    };
    for (k, q) in r.questions.iter().take(usize::from(args.count)).enumerate() {
        let object = sanitize_line(&r.scene.objects[q.object].name);
        let (choice, how_sure) = match (q.runner_up, q.level.as_slice()) {
            (_, [first, middle @ .., last]) if !middle.is_empty() => (
                format!(
                    "{}{} or {}?",
                    name(*first),
                    middle
                        .iter()
                        .map(|&r| format!(", {}", name(r)))
                        .collect::<String>(),
                    name(*last)
                ),
                "as likely as each other".to_string(),
            ),
            (Some(other), _) => (
                format!("{} or {}?", name(q.best), name(other)),
                format!("margin {:.2}", q.margin),
            ),
            (None, _) => (
                format!("only {} fits", name(q.best)),
                "nothing to choose".to_string(),
            ),
        };
        writeln!(
            out,
            "  {}. {object}: {choice} ({how_sure}; like the rest {:.2})",
            k + 1,
            q.reach
        )?;
    }
    let user = r
        .user
        .as_deref()
        .map_or_else(|| "NAME".to_string(), super::common::arg_for_hint);
    writeln!(
        out,
        "\nShow it where one or two of them go (`whereto demo add --user {user} --scene {} FILE`, or \"Show me\" in `whereto tui`), then ask again: each answer changes what whereto is unsure of.",
        r.scene_hint
    )?;
    Ok(())
}
