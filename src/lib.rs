//! whereto — tell your household robot where things go, and why.
//!
//! Pure core: [`scene`], [`constructs`], [`planner`]. Shells (store, llm, cli, tui) live
//! around it and never leak IO into the core.

pub mod cli;
pub mod constructs;
pub mod llm;
pub mod scene;
