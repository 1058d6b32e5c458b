//! Arguments and helpers shared by several subcommands.

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};
use whereto::constructs::Weights;
use whereto::planner::{Budget, PlannerKind};
use whereto::session::{PlannerConfig, Session, Whose};
use whereto::store::Store;

/// The planners, as the command line names them.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlannerArg {
    /// Monte Carlo Tree Search (the paper's planner).
    Mcts,
    /// Branch and bound: a certified optimum when it finishes.
    Exact,
    /// One object at a time, best place first.
    Greedy,
}

impl From<PlannerArg> for PlannerKind {
    fn from(p: PlannerArg) -> PlannerKind {
        match p {
            PlannerArg::Mcts => PlannerKind::Mcts,
            PlannerArg::Exact => PlannerKind::Exact,
            PlannerArg::Greedy => PlannerKind::Greedy,
        }
    }
}

/// Where the weights come from (exactly one).
#[derive(Args, Debug, Clone, Default)]
pub struct WeightArgs {
    /// Weights S,H,Se,C (spatial, habitual, semantic, commonsense); normalised to sum 1.
    #[arg(long, value_name = "S,H,Se,C", conflicts_with_all = ["profile", "user"])]
    pub weights: Option<String>,
    /// A weight profile: spatial-dominant | balanced | habitual-dominant | semantic-dominant, or a profile file.
    #[arg(long, value_name = "NAME|FILE", conflicts_with = "user")]
    pub profile: Option<String>,
    /// A stored person: their questionnaire weights, usage facts, pins and bans.
    #[arg(long, value_name = "NAME")]
    pub user: Option<String>,
}

/// Planner settings.
#[derive(Args, Debug, Clone)]
pub struct PlannerArgs {
    /// Random seed (same seed, same plan, on every machine).
    #[arg(long, default_value_t = 7)]
    pub seed: u64,
    /// MCTS iteration budget [default: 2000].
    #[arg(long, conflicts_with = "time_ms")]
    pub iterations: Option<u64>,
    /// Time budget in milliseconds instead of iterations.
    #[arg(long)]
    pub time_ms: Option<u64>,
    /// The planner.
    #[arg(long, value_enum, default_value_t = PlannerArg::Mcts)]
    pub planner: PlannerArg,
}

impl PlannerArgs {
    pub fn config(&self) -> Result<PlannerConfig> {
        let kind = PlannerKind::from(self.planner);
        let budget = match (self.iterations, self.time_ms) {
            (Some(0), _) => bail!("--iterations must be at least 1"),
            (Some(n), _) => Budget::iterations(n),
            (None, Some(0)) => bail!("--time-ms must be at least 1"),
            (None, Some(ms)) => Budget::time(std::time::Duration::from_millis(ms)),
            (None, None) => match kind {
                PlannerKind::Exact => Budget {
                    iterations: None,
                    time: Some(std::time::Duration::from_secs(60)),
                },
                _ => Budget::iterations(whereto::planner::DEFAULT_ITERATIONS),
            },
        };
        Ok(PlannerConfig {
            kind,
            seed: self.seed,
            budget,
        })
    }
}

/// What most subcommands plan: a scene, whose preferences, and the planner settings.
#[derive(Args, Debug)]
pub struct Target {
    /// A reference scene (kitchen, living_room) or the path of a scene file.
    #[arg(long)]
    pub scene: String,
    #[command(flatten)]
    pub weights: WeightArgs,
    #[command(flatten)]
    pub planner: PlannerArgs,
}

impl Target {
    /// The session to plan with, having learned from the person's stored demonstrations
    /// and the `demos` files (read after them), with `llm`'s priors and the person's
    /// rules when one is configured (`--llm`; its backend is returned, for intents), and
    /// someone's weights in force: a stored person without weights of their own gets
    /// the ones their demonstrations imply, else an error saying how to give them.
    pub fn session_with(
        &self,
        db: &Path,
        demos: &[PathBuf],
        llm: Option<&super::llm_args::LlmArgs>,
    ) -> Result<(Session, Option<Box<dyn whereto::llm::ChatBackend>>)> {
        self.session_with_extra(db, demos, llm, |_| Ok(None))
    }

    /// [`Target::session_with`], with one more demonstration after the files, made from
    /// the room (`eval --show` shows part of the ground truth this way).
    pub fn session_with_extra(
        &self,
        db: &Path,
        demos: &[PathBuf],
        llm: Option<&super::llm_args::LlmArgs>,
        extra: impl FnOnce(&whereto::scene::Scene) -> Result<Option<whereto::learn::Demonstration>>,
    ) -> Result<(Session, Option<Box<dyn whereto::llm::ChatBackend>>)> {
        let (mut session, store) = session_for(&self.scene, &self.weights, db)?;
        session.config = self.planner.config()?;
        super::demo_file::add_demos(&mut session, demos)?;
        if let Some(demo) = extra(session.priors_scene())? {
            session.demonstrations.push(demo);
        }
        // The session learns once, from the stored demonstrations and the files: with an
        // LLM on its priors and with the person's rules (`apply_llm`), without one here.
        let backend = match llm {
            Some(llm) => apply_llm(&mut session, llm, db)?,
            None => None,
        };
        if backend.is_none() && !session.demonstrations.is_empty() {
            session.learn(store.as_ref());
        }
        if let Some(store) = &store {
            session.notices.extend(store.take_warnings());
        }
        session.require_weights()?;
        Ok((session, backend))
    }
}

