//! whereto-core — the pure core of whereto: tell your household robot where things go,
//! and why.
//!
//! Nothing here does IO. Scene and profile files are parsed from bytes or `&str`; the
//! shells (the `whereto` crate: store, llm, embed, cli, tui) read files, talk to servers
//! and terminals, and hand the core what it needs. The compiler keeps it so: this crate
//! depends on no IO crate.
//!
//! Layers, each using only those above it:
//! - [`text`] (the one sanitiser), [`scene`] (model, parsing, validation, geometry);
//! - [`constructs`] (f1–f4, R, decomposition), [`questionnaire`];
//! - [`planner`] (MCTS, exact, greedy), [`profile`] (the event model of a person's
//!   preferences and facts), [`profiles`] (the paper's Table 3);
//! - [`situation`] (a room and a person's preferences for it: what a plan is made in);
//! - [`explain`] (faithful explanations from the score decomposition);
//! - [`dialogue`] (understanding what the person says, and the conversation machine),
//!   [`picture`] (the floor plan, the elevation and the SVG of a plan).

pub mod constructs;
pub mod dialogue;
pub mod explain;
pub mod learn;
pub mod picture;
pub mod planner;
pub mod profile;
pub mod profiles;
pub mod questionnaire;
pub mod scene;
pub mod seeded;
pub mod situation;
pub mod text;
