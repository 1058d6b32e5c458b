//! `whereto profile …`: list, show, set weights, history, export, import, delete.

use anyhow::Context;
use serde_json::{Value, json};
use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use whereto::constructs::Weights;
use whereto::questionnaire::{ITEMS, LIKERT, N_ITEMS};
use whereto::store::{
    Change, Event, EventId, ImportOptions, NewEvent, ProfileState, Source, Store, StoredDemo,
};
use whereto::text::{sanitize_line, sanitize_snippet};

/// Arguments of `whereto profile`.
#[derive(clap::Args, Debug, Clone)]
pub struct ProfileArgs {
    #[command(subcommand)]
    pub command: ProfileCommand,
}

/// The `profile` subcommands.
#[derive(clap::Subcommand, Debug, Clone)]
pub enum ProfileCommand {
    /// List the users and their weights.
    List,
    /// Show a user's weights, answers and facts.
    Show {
        name: String,
        /// The scene to show (its own answers and facts apply there).
        #[arg(long, value_name = "ID")]
        scene: Option<String>,
        /// Machine-readable output.
        #[arg(long)]
        json: bool,
    },
    /// Set weights by hand: S,H,Se,C (normalised to sum 1). Creates the user if new.
    SetWeights {
        name: String,
        /// spatial,habitual,semantic,commonsense, e.g. 0.34,0.40,0.18,0.08
        #[arg(value_name = "S,H,Se,C", allow_hyphen_values = true)]
        weights: String,
        /// Only for this scene.
        #[arg(long, value_name = "ID")]
        scene: Option<String>,
    },
    /// Go back to the weights the questionnaire gives.
    ResetWeights {
        name: String,
        #[arg(long, value_name = "ID")]
        scene: Option<String>,
    },
    /// Undo the user's latest change (answer, weights, pin, …).
    Undo { name: String },
    /// Everything recorded about a user, oldest first.
    History {
        name: String,
        #[arg(long)]
        json: bool,
    },
    /// Write a user's profile file (with full history).
    Export {
        name: String,
        /// Write here instead of stdout (`-` is stdout). An existing regular file is
        /// replaced atomically; a symlink, device or directory is refused.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// Read a profile file (see profiles/README.md).
    Import {
        file: PathBuf,
        /// Import under this name instead of the file's "user".
        #[arg(long = "as", value_name = "NAME")]
        rename: Option<String>,
        /// Replace an existing user of that name (its history is deleted).
        #[arg(long)]
        replace: bool,
    },
    /// Delete a user and everything recorded about them.
    Delete { name: String },
}

/// Run `whereto profile …`.
pub fn run(args: &ProfileArgs, db: &Path) -> anyhow::Result<()> {
    let store = if read_only(&args.command) {
        super::common::open_store_for_reading(db)?
    } else {
        super::common::open_store(db)?
    };
    let result = run_on(&store, args);
    super::common::print_store_warnings(&store);
    result
}

/// Does the command only read the database?
fn read_only(c: &ProfileCommand) -> bool {
    matches!(
        c,
        ProfileCommand::List
            | ProfileCommand::Show { .. }
            | ProfileCommand::History { .. }
            | ProfileCommand::Export { .. }
    )
}

fn run_on(store: &Store, args: &ProfileArgs) -> anyhow::Result<()> {
    let stdout = std::io::stdout();
    let out = &mut stdout.lock();
    match &args.command {
        ProfileCommand::List => list(store, out),
        ProfileCommand::Show { name, scene, json } => {
            show(store, name, scene.as_deref(), *json, out)
        }
        ProfileCommand::SetWeights {
            name,
            weights,
            scene,
        } => set_weights(store, name, weights, scene.as_deref(), out),
        ProfileCommand::ResetWeights { name, scene } => {
            reset_weights(store, name, scene.as_deref(), out)
        }
        ProfileCommand::Undo { name } => undo(store, name, out),
        ProfileCommand::History { name, json } => history(store, name, *json, out),
        ProfileCommand::Export { name, out: file } => export(store, name, file.as_deref(), out),
        ProfileCommand::Import {
            file,
            rename,
            replace,
        } => import(store, file, rename.clone(), *replace, out),
        ProfileCommand::Delete { name } => {
            store.delete_user(name)?;
            writeln!(
                out,
                "deleted user '{}' and everything recorded about them",
                sanitize_snippet(name, 80)
            )?;
            Ok(())
        }
    }
}

fn list(store: &Store, out: &mut dyn Write) -> anyhow::Result<()> {
    let users = store.users()?;
    if users.is_empty() {
        writeln!(
            out,
            "no users yet; create one with whereto questionnaire --user NAME"
        )?;
    }
    for u in users {
        let st = store.state(&u, None)?;
        let w = match st.weights {
            Some(w) => w.to_string(),
            None if store.demos(&u, None)?.is_empty() => "no weights yet".to_string(),
            None => "no weights yet (demonstrated)".to_string(),
        };
        let (a, _) = st.answers();
        let u = sanitize_line(&u);
        writeln!(out, "{u:<24} {w:<40} ({}/{N_ITEMS} answered)", a.answered())?;
    }
    Ok(())
}

/// The `show --json` document.
pub fn state_json(user: &str, st: &ProfileState) -> Value {
    let (answers, answers_scope) = st.answers();
    let bans: Vec<Value> = st
        .facts
        .bans
        .iter()
        .map(|(o, r)| json!({"object": o, "receptacle": r}))
        .collect();
    json!({
        "user": user,
        "scope": st.scope,
        "weights": st.weights.map(|w| w.to_json()),
        "weights_source": st.weights_source.to_string(),
        "answers": answers.to_json(),
        "answers_scope": answers_scope,
        "complete": st.complete,
        "facts": {"usage": st.facts.usage, "pins": st.facts.pins, "bans": bans},
    })
}

fn show(
    store: &Store,
    name: &str,
    scene: Option<&str>,
    as_json: bool,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let st = store.state(name, scene)?;
    // Every room's demonstrations for all rooms; the scene's own for one.
    let demos = store.demos(name, scene)?;
    if as_json {
        let mut v = state_json(name, &st);
        v["demonstrations"] = Value::Array(demos.iter().map(demo_json).collect());
        writeln!(out, "{}", whereto::output::json_pretty(&v))?;
        return Ok(());
    }
    let where_ = scene.map_or_else(
        || "all rooms".to_string(),
        |s| format!("scene '{}'", sanitize_snippet(s, 80)),
    );
    writeln!(out, "{} ({where_})", sanitize_line(name))?;
    match &st.weights {
        Some(w) => {
            writeln!(
                out,
                "weights, from {}:",
                sanitize_line(&st.weights_source.to_string())
            )?;
            super::questionnaire::write_weight_bars(out, w)?;
            writeln!(out, "{}", whereto::profile::plain_words(w))?;
        }
        None if demos.is_empty() => writeln!(
            out,
            "no weights yet: finish the questionnaire or use profile set-weights"
        )?,
        // Plans of a demonstrated room use the weights the demonstrations imply.
        None => writeln!(
            out,
            "no weights yet: plans of a room shown below use the weights its demonstrations imply (`whereto learn --user {} --scene ROOM` shows them); the questionnaire or profile set-weights gives weights for every room",
            sanitize_line(name)
        )?,
    }
    show_answers(&st, out)?;
    show_facts(&st, out)?;
    show_demos(&demos, out)
}

/// One stored demonstration in `profile show --json`.
fn demo_json(d: &StoredDemo) -> Value {
    json!({
        "id": d.id,
        "scene": d.scene,
        "objects": d.placements.iter().map(|p| p.object.as_str()).collect::<Vec<_>>(),
        "at": d.at,
        "source": d.source.as_str(),
        "words": d.words,
    })
}

/// `demonstration #13 of kitchen, 2026-…: 2 objects (apples, cutlery) — "mine.json"`.
fn show_demos(demos: &[StoredDemo], out: &mut dyn Write) -> anyhow::Result<()> {
    for d in demos {
        let n = d.placements.len();
        let mut objects: Vec<&str> = d.placements.iter().map(|p| p.object.as_str()).collect();
        if objects.len() > 8 {
            objects.truncate(8);
            objects.push("…");
        }
        let words = d
            .words
            .as_deref()
            .map_or_else(String::new, |w| format!(" — \"{}\"", sanitize_line(w)));
        writeln!(
            out,
            "demonstration #{} of {}, {}: {n} object{} ({}){words}",
            d.id,
            sanitize_line(&d.scene),
            d.at,
            if n == 1 { "" } else { "s" },
            sanitize_line(&objects.join(", "))
        )?;
    }
    Ok(())
}

fn show_answers(st: &ProfileState, out: &mut dyn Write) -> anyhow::Result<()> {
    let (answers, scope) = st.answers();
    let scope = scope.map_or_else(
        || "all rooms".to_string(),
        |s| format!("scene '{}'", sanitize_snippet(s, 80)),
    );
    writeln!(out, "answers ({scope}, {}/{N_ITEMS}):", answers.answered())?;
    for it in &ITEMS {
        match answers.get(it.id) {
            Some(v) => writeln!(
                out,
                "  {:<14} {v} {:<27} {}",
                it.id,
                LIKERT[usize::from(v) - 1],
                it.text
            )?,
            None => writeln!(
                out,
                "  {:<14} - {:<27} {}",
                it.id, "(not answered)", it.text
            )?,
        }
    }
    Ok(())
}

fn show_facts(st: &ProfileState, out: &mut dyn Write) -> anyhow::Result<()> {
    let q = sanitize_line;
    for (o, r) in &st.facts.pins {
        writeln!(out, "pin: {} → {}", q(o), q(r))?;
    }
    for (o, r) in &st.facts.bans {
        writeln!(out, "ban: {} never goes to {}", q(o), q(r))?;
    }
    for (o, u) in &st.facts.usage {
        writeln!(
            out,
            "usage: {} = {} a week",
            q(o),
            whereto::text::number(*u)
        )?;
    }
    Ok(())
}

fn set_weights(
    store: &Store,
    name: &str,
    csv: &str,
    scene: Option<&str>,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let weights = Weights::parse_csv(csv)?;
    let existed = store.has_user(name)?;
    store.ensure_user(name)?;
    store.record(
        name,
        NewEvent::new(Change::WeightsSet { weights }, Source::Manual).scoped(scene),
    )?;
    if !existed {
        writeln!(out, "created user '{name}'")?;
    }
    writeln!(out, "weights of {name} set to {weights}")?;
    writeln!(out, "{}", whereto::profile::plain_words(&weights))?;
    Ok(())
}

fn reset_weights(
    store: &Store,
    name: &str,
    scene: Option<&str>,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    store.record(
        name,
        NewEvent::new(Change::WeightsReset, Source::Manual).scoped(scene),
    )?;
    let st = store.state(name, scene)?;
    match st.weights {
        Some(w) => writeln!(out, "weights of {name} are the questionnaire's again: {w}")?,
        None => writeln!(
            out,
            "weights of {name} reset; the questionnaire is not complete, so there are none yet"
        )?,
    }
    Ok(())
}

fn undo(store: &Store, name: &str, out: &mut dyn Write) -> anyhow::Result<()> {
    match store.undo_last(name, None, Source::Manual, None)? {
        Some(e) => writeln!(
            out,
            "undid #{}: {}",
            e.id,
            sanitize_line(&e.change.describe())
        )?,
        None => writeln!(out, "nothing to undo for {name}")?,
    }
    Ok(())
}

fn history(store: &Store, name: &str, as_json: bool, out: &mut dyn Write) -> anyhow::Result<()> {
    let events = store.history(name)?;
    if as_json {
        let list: Vec<Value> = events.iter().map(Event::to_json).collect();
        writeln!(out, "{}", whereto::output::json_pretty(&Value::Array(list)))?;
        return Ok(());
    }
    if events.is_empty() {
        writeln!(out, "nothing recorded for {} yet", sanitize_line(name))?;
    }
    let undone: BTreeSet<EventId> = whereto::store::undone_ids(&events);
    for e in &events {
        writeln!(
            out,
            "{}",
            sanitize_line(&history_line(e, undone.contains(&e.id)))
        )?;
    }
    Ok(())
}

/// `#12  2025-03-01T12:00:00.000Z  conversation  [kitchen]  pinned mug to shelf  — "…"`
fn history_line(e: &Event, undone: bool) -> String {
    let mut line = format!("#{:<4} {}  {:<13}", e.id, e.at, e.source.as_str());
    if let Some(s) = &e.scope {
        line.push_str(&format!(" [{s}]"));
    }
    match (&e.change, e.undoes) {
        (Change::Undo, Some(t)) => line.push_str(&format!("  undid #{t}")),
        (c, _) => line.push_str(&format!("  {}", c.describe())),
    }
    if let Some(w) = &e.words {
        line.push_str(&format!("  — \"{w}\""));
    }
    if undone {
        line.push_str("  (undone)");
    }
    line
}

fn export(
    store: &Store,
    name: &str,
    file: Option<&Path>,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(&store.export_profile(name)?)? + "\n";
    match file {
        Some(path) if !whereto::output::is_stdout(path) => {
            whereto::output::write_file(path, text.as_bytes())?;
            eprintln!("exported {name} to {}", path.display());
        }
        _ => out.write_all(text.as_bytes())?,
    }
    Ok(())
}

fn import(
    store: &Store,
    file: &Path,
    rename: Option<String>,
    replace: bool,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    let text = whereto::input::read_text(file, whereto::input::MAX_PROFILE_BYTES)
        .with_context(|| format!("cannot read the profile file {}", file.display()))?;
    let value: Value = serde_json::from_str(&text).with_context(|| {
        format!(
            "{} is not a whereto profile file (not valid JSON)",
            file.display()
        )
    })?;
    let name = store
        .import_profile(&value, &ImportOptions { rename, replace })
        .with_context(|| format!("importing {}", file.display()))?;
    let st = store.state(&name, None)?;
    let w = st
        .weights
        .map_or_else(|| "no weights yet".to_string(), |w| w.to_string());
    writeln!(out, "imported profile '{}': {w}", sanitize_line(&name))?;
    Ok(())
}
