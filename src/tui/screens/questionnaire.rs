//! The questionnaire: one statement per screen, the five labelled answers.

use crate::questionnaire::{LIKERT, N_ITEMS};
use crate::tui::app::App;
use crate::tui::ui::Theme;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, LineGauge, Paragraph, Wrap};

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let [head, gauge, _, statement, choices, foot] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Length(1),
        Constraint::Length(1),
        Constraint::Length(5),
        Constraint::Length(7),
        Constraint::Min(0),
    ])
    .areas(area);
    let answered = app.answers.answered();
    f.render_widget(
        Paragraph::new(Line::from(vec![
            Span::styled(
                format!("Statement {} / {N_ITEMS}", app.pos + 1),
                theme.accent(),
            ),
            Span::raw(format!("   ({answered} answered, each saved at once)")),
        ])),
        head,
    );
    f.render_widget(
        LineGauge::default()
            .filled_style(theme.accent())
            .ratio(answered as f64 / N_ITEMS as f64)
            .label(""),
        gauge,
    );
    let item = app.item();
    f.render_widget(
        Paragraph::new(Line::from(Span::styled(
            format!("“{}”", item.text),
            theme.accent(),
        )))
        .wrap(Wrap { trim: true })
        .block(
            Block::default()
                .borders(Borders::ALL)
                .title(" Think of the last time you tidied up. How much do you agree? "),
        ),
        statement,
    );
    let current = app.answers.get(item.id);
    let lines: Vec<Line> = LIKERT
        .iter()
        .enumerate()
        .map(|(k, label)| {
            let v = k as u8 + 1;
            let text = format!("  {v}  {label}");
            if current == Some(v) {
                Line::from(Span::styled(format!("{text}  ✓"), theme.selected()))
            } else {
                Line::from(text)
            }
        })
        .collect();
    f.render_widget(
        Paragraph::new(lines),
        choices.inner(ratatui::layout::Margin::new(1, 1)),
    );
    let note = if app.pos > 0 || current.is_some() {
        "Press 1–5 to answer; ← goes back to change an answer."
    } else {
        "Press 1–5 to answer."
    };
    f.render_widget(Paragraph::new(Span::styled(note, theme.dim())), foot);
}
