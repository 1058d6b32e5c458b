//! whereto — tell your household robot where things go, and why.
//!
//! The shells around the pure core ([`whereto_core`], re-exported here under the same
//! module names): [`input`] (bounded reads of untrusted files), [`store`] (SQLite),
//! [`llm`] (OpenAI-compatible chat), [`session`] and [`chat`] (what the CLI and the TUI
//! both drive), [`report`] (JSON), [`svg`] (the picture of a plan) and [`output`] (writing
//! files a person named), [`mod@bench`] and [`tui`].

pub use whereto_core::{
    constructs, dialogue, explain, learn, picture, planner, profile, profiles, questionnaire,
    scene, situation, text,
};

pub mod bench;
pub mod bench_explain;
pub mod bench_home;
pub mod chat;
pub mod embed;
pub mod http;
pub mod input;
pub mod learning;
pub mod llm;
pub mod logging;
pub mod output;
pub mod report;
pub mod scenes;
pub mod session;
pub mod store;
pub mod svg;
pub mod tui;
pub mod vectors_kept;
