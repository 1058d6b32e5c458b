//! Choose or create a person: type a new name (an editable line) or pick someone stored.

use super::component::{Action, Component, Context, KeyHelp};
use crate::tui::input::LineInput;
use crate::tui::text::sanitize_line;
use crossterm::event::{KeyCode, KeyEvent};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, List, ListItem, ListState, Paragraph};

/// The person screen.
#[derive(Debug, Clone)]
pub struct UserScreen {
    users: Vec<String>,
    selected: usize,
    name: LineInput,
    status: Option<String>,
}

impl UserScreen {
    /// The people in the store (names are sanitized for drawing).
    pub fn new(users: &[String]) -> UserScreen {
        let mut name = LineInput::new(crate::store::MAX_USER_NAME);
        name.set_focused(true);
        UserScreen {
            users: users.iter().map(|u| sanitize_line(u)).collect(),
            selected: 0,
            name,
            status: None,
        }
    }

    /// The name typed so far.
    pub fn name(&self) -> &str {
        self.name.text()
    }

    /// The stored person the cursor is on.
    pub fn selected(&self) -> usize {
        self.selected
    }
}

impl Component for UserScreen {
    fn on_key(&mut self, key: KeyEvent, _cx: &Context) -> Action {
        match key.code {
            KeyCode::Char('q') if self.name.is_empty() => {
                return Action::Quit;
            }
            KeyCode::Esc => self.name.clear(),
            KeyCode::Up => self.selected = self.selected.saturating_sub(1),
            KeyCode::Down if self.selected + 1 < self.users.len() => self.selected += 1,
            KeyCode::Enter => {
                let name = self.name.text().trim().to_string();
                if !name.is_empty() {
                    return Action::OpenUser(name);
                }
                match self.users.get(self.selected) {
                    Some(u) => return Action::OpenUser(u.clone()),
                    None => self.status = Some("Type a name first.".into()),
                }
            }
            _ => {
                self.name.edit(&key);
            }
        }
        Action::None
    }

    fn draw(&self, f: &mut Frame, area: Rect, cx: &Context) {
        let theme = cx.theme;
        let [intro, input, list, status] = Layout::vertical([
            Constraint::Length(3),
            Constraint::Length(3),
            Constraint::Min(3),
            Constraint::Length(1),
        ])
        .areas(area);
        f.render_widget(
            Paragraph::new(vec![
                Line::from(Span::styled("Who is tidying up?", theme.accent())),
                Line::from("Type a new name, or choose someone below; Enter continues."),
            ]),
            intro,
        );
        let block = Block::default()
            .borders(Borders::ALL)
            .border_style(theme.focused_border())
            .title(" New person ");
        let inner = block.inner(input);
        f.render_widget(block, input);
        f.render_widget(self.name.widget(), inner);
        let items: Vec<ListItem> = if self.users.is_empty() {
            vec![ListItem::new(Span::styled("(nobody yet)", theme.dim()))]
        } else {
            self.users
                .iter()
                .map(|u| ListItem::new(u.as_str()))
                .collect()
        };
        let mut state = ListState::default();
        if !self.users.is_empty() && self.name.is_empty() {
            state.select(Some(self.selected));
        }
        f.render_stateful_widget(
            List::new(items)
                .block(Block::default().borders(Borders::ALL).title(" People "))
                .highlight_style(theme.selected())
                .highlight_symbol("▸ "),
            list,
            &mut state,
        );
        if let Some(s) = &self.status {
            f.render_widget(Paragraph::new(s.as_str()), status);
        }
    }

    fn help(&self) -> Vec<KeyHelp> {
        vec![
            ("type", "new name"),
            ("↑↓", "choose"),
            ("Enter", "continue"),
            ("q", "quit (empty name)"),
        ]
    }

    fn title(&self) -> &'static str {
        "who is it?"
    }

    fn status(&self) -> Option<&str> {
        self.status.as_deref()
    }
}
