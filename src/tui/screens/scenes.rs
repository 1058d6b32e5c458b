//! Choose the room to plan.

use crate::tui::app::App;
use crate::tui::ui::Theme;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::Span;
use ratatui::widgets::{Block, Borders, List, ListItem, ListState, Paragraph};

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let [intro, list] = Layout::vertical([Constraint::Length(2), Constraint::Min(3)]).areas(area);
    f.render_widget(
        Paragraph::new(Span::styled("Which room shall we tidy?", theme.accent())),
        intro,
    );
    let items: Vec<ListItem> = app
        .scenes
        .iter()
        .map(|s| ListItem::new(s.label.as_str()))
        .collect();
    let mut state = ListState::default();
    if !app.scenes.is_empty() {
        state.select(Some(app.scene_selected));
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
