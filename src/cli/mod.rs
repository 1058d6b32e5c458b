//! Command-line interface: thin subcommands over the library's `Session`.

pub mod bench;
pub mod chat;
pub mod common;
pub mod eval;
pub mod explain;
pub mod model;
pub mod plan;
pub mod priors;
pub mod profile;
pub mod questionnaire;
pub mod scene;
pub mod tui;

use clap::{CommandFactory, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use whereto::store::Store;

/// Tell your household robot where things go, and why.
#[derive(Parser, Debug)]
#[command(name = "whereto", version, about)]
pub struct Cli {
    /// The database file [default: $XDG_DATA_HOME/whereto/whereto.db].
    #[arg(long, global = true, env = "WHERETO_DB", value_name = "PATH")]
    pub db: Option<PathBuf>,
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
    /// Plan where everything goes, and show the trajectory.
    Plan(plan::PlanArgs),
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
    /// The sentence-embedding model: install, status, similarity.
    Model(model::ModelArgs),
}

/// Parse the command line, run it, and report errors on stderr.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", whereto::llm::sanitize(&format!("{e:#}")));
            ExitCode::FAILURE
        }
    }
}

fn run(cli: &Cli) -> anyhow::Result<()> {
    let db = match &cli.db {
        Some(p) => p.clone(),
        None => Store::default_path()?,
    };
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
        Command::Plan(a) => plan::run(a, &db),
        Command::Scene(a) => scene::run(a, &db),
        Command::Eval(a) => eval::run(a, &db),
        Command::Bench(a) => bench::run(a),
        Command::Explain(a) => explain::run(a, &db),
        Command::Chat(a) => chat::run(a, &db),
        Command::Priors(a) => priors::run(a, &common::open_store(&db)?),
        Command::Tui(a) => tui::run(a, &db),
        Command::Model(a) => model::run(a, &db),
    }
}
