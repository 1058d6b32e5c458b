//! One `Session` that the CLI, the chat REPL and the TUI all drive: the [`Situation`]
//! (a room with the priors in force, and the person's preferences for it — the one owner
//! of weights and facts), whose they are, the planner settings, and what the person must
//! be told. Planning, trajectories and explanations are computed here once, and
//! [`Session::open`] is the one way the CLI and the TUI build a session.

use crate::constructs::Weights;
use crate::explain::{Explanation, explain_all};
use crate::planner::{
    self, Budget, Constraints, Plan, PlanError, PlanOptions, PlannerKind, Problem, Progress, Step,
};
use crate::profile::Preferences;
use crate::questionnaire::weights_from_answers;
use crate::scene::Scene;
use crate::situation::Situation;
use crate::store::Store;
use std::sync::Arc;

mod ask;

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

/// Why a session could not be built.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error(transparent)]
    Store(#[from] crate::store::StoreError),
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    /// A stored person has no weights, and no demonstration gave any
    /// ([`Session::require_weights`]).
    #[error("{0}")]
    NoWeights(String),
}

/// Whose preferences a session plans with.
#[derive(Debug, Clone, PartialEq)]
pub enum Whose {
    /// A stored person: their weights for the scene, their usage, pins and bans.
    User(String),
    /// These weights, no facts (`--weights`, `--profile`).
    Weights(Weights),
    /// Nobody's: equal weights, and a notice saying so.
    Default,
}

#[derive(Debug, Clone)]
pub struct Session {
    /// The room and the person's preferences for it.
    pub situation: Situation,
    pub user: Option<String>,
    pub config: PlannerConfig,
    /// Where the commonsense priors came from (`curated`, `llm`, `cache`).
    pub priors_source: String,
    /// Things the person should be told (fallbacks, ignored facts).
    pub notices: Vec<String>,
    /// How the person showed they arrange this room (stored demonstrations, then
    /// `--demo` files, later ones winning per object): what whereto learns from.
    pub demonstrations: Vec<crate::learn::Demonstration>,
    /// How many of [`Session::demonstrations`] are the person's stored ones (the first
    /// ones): [`Session::refresh_demonstrations`] replaces those and keeps the files'.
    stored_demonstrations: usize,
    /// Why a stored person's own weights are missing (the store's words), while no
    /// demonstration has given any: [`Session::require_weights`] says so.
    missing_weights: Option<String>,
    /// Where the weights came from.
    pub weights_origin: WeightsOrigin,
    /// What [`Session::learn`] learned from the demonstrations.
    pub learned: Option<crate::learn::Learned>,
    /// Where a stored person's weights come from (`questionnaire (kitchen)`, `manual
    /// (event 12)`), as the store derives it.
    pub stored_weights_source: Option<String>,
    /// The person's rules as the LLM read them from the demonstrations (sanitised, at
    /// most 300 characters), when an LLM is configured and could read them.
    pub rules: Option<String>,
    /// The LLM [`Session::learn`] asks for the person's rules (`None`: `--llm off`, and
    /// nothing is asked).
    llm: Option<crate::llm::SharedBackend>,
    /// The room's population priors, kept while learned ones are in force.
    population: Option<Scene>,
    /// The objects' similarity, computed once (the room's names and tags do not change
    /// within a session, so every later [`Session::learn`] reuses it).
    similarity: Option<crate::learn::Similarity>,
    /// The usage the person had stated when [`Session::learn`] last learned (by object
    /// index): [`Session::relearn_if_usage_changed`] learns again when it differs.
    learned_with_usage: Option<std::collections::BTreeMap<usize, f64>>,
}

/// The notice that shows the person their rules.
pub const RULES_NOTICE: &str = "your rules, as the LLM read them: ";
/// How the notice of the weights inferred from a demonstration begins.
const DEMONSTRATION_WEIGHTS: &str = "weights from your demonstration";
/// The prefix of every other notice about the rules.
const RULES_NOTE: &str = "rules: ";

