//! The deterministic rule-based parser of `whereto chat` (used with `--llm off`, and as
//! the fallback when an LLM reply is invalid).
//!
//! Stages, first match wins: commands ("help", "undo", "show weights", "reset to my
//! questionnaire"), questions ("why …", "where is …", "what about …"), placement rules
//! (unpin, unban, ban, pin), usage facts ("I use the X every day"), re-weighting
//! (construct synonyms, intensifiers, negation, numbers). Object and receptacle names are
//! resolved by [`super::names`]; an unknown or ambiguous name, an out-of-range number, a
//! contradiction or anything else unclear is refused with a reason and suggestions —
//! never guessed.

mod commands;
mod placement;
mod questions;
mod spans;
mod usage;
mod weights;
mod words;

pub use words::normalize;

use super::intent::Intent;
use super::names::NameError;
use crate::scene::Scene;
use commands::command;
use placement::placement;
use questions::question;
use usage::usage;
use weights::weights;
use words::strip_politeness;

/// Why an utterance was not understood, with things the person could say instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{reason}")]
pub struct NotUnderstood {
    pub reason: String,
    pub suggestions: Vec<String>,
}

/// Example utterances shown by "help" and when nothing was understood.
pub const EXAMPLES: &[&str] = &[
    "convenience matters more to me",
    "I don't care what other people would expect",
    "group related things together much more",
    "a bit less about layout",
    "make spatial 0.5",
    "reset to my questionnaire",
    "I use the tea towel every day",
    "keep the kettle on the island",
    "never put the cleaner in the upper cupboards",
    "why is the kettle on the countertop?",
    "why not the drawers?",
    "show weights",
    "what changed?",
    "undo",
    "replan",
    "quit",
];

pub(super) fn refuse(reason: impl Into<String>) -> NotUnderstood {
    NotUnderstood {
        reason: reason.into(),
        suggestions: EXAMPLES.iter().map(|s| s.to_string()).collect(),
    }
}

pub(super) fn refuse_with(reason: impl Into<String>, suggestions: &[&str]) -> NotUnderstood {
    NotUnderstood {
        reason: reason.into(),
        suggestions: suggestions.iter().map(|s| s.to_string()).collect(),
    }
}

impl From<NameError> for NotUnderstood {
    fn from(e: NameError) -> Self {
        NotUnderstood {
            reason: e.to_string(),
            suggestions: e.suggestions(),
        }
    }
}

pub(super) type Parsed = Result<Intent, NotUnderstood>;

/// Parse one utterance with the rules.
pub fn parse(text: &str, scene: &Scene) -> Parsed {
    let owned = normalize(text);
    let w: Vec<&str> = owned.iter().map(String::as_str).collect();
    if w.iter().all(|x| *x == ",") {
        return Err(refuse("say something, for example one of these"));
    }
    if let Some(i) = command(&w) {
        return Ok(i);
    }
    let w = strip_politeness(&w);
    if let Some(r) = question(w, scene) {
        return r;
    }
    if let Some(r) = placement(w, scene) {
        return r;
    }
    if let Some(r) = usage(w, scene, text) {
        return r;
    }
    if let Some(r) = weights(w) {
        return r;
    }
    Err(refuse(
        "I didn't understand that; I can change how much each construct matters, note how often you use things, pin or ban places, and explain the plan",
    ))
}
