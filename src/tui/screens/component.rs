//! What the screens and the app share: the [`Screen`]s, the [`Action`]s a key asks
//! for, the [`Context`] every screen may read and the [`Component`] trait.

use crate::constructs::Weights;
use crate::tui::theme::Theme;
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
    /// "Show me": the person puts each object of the room somewhere (a demonstration).
    ShowMe,
}

/// A scene the person can choose.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneChoice {
    /// What [`crate::scenes::load_scene`] is given (a reference id or a path).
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
    /// Leave the questionnaire unfinished: show whereto how the room is arranged instead
    /// ("Show me"), whose demonstration gives the weights.
    SkipQuestionnaire,
    /// Show another screen.
    Goto(Screen),
    /// Plan this scene (a reference id or a path).
    Plan(String),
    /// A line for the conversation.
    Chat(String),
    /// Save the plan (to this path, or a fresh name).
    Save(Option<PathBuf>),
    /// Open "Show me" for this scene (a reference id or a path).
    ShowMe(String),
    /// Store what the person showed as a demonstration of the scene and plan again:
    /// (object id, receptacle id) pairs, in the order shown.
    StoreDemo {
        scene: String,
        placements: Vec<(String, String)>,
    },
    /// The person answered in "Show me" (asking in `demo next`'s order): reckon the order
    /// of the objects still to come from what they showed so far (the same pairs).
    ShowMeAnswered {
        scene: String,
        placements: Vec<(String, String)>,
    },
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
