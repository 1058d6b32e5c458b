//! Command-line interface (provisional: the lead merges the commands of all shells).

pub mod priors;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "whereto",
    version,
    about = "Tell your household robot where things go, and why."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Derive the commonsense priors (f4) of a scene with an LLM.
    Priors(priors::PriorsArgs),
}

/// Parse the arguments and run; errors print as one message and exit 1.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let cache = crate::llm::MemoryCache::new();
    let result = match &cli.command {
        Command::Priors(args) => priors::run(args, &cache),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", crate::llm::sanitize(&format!("{e:#}")));
            ExitCode::FAILURE
        }
    }
}
