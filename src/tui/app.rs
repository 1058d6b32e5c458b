//! The TUI's state and key handling: a pure state machine. [`App::on_key`] returns the
//! [`AppCommand`]s a runtime must carry out; their results come back through
//! [`App::on_user_loaded`], [`App::on_answer_saved`], [`App::on_worker`] and
//! [`App::on_error`]. Nothing here does IO, so tests drive it key by key.

use super::sanitize_line;
use super::worker::{PlanView, WorkerMsg};
use crate::constructs::{Construct, Weights};
use crate::planner::Progress;
use crate::questionnaire::{self, Answers, ITEMS, N_ITEMS};
use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use std::path::PathBuf;

/// Longest chat line accepted, in characters.
pub const MAX_INPUT: usize = 500;

/// A scene the person can choose.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneChoice {
    /// What [`crate::input::load_scene`] is given (a reference id or a path).
    pub arg: String,
    /// How it is shown (sanitized).
    pub label: String,
}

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

/// The screens, in the order a new person meets them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Screen {
    User,
    Questionnaire,
    Profile,
    Scenes,
    Plan,
}

/// Where keys go on the plan screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Focus {
    List,
    Chat,
    SavePath,
}

/// Who said a chat line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Who {
    You,
    Whereto,
    Note,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ChatLine {
    pub who: Who,
    pub text: String,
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
    /// Save the plan as JSON (to this path, or a fresh name).
    Save(Option<PathBuf>),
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
        }
    }
}

/// The whole state of the TUI.
#[derive(Debug, Clone)]
pub struct App {
    pub screen: Screen,
    pub color: bool,
    /// Set when the app should end (exit status 0).
    pub quit: bool,
    /// Set when the app cannot go on (the loop returns an error).
    pub fatal: Option<String>,
    /// An error shown over the screen until dismissed.
    pub error: Option<String>,
    /// A one-line message (e.g. where a plan was saved).
    pub status: Option<String>,

    // Person screen.
    pub users: Vec<String>,
    pub user_selected: usize,
    pub name_input: String,
    preset_user: Option<String>,
    pub user: Option<String>,

    // Questionnaire.
    pub order: [usize; N_ITEMS],
    pub answers: Answers,
    /// Position within `order` of the statement on screen.
    pub pos: usize,
    pub weights: Option<Weights>,

    // Scene screen.
    pub scenes: Vec<SceneChoice>,
    pub scene_selected: usize,
    fixed_scene: Option<String>,
    pub scene: Option<String>,

    // Plan screen.
    pub plan: Option<PlanView>,
    pub selected: usize,
    pub focus: Focus,
    pub chat: Vec<ChatLine>,
    pub input: String,
    pub save_input: String,
    /// Chat lines scrolled back from the newest.
    pub chat_scroll: usize,
    /// Commands sent to the worker and not finished yet.
    pub pending: usize,
    pub progress: Option<Progress>,
}

impl App {
    pub fn new(opts: AppOptions) -> App {
        App {
            screen: Screen::User,
            color: opts.color,
            quit: false,
            fatal: None,
            error: None,
            status: None,
            users: opts.users.iter().map(|u| sanitize_line(u)).collect(),
            user_selected: 0,
            name_input: String::new(),
            preset_user: opts.user,
            user: None,
            order: std::array::from_fn(|i| i),
            answers: Answers::new(),
            pos: 0,
            weights: None,
            scenes: opts.scenes,
            scene_selected: 0,
            fixed_scene: opts.scene,
            scene: None,
            plan: None,
            selected: 0,
            focus: Focus::List,
            chat: Vec::new(),
            input: String::new(),
            save_input: String::new(),
            chat_scroll: 0,
            pending: 0,
            progress: None,
        }
    }

    /// The commands to run before the first key (opening a preset user).
    pub fn start(&mut self) -> Vec<AppCommand> {
        match self.preset_user.take() {
            Some(u) => vec![AppCommand::OpenUser(u)],
            None => Vec::new(),
        }
    }

