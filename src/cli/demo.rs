//! `whereto demo …`: a person's demonstrations of a room — where they put (some of) its
//! objects, the study's Task 1 — stored per person and scene: add one from a file, list,
//! show and delete them. Each is an event (`demo_add`, `demo_delete`), so `profile undo`
//! reverts them and profile files carry them; `plan --user` (and `chat`, `explain`, the
//! TUI) plans with the person's stored demonstrations, `plan --demo FILE` with a file's.

use anyhow::Result;
use serde_json::{Value, json};
use std::io::Write;
use std::path::{Path, PathBuf};
use whereto::store::{DemoEntry, EventId, Source, Store, StoredDemo};
use whereto::text::{sanitize_line, sanitize_snippet};

/// Arguments of `whereto demo`.
#[derive(clap::Args, Debug, Clone)]
pub struct DemoArgs {
    #[command(subcommand)]
    pub command: DemoCommand,
}

/// The `demo` subcommands.
#[derive(clap::Subcommand, Debug, Clone)]
pub enum DemoCommand {
    /// Store a demonstration file for a person and scene (creates the person if new).
    ///
    /// The file: {"scene": "kitchen", "placements": [{"object": "apples", "receptacle":
    /// "fridge interior", "position": [x, y, z]}, …]}; objects and receptacles by id or
    /// name, `scene` and `position` optional, and it may be partial.
    Add {
        /// The person.
        #[arg(long, value_name = "NAME")]
        user: String,
        /// A reference scene (kitchen, living_room) or the path of a scene file.
        #[arg(long)]
        scene: String,
        /// The demonstration file (objects and receptacles by id or name; may be partial).
        file: PathBuf,
    },
    /// A person's demonstrations in force: id, scene, how many placements, when.
    List {
        /// The person.
        #[arg(long, value_name = "NAME")]
        user: String,
        /// Only this scene's (an id, or a scene file).
        #[arg(long)]
        scene: Option<String>,
        /// Machine-readable output.
        #[arg(long)]
        json: bool,
    },
    /// One demonstration: where each object went (deleted and undone ones too, marked).
    Show {
        /// The person.
        #[arg(long, value_name = "NAME")]
        user: String,
        /// Its id, as `demo list` shows it (`12` or `#12`).
        #[arg(value_parser = parse_id)]
        id: EventId,
        /// Machine-readable output; its `demonstration` is a file `demo add` reads.
        #[arg(long)]
        json: bool,
    },
    /// Which objects to show whereto next: those whose place it is least sure of, weighted
    /// by how much of the rest of the room each is like. With no demonstration yet it
    /// says where to start; after each one, ask again.
    Next(super::demo_next::NextArgs),
    /// Delete a demonstration (`whereto profile undo NAME` brings it back).
    Delete {
        /// The person.
        #[arg(long, value_name = "NAME")]
        user: String,
        /// Its id, as `demo list` shows it.
        #[arg(value_parser = parse_id)]
        id: EventId,
    },
}

fn parse_id(s: &str) -> Result<EventId, String> {
    s.trim()
        .trim_start_matches('#')
        .parse::<EventId>()
        .ok()
        .filter(|&n| n > 0)
        .ok_or_else(|| {
            format!(
                "expected a demonstration id such as 12 (see `whereto demo list`), got '{}'",
                sanitize_snippet(s, 40)
            )
        })
}

/// Run `whereto demo …`.
pub fn run(args: &DemoArgs, db: &Path) -> Result<()> {
    if let DemoCommand::Next(next) = &args.command {
        // It opens the store only for a person, and only to read.
        return super::demo_next::run(next, db, &mut std::io::stdout().lock());
    }
    let reads_only = matches!(
        args.command,
        DemoCommand::List { .. } | DemoCommand::Show { .. }
    );
    let store = if reads_only {
        super::common::open_store_for_reading(db)?
    } else {
        super::common::open_store(db)?
    };
    let stdout = std::io::stdout();
    let out = &mut stdout.lock();
    let result = match &args.command {
        DemoCommand::Add { user, scene, file } => add(&store, user, scene, file, out),
        DemoCommand::List { user, scene, json } => list(&store, user, scene.as_deref(), *json, out),
        DemoCommand::Show { user, id, json } => show(&store, user, *id, *json, out),
        DemoCommand::Delete { user, id } => delete(&store, user, *id, out),
        DemoCommand::Next(_) => Ok(()),
    };
    super::common::print_store_warnings(&store);
    result
}

