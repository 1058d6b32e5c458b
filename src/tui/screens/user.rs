//! Choose or create a person.

use crate::tui::app::App;
use crate::tui::ui::Theme;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Position, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, List, ListItem, ListState, Paragraph};

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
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
    let shown = app.name_input.to_string();
    f.render_widget(
        Paragraph::new(shown.clone()).block(
            Block::default()
                .borders(Borders::ALL)
                .border_style(theme.focused_border())
                .title(" New person "),
        ),
        input,
    );
    let cx = input.x
        + 1
        + shown
            .chars()
            .count()
            .min(input.width.saturating_sub(3) as usize) as u16;
    f.set_cursor_position(Position::new(cx, input.y + 1));
    let items: Vec<ListItem> = if app.users.is_empty() {
        vec![ListItem::new(Span::styled("(nobody yet)", theme.dim()))]
    } else {
        app.users
            .iter()
            .map(|u| ListItem::new(u.as_str()))
            .collect()
    };
    let mut state = ListState::default();
    if !app.users.is_empty() && app.name_input.is_empty() {
        state.select(Some(app.user_selected));
    }
    f.render_stateful_widget(
        List::new(items)
            .block(Block::default().borders(Borders::ALL).title(" People "))
            .highlight_style(theme.selected())
            .highlight_symbol("▸ "),
        list,
        &mut state,
    );
    if let Some(s) = &app.status {
        f.render_widget(Paragraph::new(s.as_str()), status);
    }
}
