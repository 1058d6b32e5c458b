//! Command-line interface (provisional: `questionnaire` and `profile` only).

pub mod profile;
pub mod questionnaire;

use clap::{Parser, Subcommand};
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
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Answer the 12-item questionnaire; your answers become your weights.
    Questionnaire(questionnaire::QuestionnaireArgs),
    /// List, show, change, export, import and delete profiles.
    Profile(profile::ProfileArgs),
}

/// Parse the command line, run it, and report errors on stderr.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: &Cli) -> anyhow::Result<()> {
    let db = match &cli.db {
        Some(p) => p.clone(),
        None => Store::default_path()?,
    };
    match &cli.command {
        Command::Questionnaire(a) => questionnaire::run(a, &db),
        Command::Profile(a) => profile::run(a, &db),
    }
}
