//! The plan screen's state: the plan on show, the selection, the picture view, the
//! chat and its inputs, and the commands sent to the worker; its keys and the worker's
//! messages update it.

use super::picture::PictureView;
use crate::planner::Progress;
use crate::tui::input::LineInput;
use crate::tui::model::{PlanView, WorkerMsg, default_save_name};
use crate::tui::screens::component::{Action, KeyHelp};
use crate::tui::text::{sanitize_line, sanitize_text};
use crossterm::event::{KeyCode, KeyEvent};
use std::cell::Cell;
use std::path::PathBuf;

/// Longest chat line accepted, in characters.
pub const MAX_INPUT: usize = 500;
/// Longest save path accepted, in characters.
pub const MAX_PATH: usize = 4096;
/// Lines moved by PgUp / PgDn.
const PAGE: usize = 3;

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

/// The plan screen's state.
#[derive(Debug, Clone)]
pub struct PlanScreen {
    /// The scene being planned (as given: an id or a path).
    pub(super) scene: Option<String>,
    pub(super) plan: Option<PlanView>,
    pub(super) selected: usize,
    pub(super) focus: Focus,
    pub(super) view: PictureView,
    pub(super) chat: Vec<ChatLine>,
    pub(super) input: LineInput,
    pub(super) save_input: LineInput,
    /// Chat lines scrolled back from the newest.
    pub(super) chat_scroll: usize,
    /// Explanation lines scrolled past.
    pub(super) why_scroll: usize,
    /// Commands sent to the worker and not finished yet.
    pub(super) pending: usize,
    pub(super) progress: Option<Progress>,
    pub(super) status: Option<String>,
    /// Found while drawing: how far the explanation and the chat can scroll.
    pub(super) why_max: Cell<usize>,
    pub(super) chat_max: Cell<usize>,
    /// The placement list's first row on show (kept between frames).
    pub(super) list_offset: Cell<usize>,
}

impl Default for PlanScreen {
    fn default() -> Self {
        PlanScreen {
            scene: None,
            plan: None,
            selected: 0,
            focus: Focus::List,
            view: PictureView::Floor,
            chat: Vec::new(),
            input: LineInput::new(MAX_INPUT),
            save_input: LineInput::new(MAX_PATH),
            chat_scroll: 0,
            why_scroll: 0,
            pending: 0,
            progress: None,
            status: None,
            why_max: Cell::new(0),
            chat_max: Cell::new(0),
            list_offset: Cell::new(0),
        }
    }
}

impl PlanScreen {
    /// Start planning `scene` (the command goes to the worker; its messages come back
    /// through [`Self::on_worker`]).
    pub fn start(&mut self, scene: String) {
        *self = PlanScreen {
            scene: Some(scene),
            pending: self.pending + 1,
            view: self.view,
            ..PlanScreen::default()
        };
    }

    /// Plan the same scene again after a change made outside the chat (a
    /// demonstration), keeping the conversation, the selection and the view, with a
    /// note saying why.
    pub fn restart(&mut self, note: String) {
        let chat = std::mem::take(&mut self.chat);
        let selected = self.selected;
        let scene = self.scene.take().unwrap_or_default();
        self.start(scene);
        self.chat = chat;
        self.selected = selected;
        self.note(note);
    }

    /// A note in the conversation (and the status line).
    pub fn note(&mut self, text: String) {
        let text = sanitize_line(&text);
        self.chat.push(ChatLine {
            who: Who::Note,
            text: text.clone(),
        });
        self.status = Some(text);
    }

    /// The scene being planned, as given (an id or a path).
    pub fn scene(&self) -> Option<&str> {
        self.scene.as_deref()
    }

    /// Whether the worker is busy (planning, or answering in the chat).
    pub fn busy(&self) -> bool {
        self.pending > 0
    }
    pub fn plan(&self) -> Option<&PlanView> {
        self.plan.as_ref()
    }
    /// The selected object.
    pub fn selected(&self) -> usize {
        self.selected
    }
    pub fn focus(&self) -> Focus {
        self.focus
    }
    pub fn view(&self) -> PictureView {
        self.view
    }
    pub fn chat(&self) -> &[ChatLine] {
        &self.chat
    }
    /// The chat line being typed.
    pub fn input(&self) -> &str {
        self.input.text()
    }
    pub fn progress(&self) -> Option<Progress> {
        self.progress
    }

    fn set_focus(&mut self, focus: Focus) {
        self.focus = focus;
        self.input.set_focused(focus == Focus::Chat);
        self.save_input.set_focused(focus == Focus::SavePath);
    }

    fn select(&mut self, i: usize) {
        if i != self.selected {
            self.selected = i;
            self.why_scroll = 0;
        }
    }

    fn n_objects(&self) -> usize {
        self.plan.as_ref().map_or(0, |p| p.objects.len())
    }

    fn chat_send(&mut self, line: String) -> Action {
        self.chat.push(ChatLine {
            who: Who::You,
            text: sanitize_line(&line),
        });
        self.chat_scroll = 0;
        self.pending += 1;
        self.progress = None;
        Action::Chat(line)
    }

    fn scroll(value: usize, up: bool, max: usize) -> usize {
        if up {
            value.saturating_sub(PAGE)
        } else {
            (value + PAGE).min(max)
        }
    }

