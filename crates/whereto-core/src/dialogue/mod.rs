//! The conversation core of `whereto chat`: understanding what a person says (a
//! rule-based parser, or an LLM's JSON intent validated against a schema), and a pure
//! state machine that turns their words into changes, replans and answers.
//!
//! Nothing here does IO: the REPL and the TUI drive [`machine::Conversation::handle`]
//! and carry out the [`machine::Effect`]s it returns.

pub mod intent;
pub mod machine;
pub mod names;
pub mod parse;

pub use intent::{
    Direction, Intent, WeightChange, intent_prompt, intent_schema, parse_intent_json,
};
pub use machine::{Change, Conversation, Effect, Event, Facts};
pub use parse::{NotUnderstood, parse};

/// Strip control characters and escape sequences (the crate's one sanitiser).
pub use crate::text::sanitize;

#[cfg(test)]
mod tests {
    #[test]
    fn sanitize_strips_escapes_but_keeps_newlines() {
        assert_eq!(super::sanitize("a\u{1b}[31mb\nc\u{7}"), "ab\nc");
    }
}
