//! The profile: the four weights as bars, and in plain words.

use crate::constructs::Construct;
use crate::tui::app::{App, plain_words};
use crate::tui::ui::Theme;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph, Wrap};

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let [bars, words, next] = Layout::vertical([
        Constraint::Length(7),
        Constraint::Length(4),
        Constraint::Min(1),
    ])
    .areas(area);
    let who = app.user.as_deref().unwrap_or("you");
    let block = Block::default()
        .borders(Borders::ALL)
        .title(format!(" What matters to {who} "));
    let Some(w) = app.weights else {
        f.render_widget(
            Paragraph::new("No weights yet: answer all 12 statements first (← goes back).")
                .block(block),
            bars,
        );
        return;
    };
    let inner_w = bars.width.saturating_sub(2) as usize;
    let bar_w = inner_w.saturating_sub(28 + 7 + 2).max(1);
    let top = w.dominant();
    let lines: Vec<Line> = Construct::ALL
        .iter()
        .map(|&c| {
            let v = w.get(c);
            let n = (v * bar_w as f64 * 2.0).round() as usize; // a weight of 0.5 fills the bar
            let style = if c == top {
                theme.accent()
            } else {
                ratatui::style::Style::new()
            };
            Line::from(vec![
                Span::styled(format!(" {:<28}", c.title()), style),
                Span::raw(format!("{v:>5.2}  ")),
                Span::styled("█".repeat(n.min(bar_w)), style),
            ])
        })
        .collect();
    let mut text = vec![Line::from("")];
    text.extend(lines);
    f.render_widget(Paragraph::new(text).block(block), bars);
    f.render_widget(
        Paragraph::new(Span::styled(plain_words(&w), theme.accent())).wrap(Wrap { trim: true }),
        words.inner(ratatui::layout::Margin::new(1, 1)),
    );
    let then = if app.scene_fixed() {
        "Enter: plan the room."
    } else {
        "Enter: choose a room."
    };
    let mut foot = vec![Line::from(then)];
    if let Some(s) = &app.status {
        foot.push(Line::from(s.as_str()));
    }
    f.render_widget(
        Paragraph::new(foot),
        next.inner(ratatui::layout::Margin::new(1, 0)),
    );
}