    fn key_list(&mut self, key: KeyEvent) -> Action {
        let n = self.n_objects();
        let has_plan = self.plan.is_some();
        match key.code {
            KeyCode::Up | KeyCode::Char('k') => self.select(self.selected.saturating_sub(1)),
            KeyCode::Down | KeyCode::Char('j') if self.selected + 1 < n => {
                self.select(self.selected + 1)
            }
            KeyCode::Home => self.select(0),
            KeyCode::End => self.select(n.saturating_sub(1)),
            KeyCode::Tab | KeyCode::Char('c') | KeyCode::Char('/') | KeyCode::Char(':') => {
                self.set_focus(Focus::Chat)
            }
            KeyCode::PageUp => self.why_scroll = Self::scroll(self.why_scroll, true, 0),
            KeyCode::PageDown => {
                self.why_scroll = Self::scroll(self.why_scroll, false, self.why_max.get())
            }
            KeyCode::Char('v') if has_plan => self.view = self.view.toggled(),
            KeyCode::Char('s') if has_plan => {
                self.pending += 1;
                return Action::Save(None);
            }
            KeyCode::Char('S') | KeyCode::Char('e') if has_plan => {
                let id = self.plan.as_ref().map_or("plan", |p| p.scene_id.as_str());
                self.save_input.set(&default_save_name(id));
                self.set_focus(Focus::SavePath);
            }
            KeyCode::Char('r') if has_plan => return self.chat_send("replan".into()),
            KeyCode::Char('u') if has_plan => return self.chat_send("undo".into()),
            KeyCode::Char('?') if has_plan => return self.chat_send("help".into()),
            KeyCode::Char('d') => {
                if let Some(scene) = &self.scene {
                    return Action::ShowMe(scene.clone());
                }
            }
            KeyCode::Char('q') => return Action::Quit,
            _ => {}
        }
        Action::None
    }

    fn key_chat(&mut self, key: KeyEvent) -> Action {
        match key.code {
            KeyCode::Esc | KeyCode::Tab => self.set_focus(Focus::List),
            KeyCode::Enter => {
                let line = self.input.take().trim().to_string();
                if !line.is_empty() {
                    return self.chat_send(line);
                }
            }
            KeyCode::PageUp => {
                self.chat_scroll = (self.chat_scroll + PAGE).min(self.chat_max.get())
            }
            KeyCode::PageDown => self.chat_scroll = self.chat_scroll.saturating_sub(PAGE),
            KeyCode::Up => self.select(self.selected.saturating_sub(1)),
            KeyCode::Down if self.selected + 1 < self.n_objects() => self.select(self.selected + 1),
            KeyCode::Down => {}
            _ => {
                self.input.edit(&key);
            }
        }
        Action::None
    }

    fn key_save_path(&mut self, key: KeyEvent) -> Action {
        match key.code {
            KeyCode::Esc => self.set_focus(Focus::List),
            KeyCode::Enter => {
                let path = self.save_input.text().trim().to_string();
                self.set_focus(Focus::List);
                if !path.is_empty() {
                    self.pending += 1;
                    return Action::Save(Some(PathBuf::from(path)));
                }
            }
            _ => {
                self.save_input.edit(&key);
            }
        }
        Action::None
    }

    /// A message from the worker (failures, quitting and crashes are the app's).
    pub fn on_worker(&mut self, msg: WorkerMsg) {
        match msg {
            WorkerMsg::Progress(p) => self.progress = Some(p),
            WorkerMsg::Planned(view) => {
                if self.selected >= view.objects.len() {
                    self.select(0);
                }
                self.plan = Some(*view);
            }
            WorkerMsg::Text(t) => {
                for line in sanitize_text(&t, true).lines() {
                    self.chat.push(ChatLine {
                        who: Who::Whereto,
                        text: line.to_string(),
                    });
                }
                self.chat_scroll = 0;
            }
            WorkerMsg::Saved(s) => {
                let text = format!(
                    "Saved the plan to {} and its picture to {}",
                    sanitize_line(&s.json.display().to_string()),
                    sanitize_line(&s.svg.display().to_string())
                );
                self.chat.push(ChatLine {
                    who: Who::Note,
                    text: text.clone(),
                });
                self.status = Some(text);
            }
            WorkerMsg::Done => {
                self.pending = self.pending.saturating_sub(1);
                if self.pending == 0 {
                    self.progress = None;
                }
            }
            // The app's own (it handles them before the plan screen sees anything).
            WorkerMsg::Failed(_)
            | WorkerMsg::Quit
            | WorkerMsg::Crashed(_)
            | WorkerMsg::AskOrder { .. } => {}
        }
    }

    /// React to a key, where the focus is.
    pub fn key(&mut self, key: KeyEvent) -> Action {
        match self.focus {
            Focus::List => self.key_list(key),
            Focus::Chat => self.key_chat(key),
            Focus::SavePath => self.key_save_path(key),
        }
    }

    /// The keys that work now.
    pub fn keys(&self) -> Vec<KeyHelp> {
        match self.focus {
            Focus::List => vec![
                ("↑↓", "object"),
                ("Tab", "chat"),
                ("v", "view"),
                ("s/e", "save/as"),
                ("u", "undo"),
                ("r", "replan"),
                ("d", "show me"),
                ("q", "quit"),
                ("PgUp/Dn", "why"),
            ],
            Focus::Chat => vec![
                ("Enter", "send"),
                ("Esc", "leave input"),
                ("↑↓", "object"),
                ("PgUp/Dn", "scroll"),
                ("Ctrl-C", "quit"),
            ],
            Focus::SavePath => vec![("Enter", "save"), ("Esc", "cancel")],
        }
    }
}