    /// Whether the worker is busy (planning, or answering in the chat).
    pub fn busy(&self) -> bool {
        self.pending > 0
    }

    /// Whether `--scene` fixed the room (no scene screen).
    pub fn scene_fixed(&self) -> bool {
        self.fixed_scene.is_some()
    }

    /// The statement on screen (questionnaire).
    pub fn item(&self) -> &'static questionnaire::Item {
        &ITEMS[self.order[self.pos.min(N_ITEMS - 1)]]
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
        match self.screen {
            Screen::User => self.key_user(key, ctrl),
            Screen::Questionnaire => self.key_questionnaire(key),
            Screen::Profile => self.key_profile(key),
            Screen::Scenes => self.key_scenes(key),
            Screen::Plan => match self.focus {
                Focus::List => self.key_plan(key),
                Focus::Chat => self.key_chat(key, ctrl),
                Focus::SavePath => self.key_save_path(key, ctrl),
            },
        }
    }

    fn dismiss_error(&mut self) {
        self.error = None;
        // A first plan that failed: go back to where a scene is chosen.
        if self.screen == Screen::Plan && self.plan.is_none() && !self.busy() {
            self.screen = if self.fixed_scene.is_some() || self.scenes.is_empty() {
                Screen::Profile
            } else {
                Screen::Scenes
            };
        }
    }

    fn key_user(&mut self, key: KeyEvent, ctrl: bool) -> Vec<AppCommand> {
        match key.code {
            KeyCode::Char('q') if self.name_input.is_empty() => self.quit = true,
            KeyCode::Char(c)
                if !ctrl
                    && !c.is_control()
                    && self.name_input.chars().count() < crate::store::MAX_USER_NAME =>
            {
                self.name_input.push(c);
            }
            KeyCode::Backspace => {
                self.name_input.pop();
            }
            KeyCode::Esc => self.name_input.clear(),
            KeyCode::Up => self.user_selected = self.user_selected.saturating_sub(1),
            KeyCode::Down if self.user_selected + 1 < self.users.len() => {
                self.user_selected += 1;
            }
            KeyCode::Enter => {
                let name = self.name_input.trim().to_string();
                if !name.is_empty() {
                    return vec![AppCommand::OpenUser(name)];
                }
                match self.users.get(self.user_selected) {
                    Some(u) => return vec![AppCommand::OpenUser(u.clone())],
                    None => self.status = Some("Type a name first.".into()),
                }
            }
            _ => {}
        }
        Vec::new()
    }

    /// The person is loaded: to the questionnaire if it is not done, else the profile.
    pub fn on_user_loaded(
        &mut self,
        name: &str,
        answers: Answers,
        weights: Option<Weights>,
    ) -> Vec<AppCommand> {
        self.user = Some(name.to_string());
        self.order = questionnaire::order_for(name, None);
        self.answers = answers;
        self.weights = weights;
        self.status = None;
        match (weights, answers.first_unanswered(&self.order)) {
            (None, first) => {
                self.pos = first.unwrap_or(0);
                self.screen = Screen::Questionnaire;
            }
            (Some(_), _) => {
                self.pos = N_ITEMS - 1;
                self.screen = Screen::Profile;
            }
        }
        Vec::new()
    }

    fn key_questionnaire(&mut self, key: KeyEvent) -> Vec<AppCommand> {
        match key.code {
            KeyCode::Char(c @ '1'..='5') => {
                let value = c as u8 - b'0';
                let item = self.item().id;
                if self.answers.set(item, value).is_err() {
                    return Vec::new();
                }
                let Some(user) = self.user.clone() else {
                    return Vec::new();
                };
                // Next: the first unanswered statement after this one (wrapping).
                let next = (1..N_ITEMS)
                    .map(|d| (self.pos + d) % N_ITEMS)
                    .find(|&p| self.answers.get(ITEMS[self.order[p]].id).is_none());
                match next {
                    Some(p) => self.pos = p,
                    None => self.screen = Screen::Profile,
                }
                return vec![AppCommand::RecordAnswer { user, item, value }];
            }
            KeyCode::Left | KeyCode::Backspace => self.pos = self.pos.saturating_sub(1),
            KeyCode::Right | KeyCode::Enter if self.answers.get(self.item().id).is_some() => {
                if self.answers.complete()
                    && (key.code == KeyCode::Enter || self.pos + 1 == N_ITEMS)
                {
                    self.screen = Screen::Profile;
                } else if self.pos + 1 < N_ITEMS {
                    self.pos += 1;
                }
            }
            KeyCode::Char('q') => self.quit = true,
            _ => {}
        }
        Vec::new()
    }

    /// An answer was stored; `weights` are the person's weights now (once complete).
    pub fn on_answer_saved(&mut self, weights: Option<Weights>) {
        self.weights = weights;
    }

    fn key_profile(&mut self, key: KeyEvent) -> Vec<AppCommand> {
        match key.code {
            KeyCode::Enter => {
                if self.weights.is_none() {
                    self.status = Some("No weights yet: answer the questionnaire first.".into());
                    return Vec::new();
                }
                match self.fixed_scene.clone() {
                    Some(scene) => return self.start_plan(scene),
                    None => self.screen = Screen::Scenes,
                }
            }
            KeyCode::Left | KeyCode::Backspace => {
                self.pos = N_ITEMS - 1;
                self.screen = Screen::Questionnaire;
            }
            KeyCode::Char('q') => self.quit = true,
            _ => {}
        }
        Vec::new()
    }

    fn key_scenes(&mut self, key: KeyEvent) -> Vec<AppCommand> {
        match key.code {
            KeyCode::Up | KeyCode::Char('k') => {
                self.scene_selected = self.scene_selected.saturating_sub(1)
            }
            KeyCode::Down | KeyCode::Char('j') if self.scene_selected + 1 < self.scenes.len() => {
                self.scene_selected += 1;
            }
            KeyCode::Enter => {
                if let Some(s) = self.scenes.get(self.scene_selected) {
                    let arg = s.arg.clone();
                    return self.start_plan(arg);
                }
            }
            KeyCode::Left | KeyCode::Backspace => self.screen = Screen::Profile,
            KeyCode::Char('q') => self.quit = true,
            _ => {}
        }
        Vec::new()
    }

    fn start_plan(&mut self, scene: String) -> Vec<AppCommand> {
        self.screen = Screen::Plan;
        self.plan = None;
        self.selected = 0;
        self.focus = Focus::List;
        self.chat.clear();
        self.chat_scroll = 0;
        self.scene = Some(scene.clone());
        self.pending += 1;
        self.progress = None;
        vec![AppCommand::Plan {
            user: self.user.clone(),
            scene,
        }]
    }

    fn chat_send(&mut self, line: String) -> Vec<AppCommand> {
        self.chat.push(ChatLine {
            who: Who::You,
            text: sanitize_line(&line),
        });
        self.chat_scroll = 0;
        self.pending += 1;
        self.progress = None;
        vec![AppCommand::Chat(line)]
    }

    fn key_plan(&mut self, key: KeyEvent) -> Vec<AppCommand> {
        let n = self.plan.as_ref().map_or(0, |p| p.objects.len());
        match key.code {
            KeyCode::Up | KeyCode::Char('k') => self.selected = self.selected.saturating_sub(1),
            KeyCode::Down | KeyCode::Char('j') if self.selected + 1 < n => {
                self.selected += 1;
            }
            KeyCode::Home => self.selected = 0,
            KeyCode::End => self.selected = n.saturating_sub(1),
            KeyCode::Tab | KeyCode::Char('c') | KeyCode::Char('/') | KeyCode::Char(':') => {
                self.focus = Focus::Chat
            }
            KeyCode::PageUp => self.chat_scroll = self.chat_scroll.saturating_add(3),
            KeyCode::PageDown => self.chat_scroll = self.chat_scroll.saturating_sub(3),
            KeyCode::Char('s') if self.plan.is_some() => {
                self.pending += 1;
                return vec![AppCommand::Save(None)];
            }
            KeyCode::Char('S') | KeyCode::Char('e') if self.plan.is_some() => {
                let id = self.plan.as_ref().map_or("plan", |p| p.scene_id.as_str());
                self.save_input = super::worker::default_save_name(id);
                self.focus = Focus::SavePath;
            }
            KeyCode::Char('r') if self.plan.is_some() => return self.chat_send("replan".into()),
            KeyCode::Char('u') if self.plan.is_some() => return self.chat_send("undo".into()),
            KeyCode::Char('?') if self.plan.is_some() => return self.chat_send("help".into()),
            KeyCode::Char('q') => self.quit = true,
            _ => {}
        }
        Vec::new()
    }

    fn key_chat(&mut self, key: KeyEvent, ctrl: bool) -> Vec<AppCommand> {
        match key.code {
            KeyCode::Esc | KeyCode::Tab => self.focus = Focus::List,
            KeyCode::Enter => {
                let line = self.input.trim().to_string();
                self.input.clear();
                if !line.is_empty() {
                    return self.chat_send(line);
                }
            }
            KeyCode::Backspace => {
                self.input.pop();
            }
            KeyCode::Char('u') if ctrl => self.input.clear(),
            KeyCode::Char(c)
                if !ctrl && !c.is_control() && self.input.chars().count() < MAX_INPUT =>
            {
                self.input.push(c);
            }
            KeyCode::PageUp => self.chat_scroll = self.chat_scroll.saturating_add(3),
            KeyCode::PageDown => self.chat_scroll = self.chat_scroll.saturating_sub(3),
            KeyCode::Up => self.selected = self.selected.saturating_sub(1),
            KeyCode::Down => {
                let n = self.plan.as_ref().map_or(0, |p| p.objects.len());
                if self.selected + 1 < n {
                    self.selected += 1;
                }
            }
            _ => {}
        }
        Vec::new()
    }

    fn key_save_path(&mut self, key: KeyEvent, ctrl: bool) -> Vec<AppCommand> {
        match key.code {
            KeyCode::Esc => self.focus = Focus::List,
            KeyCode::Enter => {
                let path = self.save_input.trim().to_string();
                self.focus = Focus::List;
                if !path.is_empty() {
                    self.pending += 1;
                    return vec![AppCommand::Save(Some(PathBuf::from(path)))];
                }
            }
            KeyCode::Backspace => {
                self.save_input.pop();
            }
            KeyCode::Char('u') if ctrl => self.save_input.clear(),
            KeyCode::Char(c)
                if !ctrl && !c.is_control() && self.save_input.chars().count() < 4096 =>
            {
                self.save_input.push(c);
            }
            _ => {}
        }
        Vec::new()
    }

    /// A message from the worker.
    pub fn on_worker(&mut self, msg: WorkerMsg) -> Vec<AppCommand> {
        match msg {
            WorkerMsg::Progress(p) => self.progress = Some(p),
            WorkerMsg::Planned(view) => {
                if self.selected >= view.objects.len() {
                    self.selected = 0;
                }
                self.plan = Some(*view);
            }
            WorkerMsg::Text(t) => {
                for line in super::sanitize_text(&t, true).lines() {
                    self.chat.push(ChatLine {
                        who: Who::Whereto,
                        text: line.to_string(),
                    });
                }
                self.chat_scroll = 0;
            }
            WorkerMsg::Saved(p) => {
                let text = format!(
                    "Saved the plan to {}",
                    sanitize_line(&p.display().to_string())
                );
                self.chat.push(ChatLine {
                    who: Who::Note,
                    text: text.clone(),
                });
                self.status = Some(text);
            }
            WorkerMsg::Failed(e) => self.error = Some(sanitize_line(&e)),
            WorkerMsg::Quit => self.quit = true,
            WorkerMsg::Done => {
                self.pending = self.pending.saturating_sub(1);
                if self.pending == 0 {
                    self.progress = None;
                }
            }
            WorkerMsg::Crashed(e) => self.fatal = Some(e),
        }
        Vec::new()
    }

    /// A command failed before it reached the worker (or a store operation failed).
    pub fn on_error(&mut self, msg: &str) {
        self.error = Some(sanitize_line(msg));
    }

    /// The keys of the screen on show, for the help bar.
    pub fn help(&self) -> Vec<(&'static str, &'static str)> {
        if self.error.is_some() {
            return vec![("Enter", "dismiss"), ("q", "quit")];
        }
        match self.screen {
            Screen::User => vec![
                ("type", "new name"),
                ("↑↓", "choose"),
                ("Enter", "continue"),
                ("q", "quit (empty name)"),
            ],
            Screen::Questionnaire => vec![
                ("1–5", "answer"),
                ("←/Bksp", "back"),
                ("→", "next"),
                ("q", "quit (answers kept)"),
            ],
            Screen::Profile => vec![("Enter", "continue"), ("←", "answers"), ("q", "quit")],
            Screen::Scenes => vec![
                ("↑↓", "choose"),
                ("Enter", "plan"),
                ("←", "back"),
                ("q", "quit"),
            ],
            Screen::Plan => match self.focus {
                Focus::List => vec![
                    ("↑↓", "object"),
                    ("Tab", "chat"),
                    ("s", "save"),
                    ("e", "save as"),
                    ("u", "undo"),
                    ("r", "replan"),
                    ("q", "quit"),
                ],
                Focus::Chat => vec![
                    ("Enter", "send"),
                    ("Esc", "leave input"),
                    ("↑↓", "object"),
                    ("PgUp/Dn", "scroll"),
                    ("Ctrl-C", "quit"),
                ],
                Focus::SavePath => vec![("Enter", "save"), ("Esc", "cancel")],
            },
        }
    }
}

