//! One `Session` that the CLI, the chat REPL and the TUI all drive: a scene (with the
//! priors in force and the person's own usage), weights, hard constraints, and the
//! planner settings. Planning, trajectories and reports are computed here once.

use crate::constructs::Weights;
use crate::explain::{Explanation, explain_all};
use crate::planner::{
    self, Budget, Constraints, Plan, PlanError, PlanOptions, PlannerKind, Problem, Progress, Step,
};
use crate::scene::Scene;
use std::collections::BTreeMap;

/// Planner settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerConfig {
    pub kind: PlannerKind,
    pub seed: u64,
    pub budget: Budget,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            kind: PlannerKind::Mcts,
            seed: 7,
            budget: Budget::iterations(planner::DEFAULT_ITERATIONS),
        }
    }
}

/// A plan with everything derived from it.
#[derive(Debug, Clone)]
pub struct PlanOutcome {
    pub plan: Plan,
    pub trajectory: Vec<Step>,
    /// One explanation per object, computed from the score decomposition.
    pub explanations: Vec<Explanation>,
}

/// Facts stated by the person, by id (as stored), applied to a scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Facts {
    pub usage: BTreeMap<String, f64>,
    pub pins: BTreeMap<String, String>,
    pub bans: Vec<(String, String)>,
}

/// Why a stored person's session could not be built.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error(transparent)]
    Store(#[from] crate::store::StoreError),
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
}

#[derive(Debug, Clone)]
pub struct Session {
    /// The scene with the priors in force (curated, or LLM-derived), before personal usage.
    pub priors_scene: Scene,
    /// `priors_scene` with the person's usage overrides applied: what the planner sees.
    pub scene: Scene,
    pub weights: Weights,
    pub constraints: Constraints,
    pub user: Option<String>,
    pub config: PlannerConfig,
    /// Where the commonsense priors came from (`curated`, `llm`, `cache`).
    pub priors_source: String,
    /// Things the person should be told (fallbacks, ignored facts).
    pub notices: Vec<String>,
}

impl Session {
    pub fn new(scene: Scene, weights: Weights) -> Session {
        Session {
            priors_scene: scene.clone(),
            scene,
            weights,
            constraints: Constraints::default(),
            user: None,
            config: PlannerConfig::default(),
            priors_source: "curated".into(),
            notices: Vec::new(),
        }
    }

    /// The session of a stored person for `scene`: their weights for it, usage facts,
    /// pins and bans (what `plan --user`, `chat --user` and the TUI plan with).
    pub fn for_user(
        scene: Scene,
        store: &crate::store::Store,
        user: &str,
    ) -> Result<Session, SessionError> {
        let state = store.state(user, Some(&scene.id))?;
        let weights = store.weights_for(user, Some(&scene.id))?;
        let mut session = Session::new(scene, weights);
        session.user = Some(user.to_string());
        let facts = Facts {
            usage: state.usage.clone(),
            pins: state.pins.clone(),
            bans: state.bans.iter().cloned().collect(),
        };
        session.apply_facts(&facts)?;
        Ok(session)
    }

    /// Replace the commonsense priors (e.g. with LLM-derived scores).
    pub fn set_commonsense(&mut self, scores: &[(usize, usize, f64)], source: &str) {
        for &(o, r, s) in scores {
            self.priors_scene.set_commonsense(o, r, s);
            self.scene.set_commonsense(o, r, s);
        }
        self.priors_source = source.to_string();
    }

    /// Apply commonsense priors derived by an LLM (or read from the cache), telling the
    /// person when the LLM could not be used and what was used instead.
    pub fn apply_priors(&mut self, outcome: &crate::llm::PriorsOutcome) {
        self.set_commonsense(&outcome.scores, outcome.source.as_str());
        for w in &outcome.warnings {
            self.notices.push(format!("priors: {w}"));
        }
        if let Some(e) = &outcome.error {
            let used = match outcome.source {
                crate::llm::PriorSource::Cache => "the cached LLM priors",
                _ => "the scene's curated priors",
            };
            self.notices.push(format!(
                "the LLM could not be used ({e}); planning with {used}"
            ));
        }
    }

    /// Apply per-object usage overrides (object index → uses per week); objects not listed
    /// get their prior usage back.
    pub fn set_usage(
        &mut self,
        usage: &BTreeMap<usize, f64>,
    ) -> Result<(), crate::scene::SceneError> {
        let mut scene = self.priors_scene.clone();
        for (&o, &u) in usage {
            scene.set_usage(o, u)?;
        }
        if scene.usage_max() <= 0.0 {
            return Err(crate::scene::SceneError::Invalid {
                source_name: scene.source.clone(),
                field: "usage".into(),
                problem: "at least one object must be used sometimes (all usage is 0)".into(),
            });
        }
        self.scene = scene;
        Ok(())
    }

    /// Apply stored facts (ids). Unknown ids are skipped with a notice, never guessed.
    pub fn apply_facts(&mut self, facts: &Facts) -> Result<(), crate::scene::SceneError> {
        let mut usage = BTreeMap::new();
        for (oid, &u) in &facts.usage {
            match self.priors_scene.object_index(oid) {
                Some(o) => {
                    usage.insert(o, u);
                }
                None => self.notices.push(format!(
                    "ignored a stored usage for '{oid}': not an object of {}",
                    self.priors_scene.id
                )),
            }
        }
        self.set_usage(&usage)?;
        let pins = facts.pins.iter().map(|(o, r)| (o.as_str(), r.as_str()));
        let bans = facts.bans.iter().map(|(o, r)| (o.as_str(), r.as_str()));
        let c = Constraints {
            pins: self.resolve_pairs(pins, "pin", "→"),
            bans: self.resolve_pairs(bans, "ban", "✗"),
        };
        self.constraints = c;
        Ok(())
    }

    /// (object id, receptacle id) facts as indices; unknown ids are skipped with a notice.
    fn resolve_pairs<'a>(
        &mut self,
        pairs: impl Iterator<Item = (&'a str, &'a str)>,
        what: &str,
        arrow: &str,
    ) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for (oid, rid) in pairs {
            match (
                self.scene.object_index(oid),
                self.scene.receptacle_index(rid),
            ) {
                (Some(o), Some(r)) => out.push((o, r)),
                _ => self.notices.push(format!(
                    "ignored a stored {what} '{oid}' {arrow} '{rid}': unknown id in {}",
                    self.scene.id
                )),
            }
        }
        out
    }

    /// The planning problem for the current state.
    pub fn problem(&self) -> Result<Problem<'_>, PlanError> {
        Problem::new(&self.scene, self.weights, self.constraints.clone())
    }

    /// Plan with the session's planner settings.
    pub fn plan(
        &self,
        progress: Option<&mut dyn FnMut(Progress)>,
    ) -> Result<PlanOutcome, PlanError> {
        let problem = self.problem()?;
        let plan = planner::plan(
            &problem,
            PlanOptions {
                kind: self.config.kind,
                seed: self.config.seed,
                budget: self.config.budget,
                progress,
            },
        );
        let trajectory = planner::trajectory(&self.scene, &plan);
        let explanations = explain_all(
            &self.scene,
            &self.weights,
            &plan.arrangement,
            &self.constraints,
        );
        Ok(PlanOutcome {
            plan,
            trajectory,
            explanations,
        })
    }
}
