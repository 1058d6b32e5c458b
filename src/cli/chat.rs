//! `whereto chat`: a line-based conversation (terminal or pipe) driving the shared
//! [`ChatDriver`].

use super::common::{PlannerArgs, WeightArgs, open_store, session_for};
use anyhow::{Result, bail};
use clap::Args;
use std::io::{BufRead, IsTerminal, Write};
use std::path::Path;
use whereto::chat::{ChatDriver, ChatOutput, IntentModel};

#[derive(Args, Debug)]
pub struct ChatArgs {
    /// A reference scene (kitchen, living_room) or the path of a scene file.
    #[arg(long)]
    pub scene: String,
    #[command(flatten)]
    pub weights: WeightArgs,
    #[command(flatten)]
    pub planner: PlannerArgs,
}

pub fn run(args: &ChatArgs, db: &Path, llm: Option<Box<dyn IntentModel>>) -> Result<()> {
    if args.weights.user.is_none()
        && args.weights.weights.is_none()
        && args.weights.profile.is_none()
    {
        bail!(
            "say who is talking: --user NAME (changes are remembered), or --weights / --profile for a chat that is not saved"
        );
    }
    let mut session = session_for(&args.scene, &args.weights, db, true)?;
    session.config = args.planner.config()?;
    let store = match &args.weights.user {
        Some(_) => Some(open_store(db)?),
        None => None,
    };
    let mut driver = ChatDriver::new(session, store, llm)?;
    let interactive = std::io::stdin().is_terminal();
    let mut stdout = std::io::stdout().lock();
    let first = driver.start();
    if print_outputs(&mut stdout, first)? {
        return Ok(());
    }
    let stdin = std::io::stdin();
    let mut lines = stdin.lock().lines();
    loop {
        if interactive {
            write!(stdout, "› ")?;
            stdout.flush()?;
        }
        let Some(line) = lines.next() else { break };
        let line = line?;
        if !interactive && !line.trim().is_empty() {
            writeln!(stdout, "› {}", whereto::dialogue::sanitize(line.trim()))?;
        }
        let outputs = driver.handle_line(&line);
        if print_outputs(&mut stdout, outputs)? {
            break;
        }
    }
    Ok(())
}

/// Print driver outputs; returns true on quit.
fn print_outputs(out: &mut impl Write, outputs: Vec<ChatOutput>) -> Result<bool> {
    let mut quit = false;
    for o in outputs {
        match o {
            ChatOutput::Text(t) => writeln!(out, "{t}")?,
            ChatOutput::Quit => quit = true,
            // The conversation prints the plan and what moved itself.
            ChatOutput::Planned { .. } => {}
        }
    }
    out.flush()?;
    Ok(quit)
}
