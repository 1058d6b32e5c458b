//! The plan view: a status line (progress gauge while planning; else the reward, or the
//! weights before → after a change), the room sketch and the placement list, the
//! explanation of the selected object with its runner-up, and the chat pane.

use super::room;
use crate::constructs::{Construct, Weights};
use crate::tui::app::{App, Focus, Who};
use crate::tui::ui::{Theme, truncate, wrap};
use crate::tui::worker::PlanView;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Position, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Gauge, List, ListItem, ListState, Paragraph, Wrap};

pub fn draw(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let Some(view) = &app.plan else {
        draw_waiting(f, area, app, theme);
        return;
    };
    let rest = area.height.saturating_sub(1);
    let chat_h = (rest * 28 / 100).max(6);
    let expl_h = (rest * 27 / 100).max(6);
    let [status, top, expl, chat] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(3),
        Constraint::Length(expl_h),
        Constraint::Length(chat_h),
    ])
    .areas(area);
    draw_status(f, status, app, view, theme);
    let list_w = (top.width * 45 / 100).min(40);
    let [sketch, list] =
        Layout::horizontal([Constraint::Min(10), Constraint::Length(list_w)]).areas(top);
    room::draw(f, sketch, app, view, theme);
    draw_list(f, list, app, view, theme);
    draw_explanation(f, expl, app, view, theme);
    draw_chat(f, chat, app, theme);
}

fn gauge_label(app: &App) -> String {
    match app.progress {
        Some(p) => format!(
            "planning… {:>3.0}%  {} iterations  best R {:.4}",
            p.fraction * 100.0,
            p.iterations,
            p.best_reward
        ),
        None => "working…".into(),
    }
}

fn gauge(app: &App, theme: Theme) -> Gauge<'static> {
    let ratio = app.progress.map_or(0.0, |p| p.fraction.clamp(0.0, 1.0));
    Gauge::default()
        .gauge_style(theme.accent())
        .ratio(ratio)
        .label(gauge_label(app))
}

fn draw_waiting(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let [msg, g, chat] = Layout::vertical([
        Constraint::Length(2),
        Constraint::Length(1),
        Constraint::Min(3),
    ])
    .areas(area);
    let scene = app.scene.as_deref().unwrap_or("the room");
    f.render_widget(
        Paragraph::new(Span::styled(format!("Planning {scene}…"), theme.accent())),
        msg,
    );
    if app.busy() {
        f.render_widget(gauge(app, theme), g);
    }
    draw_chat(f, chat, app, theme);
}

/// `S .25→.20  H .40→.52 …`: the weights that changed.
pub fn weights_change(before: &Weights, after: &Weights) -> String {
    let short = ["S", "H", "Se", "C"];
    Construct::ALL
        .iter()
        .map(|&c| {
            let (a, b) = (before.get(c), after.get(c));
            if (a - b).abs() < 0.0005 {
                format!("{} {:.2}", short[c.index()], b)
            } else {
                format!("{} {:.2}→{:.2}", short[c.index()], a, b)
            }
        })
        .collect::<Vec<_>>()
        .join("  ")
}

fn draw_status(f: &mut Frame, area: Rect, app: &App, view: &PlanView, theme: Theme) {
    if app.busy() {
        f.render_widget(gauge(app, theme), area);
        return;
    }
    let line = match view.weights_before {
        Some(before) => Line::from(vec![
            Span::styled("weights ", theme.moved()),
            Span::styled(weights_change(&before, &view.weights), theme.moved()),
            Span::raw(format!(
                "   {} moved   R {:.4}",
                view.moved.len(),
                view.reward
            )),
        ]),
        None => Line::from(vec![
            Span::raw(format!(
                "weights {}",
                weights_change(&view.weights, &view.weights)
            )),
            Span::raw(format!("   R {:.4}", view.reward)),
            Span::styled(format!("   {}", view.planner), theme.dim()),
        ]),
    };
    let line = match &app.status {
        Some(s) => Line::from(Span::raw(s.clone())),
        None => line,
    };
    f.render_widget(Paragraph::new(line), area);
}

fn draw_list(f: &mut Frame, area: Rect, app: &App, view: &PlanView, theme: Theme) {
    let inner = area.width.saturating_sub(2) as usize;
    let obj_w = view
        .objects
        .iter()
        .map(|o| o.chars().count())
        .max()
        .unwrap_or(8)
        .min(inner.saturating_sub(4) / 2)
        .max(4);
    let rec_w = inner.saturating_sub(obj_w + 4);
    let items: Vec<ListItem> = (0..view.objects.len())
        .map(|i| {
            let mark = if view.moved.contains(&i) {
                "*"
            } else if view.pinned.get(i) == Some(&true) {
                "#"
            } else {
                " "
            };
            let style = if view.moved.contains(&i) {
                theme.moved()
            } else {
                Style::new()
            };
            let r = view.placement[i];
            ListItem::new(Line::from(vec![
                Span::styled(mark, style),
                Span::styled(
                    format!("{:<obj_w$} ", truncate(&view.objects[i], obj_w)),
                    style,
                ),
                Span::styled(truncate(&view.receptacles[r], rec_w), theme.dim()),
            ]))
        })
        .collect();
    let mut state = ListState::default();
    state.select(Some(app.selected.min(view.objects.len().saturating_sub(1))));
    let border = if app.focus == Focus::List {
        theme.focused_border()
    } else {
        Style::new()
    };
    let title = if view.moved.is_empty() {
        " Placements ".to_string()
    } else {
        format!(" Placements · {} moved * ", view.moved.len())
    };
    f.render_stateful_widget(
        List::new(items)
            .block(
                Block::default()
                    .borders(Borders::ALL)
                    .border_style(border)
                    .title(title),
            )
            .highlight_style(theme.selected()),
        area,
        &mut state,
    );
}

