//! whereto — tell your household robot where things go, and why.
//!
//! Pure core: [`scene`], [`constructs`], [`planner`]. Shells (store, llm, cli, tui) live
//! around it and never leak IO into the core.

pub mod bench;
pub mod chat;
pub mod constructs;
pub mod dialogue;
pub mod embed;
pub mod explain;
pub mod llm;
pub mod planner;
pub mod profiles;
pub mod questionnaire;
pub mod report;
pub mod scene;
pub mod session;
pub mod store;
pub mod text;
pub mod tui;
