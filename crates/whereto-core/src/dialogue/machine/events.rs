//! What the conversation reacts to ([`Event`]) and what it asks its driver to do
//! ([`Effect`]).

use crate::profile::{NewEvent, Preferences};
use serde_json::Value;

/// Something that happened, for the machine to react to.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// A line the person typed.
    Line(String),
    /// The LLM's reply to the last [`Effect::AskLlm`]: its JSON, or the client's error.
    IntentFromLlm(Result<Value, String>),
    /// The planner finished the last [`Effect::Replan`].
    Planned {
        arrangement: Vec<usize>,
        reward: f64,
        /// What the replan kept where it was although a fresh plan would have moved it
        /// ([`crate::planner::Settled`]).
        settled: Option<crate::planner::Settled>,
    },
    /// The planner failed.
    PlanFailed(String),
    /// The driver carried out [`Effect::Undo`].
    Undone(Result<Option<Undone>, String>),
    /// The driver's answer to [`Effect::UseLearned`]: the weights learned from the
    /// person's demonstrations, or why there are none (in words, for the person).
    Learned {
        words: String,
        learned: Result<LearnedWeights, String>,
    },
}

/// Weights inferred from the person's demonstrations of the room.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LearnedWeights {
    pub weights: crate::constructs::Weights,
    /// How sure the inference is, in [0, 1].
    pub confidence: f64,
    /// How many objects the demonstrations showed.
    pub objects: usize,
}

/// What an undo walked back, and the preferences in force after it (as the store
/// derives them). `None` in [`Event::Undone`]: there was nothing to undo.
#[derive(Debug, Clone, PartialEq)]
pub struct Undone {
    /// A short description of the change that was undone, for the person.
    pub what: String,
    pub preferences: Preferences,
}

/// Something the driver must do.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    Print(String),
    /// Ask the LLM for the intent of `text` (prompt: [`crate::dialogue::intent_prompt`];
    /// then send [`Event::IntentFromLlm`]).
    AskLlm {
        text: String,
    },
    /// Store this change, with the person's words, so a new chat continues from it.
    Record(NewEvent),
    /// Walk back the person's latest stored change, then send [`Event::Undone`].
    Undo {
        words: String,
    },
    /// Find the weights learned from the person's demonstrations of the room, then send
    /// [`Event::Learned`] (the machine adopts them as a change of weights).
    UseLearned {
        words: String,
    },
    /// Plan the situation as it is now, then send [`Event::Planned`] or
    /// [`Event::PlanFailed`].
    Replan,
    /// A line for the log (never shown to the person): e.g. how the LLM and the rules
    /// each read an utterance.
    Log(String),
    Quit,
}
