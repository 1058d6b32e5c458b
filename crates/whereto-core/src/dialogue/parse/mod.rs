//! Understanding what a person says in their own words (used with `--llm off`, and to
//! check what an LLM proposes).
//!
//! A grammar finds the structure — commands ("undo", "put it back"), questions ("why is
//! …", "what about …", "what matters most to me?"), placement rules (pins, bans and
//! their lifting), usage facts ("I use X every day", "barely ever"), and re-weighting
//! ("A more than B", "A is the most important thing", "twice as important", "don't care
//! at all", "not … any more"). The words in its slots — which object, which place,
//! which construct — are resolved against the scene's names and the constructs'
//! descriptions, lexically first and then by sentence-embedding similarity
//! ([`super::semantic`]). The result is a [`Reading`]: an intent, a question back when
//! two readings are close (the person's answer completes it), or a refusal with the
//! nearest examples. Misreading is worse than refusing: nothing is guessed.

mod commands;
mod compare;
mod constructs;
mod placement;
mod questions;
mod reading;
mod spans;
mod usage;
mod weight_words;
mod weights;
mod words;

pub use words::normalize;

use super::intent::Intent;
use super::names::NameError;
use super::semantic::Embeddings;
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
    "what matters most to me?",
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

/// Understand one utterance.
pub fn understand(text: &str, cx: &Context) -> Reading {
    let owned = normalize(text);
    let w: Vec<&str> = owned.iter().map(String::as_str).collect();
    if w.iter().all(|x| *x == ",") {
        return Reading::Refuse(refuse("say something, for example one of these"));
    }
    let asked = words::is_question(text, &w);
    if let Some(i) = commands::command(&w) {
        return Reading::Intent(i);
    }
    let w = words::strip_politeness(&w);
    let stages: [&dyn Fn() -> Option<Reading>; 4] = [
        &|| questions::question(w, asked, cx),
        &|| placement::placement(w, cx),
        &|| usage::usage(w, cx, text),
        &|| weights::weights(w, cx),
    ];
    for stage in stages {
        if let Some(r) = stage() {
            return r;
        }
    }
    Reading::Refuse(nearest_examples(
        text,
        cx,
        "that doesn't fit anything I can change: I can change how much each construct matters, note how often you use things, pin or ban places, and explain the plan",
    ))
}

/// A refusal that offers the two examples nearest to what was said (by similarity,
/// when vectors are available), else the usual examples.
fn nearest_examples(text: &str, cx: &Context, reason: &str) -> NotUnderstood {
    let scored: Vec<(&str, f32)> = EXAMPLES
        .iter()
        .filter_map(|e| cx.vectors.similarity(text, e).map(|s| (*e, s)))
        .collect();
    if scored.len() == EXAMPLES.len() {
        let best = super::semantic::ranked(scored);
        return refuse_with(
            reason,
            &best.iter().take(2).map(|(e, _)| *e).collect::<Vec<_>>(),
        );
    }
    refuse(reason)
}

/// Parse one utterance with the grammar and the lexical name matcher only (no vectors,
/// no conversation): an intent, or why not (a question back is returned as its text).
pub fn parse(text: &str, scene: &Scene) -> Parsed {
    let none = Embeddings::none();
    match understand(text, &Context::plain(scene, &none)) {
        Reading::Intent(i) => Ok(i),
        Reading::Refuse(e) => Err(e),
        Reading::Ask(q) => Err(NotUnderstood {
            reason: q.text,
            suggestions: Vec::new(),
        }),
    }
}

/// The texts whose vectors would help to understand `text` (the driver embeds them and
/// adds them to the conversation's vectors before the line is handled).
pub fn texts_to_embed(text: &str, cx: &Context) -> Vec<String> {
    cx.vectors.take_missing();
    let _ = understand(text, cx);
    cx.vectors.take_missing()
}
