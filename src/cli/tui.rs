//! `whereto tui`: the full-screen interface (also what `whereto` alone opens on a terminal).

use super::common::PlannerArgs;
use anyhow::{Context, Result, bail};
use std::io::IsTerminal;
use std::path::Path;
use whereto::scene::REFERENCE_SCENES;
use whereto::tui::{
    self, App, AppOptions, DemoFiles, LoopEvent, Runtime, RuntimeOptions, SceneChoice,
};

/// Arguments of `whereto tui`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct TuiArgs {
    /// The person (created if new); skips the person screen.
    #[arg(long, value_name = "NAME")]
    pub user: Option<String>,
    /// A reference scene (kitchen, living_room) or a scene file; skips the room screen.
    #[arg(long, value_name = "ID|FILE")]
    pub scene: Option<String>,
    /// A demonstration of the `--scene` room, as `plan --demo` takes it (repeatable):
    /// its plans learn from it, after the person's stored ones, and "Show me" starts
    /// from where it put things. The file is read, not stored: storing what you show in
    /// "Show me" keeps it, and from then on stands in for the file.
    #[arg(long = "demo", value_name = "FILE", requires = "scene")]
    pub demos: Vec<std::path::PathBuf>,
    /// Scene files to offer on the room screen, besides the reference scenes.
    #[arg(value_name = "SCENE_FILE")]
    pub scene_files: Vec<String>,
    #[command(flatten)]
    pub planner: PlannerArgs,
    #[command(flatten)]
    pub llm: super::llm_args::LlmArgs,
    #[command(flatten)]
    pub embed: super::embed_args::EmbedArgs,
}

impl Default for PlannerArgs {
    fn default() -> Self {
        PlannerArgs {
            seed: 7,
            iterations: None,
            time_ms: None,
            planner: super::common::PlannerArg::Mcts,
        }
    }
}

/// Whether stdin and stdout are both a terminal.
pub fn on_terminal() -> bool {
    std::io::stdin().is_terminal() && std::io::stdout().is_terminal()
}

/// The scenes offered: the reference scenes, then the files given.
fn scene_choices(files: &[String]) -> Vec<SceneChoice> {
    let label = |arg: &str| match whereto::scenes::load_scene(arg) {
        Ok(s) => format!(
            "{} — {} objects, {} receptacles{}",
            s.name,
            s.n_objects(),
            s.n_receptacles(),
            if s.source.starts_with("embedded:") {
                String::new()
            } else {
                format!("  ({arg})")
            }
        ),
        Err(e) => format!("{arg} (cannot be loaded: {e})"),
    };
    REFERENCE_SCENES
        .iter()
        .map(|(id, _)| id.to_string())
        .chain(files.iter().cloned())
        .map(|arg| SceneChoice {
            label: tui::sanitize_line(&label(&arg)),
            arg,
        })
        .collect()
}

pub fn run(args: &TuiArgs, db: &Path) -> Result<()> {
    if !on_terminal() {
        bail!("whereto tui needs a terminal (use `whereto plan` or `whereto chat` in scripts)");
    }
    let config = args.planner.config()?;
    // Fail before the screen is taken over.
    let mut demo_files = None;
    if let Some(s) = &args.scene {
        let scene = whereto::scenes::load_scene(s).with_context(|| format!("--scene {s}"))?;
        if !args.demos.is_empty() {
            let demos = args
                .demos
                .iter()
                .map(|path| super::demo_file::read_demo_file(path, &scene))
                .collect::<Result<Vec<_>>>()?;
            demo_files = Some(DemoFiles {
                scene: s.clone(),
                demos,
            });
        }
    }
    let log_path = tui::log::path_for_db(db);
    if let Err(e) = tui::log::init(&log_path) {
        eprintln!("note: no log file ({}: {e})", log_path.display());
    }
    tui::log::line("start");
    let (tx, rx) = std::sync::mpsc::channel::<LoopEvent>();
    let mut opts = RuntimeOptions::new(db.to_path_buf());
    opts.config = config;
    opts.demo_files = demo_files;
    let resolved = args.llm.resolve()?;
    for w in &resolved.warnings {
        tui::log::line(&format!("llm: {w}"));
    }
    // Sentence embeddings for the chat pane (the default falls back to the lexical ones).
    let (embedder, notices) = super::common::embedder_alone(&args.embed, &args.llm)?;
    for n in &notices {
        tui::log::line(&format!("embed: {n}"));
    }
    let with_llm = resolved.choice != whereto::llm::LlmChoice::Off;
    opts.conversation = Box::new(move |mut session, db: &Path, progress| {
        session.notices.extend(notices.iter().cloned());
        let store = whereto::store::Store::open(db).map_err(|e| e.to_string())?;
        let intents = if with_llm {
            // With a model: commonsense priors (through the store's cache) and LLM intents.
            let backend = whereto::llm::build_backend(&resolved).map_err(|e| e.to_string())?;
            backend.map(|b| {
                // One backend: the priors, the person's rules when the session learns from
                // demonstrations (here and after "Show me"), and the chat's intents.
                let shared = whereto::llm::SharedBackend::new(b);
                session.derive_llm_priors(shared.clone(), &store);
                Box::new(whereto::llm::LlmIntent::new(Box::new(shared)))
                    as Box<dyn whereto::dialogue::IntentModel>
            })
        } else {
            None
        };
        let store = session.user.as_ref().map(|_| store);
        tui::worker::conversation(session, store, intents, Some(embedder.clone()), progress)
    });
    let mut runtime = Runtime::new(opts, tx.clone())
        .with_context(|| format!("opening the whereto database {}", db.display()))?;
    let mut app = App::new(AppOptions {
        users: runtime.users()?,
        user: args.user.clone(),
        scene: args.scene.clone(),
        scenes: scene_choices(&args.scene_files),
        color: std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()),
    });
    tui::term::run_terminal(&mut app, &mut runtime, tx, &rx)?;
    tui::log::line("end");
    Ok(())
}