/// Where a session's weights come from.
#[derive(Debug, Clone, PartialEq)]
pub enum WeightsOrigin {
    /// A stored person's weights (questionnaire or changes).
    User,
    /// `--weights` or `--profile`.
    Given,
    /// Nobody's: balanced.
    Default,
    /// Inferred from the person's demonstration.
    Demonstration { confidence: f64 },
}

/// Where a scene's own commonsense priors come from: curated in a scene file, or derived
/// (names-only scenes: embeddings and Housekeep's votes, see `scene::names_only`).
pub fn default_priors_source(scene: &Scene) -> &'static str {
    if scene.is_names_only() {
        "derived"
    } else {
        "curated"
    }
}

impl WeightsOrigin {
    /// The `weights_source` of `plan --json`.
    pub fn key(&self) -> &'static str {
        match self {
            WeightsOrigin::User => "user",
            WeightsOrigin::Given => "given",
            WeightsOrigin::Default => "default",
            WeightsOrigin::Demonstration { .. } => "demonstration",
        }
    }
}

impl Session {
    /// A session for `scene` with `weights` and no facts.
    pub fn new(scene: Scene, weights: Weights) -> Session {
        let notices = crate::scenes::scene_notices(&scene);
        Session {
            priors_source: default_priors_source(&scene).into(),
            situation: Situation::without_facts(Arc::new(scene), weights),
            user: None,
            config: PlannerConfig::default(),
            notices,
            demonstrations: Vec::new(),
            stored_demonstrations: 0,
            missing_weights: None,
            weights_origin: WeightsOrigin::Given,
            learned: None,
            stored_weights_source: None,
            rules: None,
            llm: None,
            population: None,
            similarity: None,
            learned_with_usage: None,
        }
    }

    /// The session for `scene_arg` (a reference scene or a scene file) and `whose`
    /// preferences: what `plan`, `explain`, `chat` and the TUI all build.
    pub fn open(scene_arg: &str, whose: Whose, store: Option<&Store>) -> anyhow::Result<Session> {
        let mut session = Session::open_unlearned(scene_arg, whose, store)?;
        if session.user.is_some() {
            session.learn(store);
        }
        Ok(session)
    }

    /// [`Session::open`] before it learns from the person's stored demonstrations: for a
    /// caller that adds demonstrations of its own (`--demo` files) and then learns from
    /// all of them once, with [`Session::learn`] (or [`Session::derive_llm_priors`]).
    pub fn open_unlearned(
        scene_arg: &str,
        whose: Whose,
        store: Option<&Store>,
    ) -> anyhow::Result<Session> {
        let scene = crate::scenes::load_scene(scene_arg)?;
        Ok(match (whose, store) {
            (Whose::User(user), Some(store)) => Session::for_user(scene, store, &user)?,
            (Whose::User(user), None) => {
                anyhow::bail!("cannot use the preferences of '{user}' without a database")
            }
            (Whose::Weights(w), _) => Session::new(scene, w),
            (Whose::Default, _) => {
                let mut s = Session::new(scene, Weights::uniform());
                s.weights_origin = WeightsOrigin::Default;
                s.notices.push(
                    "no weights given: planning with balanced weights (0.25 each); choose with --weights, --profile or --user"
                        .into(),
                );
                s
            }
        })
    }

    /// The session of a stored person for `scene`: their weights for it, usage facts,
    /// pins and bans, and their demonstrations of it (what `plan --user`, `chat --user`
    /// and the TUI plan with). A person without weights yet (no questionnaire, no
    /// weights set) starts from balanced ones, for [`Session::learn`] to infer from
    /// their demonstrations; with none to infer from, [`Session::require_weights`] says
    /// what to do.
    pub fn for_user(scene: Scene, store: &Store, user: &str) -> Result<Session, SessionError> {
        let state = store.state(user, Some(&scene.id))?;
        let (weights, missing_weights) = match store.weights_for(user, Some(&scene.id)) {
            Ok(w) => (w, None),
            Err(e @ crate::store::StoreError::NoWeights { .. }) => {
                (Weights::uniform(), Some(e.to_string()))
            }
            Err(e) => return Err(e.into()),
        };
        let questionnaire = weights_from_answers(state.answers().0).ok();
        let preferences = Preferences {
            weights,
            facts: state.facts,
        };
        let (demonstrations, demo_notices) = stored_demonstrations(&scene, &state.demonstrations);
        let priors_source = default_priors_source(&scene).into();
        let mut notices = crate::scenes::scene_notices(&scene);
        let (situation, situation_notices) = Situation::new(Arc::new(scene), preferences)?;
        notices.extend(situation_notices);
        notices.extend(demo_notices);
        Ok(Session {
            situation: situation.with_questionnaire(questionnaire),
            user: Some(user.to_string()),
            config: PlannerConfig::default(),
            priors_source,
            notices,
            stored_demonstrations: demonstrations.len(),
            demonstrations,
            weights_origin: if missing_weights.is_some() {
                WeightsOrigin::Default
            } else {
                WeightsOrigin::User
            },
            missing_weights,
            learned: None,
            stored_weights_source: Some(state.weights_source.to_string()),
            rules: None,
            llm: None,
            population: None,
            similarity: None,
            learned_with_usage: None,
        })
    }

