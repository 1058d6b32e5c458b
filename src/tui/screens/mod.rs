//! One component per screen. Each owns its state, turns a key into an [`Action`]
//! (updating its own state on the way) and draws itself into the body area between the
//! title line and the help bar ([`Component`]). The app routes keys to the screen on show
//! and carries out the actions that reach beyond it (another screen, the store, the
//! worker). Screens read what they share — who it is, their weights, how to draw — from
//! a [`Context`]; they never see the app or each other.

pub mod plan;
pub mod profile;
pub mod questionnaire;
pub mod scenes;
pub mod user;

use super::theme::Theme;
use crate::constructs::Weights;
use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::Rect;
use std::path::PathBuf;

/// The screens, in the order a new person meets them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Screen {
    User,
    Questionnaire,
    Profile,
    Scenes,
    Plan,
}

/// A scene the person can choose.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneChoice {
    /// What [`crate::input::load_scene`] is given (a reference id or a path).
    pub arg: String,
    /// How it is shown (sanitized).
    pub label: String,
}

/// What a key asks of the app, beyond the screen's own state.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Nothing more.
    None,
    Quit,
    /// Open (create if new) this person.
    OpenUser(String),
    /// Store one questionnaire answer; `done` when every statement is answered.
    Answer {
        item: &'static str,
        value: u8,
        done: bool,
    },
    /// Go on from the profile: to the room screen, or straight to the plan of the room
    /// given with `--scene`.
    ChooseRoom,
    /// Back from the profile to the last statement.
    ReviewAnswers,
    /// Show another screen.
    Goto(Screen),
    /// Plan this scene (a reference id or a path).
    Plan(String),
    /// A line for the conversation.
    Chat(String),
    /// Save the plan (to this path, or a fresh name).
    Save(Option<PathBuf>),
}

/// What every screen may read.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    /// The person, once chosen.
    pub user: Option<&'a str>,
    /// Their weights, once the questionnaire is complete.
    pub weights: Option<Weights>,
    /// Whether `--scene` fixed the room (no room screen).
    pub scene_fixed: bool,
    pub theme: Theme,
}

/// A key and what it does, for the help bar.
pub type KeyHelp = (&'static str, &'static str);

/// A screen: state, keys → actions, drawing.
pub trait Component {
    /// React to a key press (the app has already filtered releases and repeats, Ctrl-C
    /// and the error pop-up).
    fn on_key(&mut self, key: KeyEvent, cx: &Context) -> Action;
    /// Draw into `area` (the body between the title and the help bar).
    fn draw(&self, f: &mut Frame, area: Rect, cx: &Context);
    /// The keys that work now, most useful first.
    fn help(&self) -> Vec<KeyHelp>;
    /// The screen's name in the title line.
    fn title(&self) -> &'static str;
    /// A one-line message of the screen, if any.
    fn status(&self) -> Option<&str> {
        None
    }
}