/// An argument as the person gave it, for a command line to copy: a reference scene's
/// name or a file's path (single-quoted when the shell would split or expand it; control
/// characters removed).
pub fn arg_for_hint(arg: &str) -> String {
    let s = whereto::text::sanitize_line(arg);
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_./-".contains(c))
    {
        s
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// What the weights were resolved from, for display.
pub fn describe_source(w: &WeightArgs) -> String {
    if let Some(u) = &w.user {
        format!("user {u}")
    } else if let Some(p) = &w.profile {
        format!("profile {p}")
    } else if w.weights.is_some() {
        "--weights".into()
    } else {
        "default (balanced)".into()
    }
}

/// Open the store at `db` for a command that writes to it (only when a command needs it).
pub fn open_store(db: &Path) -> Result<Store> {
    Ok(Store::open(db)?)
}

/// Open the store at `db` for a command that only reads it: works on a read-only
/// database, and creates nothing when there is none.
pub fn open_store_for_reading(db: &Path) -> Result<Store> {
    Ok(Store::open_read_only(db)?)
}

/// Print the store's warnings (damaged events it skipped) on stderr.
pub fn print_store_warnings(store: &Store) {
    for w in store.take_warnings() {
        eprintln!("warning: {w}");
    }
}

/// Build a session for `scene` with the weights chosen on the command line (balanced,
/// with a notice, when none were chosen), and the store a person's preferences were read
/// from. The session has not learned from the person's demonstrations yet:
/// [`Target::session_with`] learns once, from them and the `--demo` files together.
pub fn session_for(scene_arg: &str, w: &WeightArgs, db: &Path) -> Result<(Session, Option<Store>)> {
    let whose = if let Some(user) = &w.user {
        Whose::User(user.clone())
    } else if let Some(text) = &w.weights {
        Whose::Weights(Weights::parse_csv(text).with_context(|| format!("--weights '{text}'"))?)
    } else if let Some(p) = &w.profile {
        Whose::Weights(whereto::input::load_profile_weights(p)?.1)
    } else {
        Whose::Default
    };
    let store = match &whose {
        Whose::User(_) => Some(open_store_for_reading(db)?),
        _ => None,
    };
    let mut session = Session::open_unlearned(scene_arg, whose, store.as_ref())?;
    if let Some(store) = &store {
        session.notices.extend(store.take_warnings());
    }
    Ok((session, store))
}

/// Resolve `--llm`: with a model configured, derive the scene's commonsense priors
/// (through the store's cache) into the session, let the session ask it for the person's
/// rules when it learns from demonstrations, and return the backend for intents.
pub fn apply_llm(
    session: &mut Session,
    llm: &super::llm_args::LlmArgs,
    db: &Path,
) -> Result<Option<Box<dyn whereto::llm::ChatBackend>>> {
    let resolved = llm.resolve()?;
    for w in &resolved.warnings {
        session.notices.push(w.clone());
    }
    let Some(backend) = whereto::llm::build_backend(&resolved)? else {
        return Ok(None);
    };
    let store = open_store(db)?;
    let shared = whereto::llm::SharedBackend::new(backend);
    session.derive_llm_priors(shared.clone(), &store);
    Ok(Some(Box::new(shared)))
}

/// The sentence-embedding backend for understanding what people say (`--embed`; the
/// default falls back to the lexical one, with a notice, when the model is not
/// installed).
pub fn embedder(
    session: &mut Session,
    embed: &super::embed_args::EmbedArgs,
    llm: &super::llm_args::LlmArgs,
) -> Result<whereto::chat::SharedVectors> {
    let (embedder, notices) = embedder_alone(embed, llm)?;
    session.notices.extend(notices);
    Ok(embedder)
}

/// The sentence-embedding backend and what to tell the person about it.
pub fn embedder_alone(
    embed: &super::embed_args::EmbedArgs,
    llm: &super::llm_args::LlmArgs,
) -> Result<(whereto::chat::SharedVectors, Vec<String>)> {
    let resolved = embed.settings(llm.config.clone()).resolve()?;
    let (embedder, notices) = whereto::embed::build_embedder(&resolved)?;
    Ok((std::sync::Arc::from(embedder), notices))
}
