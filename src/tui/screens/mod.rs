//! One component per screen. Each owns its state, turns a key into an [`Action`]
//! (updating its own state on the way) and draws itself into the body area between the
//! title line and the help bar ([`Component`]). The app routes keys to the screen on show
//! and carries out the actions that reach beyond it (another screen, the store, the
//! worker). Screens read what they share — who it is, their weights, how to draw — from
//! a [`Context`]; they never see the app or each other.

mod component;
pub mod plan;
pub mod profile;
pub mod questionnaire;
pub mod scenes;
pub mod show_me;
pub mod user;

pub use component::{Action, Component, Context, KeyHelp, SceneChoice, Screen};
