//! The app: routes keys to the screen on show and carries out what the screens ask for.
//! A pure state machine: [`App::on_key`] returns the [`AppCommand`]s a runtime must carry
//! out; their results come back through [`App::on_user_loaded`],
//! [`App::on_answer_saved`], [`App::on_worker`] and [`App::on_error`]. Nothing here does
//! IO, so tests drive it key by key.
//!
//! Each screen ([`super::screens`]) owns its state, keys and drawing; the app holds only
//! what they share — who it is and their weights — plus the error pop-up and the end.

use super::model::{PlanView, WorkerMsg};
use super::screens::plan::PlanScreen;
use super::screens::profile::ProfileScreen;
use super::screens::questionnaire::QuestionnaireScreen;
use super::screens::scenes::ScenesScreen;
use super::screens::show_me::{DemoRoom, ShowMeScreen};
use super::screens::user::UserScreen;
use super::screens::{Action, Component, Context, KeyHelp, SceneChoice, Screen};
use super::text::sanitize_line;
use super::theme::Theme;
use crate::constructs::Weights;
use crate::questionnaire::Answers;
use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use std::path::PathBuf;

pub use super::screens::plan::{ChatLine, Focus, MAX_INPUT, Who};
pub use super::screens::profile::plain_words;

/// How the app starts.
#[derive(Debug, Clone, Default)]
pub struct AppOptions {
    /// The people in the store.
    pub users: Vec<String>,
    /// `--user`: skip the person screen.
    pub user: Option<String>,
    /// `--scene`: skip the scene screen.
    pub scene: Option<String>,
    /// The scenes offered on the scene screen.
    pub scenes: Vec<SceneChoice>,
    /// Colours (off with `NO_COLOR`).
    pub color: bool,
}

/// What the runtime must do.
#[derive(Debug, Clone, PartialEq)]
pub enum AppCommand {
    /// Create the person if new, and load their answers and weights.
    OpenUser(String),
    /// Store one questionnaire answer (all rooms) right away.
    RecordAnswer {
        user: String,
        item: &'static str,
        value: u8,
    },
    /// Build the session for this person and scene, and make the first plan.
    Plan { user: Option<String>, scene: String },
    /// A line for the conversation.
    Chat(String),
    /// Save the plan as JSON and its picture as SVG (to this path, or a fresh name).
    Save(Option<PathBuf>),
    /// Load the room (and where the person's stored demonstrations put things) for
    /// "Show me"; the answer comes back through [`App::on_show_me`].
    OpenShowMe { user: String, scene: String },
    /// The questionnaire was skipped with `--scene` given: plan the room when the
    /// person has shown it before ([`App::on_skipped`]), else open "Show me" for it.
    SkipToRoom { user: String, scene: String },
    /// Store what the person showed as a demonstration of the scene (object id,
    /// receptacle id pairs); then [`App::on_demo_stored`].
    StoreDemo {
        user: String,
        scene: String,
        placements: Vec<(String, String)>,
    },
    /// "Show me" was answered: the order of the objects still to come, from the stored
    /// demonstrations and what was shown so far, ranked on the asker's thread; it comes
    /// back as a [`WorkerMsg::AskOrder`] answering `serial`.
    AskNext {
        user: String,
        scene: String,
        placements: Vec<(String, String)>,
        serial: u64,
    },
}

impl AppCommand {
    /// For the log.
    pub fn describe(&self) -> String {
        match self {
            AppCommand::OpenUser(u) => format!("open user {u}"),
            AppCommand::RecordAnswer { user, item, value } => {
                format!("answer {item}={value} for {user}")
            }
            AppCommand::Plan { user, scene } => {
                format!("plan {scene} for {}", user.as_deref().unwrap_or("(nobody)"))
            }
            AppCommand::Chat(l) => format!("chat: {l}"),
            AppCommand::Save(p) => format!("save to {p:?}"),
            AppCommand::OpenShowMe { user, scene } => format!("show me {scene} for {user}"),
            AppCommand::SkipToRoom { user, scene } => {
                format!("skip the questionnaire to {scene} for {user}")
            }
            AppCommand::StoreDemo {
                user,
                scene,
                placements,
            } => format!(
                "store a demonstration of {scene} for {user} ({} placements)",
                placements.len()
            ),
            AppCommand::AskNext {
                user,
                scene,
                placements,
                ..
            } => format!(
                "what to ask next in {scene} for {user} ({} shown so far)",
                placements.len()
            ),
        }
    }
}

