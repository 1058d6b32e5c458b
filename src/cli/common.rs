//! Arguments and helpers shared by several subcommands.

use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::Path;
use whereto::constructs::Weights;
use whereto::planner::{Budget, PlannerKind};
use whereto::session::{PlannerConfig, Session};
use whereto::session_build::{self, Whose};
use whereto::store::Store;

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
    /// mcts | exact | greedy
    #[arg(long, default_value = "mcts", value_parser = ["mcts", "exact", "greedy"])]
    pub planner: String,
}

impl PlannerArgs {
    pub fn config(&self) -> Result<PlannerConfig> {
        let kind = PlannerKind::parse(&self.planner)
            .with_context(|| format!("unknown planner '{}'", self.planner))?;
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
    /// The session to plan with (see [`session_for`]).
    pub fn session(&self, db: &Path, require: bool) -> Result<Session> {
        let mut session = session_for(&self.scene, &self.weights, db, require)?;
        session.config = self.planner.config()?;
        Ok(session)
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

/// Open the store at `db` (only when a command needs it).
pub fn open_store(db: &Path) -> Result<Store> {
    Store::open(db).with_context(|| format!("opening the whereto database {}", db.display()))
}

/// Build a session for `scene` with the weights chosen on the command line.
/// `require` makes a missing weight source an error (instead of balanced weights).
pub fn session_for(scene_arg: &str, w: &WeightArgs, db: &Path, require: bool) -> Result<Session> {
    let scene = whereto::input::load_scene(scene_arg)?;
    if let Some(user) = &w.user {
        let store = open_store(db)?;
        return Ok(session_build::from_scene(scene, Whose::User(&store, user))?);
    }
    let weights = if let Some(text) = &w.weights {
        Weights::parse_csv(text).with_context(|| format!("--weights '{text}'"))?
    } else if let Some(p) = &w.profile {
        whereto::input::load_profile_weights(p)?.1
    } else if require {
        bail!("say whose preferences to use: --weights S,H,Se,C, --profile NAME or --user NAME");
    } else {
        Weights::uniform()
    };
    Ok(session_build::from_scene(scene, Whose::Weights(weights))?)
}

/// Resolve `--llm`: with a model configured, derive the scene's commonsense priors
/// (through the store's cache) into the session, and return the backend for intents.
pub fn apply_llm(
    session: &mut Session,
    llm: &whereto::llm::LlmArgs,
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
    session_build::apply_llm_priors(session, backend.as_ref(), &store);
    Ok(Some(backend))
}
