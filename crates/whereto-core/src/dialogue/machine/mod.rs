//! The conversation as a pure state machine: [`Conversation::handle`] takes an
//! [`Event`] (a line typed, an LLM reply, a finished plan, a finished undo) together
//! with the [`Situation`] it is about, and returns the [`Effect`]s the driver must carry
//! out (print, ask the LLM, record a change, undo, replan, quit). The REPL and the TUI
//! are two drivers of this one thing; its tests need no IO.
//!
//! The situation owns the person's preferences; the machine changes them only through
//! [`Situation::apply`] (which refuses what cannot be planned) and, after an undo,
//! [`Situation::replace`] with what the store derives. What the machine itself keeps is
//! the conversation: what it waits for ([`State`]), the plan on screen, the object last
//! talked about, and what changed last.
//!
//! [`Situation`]: crate::situation::Situation
//! [`Situation::apply`]: crate::situation::Situation::apply
//! [`Situation::replace`]: crate::situation::Situation::replace

mod answers;
mod apply;
mod changes;
mod conversation;
mod events;
mod format;
mod group;

pub use changes::{reweight, set_weight};
pub use conversation::{Conversation, State};
pub use events::{Effect, Event, LearnedWeights, Undone};
pub use format::{describe_change, help_text, weights_diff, weights_line};