/// The TUI: the screens and what they share.
#[derive(Debug, Clone)]
pub struct App {
    /// Colours (off with `NO_COLOR`).
    pub color: bool,
    /// Set when the app should end (exit status 0).
    pub quit: bool,
    /// Set when the app cannot go on (the loop returns an error).
    pub fatal: Option<String>,
    /// An error shown over the screen until dismissed.
    pub error: Option<String>,
    screen: Screen,
    /// The person, once chosen, and their weights once the questionnaire is complete.
    user: Option<String>,
    weights: Option<Weights>,
    /// `--user`, opened by [`App::start`].
    preset_user: Option<String>,
    /// `--scene`: the room, without a room screen.
    fixed_scene: Option<String>,
    user_screen: UserScreen,
    questionnaire: QuestionnaireScreen,
    profile: ProfileScreen,
    scenes: ScenesScreen,
    plan: PlanScreen,
    show_me: ShowMeScreen,
    /// The screen "Show me" was opened from (it goes back there).
    show_me_from: Screen,
    /// The number of the latest "what next?" asked, and of the last asked before "Show
    /// me" opened (answers to those are for a room no longer on show).
    ask_serial: u64,
    ask_floor: u64,
}

impl App {
    pub fn new(opts: AppOptions) -> App {
        App {
            color: opts.color,
            quit: false,
            fatal: None,
            error: None,
            screen: Screen::User,
            user: None,
            weights: None,
            preset_user: opts.user,
            fixed_scene: opts.scene,
            user_screen: UserScreen::new(&opts.users),
            questionnaire: QuestionnaireScreen::default(),
            profile: ProfileScreen::default(),
            scenes: ScenesScreen::new(opts.scenes),
            plan: PlanScreen::default(),
            show_me: ShowMeScreen::default(),
            show_me_from: Screen::Scenes,
            ask_serial: 0,
            ask_floor: 0,
        }
    }

    /// The commands to run before the first key (opening a preset user).
    pub fn start(&mut self) -> Vec<AppCommand> {
        match self.preset_user.take() {
            Some(u) => vec![AppCommand::OpenUser(u)],
            None => Vec::new(),
        }
    }

    /// The screen on show.
    pub fn screen(&self) -> Screen {
        self.screen
    }
    /// The person, once chosen.
    pub fn user(&self) -> Option<&str> {
        self.user.as_deref()
    }
    /// The person's weights, once their questionnaire is complete.
    pub fn weights(&self) -> Option<Weights> {
        self.weights
    }
    pub fn questionnaire(&self) -> &QuestionnaireScreen {
        &self.questionnaire
    }
    pub fn plan_screen(&self) -> &PlanScreen {
        &self.plan
    }
    pub fn show_me(&self) -> &ShowMeScreen {
        &self.show_me
    }
    /// The plan on show, once there is one.
    pub fn plan(&self) -> Option<&PlanView> {
        self.plan.plan()
    }
    /// Whether the worker is busy (planning, or answering in the chat).
    /// Whether a plan is being made, or "Show me" waits for what to ask next.
    pub fn busy(&self) -> bool {
        self.plan.busy() || self.ranking()
    }
    /// Whether "Show me" waits for what to ask next.
    pub fn ranking(&self) -> bool {
        self.screen == Screen::ShowMe && self.show_me.ranking()
    }
    /// Whether `--scene` fixed the room (no scene screen).
    pub fn scene_fixed(&self) -> bool {
        self.fixed_scene.is_some()
    }
    /// The one-line message of the screen on show, if any.
    pub fn status(&self) -> Option<&str> {
        self.current().status()
    }

