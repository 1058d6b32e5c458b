//! The conversation core of `whereto chat`: understanding what a person says (a
//! rule-based parser, or an LLM's JSON intent validated against a schema), and a pure
//! state machine that turns their words into changes, replans and answers.
//!
//! Nothing here does IO: the REPL and the TUI drive [`machine::Conversation::handle`]
//! and carry out the [`machine::Effect`]s it returns.

mod examples;
pub mod intent;
pub mod machine;
pub mod names;
pub mod parse;
pub mod semantic;

pub use intent::{
    Direction, Intent, WeightChange, intent_prompt, intent_schema, parse_intent_json,
};
pub use machine::{
    Conversation, Effect, Event, LearnedWeights, State, Undone, describe_change, help_text,
    reweight, set_weight, weights_diff, weights_line,
};
pub use parse::{
    Choice, Context, NotUnderstood, Question, Reading, parse, texts_to_embed, understand,
};
pub use semantic::{Embeddings, VectorKind};

/// Something that turns an utterance into an intent JSON (an LLM, a recording, a
/// mock): the port the conversation's driver asks for [`Effect::AskLlm`].
pub trait IntentModel: Send {
    /// The model's JSON for the utterance about `scene`, or a one-line error.
    fn intent(
        &mut self,
        scene: &crate::scene::Scene,
        utterance: &str,
    ) -> Result<serde_json::Value, String>;
}
