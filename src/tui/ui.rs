//! The frame around the screen on show: the title line, the help bar, the error pop-up
//! and the "terminal too small" note. The screen itself draws the body
//! ([`super::screens::Component::draw`]).

use super::app::App;
use super::screens::{KeyHelp, Screen};
use super::text::wrap;
use super::theme::Theme;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};

/// Smallest usable terminal.
pub const MIN_WIDTH: u16 = 60;
pub const MIN_HEIGHT: u16 = 16;

/// Draw one frame.
pub fn draw(f: &mut Frame, app: &App) {
    let area = f.area();
    let cx = app.context();
    let theme = cx.theme;
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        too_small(f, area);
        return;
    }
    let [title, body, help] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(1),
        Constraint::Length(1),
    ])
    .areas(area);
    draw_title(f, title, app, theme);
    app.current().draw(f, body, &cx);
    draw_help(f, help, &app.help(), theme);
    if let Some(e) = &app.error {
        draw_error(f, body, e, theme);
    }
}

fn too_small(f: &mut Frame, area: Rect) {
    let text = format!(
        "Terminal too small: {}×{} (needs {MIN_WIDTH}×{MIN_HEIGHT}). Enlarge it, or press q / Ctrl-C to quit.",
        area.width, area.height
    );
    f.render_widget(Paragraph::new(text).wrap(Wrap { trim: true }), area);
}

fn draw_title(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let mut spans = vec![
        Span::styled(" whereto ", theme.key()),
        Span::raw(" "),
        Span::styled(app.current().title(), theme.accent()),
    ];
    if let Some(u) = app.user() {
        spans.push(Span::raw(format!("  ·  {u}")));
    }
    if let Some(p) = app.plan().filter(|_| app.screen() == Screen::Plan) {
        spans.push(Span::raw(format!("  ·  {}", p.scene_name)));
    }
    f.render_widget(Paragraph::new(Line::from(spans)), area);
}

/// The help bar: the keys in order, leaving out those that do not fit.
fn draw_help(f: &mut Frame, area: Rect, keys: &[KeyHelp], theme: Theme) {
    let mut spans = Vec::new();
    let mut used = 0usize;
    for (k, what) in keys {
        let key = format!(" {k} ");
        let text = format!(" {what}  ");
        let w = key.chars().count() + text.chars().count();
        if used + w > area.width as usize + 2 {
            continue;
        }
        used += w;
        spans.push(Span::styled(key, theme.key()));
        spans.push(Span::raw(text));
    }
    f.render_widget(Paragraph::new(Line::from(spans)), area);
}

fn draw_error(f: &mut Frame, area: Rect, msg: &str, theme: Theme) {
    let w = area.width.saturating_sub(8).clamp(20, 70);
    let inner_w = w.saturating_sub(4).max(1) as usize;
    let lines = wrap(msg, inner_w);
    let h = (lines.len() as u16 + 4).min(area.height);
    let r = Rect {
        x: area.x + (area.width.saturating_sub(w)) / 2,
        y: area.y + (area.height.saturating_sub(h)) / 2,
        width: w.min(area.width),
        height: h,
    };
    let mut text: Vec<Line> = lines.into_iter().map(Line::from).collect();
    text.push(Line::from(""));
    text.push(Line::from(Span::styled(
        "Enter: dismiss   q: quit",
        theme.dim(),
    )));
    f.render_widget(Clear, r);
    f.render_widget(
        Paragraph::new(text).block(
            Block::default()
                .borders(Borders::ALL)
                .border_style(theme.error())
                .title(Span::styled(" Something went wrong ", theme.error())),
        ),
        r,
    );
}
