//! Choose the room to plan.

use super::component::{Action, Component, Context, KeyHelp, SceneChoice, Screen};
use crossterm::event::{KeyCode, KeyEvent};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::Span;
use ratatui::widgets::{Block, Borders, List, ListItem, ListState, Paragraph};

/// The room screen.
#[derive(Debug, Clone, Default)]
pub struct ScenesScreen {
    scenes: Vec<SceneChoice>,
    selected: usize,
}

impl ScenesScreen {
    pub fn new(scenes: Vec<SceneChoice>) -> ScenesScreen {
        ScenesScreen {
            scenes,
            selected: 0,
        }
    }

    /// Whether there is any room to choose.
    pub fn is_empty(&self) -> bool {
        self.scenes.is_empty()
    }

    pub fn selected(&self) -> usize {
        self.selected
    }
}

impl Component for ScenesScreen {
    fn on_key(&mut self, key: KeyEvent, _cx: &Context) -> Action {
        match key.code {
            KeyCode::Up | KeyCode::Char('k') => self.selected = self.selected.saturating_sub(1),
            KeyCode::Down | KeyCode::Char('j') if self.selected + 1 < self.scenes.len() => {
                self.selected += 1;
            }
            KeyCode::Enter => {
                if let Some(s) = self.scenes.get(self.selected) {
                    return Action::Plan(s.arg.clone());
                }
            }
            KeyCode::Char('d') => {
                if let Some(s) = self.scenes.get(self.selected) {
                    return Action::ShowMe(s.arg.clone());
                }
            }
            KeyCode::Left | KeyCode::Backspace => return Action::Goto(Screen::Profile),
            KeyCode::Char('q') => return Action::Quit,
            _ => {}
        }
        Action::None
    }

    fn draw(&self, f: &mut Frame, area: Rect, cx: &Context) {
        let theme = cx.theme;
        let [intro, list] =
            Layout::vertical([Constraint::Length(2), Constraint::Min(3)]).areas(area);
        f.render_widget(
            Paragraph::new(Span::styled("Which room shall we tidy?", theme.accent())),
            intro,
        );
        let items: Vec<ListItem> = self
            .scenes
            .iter()
            .map(|s| ListItem::new(s.label.as_str()))
            .collect();
        let mut state = ListState::default();
        if !self.scenes.is_empty() {
            state.select(Some(self.selected));
        }
        f.render_stateful_widget(
            List::new(items)
                .block(Block::default().borders(Borders::ALL).title(" Rooms "))
                .highlight_style(theme.selected())
                .highlight_symbol("▸ "),
            list,
            &mut state,
        );
    }

    fn help(&self) -> Vec<KeyHelp> {
        vec![
            ("↑↓", "choose"),
            ("Enter", "plan"),
            ("d", "show me where things go"),
            ("←", "back"),
            ("q", "quit"),
        ]
    }

    fn title(&self) -> &'static str {
        "choose a room"
    }
}