/// The profile in plain words: "You put habitual convenience first, then spatial
/// practicality; commonsense appropriateness matters least to you."
pub fn plain_words(w: &Weights) -> String {
    const TIE: f64 = 0.01;
    let mut cs = Construct::ALL;
    cs.sort_by(|a, b| w.get(*b).total_cmp(&w.get(*a)));
    let v = |c: Construct| w.get(c);
    if v(cs[0]) - v(cs[3]) < TIE {
        return "You weigh all four about equally.".into();
    }
    let (top, rest) = if v(cs[0]) - v(cs[1]) < TIE {
        (
            format!("You put {} and {} first", cs[0].title(), cs[1].title()),
            2,
        )
    } else {
        (
            format!("You put {} first, then {}", cs[0].title(), cs[1].title()),
            2,
        )
    };
    let least = if v(cs[2]) - v(cs[3]) < TIE && rest <= 2 && v(cs[1]) - v(cs[2]) >= TIE {
        format!(
            "{} and {} matter least to you",
            cs[2].title(),
            cs[3].title()
        )
    } else {
        format!("{} matters least to you", cs[3].title())
    };
    format!("{top}; {least}.")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_words_orders_constructs() {
        let w = Weights::new([0.3, 0.4, 0.2, 0.1]).unwrap();
        assert_eq!(
            plain_words(&w),
            "You put habitual convenience first, then spatial practicality; commonsense appropriateness matters least to you."
        );
        assert_eq!(
            plain_words(&Weights::uniform()),
            "You weigh all four about equally."
        );
        let w = Weights::new([0.35, 0.35, 0.15, 0.15]).unwrap();
        assert_eq!(
            plain_words(&w),
            "You put spatial practicality and habitual convenience first; semantic coherence and commonsense appropriateness matter least to you."
        );
    }
}
