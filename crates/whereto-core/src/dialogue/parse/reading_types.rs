//! What the parser gives and takes: a [`Reading`] of an utterance (an intent, a question
//! back, or a refusal), and the [`Context`] it reads it in.

use crate::dialogue::examples::EXAMPLES;
use crate::dialogue::intent::Intent;
use crate::dialogue::names::NameError;
use crate::dialogue::semantic::Embeddings;
use crate::scene::Scene;

/// Why an utterance was not understood, with things the person could say instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{reason}")]
pub struct NotUnderstood {
    pub reason: String,
    pub suggestions: Vec<String>,
}

/// One of the readings a question back offers.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// How the question names it ("grouping related things (semantic coherence)").
    pub label: String,
    /// Words that pick it in the person's answer ("grouping", "semantic", …).
    pub keys: Vec<String>,
    pub intent: Intent,
}

/// A short question naming the readings that are too close to choose between.
#[derive(Debug, Clone, PartialEq)]
pub struct Question {
    pub text: String,
    pub choices: Vec<Choice>,
}

/// What an utterance means.
#[derive(Debug, Clone, PartialEq)]
pub enum Reading {
    Intent(Intent),
    /// Two or more readings are close: ask which one.
    Ask(Question),
    Refuse(NotUnderstood),
}

/// What the parser knows besides the words: the scene, the vectors of the texts it
/// compares, and the object last talked about ("it", "them").
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    pub scene: &'a Scene,
    pub vectors: &'a Embeddings,
    pub last_object: Option<usize>,
}

impl<'a> Context<'a> {
    /// A context with no vectors and no conversation so far.
    pub fn plain(scene: &'a Scene, vectors: &'a Embeddings) -> Context<'a> {
        Context {
            scene,
            vectors,
            last_object: None,
        }
    }
}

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

impl From<NotUnderstood> for Reading {
    fn from(e: NotUnderstood) -> Reading {
        Reading::Refuse(e)
    }
}

pub(super) type Parsed = Result<Intent, NotUnderstood>;

impl From<Parsed> for Reading {
    fn from(p: Parsed) -> Reading {
        match p {
            Ok(i) => Reading::Intent(i),
            Err(e) => Reading::Refuse(e),
        }
    }
}
