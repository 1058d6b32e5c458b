//! Drawing: the title line, the screen on show, the help bar, error pop-ups, and the
//! "terminal too small" note. Colours only when the app has them (`NO_COLOR` honoured);
//! emphasis is otherwise bold / reverse video.

use super::app::{App, Screen};
use super::screens;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};

/// Smallest usable terminal.
pub const MIN_WIDTH: u16 = 60;
pub const MIN_HEIGHT: u16 = 16;

/// Styles, with or without colour.
#[derive(Debug, Clone, Copy)]
pub struct Theme {
    pub color: bool,
}

impl Theme {
    fn pick(&self, colored: Style, plain: Style) -> Style {
        if self.color { colored } else { plain }
    }
    pub fn accent(&self) -> Style {
        self.pick(
            Style::new().fg(Color::Cyan).add_modifier(Modifier::BOLD),
            Style::new().add_modifier(Modifier::BOLD),
        )
    }
    pub fn selected(&self) -> Style {
        self.pick(
            Style::new()
                .fg(Color::Black)
                .bg(Color::Cyan)
                .add_modifier(Modifier::BOLD),
            Style::new().add_modifier(Modifier::REVERSED),
        )
    }
    pub fn moved(&self) -> Style {
        self.pick(
            Style::new().fg(Color::Yellow).add_modifier(Modifier::BOLD),
            Style::new().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
        )
    }
    pub fn dim(&self) -> Style {
        self.pick(Style::new().fg(Color::DarkGray), Style::new())
    }
    pub fn error(&self) -> Style {
        self.pick(
            Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
            Style::new().add_modifier(Modifier::BOLD),
        )
    }
    pub fn key(&self) -> Style {
        self.pick(
            Style::new().fg(Color::Black).bg(Color::Gray),
            Style::new().add_modifier(Modifier::REVERSED),
        )
    }
    pub fn focused_border(&self) -> Style {
        self.pick(
            Style::new().fg(Color::Cyan),
            Style::new().add_modifier(Modifier::BOLD),
        )
    }
}

/// Draw one frame.
pub fn draw(f: &mut Frame, app: &App) {
    let area = f.area();
    let theme = Theme { color: app.color };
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
    match app.screen {
        Screen::User => screens::user::draw(f, body, app, theme),
        Screen::Questionnaire => screens::questionnaire::draw(f, body, app, theme),
        Screen::Profile => screens::profile::draw(f, body, app, theme),
        Screen::Scenes => screens::scenes::draw(f, body, app, theme),
        Screen::Plan => screens::plan::draw(f, body, app, theme),
    }
    draw_help(f, help, app, theme);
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
    let screen = match app.screen {
        Screen::User => "who is it?",
        Screen::Questionnaire => "questionnaire",
        Screen::Profile => "profile",
        Screen::Scenes => "choose a room",
        Screen::Plan => "plan",
    };
    let mut spans = vec![
        Span::styled(" whereto ", theme.key()),
        Span::raw(" "),
        Span::styled(screen, theme.accent()),
    ];
    if let Some(u) = &app.user {
        spans.push(Span::raw(format!("  ·  {u}")));
    }
    if let Some(p) = app.plan.as_ref().filter(|_| app.screen == Screen::Plan) {
        spans.push(Span::raw(format!("  ·  {}", p.scene_name)));
    }
    f.render_widget(Paragraph::new(Line::from(spans)), area);
}

fn draw_help(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let mut spans = Vec::new();
    for (k, what) in app.help() {
        spans.push(Span::styled(format!(" {k} "), theme.key()));
        spans.push(Span::raw(format!(" {what}  ")));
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

/// Word-wrap `text` to `width` columns (characters; long words are cut).
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(1);
    let mut out = Vec::new();
    for para in text.split('\n') {
        let mut line = String::new();
        let mut len = 0;
        for word in para.split_whitespace() {
            let mut word: String = word.to_string();
            let mut wl = word.chars().count();
            while wl > width {
                if len > 0 {
                    out.push(std::mem::take(&mut line));
                    len = 0;
                }
                let head: String = word.chars().take(width).collect();
                out.push(head);
                word = word.chars().skip(width).collect();
                wl = word.chars().count();
            }
            if wl == 0 {
                continue;
            }
            if len > 0 && len + 1 + wl > width {
                out.push(std::mem::take(&mut line));
                len = 0;
            }
            if len > 0 {
                line.push(' ');
                len += 1;
            }
            line.push_str(&word);
            len += wl;
        }
        out.push(line);
    }
    out
}

/// Cut `s` to `width` characters, ending in "…" when cut.
pub fn truncate(s: &str, width: usize) -> String {
    if s.chars().count() <= width {
        return s.to_string();
    }
    if width == 0 {
        return String::new();
    }
    let mut t: String = s.chars().take(width - 1).collect();
    t.push('…');
    t
}

#[cfg(test)]
mod tests {
    #[test]
    fn wrap_and_truncate() {
        assert_eq!(super::wrap("aa bb cc", 5), vec!["aa bb", "cc"]);
        assert_eq!(super::wrap("abcdefg", 3), vec!["abc", "def", "g"]);
        assert_eq!(super::truncate("kitchen", 4), "kit…");
        assert_eq!(super::truncate("kit", 4), "kit");
    }
}
