//! `whereto chat`: a line-based conversation (terminal or pipe) driving the shared
//! [`ChatDriver`].

use super::common::{Target, open_store};
use anyhow::{Result, bail};
use clap::Args;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use whereto::chat::{ChatDriver, ChatOutput};
use whereto::dialogue::IntentModel;
use whereto::planner::Progress;

#[derive(Args, Debug)]
pub struct ChatArgs {
    #[command(flatten)]
    pub target: Target,
    #[command(flatten)]
    pub llm: super::llm_args::LlmArgs,
    #[command(flatten)]
    pub embed: super::embed_args::EmbedArgs,
    /// A demonstration of the room, as `plan --demo` takes it (repeatable): the chat
    /// starts from the plan learned from it (with no weights given, the demonstration's
    /// own). The file is read, not stored: `whereto demo add` keeps one for a person.
    #[arg(long = "demo", value_name = "FILE")]
    pub demos: Vec<std::path::PathBuf>,
}

pub fn run(args: &ChatArgs, db: &Path) -> Result<()> {
    if args.target.weights.user.is_none()
        && args.target.weights.weights.is_none()
        && args.target.weights.profile.is_none()
        && args.demos.is_empty()
    {
        bail!(
            "say who is talking: --user NAME (changes are remembered), or --weights / --profile / --demo FILE for a chat that is not saved"
        );
    }
    let (mut session, backend) = args.target.session_with(db, &args.demos, Some(&args.llm))?;
    let llm: Option<Box<dyn IntentModel>> =
        backend.map(|b| Box::new(whereto::llm::LlmIntent::new(b)) as Box<dyn IntentModel>);
    let store = match &args.target.weights.user {
        Some(_) => Some(open_store(db)?),
        None => None,
    };
    let embedder = super::common::embedder(&mut session, &args.embed, &args.llm)?;
    let mut driver = ChatDriver::new(session, store, llm)?.with_embedder(embedder);
    // A plan of a whole home takes a while: on a terminal its progress is shown on
    // stderr, as `plan` shows it, and wiped before the answer is printed.
    let shown = Arc::new(AtomicBool::new(false));
    if std::io::stderr().is_terminal() {
        driver.set_progress(Some(progress_sink(Arc::clone(&shown))));
    }
    let interactive = std::io::stdin().is_terminal();
    let mut stdout = std::io::stdout().lock();
    let first = driver.start();
    wipe_progress(&shown);
    if print_outputs(&mut stdout, first)? {
        return Ok(());
    }
    let stdin = std::io::stdin();
    let mut input = stdin.lock();
    loop {
        if interactive {
            write!(stdout, "› ")?;
            stdout.flush()?;
        }
        // Invalid UTF-8 reads lossily: a line not understood, never the end of the session.
        let Some(line) =
            whereto::input::read_line_lossy(&mut input, whereto::input::MAX_LINE_BYTES)?
        else {
            break;
        };
        if !interactive && !line.trim().is_empty() {
            writeln!(stdout, "› {}", whereto::text::sanitize(line.trim()))?;
        }
        let outputs = driver.handle_line(&line);
        wipe_progress(&shown);
        if print_outputs(&mut stdout, outputs)? {
            break;
        }
    }
    Ok(())
}

/// Every plan's progress, as `plan` shows it (on stderr); `shown` says a line is standing.
fn progress_sink(shown: Arc<AtomicBool>) -> Box<dyn FnMut(Progress) + Send> {
    let mut line = super::plan::ProgressLine::default();
    Box::new(move |p: Progress| {
        if line.show(&p) {
            shown.store(true, Ordering::Relaxed);
        }
    })
}

/// Clear the progress line, if one is standing, so that the answer starts on a clean line.
fn wipe_progress(shown: &AtomicBool) {
    if shown.swap(false, Ordering::Relaxed) {
        eprint!("\r\x1b[2K");
    }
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