fn draw_explanation(f: &mut Frame, area: Rect, app: &App, view: &PlanView, theme: Theme) {
    let block = Block::default().borders(Borders::ALL);
    let Some(e) = view.explanations.get(app.selected) else {
        f.render_widget(Paragraph::new("No explanation.").block(block), area);
        return;
    };
    let obj = &view.objects[e.object];
    let here = &view.receptacles[e.receptacle];
    let title = truncate(
        &format!(" Why the {obj} goes in the {here} "),
        area.width.saturating_sub(4) as usize,
    );
    let title = if e.pinned {
        truncate(
            &format!(" Why the {obj} goes in the {here} (pinned by you) "),
            area.width.saturating_sub(4) as usize,
        )
    } else {
        title
    };
    let mut lines = Vec::new();
    if let Some(alt) = &e.runner_up {
        let parts: Vec<String> = Construct::ALL
            .iter()
            .filter(|c| e.contributions[c.index()].abs() >= 0.00005)
            .map(|c| format!("{} {:+.4}", c.key(), e.contributions[c.index()]))
            .collect();
        lines.push(Line::from(vec![
            Span::styled(
                format!("Why not the {}? ", view.receptacles[alt.receptacle]),
                theme.accent(),
            ),
            Span::raw(format!("R {:.4} lower ({})", e.margin, parts.join(", "))),
        ]));
    } else {
        lines.push(Line::from(Span::styled(
            "No other receptacle is possible for it.",
            theme.dim(),
        )));
    }
    lines.push(Line::from(e.text.clone()));
    f.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .block(block.title(Span::styled(title, theme.accent()))),
        area,
    );
}

fn draw_chat(f: &mut Frame, area: Rect, app: &App, theme: Theme) {
    let focused = matches!(app.focus, Focus::Chat | Focus::SavePath);
    let border = if focused {
        theme.focused_border()
    } else {
        Style::new()
    };
    let title = match app.focus {
        Focus::Chat => " Chat — type, Enter sends, Esc leaves ",
        Focus::SavePath => " Save the plan as JSON ",
        Focus::List => " Chat (Tab to type) ",
    };
    let block = Block::default()
        .borders(Borders::ALL)
        .border_style(border)
        .title(title);
    let inner = block.inner(area);
    f.render_widget(block, area);
    if inner.height == 0 || inner.width < 4 {
        return;
    }
    let [hist, input] = Layout::vertical([Constraint::Min(0), Constraint::Length(1)]).areas(inner);
    let w = hist.width as usize;
    let mut lines: Vec<Line> = Vec::new();
    for l in &app.chat {
        let (prefix, style) = match l.who {
            Who::You => ("you: ", theme.accent()),
            Who::Whereto => ("", Style::new()),
            Who::Note => ("· ", theme.dim()),
        };
        for (k, piece) in wrap(&format!("{prefix}{}", l.text), w)
            .into_iter()
            .enumerate()
        {
            let s = if k == 0 || l.who != Who::You {
                style
            } else {
                theme.accent()
            };
            lines.push(Line::from(Span::styled(piece, s)));
        }
    }
    let h = hist.height as usize;
    let end = lines
        .len()
        .saturating_sub(app.chat_scroll.min(lines.len().saturating_sub(h)));
    let start = end.saturating_sub(h);
    f.render_widget(Paragraph::new(lines[start..end].to_vec()), hist);
    let (prompt, text) = match app.focus {
        Focus::SavePath => ("save as: ", app.save_input.as_str()),
        _ => ("> ", app.input.as_str()),
    };
    let room = (input.width as usize).saturating_sub(prompt.chars().count() + 1);
    let n = text.chars().count();
    let shown: String = text.chars().skip(n.saturating_sub(room)).collect();
    let cursor_x = input.x + (prompt.chars().count() + shown.chars().count()) as u16;
    let style = if focused { Style::new() } else { theme.dim() };
    f.render_widget(
        Paragraph::new(Line::from(vec![
            Span::styled(prompt, theme.accent()),
            Span::styled(shown, style),
        ])),
        input,
    );
    if focused {
        f.set_cursor_position(Position::new(cursor_x, input.y));
    }
}
