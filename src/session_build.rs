//! The one way a [`Session`] is built from what a person chose, shared by the CLI
//! (`plan`, `chat`, `explain`, … through `cli/common.rs`) and the TUI: a stored person's
//! session is their weights for the scene, usage facts, pins and bans
//! ([`Session::for_user`]); anyone else's is the scene with the weights given. With a
//! language model, the scene's commonsense priors come from it (through the store's
//! cache) — [`apply_llm_priors`], the same step for `plan --llm`, `chat --llm` and
//! `tui --llm`.

use crate::constructs::Weights;
use crate::llm::{ChatBackend, PriorsOptions, derive_priors};
use crate::scene::{Scene, SceneError};
use crate::session::{PlannerConfig, Session, SessionError};
use crate::store::Store;

/// Whose preferences a session plans with.
#[derive(Clone, Copy)]
pub enum Whose<'a> {
    /// A stored person (their weights for the scene, usage, pins and bans).
    User(&'a Store, &'a str),
    /// These weights, no stored facts.
    Weights(Weights),
}

/// Why a session could not be built.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Session(#[from] SessionError),
}

/// The session for a loaded scene.
pub fn from_scene(scene: Scene, whose: Whose) -> Result<Session, SessionError> {
    Ok(match whose {
        Whose::User(store, user) => Session::for_user(scene, store, user)?,
        Whose::Weights(w) => Session::new(scene, w),
    })
}

/// The session for a reference scene id or a scene file, with these planner settings.
pub fn session(
    scene_arg: &str,
    whose: Whose,
    config: PlannerConfig,
) -> Result<Session, BuildError> {
    let scene = crate::input::load_scene(scene_arg)?;
    let mut session = from_scene(scene, whose)?;
    session.config = config;
    Ok(session)
}

/// Replace the session's commonsense priors with the language model's (asked once per
/// scene and model; answers are cached in `store`), with a notice when it could not be
/// used and what was used instead.
pub fn apply_llm_priors(session: &mut Session, backend: &dyn ChatBackend, store: &Store) {
    let opts = PriorsOptions {
        refresh: false,
        arrangement: None,
    };
    let outcome = derive_priors(&session.priors_scene, Some(backend), store, &opts);
    session.apply_priors(&outcome);
}