fn add(store: &Store, user: &str, scene_arg: &str, file: &Path, out: &mut dyn Write) -> Result<()> {
    let scene = whereto::scenes::load_scene(scene_arg)?;
    let demo = super::demo_file::read_demo_file(file, &scene)?;
    let existed = store.has_user(user)?;
    store.ensure_user(user)?;
    let words = file.file_name().map_or_else(
        || file.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let id = store.add_demo(user, &scene, &demo, Source::Manual, Some(&words))?;
    let user = sanitize_line(user);
    if !existed {
        writeln!(out, "created user '{user}'")?;
    }
    writeln!(
        out,
        "stored demonstration #{id} of {} for {user}: {} from {}",
        scene.id,
        placements(demo.placements.len()),
        sanitize_line(&words)
    )?;
    writeln!(
        out,
        "`whereto plan --user {user} --scene {}` plans with it; `whereto profile undo {user}` takes it back",
        super::common::arg_for_hint(scene_arg)
    )?;
    Ok(())
}

fn placements(n: usize) -> String {
    if n == 1 {
        "1 placement".into()
    } else {
        format!("{n} placements")
    }
}

/// The scene id a `--scene` names: a scene file's own id, else the text itself.
fn scene_id(arg: &str) -> Result<String> {
    if whereto::scene::reference(arg).is_none() && Path::new(arg).is_file() {
        return Ok(whereto::scenes::load_scene(arg)?.id);
    }
    Ok(arg.to_string())
}

/// One line of `demo list --json`.
fn entry_json(d: &StoredDemo) -> Value {
    json!({
        "id": d.id,
        "scene": d.scene,
        "placements": d.placements.len(),
        "at": d.at,
        "source": d.source.as_str(),
        "words": d.words,
    })
}

fn list(
    store: &Store,
    user: &str,
    scene: Option<&str>,
    as_json: bool,
    out: &mut dyn Write,
) -> Result<()> {
    let scene = scene.map(scene_id).transpose()?;
    let demos = store.demos(user, scene.as_deref())?;
    if as_json {
        let list: Vec<Value> = demos.iter().map(entry_json).collect();
        writeln!(out, "{}", whereto::output::json_pretty(&Value::Array(list)))?;
        return Ok(());
    }
    if demos.is_empty() {
        let of = scene
            .as_deref()
            .map_or_else(String::new, |s| format!(" of {}", sanitize_line(s)));
        let user = sanitize_line(user);
        writeln!(
            out,
            "no demonstrations{of} for {user} yet; add one with whereto demo add --user {user} --scene SCENE FILE"
        )?;
    }
    for d in &demos {
        let words = d
            .words
            .as_deref()
            .map_or_else(String::new, |w| format!("  {}", sanitize_line(w)));
        writeln!(
            out,
            "#{:<5} {:<16} {:<14} {}  {}{words}",
            d.id,
            d.scene,
            placements(d.placements.len()),
            d.at,
            d.source
        )?;
    }
    Ok(())
}

fn show(store: &Store, user: &str, id: EventId, as_json: bool, out: &mut dyn Write) -> Result<()> {
    let DemoEntry { demo, status } = store.demo(user, id)?;
    if as_json {
        let v = json!({
            "id": demo.id,
            "user": user,
            "scene": demo.scene,
            "at": demo.at,
            "source": demo.source.as_str(),
            "words": demo.words,
            "status": status.describe(),
            "demonstration": demo.to_json(),
        });
        writeln!(out, "{}", whereto::output::json_pretty(&v))?;
        return Ok(());
    }
    let words = demo
        .words
        .as_deref()
        .map_or_else(String::new, |w| format!(", \"{}\"", sanitize_line(w)));
    writeln!(
        out,
        "demonstration #{} of {} for {}: {}, {}{words} — {}",
        demo.id,
        demo.scene,
        sanitize_line(user),
        demo.at,
        demo.source,
        status.describe()
    )?;
    for p in &demo.placements {
        let at = p.position.map_or_else(String::new, |[x, y, z]| {
            format!(
                "  at ({}, {}, {})",
                whereto::text::number(x),
                whereto::text::number(y),
                whereto::text::number(z)
            )
        });
        writeln!(out, "  {} → {}{at}", p.object, p.receptacle)?;
    }
    Ok(())
}

fn delete(store: &Store, user: &str, id: EventId, out: &mut dyn Write) -> Result<()> {
    let demo = store.delete_demo(user, id, Source::Manual)?;
    let user = sanitize_line(user);
    writeln!(
        out,
        "deleted demonstration #{id} of {} ({}); `whereto profile undo {user}` brings it back",
        demo.scene,
        placements(demo.placements.len())
    )?;
    Ok(())
}