    /// Whether someone's weights are in force: an error for a stored person who has no
    /// weights of their own while no demonstration gave any (the store's words, which
    /// say how to give them, and `whereto demo add` when there was nothing to learn from).
    pub fn require_weights(&self) -> Result<(), SessionError> {
        match &self.missing_weights {
            Some(why) if self.weights_origin == WeightsOrigin::Default => {
                Err(SessionError::NoWeights(if self.demonstrations.is_empty() {
                    format!(
                        "{why}; or show whereto how you arrange {} (`whereto demo add`, or \"Show me\" in the TUI), and it learns them",
                        self.priors_scene().id
                    )
                } else {
                    format!(
                        "{why}; the demonstrations of {} give no choice to learn weights from",
                        self.priors_scene().id
                    )
                }))
            }
            _ => Ok(()),
        }
    }

    /// The room as the planner sees it (the person's usage applied).
    pub fn scene(&self) -> &Scene {
        self.situation.scene()
    }
    /// The room with the priors in force, before the person's usage.
    pub fn priors_scene(&self) -> &Scene {
        self.situation.base()
    }
    pub fn weights(&self) -> Weights {
        self.situation.weights()
    }
    pub fn constraints(&self) -> &Constraints {
        self.situation.constraints()
    }

    /// Apply commonsense priors derived by an LLM (or read from the cache), telling the
    /// person when the LLM could not be used and what was used instead.
    pub fn apply_priors(&mut self, outcome: &crate::llm::PriorsOutcome) {
        // Curated scores are the scene's own: nothing to replace (and a names-only
        // room's scores stay read from the names).
        if outcome.source != crate::llm::PriorSource::Curated {
            self.situation.set_commonsense(&outcome.scores);
            if let Some(population) = &mut self.population {
                outcome.apply(population);
            }
        }
        self.priors_source = outcome.source.as_str().to_string();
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

    /// Replace the commonsense priors with the language model's (asked once per scene
    /// and model; answers are cached in `store`), with a notice when it could not be used
    /// and what was used instead: the same step for `plan --llm`, `chat --llm` and
    /// `tui --llm`. From then on [`Session::learn`] also asks `backend` for the person's
    /// rules; the demonstrations are learned from again on the new priors (and rules).
    pub fn derive_llm_priors(&mut self, backend: crate::llm::SharedBackend, store: &Store) {
        let opts = crate::llm::PriorsOptions {
            refresh: false,
            arrangement: None,
        };
        let outcome = crate::llm::derive_priors(self.priors_scene(), Some(&backend), store, &opts);
        self.llm = Some(backend);
        self.apply_priors(&outcome);
        if !self.demonstrations.is_empty() {
            self.learn(Some(store));
        }
    }

    /// Add each of `notices` that is not said yet: the embedding backend's fallback
    /// notice is the same whether the names-only room or the learning asked for vectors.
    fn notice_once(&mut self, notices: Vec<String>) {
        for n in notices {
            if !self.notices.contains(&n) {
                self.notices.push(n);
            }
        }
    }

    /// Learn from the session's demonstrations: personal priors blended with the room's
    /// (generalising to the objects not shown by the similarity of their descriptions),
    /// and — when nobody's weights were given — the weights under which the demonstration
    /// is closest to optimal. With an LLM set ([`Session::derive_llm_priors`]), the LLM also reads
    /// the examples and writes the person's rules, which are shown (a notice) and
    /// condition the commonsense of the objects not shown; its answer is cached in
    /// `store` when there is one. Idempotent: the population priors are kept aside.
    pub fn learn(&mut self, store: Option<&Store>) {
        if self.demonstrations.is_empty() {
            self.forget_learned();
            return;
        }
        let population = self
            .population
            .get_or_insert_with(|| (**self.situation.base()).clone())
            .clone();
        let merged = crate::learn::Demonstration::merge(&self.demonstrations);
        let stated = self.stated_usage(&population);
        if matches!(
            self.weights_origin,
            WeightsOrigin::Default | WeightsOrigin::Demonstration { .. }
        ) && let Some(inferred) =
            crate::learn::infer(&self.with_stated_usage(&population), &merged)
        {
            self.situation.set_weights(inferred.weights);
            self.weights_origin = WeightsOrigin::Demonstration {
                confidence: inferred.confidence,
            };
            self.notices.retain(|n| {
                !n.starts_with("no weights given") && !n.starts_with(DEMONSTRATION_WEIGHTS)
            });
            self.notices.push(format!(
                "{DEMONSTRATION_WEIGHTS} ({} choice{}): {} (confidence {:.2})",
                inferred.choices,
                if inferred.choices == 1 { "" } else { "s" },
                inferred.weights,
                inferred.confidence
            ));
        }
        self.ensure_similarity(store);
        self.learned_with_usage = Some(stated.clone());
        let (mut scene, mut learned) = crate::learn::personalize_with(
            &population,
            &self.demonstrations,
            self.similarity.as_ref(),
            &stated,
        );
        self.read_rules(&population, &merged, &mut scene, &mut learned, store);
        match self.situation.rebase(scene) {
            Ok(notices) => self.notices.extend(notices),
            Err(e) => self
                .notices
                .push(format!("the demonstration could not be used: {e}")),
        }
        self.learned = Some(learned);
    }

    /// Learn again when the usage the person has stated is not what the last learning
    /// read ("I use the kettle every day", or its undoing, in the conversation), so that
    /// what the demonstration says about reach and usage is read with the person's word.
    /// The weights in force and the notices stay as they are: the conversation owns the
    /// weights (and "use what you learned" reads the weights learned anew). Whether it
    /// learned again.
    pub fn relearn_if_usage_changed(&mut self, store: Option<&Store>) -> bool {
        let Some(before) = &self.learned_with_usage else {
            return false;
        };
        if self.demonstrations.is_empty() {
            return false;
        }
        let population = self.population.as_ref().unwrap_or(self.situation.base());
        if &self.stated_usage(population) == before {
            return false;
        }
        let (weights, origin, notices) = (
            self.weights(),
            self.weights_origin.clone(),
            self.notices.clone(),
        );
        self.learn(store);
        self.situation.set_weights(weights);
        self.weights_origin = origin;
        // Keep what learning anew had to say, but not the weights it would have set.
        let fresh: Vec<String> = self
            .notices
            .iter()
            .filter(|n| !notices.contains(n) && !n.starts_with(DEMONSTRATION_WEIGHTS))
            .cloned()
            .collect();
        self.notices = notices;
        self.notices.extend(fresh);
        true
    }

    /// The usage the person stated ("I use the tea towel every day"), by object index in
    /// `population`: what the demonstration is read with, and what it does not overrule.
    fn stated_usage(&self, population: &Scene) -> std::collections::BTreeMap<usize, f64> {
        self.situation
            .facts()
            .usage
            .iter()
            .filter_map(|(id, &u)| Some((population.object_index(id)?, u)))
            .collect()
    }

    /// `population` with the usage the person stated, for inferring their weights
    /// ([`Scene::with_usage`], as the situation applies it; a usage that could not be
    /// applied was refused when it was stated).
    fn with_stated_usage<'a>(&self, population: &'a Scene) -> std::borrow::Cow<'a, Scene> {
        let usage = &self.situation.facts().usage;
        if usage.is_empty() {
            return std::borrow::Cow::Borrowed(population);
        }
        match population.with_usage(usage) {
            Ok((scene, _)) => std::borrow::Cow::Owned(scene),
            Err(_) => std::borrow::Cow::Borrowed(population),
        }
    }

    /// Ask the LLM (when one is set) for the person's rules as `merged` shows them in
    /// `population`, and condition the commonsense of the objects not shown in `scene` on
    /// the receptacles the rules imply. Every problem is a notice; the previous reading's
    /// notices are replaced.
    fn read_rules(
        &mut self,
        population: &Scene,
        merged: &crate::learn::Demonstration,
        scene: &mut Scene,
        learned: &mut crate::learn::Learned,
        store: Option<&Store>,
    ) {
        self.forget_rules();
        let Some(llm) = self.llm.clone() else {
            return;
        };
        let no_cache = crate::llm::cache::NoCache;
        let cache: &dyn crate::llm::PriorCache = match store {
            Some(store) => store,
            None => &no_cache,
        };
        let outcome = crate::llm::derive_rules(population, merged, llm.0.as_ref(), cache);
        for w in &outcome.warnings {
            self.notices.push(format!("{RULES_NOTE}{w}"));
        }
        if let Some(e) = &outcome.error {
            self.notices.push(format!(
                "{RULES_NOTE}the LLM could not read your rules ({e}); the objects not shown learn only from the ones shown"
            ));
        }
        let Some(rules) = outcome.rules else {
            return;
        };
        self.notices.push(format!("{RULES_NOTICE}{rules}"));
        let done =
            crate::learn::condition_on_rules(scene, &learned.shown, &outcome.implied, &rules);
        learned.provenance.push(format!(
            "commonsense of {} object(s) not shown: shrunk toward the receptacle the person's rules imply (as {} read them{}), kappa {}",
            done.len(),
            crate::text::sanitize_snippet(&outcome.model, 80),
            if outcome.cached { ", cached" } else { "" },
            crate::learn::rules::KAPPA_RULES
        ));
        self.rules = Some(rules);
    }

    /// Drop the rules read before, and their notices.
    fn forget_rules(&mut self) {
        self.rules = None;
        self.notices
            .retain(|n| !n.starts_with(RULES_NOTICE) && !n.starts_with(RULES_NOTE));
    }

    /// Go back to the room's population priors (the demonstrations are gone): what was
    /// learned is dropped, and weights inferred from a demonstration become the
    /// balanced default again (their notice dropped too).
    fn forget_learned(&mut self) {
        if let Some(population) = self.population.take() {
            match self.situation.rebase(population) {
                Ok(notices) => self.notices.extend(notices),
                Err(e) => self
                    .notices
                    .push(format!("the room's own priors could not be restored: {e}")),
            }
        }
        self.learned = None;
        self.learned_with_usage = None;
        self.forget_rules();
        if matches!(self.weights_origin, WeightsOrigin::Demonstration { .. }) {
            self.situation.set_weights(Weights::uniform());
            self.weights_origin = WeightsOrigin::Default;
            self.notices
                .retain(|n| !n.starts_with(DEMONSTRATION_WEIGHTS));
        }
    }

    /// The weights under which the session's demonstrations are closest to optimal (on
    /// the room's population priors, as [`Session::learn`] infers them), whoever's weights
    /// are in force: `None` without a demonstration, or when no shown object had a
    /// choice of receptacle.
    pub fn inferred_weights(&self) -> Option<crate::learn::Inferred> {
        if self.demonstrations.is_empty() {
            return None;
        }
        let population = self.population.as_ref().unwrap_or(self.situation.base());
        let merged = crate::learn::Demonstration::merge(&self.demonstrations);
        crate::learn::infer(&self.with_stated_usage(population), &merged)
    }

    /// The person's stored demonstrations of the room again (after an undo or a delete
    /// changed them), read against the room and learned from anew (the `--demo` files'
    /// stay after them); returns the notices of the ones that no longer fit.
    pub fn refresh_demonstrations(
        &mut self,
        stored: &[crate::profile::StoredDemo],
        store: Option<&Store>,
    ) -> Vec<String> {
        let population = self
            .population
            .clone()
            .unwrap_or_else(|| (**self.situation.base()).clone());
        let (demos, notices) = stored_demonstrations(&population, stored);
        let n = self.stored_demonstrations.min(self.demonstrations.len());
        self.stored_demonstrations = demos.len();
        self.demonstrations.splice(..n, demos);
        self.learn(store);
        notices
    }

    /// Where the weights came from, in words (the `Weights:` line of the plan).
    pub fn weights_line(&self) -> String {
        match &self.weights_origin {
            WeightsOrigin::User => match (&self.user, &self.stored_weights_source) {
                (Some(u), Some(from)) => format!("Weights: {u}'s, from {from}"),
                (Some(u), None) => format!("Weights: {u}'s stored weights"),
                _ => "Weights: the person's stored weights".into(),
            },
            WeightsOrigin::Given => "Weights: given (--weights or --profile)".into(),
            WeightsOrigin::Default => {
                "Weights: balanced (0.25 each), because none were given".into()
            }
            WeightsOrigin::Demonstration { confidence } => {
                format!("Weights: inferred from your demonstration (confidence {confidence:.2})")
            }
        }
    }

    /// The planning problem for the current state.
    pub fn problem(&self) -> Result<Problem<'_>, PlanError> {
        self.situation.problem()
    }

    /// Plan with the session's planner settings.
    pub fn plan(
        &self,
        progress: Option<&mut dyn FnMut(Progress)>,
    ) -> Result<PlanOutcome, PlanError> {
        self.plan_from(None, progress)
    }

    /// Plan again after a change, starting from the `previous` arrangement (MCTS and the
    /// exact solver begin from it when it is still feasible, so the new plan is never
    /// worse than it under the new weights and facts); `None` plans from scratch.
    pub fn plan_from(
        &self,
        previous: Option<&[usize]>,
        progress: Option<&mut dyn FnMut(Progress)>,
    ) -> Result<PlanOutcome, PlanError> {
        let problem = self.problem()?;
        let opts = PlanOptions {
            kind: self.config.kind,
            seed: self.config.seed,
            budget: self.config.budget,
            progress,
        };
        let plan = match previous.filter(|p| p.len() == self.scene().n_objects()) {
            Some(previous) => planner::replan(&problem, opts, previous),
            None => planner::plan(&problem, opts),
        };
        let scene = self.scene();
        let trajectory = planner::trajectory(scene, &plan);
        let explanations = explain_all(
            scene,
            &self.weights(),
            &plan.arrangement,
            self.constraints(),
        );
        Ok(PlanOutcome {
            plan,
            trajectory,
            explanations,
        })
    }
}

