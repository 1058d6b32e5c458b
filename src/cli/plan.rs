//! `whereto plan`: plan an arrangement and print it (table or `--json`), and draw it
//! (`--svg FILE|-`).

use super::common::{Target, describe_source};
use anyhow::{Result, bail};
use clap::Args;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use whereto::planner::Progress;
use whereto::session::{PlanOutcome, Session};

#[derive(Args, Debug)]
pub struct PlanArgs {
    #[command(flatten)]
    pub target: Target,
    #[command(flatten)]
    pub llm: super::llm_args::LlmArgs,
    /// Print the plan as JSON (the documented contract).
    #[arg(long)]
    pub json: bool,
    /// Also draw the plan as an SVG picture (floor plan, elevation, weights, reasons) into
    /// FILE (a regular file or a new one), or onto stdout with `-` (then nothing else is).
    #[arg(long, value_name = "FILE|-")]
    pub svg: Option<PathBuf>,
    /// A demonstration of the room: where you put (some of) its objects, as `whereto demo
    /// add` reads it. Repeatable; used after the person's stored ones, a later one
    /// winning per object.
    #[arg(long = "demo", value_name = "FILE")]
    pub demos: Vec<PathBuf>,
}

pub fn run(args: &PlanArgs, db: &Path) -> Result<()> {
    let svg_to_stdout = args.svg.as_deref() == Some(Path::new("-"));
    if svg_to_stdout && args.json {
        bail!("--svg - and --json both write to stdout: give --svg a file name");
    }
    let (session, _) = args.target.session_with(db, &args.demos, Some(&args.llm))?;
    for n in &session.notices {
        eprintln!("note: {}", whereto::text::sanitize(n));
    }
    let outcome = plan_with_progress(&session)?;
    if let Some(path) = &args.svg {
        let svg = whereto::svg::plan_svg(&session, &outcome, None);
        if svg_to_stdout {
            std::io::stdout().write_all(svg.as_bytes())?;
            return Ok(());
        }
        whereto::output::write_file(path, svg.as_bytes())?;
        eprintln!("drew the plan in {}", path.display());
    }
    if args.json {
        println!(
            "{}",
            whereto::output::json_pretty(&whereto::report::plan_json(&session, &outcome))
        );
    } else {
        print_plan(&session, &outcome, &describe_source(&args.target.weights));
    }
    Ok(())
}

/// Plan, showing progress on stderr for runs longer than a moment when it is a terminal.
pub fn plan_with_progress(session: &Session) -> Result<PlanOutcome> {
    let show = std::io::stderr().is_terminal();
    let mut line = ProgressLine::default();
    let mut cb = |p: Progress| {
        if show {
            line.show(&p);
        }
    };
    let outcome = session.plan(Some(&mut cb))?;
    if line.shown() {
        eprintln!();
    }
    Ok(outcome)
}

/// A plan's progress on stderr (`plan` and `chat` on a terminal): once it has run half a
/// second, every 2%.
#[derive(Debug, Default)]
pub struct ProgressLine {
    last: f64,
}

impl ProgressLine {
    /// Show `p` when it is due; returns whether it was shown. A fraction below the last
    /// one shown is a new plan's.
    pub fn show(&mut self, p: &Progress) -> bool {
        if p.fraction < self.last {
            self.last = 0.0;
        }
        if p.elapsed.as_millis() < 500 || p.fraction - self.last < 0.02 {
            return false;
        }
        self.last = p.fraction;
        eprint!(
            "\rplanning… {:>3.0}%  {} iterations  best R {:.4}",
            p.fraction * 100.0,
            p.iterations,
            p.best_reward
        );
        true
    }

    /// Whether a line is standing (shown since the last plan started).
    pub fn shown(&self) -> bool {
        self.last > 0.0
    }
}

/// The human-readable plan.
pub fn print_plan(session: &Session, outcome: &PlanOutcome, source: &str) {
    let scene = session.scene();
    let plan = &outcome.plan;
    // The flags' label ("default (balanced)") is not where inferred weights came from.
    let heading_source = match session.weights_origin {
        whereto::session::WeightsOrigin::Demonstration { .. } => "from your demonstration",
        _ => source,
    };
    println!(
        "{} — weights {} ({heading_source}); commonsense priors: {}",
        scene.name,
        session.weights(),
        session.priors_source
    );
    let weights_line = match session.weights_origin {
        whereto::session::WeightsOrigin::Given => format!("Weights: given ({source})"),
        _ => session.weights_line(),
    };
    println!("{}", whereto::text::sanitize(&weights_line));
    let width = scene
        .objects
        .iter()
        .map(|o| o.name.len())
        .max()
        .unwrap_or(10);
    for (i, &s) in plan.arrangement.iter().enumerate() {
        let r = &scene.receptacles[scene.slots[s].receptacle];
        let primary = outcome
            .explanations
            .get(i)
            .map(|e| e.primary.title())
            .unwrap_or("");
        println!(
            "  {:<width$}  →  {:<34} {primary}",
            scene.objects[i].name, r.name
        );
    }
    println!();
    for e in &outcome.explanations {
        println!("  • {}", whereto::text::sanitize(&e.text));
    }
    println!();
    let f = plan.scores.0;
    println!(
        "scores: spatial {:.3}  habitual {:.3}  semantic {:.3}  commonsense {:.3}   R = {:.4}",
        f[0], f[1], f[2], f[3], plan.reward
    );
    if outcome.trajectory.is_empty() {
        println!("nothing to move");
    } else {
        println!("trajectory ({} steps):", outcome.trajectory.len());
        for (k, st) in outcome.trajectory.iter().enumerate() {
            let from = st
                .from
                .map(|r| scene.receptacles[r].name.as_str())
                .unwrap_or("(not placed)");
            println!(
                "  {:>2}. {} : {} → {}{}",
                k + 1,
                scene.objects[st.object].name,
                from,
                scene.receptacles[st.to].name,
                if st.temporary { " (temporary)" } else { "" }
            );
        }
    }
    let st = &plan.stats;
    let mut line = format!("planner: {}", st.planner.name());
    if let Some(seed) = st.seed {
        line += &format!(", seed {seed}");
    }
    line += &format!(
        ", {} iterations, {:.1} ms",
        st.iterations,
        st.elapsed.as_secs_f64() * 1000.0
    );
    if let Some(c) = st.certified {
        line += if c {
            ", optimum certified"
        } else {
            ", time limit hit: not certified"
        };
    }
    println!("{line}");
}
