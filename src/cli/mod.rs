//! Command-line interface: thin subcommands over the library's `Session`.

pub mod bench;
pub mod chat;
pub mod common;
pub mod demo;
pub mod demo_file;
pub mod demo_next;
pub mod embed_args;
pub mod eval;
pub mod explain;
pub mod learn;
pub mod llm_args;
pub mod model;
pub mod plan;
pub mod priors;
pub mod profile;
pub mod questionnaire;
pub mod reported;
pub mod scene;
pub mod scene_new;
pub mod tui;

use clap::{CommandFactory, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use whereto::store::Store;

pub use reported::Reported;

/// What `--help` ends with.
const AFTER_HELP: &str = "\
Exit status: 0 success (an answer such as \"it cannot go there\" included), 1 error, 2 usage error (bad or missing arguments).

Logging: -v/-vv/-vvv or RUST_LOG (e.g. RUST_LOG=whereto=debug) log to $XDG_STATE_HOME/whereto/whereto.log (next to the database when --db/WHERETO_DB names one; $WHERETO_LOG overrides), and to stderr; the TUI always logs to that file and never to the screen.

Shell completions: whereto completions bash|zsh|fish|elvish|powershell. Manual page: whereto man > whereto.1";

/// Tell your household robot where things go, and why.
#[derive(Parser, Debug)]
#[command(name = "whereto", version, about, after_help = AFTER_HELP)]
pub struct Cli {
    /// The database file [default: $XDG_DATA_HOME/whereto/whereto.db].
    #[arg(long, global = true, env = "WHERETO_DB", value_name = "PATH")]
    pub db: Option<PathBuf>,
    /// More log detail (-v info, -vv debug, -vvv trace); see "Logging" below.
    #[arg(short, long, global = true, action = clap::ArgAction::Count)]
    pub verbose: u8,
    /// Without a subcommand: the full-screen interface on a terminal, else this help.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Answer the 12-item questionnaire; your answers become your weights.
    Questionnaire(questionnaire::QuestionnaireArgs),
    /// List, show, change, export, import and delete profiles.
    Profile(profile::ProfileArgs),
    /// Show whereto how you arrange a room: store, list, show and delete demonstrations.
    Demo(demo::DemoArgs),
    /// Plan where everything goes, and show the trajectory.
    Plan(plan::PlanArgs),
    /// What was learned from a person's demonstrations of a room: weights, confidence, priors.
    Learn(learn::LearnArgs),
    /// List or show scenes (every prior the planner uses).
    Scene(scene::SceneArgs),
    /// Object accuracy and Jaccard similarity of a plan against a ground truth.
    Eval(eval::EvalArgs),
    /// Why is an object where it is, and why not somewhere else?
    Explain(explain::ExplainArgs),
    /// Talk it over: re-weight, state facts, pin, ban, ask why, undo.
    Chat(chat::ChatArgs),
    /// Derive a scene's commonsense priors (f4) with an LLM; cached in the store.
    Priors(priors::PriorsArgs),
    /// Planner quality and speed (reference and synthetic scenes).
    Bench(bench::BenchArgs),
    /// The full-screen interface: person, questionnaire, profile, room, plan and chat.
    Tui(tui::TuiArgs),
    /// Print a shell completion script (e.g. `whereto completions bash > ~/.local/share/bash-completion/completions/whereto`).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff), e.g. `whereto man > whereto.1; man ./whereto.1`.
    Man,
    /// The sentence-embedding model: install, status, similarity.
    Model(model::ModelArgs),
}

/// Parse the command line, run it, and report errors on stderr.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.downcast_ref::<Reported>().is_some() => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {}", whereto::text::sanitize(&format!("{e:#}")));
            ExitCode::FAILURE
        }
    }
}

fn run(cli: &Cli) -> anyhow::Result<()> {
    match &cli.command {
        Some(Command::Completions { shell }) => {
            let mut cmd = Cli::command();
            clap_complete::generate(*shell, &mut cmd, "whereto", &mut std::io::stdout());
            return Ok(());
        }
        Some(Command::Man) => {
            clap_mangen::Man::new(Cli::command()).render(&mut std::io::stdout())?;
            return Ok(());
        }
        _ => {}
    }
    let db = match &cli.db {
        Some(p) => p.clone(),
        None => Store::default_path()?,
    };
    start_logging(cli, &db);
    whereto::vectors_kept::keep_in(&db);
    let Some(command) = &cli.command else {
        if tui::on_terminal() {
            return tui::run(&tui::TuiArgs::default(), &db);
        }
        Cli::command().print_help()?;
        return Ok(());
    };
    match command {
        Command::Questionnaire(a) => questionnaire::run(a, &db),
        Command::Profile(a) => profile::run(a, &db),
        Command::Demo(a) => demo::run(a, &db),
        Command::Plan(a) => plan::run(a, &db),
        Command::Learn(a) => learn::run(a, &db),
        Command::Scene(a) => scene::run(a, &db),
        Command::Eval(a) => eval::run(a, &db),
        Command::Bench(a) => bench::run(a),
        Command::Explain(a) => explain::run(a, &db),
        Command::Chat(a) => chat::run(a, &db),
        Command::Priors(a) => priors::run(a, &common::open_store(&db)?),
        Command::Tui(a) => tui::run(a, &db),
        Command::Completions { .. } | Command::Man => Ok(()),
        Command::Model(a) => model::run(a, &db),
    }
}

/// Install the log (see `whereto::logging`): always for the TUI (to the file only),
/// for other commands only with -v or RUST_LOG (to the file and stderr).
fn start_logging(cli: &Cli, db: &std::path::Path) {
    let tui = match &cli.command {
        Some(Command::Tui(_)) => true,
        None => tui::on_terminal(),
        _ => false,
    };
    let asked = cli.verbose > 0 || std::env::var_os("RUST_LOG").is_some_and(|v| !v.is_empty());
    if !tui && !asked {
        return;
    }
    let path = whereto::logging::log_path(db, cli.db.is_some());
    if let Err(e) = whereto::logging::init(&path, cli.verbose.max(u8::from(tui)), !tui) {
        eprintln!("note: no log file ({}: {e})", path.display());
    }
    tracing::debug!(target: "whereto", log = %path.display(), "logging started");
}