/// A person's stored demonstrations of a room, read again against the room as it is now
/// (in order, each named `stored #ID` plus the person's words). One that no longer
/// fits — an object or receptacle renamed away — is left out with a notice saying why,
/// never an error.
pub fn stored_demonstrations(
    scene: &Scene,
    stored: &[crate::profile::StoredDemo],
) -> (Vec<crate::learn::Demonstration>, Vec<String>) {
    let mut demos = Vec::with_capacity(stored.len());
    let mut notices = Vec::new();
    for d in stored {
        // A rule stated in the chat ("keep all the fruit in the bowl") is a demonstration
        // the person said rather than showed, and explanations say so.
        let said = d.source == crate::profile::Source::Conversation;
        let kind = if said { "said" } else { "stored" };
        let source = match &d.words {
            Some(w) => format!(
                "{kind} #{} ({})",
                d.id,
                crate::text::sanitize_snippet(w, 80)
            ),
            None => format!("{kind} #{}", d.id),
        };
        match crate::learn::Demonstration::parse(&d.to_json().to_string(), scene, &source) {
            Ok(mut demo) => {
                for p in &mut demo.placements {
                    p.said = said;
                }
                demos.push(demo);
            }
            Err(e) => notices.push(format!(
                "a stored demonstration no longer fits {} and was left out ({e}); `whereto demo delete` removes it",
                scene.id
            )),
        }
    }
    (demos, notices)
}
