//! The full-screen terminal interface (`whereto tui`): choose a person, answer the
//! questionnaire, see the profile, choose a scene, and look at / talk about the plan.
//!
//! Structure (each module uses only those listed before it):
//! - [`text`], [`theme`], [`log`]: text fitting and sanitising, styles, the log file;
//! - [`input`]: one-line text inputs; [`model`]: what the worker reports and the plan
//!   screen draws ([`model::PlanView`], with its [`crate::picture::Picture`]);
//! - [`screens`]: one component per screen, each owning its state, its key handling
//!   (key → [`screens::Action`]) and its drawing;
//! - [`app::App`]: routes keys to the screen on show and turns actions into
//!   [`app::AppCommand`]s; results come back through `on_*` methods. No IO.
//! - [`ui::draw`]: the frame around the screen (title, help bar, error pop-up);
//! - [`worker`]: the thread that plans and converses ([`worker::ConversationPort`]);
//! - [`asker`]: the thread that ranks what "Show me" asks next;
//! - [`runtime`]: carries the commands out and runs the loop, generic over the ratatui
//!   `Backend` so tests draw into a `TestBackend`; [`term`] sets the terminal up and
//!   restores it.
//!
//! Everything the planner, the explanations and the conversation do is the library's
//! own ([`crate::session::Session`], [`crate::explain`], [`crate::dialogue`]).

pub mod app;
pub mod asker;
pub mod input;
pub mod log;
pub mod model;
pub mod runtime;
pub mod screens;
pub mod term;
pub mod text;
pub mod theme;
pub mod ui;
pub mod worker;

pub use app::{App, AppCommand, AppOptions};
pub use model::{PlanView, WorkerMsg};
pub use runtime::{DemoFiles, LoopEvent, Runtime, RuntimeOptions, ShowMeOrder, TuiError, run};
pub use screens::SceneChoice;
pub use text::{sanitize_line, sanitize_text};
pub use worker::{ChatOutput, ConversationFactory, ConversationPort};
