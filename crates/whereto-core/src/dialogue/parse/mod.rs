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
mod groups;
mod placement;
mod questions;
mod reading;
mod reading_types;
mod spans;
mod understand;
mod usage;
mod weight_words;
mod weights;
mod words;

pub use super::examples::EXAMPLES;
pub use reading_types::{Choice, Context, NotUnderstood, Question, Reading};
pub use understand::{parse, texts_to_embed, understand};
pub use words::normalize;