    /// What the screens share, for keys and drawing.
    pub fn context(&self) -> Context<'_> {
        Context {
            user: self.user.as_deref(),
            weights: self.weights,
            scene_fixed: self.fixed_scene.is_some(),
            theme: Theme { color: self.color },
        }
    }

    /// The screen on show, as a component.
    pub fn current(&self) -> &dyn Component {
        match self.screen {
            Screen::User => &self.user_screen,
            Screen::Questionnaire => &self.questionnaire,
            Screen::Profile => &self.profile,
            Screen::Scenes => &self.scenes,
            Screen::Plan => &self.plan,
            Screen::ShowMe => &self.show_me,
        }
    }

    /// React to a key. Only presses count (not releases or repeats on some terminals).
    pub fn on_key(&mut self, key: KeyEvent) -> Vec<AppCommand> {
        if key.kind != KeyEventKind::Press {
            return Vec::new();
        }
        let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
        if ctrl && matches!(key.code, KeyCode::Char('c') | KeyCode::Char('C')) {
            self.quit = true;
            return Vec::new();
        }
        if self.error.is_some() {
            match key.code {
                KeyCode::Enter | KeyCode::Esc | KeyCode::Char(' ') => self.dismiss_error(),
                KeyCode::Char('q') => self.quit = true,
                _ => {}
            }
            return Vec::new();
        }
        let cx = Context {
            user: self.user.as_deref(),
            weights: self.weights,
            scene_fixed: self.fixed_scene.is_some(),
            theme: Theme { color: self.color },
        };
        let action = match self.screen {
            Screen::User => self.user_screen.on_key(key, &cx),
            Screen::Questionnaire => self.questionnaire.on_key(key, &cx),
            Screen::Profile => self.profile.on_key(key, &cx),
            Screen::Scenes => self.scenes.on_key(key, &cx),
            Screen::Plan => self.plan.on_key(key, &cx),
            Screen::ShowMe => self.show_me.on_key(key, &cx),
        };
        self.apply(action)
    }

    /// Carry out what a screen asked for.
    fn apply(&mut self, action: Action) -> Vec<AppCommand> {
        match action {
            Action::None => Vec::new(),
            Action::Quit => {
                self.quit = true;
                Vec::new()
            }
            Action::OpenUser(name) => vec![AppCommand::OpenUser(name)],
            Action::Answer { item, value, done } => {
                let Some(user) = self.user.clone() else {
                    return Vec::new();
                };
                if done {
                    self.screen = Screen::Profile;
                }
                vec![AppCommand::RecordAnswer { user, item, value }]
            }
            Action::ChooseRoom => match self.fixed_scene.clone() {
                Some(scene) => self.start_plan(scene),
                None => {
                    self.screen = Screen::Scenes;
                    Vec::new()
                }
            },
            // Without weights the plans learn them from the person's demonstrations:
            // the room given is shown at once, else the room screen offers "Show me".
            Action::SkipQuestionnaire => match (self.fixed_scene.clone(), self.user.clone()) {
                (Some(scene), Some(user)) => vec![AppCommand::SkipToRoom { user, scene }],
                _ => {
                    self.screen = Screen::Scenes;
                    Vec::new()
                }
            },
            Action::ReviewAnswers => {
                self.questionnaire.review();
                self.screen = Screen::Questionnaire;
                Vec::new()
            }
            Action::Goto(screen) => {
                self.screen = screen;
                Vec::new()
            }
            Action::Plan(scene) => self.start_plan(scene),
            Action::Chat(line) => vec![AppCommand::Chat(line)],
            Action::Save(path) => vec![AppCommand::Save(path)],
            Action::ShowMe(scene) => match self.user.clone() {
                Some(user) => {
                    self.show_me_from = self.screen;
                    vec![AppCommand::OpenShowMe { user, scene }]
                }
                None => {
                    self.error = Some("Choose a person first: a demonstration is theirs.".into());
                    Vec::new()
                }
            },
            Action::StoreDemo { scene, placements } => match self.user.clone() {
                Some(user) => vec![AppCommand::StoreDemo {
                    user,
                    scene,
                    placements,
                }],
                None => Vec::new(),
            },
            Action::ShowMeAnswered { scene, placements } => match self.user.clone() {
                Some(user) => {
                    self.ask_serial += 1;
                    vec![AppCommand::AskNext {
                        user,
                        scene,
                        placements,
                        serial: self.ask_serial,
                    }]
                }
                None => {
                    self.show_me.set_ranking(false);
                    Vec::new()
                }
            },
        }
    }

    /// The questionnaire was skipped for the `--scene` room: plan it when the person has
    /// shown it before (their demonstrations give the weights), else show it.
    pub fn on_skipped(&mut self, scene: String, shown_before: bool) -> Vec<AppCommand> {
        if shown_before {
            self.start_plan(scene)
        } else {
            self.apply(Action::ShowMe(scene))
        }
    }

    /// The order of "Show me"'s objects still to come (object ids, first to ask first).
    ///
    /// `serial` numbers the request it answers: an answer for a room no longer on show
    /// (asked before "Show me" opened again) is dropped, and one overtaken by a later
    /// answer re-ranks and keeps waiting for the later one.
    pub fn on_ask_order(&mut self, serial: u64, scene: &str, order: Result<Vec<String>, String>) {
        let on_show = self.screen == Screen::ShowMe
            && serial > self.ask_floor
            && self.show_me.room().is_some_and(|r| r.scene == scene);
        if !on_show {
            return;
        }
        match order {
            Ok(ids) => self.show_me.reorder_rest(&ids),
            Err(e) => {
                self.show_me.set_ranking(false);
                self.error = Some(sanitize_line(&format!(
                    "could not choose what to ask next ({e}); the rest come in the room's order"
                )));
            }
        }
        self.show_me.set_ranking(serial < self.ask_serial);
    }

    /// The room for "Show me" is loaded: show it.
    pub fn on_show_me(&mut self, room: DemoRoom) {
        self.ask_floor = self.ask_serial;
        self.show_me = ShowMeScreen::open(room, self.show_me_from);
        self.screen = Screen::ShowMe;
    }

    /// The demonstration is stored (as event `id`, `n` placements): plan `scene` again
    /// with it — keeping the conversation when it came from that scene's plan.
    pub fn on_demo_stored(&mut self, id: i64, scene: String, n: usize) -> Vec<AppCommand> {
        let note = format!(
            "Stored your demonstration #{id} ({n} object{} shown); planning again with it.",
            if n == 1 { "" } else { "s" }
        );
        self.show_me = ShowMeScreen::default();
        if self.show_me_from == Screen::Plan && self.plan.scene() == Some(scene.as_str()) {
            self.screen = Screen::Plan;
            self.plan.restart(note);
            return vec![AppCommand::Plan {
                user: self.user.clone(),
                scene,
            }];
        }
        let cmds = self.start_plan(scene);
        self.plan.note(note);
        cmds
    }

    fn start_plan(&mut self, scene: String) -> Vec<AppCommand> {
        self.screen = Screen::Plan;
        self.plan.start(scene.clone());
        vec![AppCommand::Plan {
            user: self.user.clone(),
            scene,
        }]
    }

    fn dismiss_error(&mut self) {
        self.error = None;
        // A first plan that failed: go back to where a scene is chosen.
        if self.screen == Screen::Plan && self.plan.plan().is_none() && !self.busy() {
            self.screen = if self.fixed_scene.is_some() || self.scenes.is_empty() {
                Screen::Profile
            } else {
                Screen::Scenes
            };
        }
    }

    /// The person is loaded: to the questionnaire if it is not done, else the profile.
    pub fn on_user_loaded(
        &mut self,
        name: &str,
        answers: Answers,
        weights: Option<Weights>,
    ) -> Vec<AppCommand> {
        self.user = Some(name.to_string());
        self.weights = weights;
        self.questionnaire = QuestionnaireScreen::for_person(name, answers, weights.is_some());
        self.screen = if weights.is_some() {
            Screen::Profile
        } else {
            Screen::Questionnaire
        };
        Vec::new()
    }

    /// An answer was stored; `weights` are the person's weights now (once complete).
    pub fn on_answer_saved(&mut self, weights: Option<Weights>) {
        self.weights = weights;
    }

    /// A message from the worker.
    pub fn on_worker(&mut self, msg: WorkerMsg) -> Vec<AppCommand> {
        match msg {
            WorkerMsg::Failed(e) => self.error = Some(sanitize_line(&e)),
            WorkerMsg::Quit => self.quit = true,
            WorkerMsg::Crashed(e) => self.fatal = Some(e),
            WorkerMsg::AskOrder {
                serial,
                scene,
                order,
            } => self.on_ask_order(serial, &scene, order),
            other => self.plan.on_worker(other),
        }
        Vec::new()
    }

    /// A command failed before it reached the worker (or a store operation failed).
    pub fn on_error(&mut self, msg: &str) {
        self.error = Some(sanitize_line(msg));
        // A "what next?" that failed to go out is answered by nothing: stop waiting.
        self.show_me.set_ranking(false);
    }

    /// The keys of the screen on show, for the help bar.
    pub fn help(&self) -> Vec<KeyHelp> {
        if self.error.is_some() {
            return vec![("Enter", "dismiss"), ("q", "quit")];
        }
        self.current().help()
    }
}
