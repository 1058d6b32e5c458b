//! Drawing the plan screen: a status line (the progress gauge while planning; else the
//! reward, or the weights before → after a change), the picture beside the scrolling
//! placement list, the "Why …" panel and the chat.
//!
//! Layout: on a tall terminal (a body of 30 lines or more) the explanation and the chat
//! are both on show under the picture. On a short one (80×24) the list is as tall as the
//! placements need, and the pane below it is the explanation while the list has the keys
//! and the chat while the chat has them (its latest line shows on the explanation's
//! bottom border). The explanation is wrapped in full and scrolls (PgUp/PgDn) when it
//! is longer than its pane.

use super::picture::{self, PictureView};
use super::state::{Focus, PlanScreen, Who};
use crate::constructs::{Construct, Weights};
use crate::tui::model::PlanView;
use crate::tui::screens::component::Context;
use crate::tui::text::{truncate, wrap};
use crate::tui::theme::Theme;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Margin, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{
    Block, Borders, Gauge, List, ListItem, ListState, Paragraph, Scrollbar, ScrollbarOrientation,
    ScrollbarState,
};

/// A body at least this tall shows the explanation and the chat together.
const TALL: u16 = 30;

/// Where the parts of the plan screen go.
struct Areas {
    status: Rect,
    picture: Rect,
    list: Rect,
    why: Option<Rect>,
    chat: Option<Rect>,
}

fn areas(area: Rect, n_objects: usize, focus: Focus, why_lines: usize) -> Areas {
    let [status, rest] = Layout::vertical([Constraint::Length(1), Constraint::Min(0)]).areas(area);
    let h = rest.height;
    let (top_h, why_h, chat_h) = if area.height >= TALL {
        let mut why_h = (why_lines as u16 + 2).clamp(5, 12);
        let mut chat_h = (h / 4).max(8);
        let min_top = 12.min(h);
        while why_h + chat_h + min_top > h && chat_h > 6 {
            chat_h -= 1;
        }
        while why_h + chat_h + min_top > h && why_h > 5 {
            why_h -= 1;
        }
        (h.saturating_sub(why_h + chat_h), why_h, chat_h)
    } else {
        let want = n_objects as u16 + 2;
        let top = want.min(h.saturating_sub(7)).max(8.min(h));
        let bottom = h - top;
        match focus {
            Focus::List => (top, bottom, 0),
            Focus::Chat | Focus::SavePath => (top, 0, bottom),
        }
    };
    let [top, why, chat] = Layout::vertical([
        Constraint::Length(top_h),
        Constraint::Length(why_h),
        Constraint::Length(chat_h),
    ])
    .areas(rest);
    let list_w = (top.width * 42 / 100)
        .clamp(28, 44)
        .min(top.width.saturating_sub(16));
    let [picture, list] =
        Layout::horizontal([Constraint::Min(10), Constraint::Length(list_w)]).areas(top);
    Areas {
        status,
        picture,
        list,
        why: (why_h > 0).then_some(why),
        chat: (chat_h > 0).then_some(chat),
    }
}

pub(super) fn draw(s: &PlanScreen, f: &mut Frame, area: Rect, cx: &Context) {
    let theme = cx.theme;
    let Some(view) = &s.plan else {
        draw_waiting(s, f, area, theme);
        return;
    };
    let why = why_text(
        view,
        s.selected,
        area.width.saturating_sub(2) as usize,
        theme,
    );
    let a = areas(area, view.objects.len(), s.focus, why.lines.len());
    draw_status(s, f, a.status, view, theme);
    draw_picture(s, f, a.picture, view, theme);
    draw_list(s, f, a.list, view, theme);
    if let Some(r) = a.why {
        draw_why(s, f, r, why, a.chat.is_none(), theme);
    }
    if let Some(r) = a.chat {
        draw_chat(s, f, r, theme);
    }
}

fn gauge(s: &PlanScreen, theme: Theme) -> Gauge<'static> {
    let ratio = s.progress.map_or(0.0, |p| p.fraction.clamp(0.0, 1.0));
    let label = match s.progress {
        Some(p) => format!(
            "planning… {:>3.0}%  {} iterations  best R {:.4}",
            p.fraction * 100.0,
            p.iterations,
            p.best_reward
        ),
        None => "working…".into(),
    };
    Gauge::default()
        .gauge_style(theme.accent())
        .ratio(ratio)
        .label(label)
}

fn draw_waiting(s: &PlanScreen, f: &mut Frame, area: Rect, theme: Theme) {
    let [msg, g, chat] = Layout::vertical([
        Constraint::Length(2),
        Constraint::Length(1),
        Constraint::Min(3),
    ])
    .areas(area);
    let scene = s.scene.as_deref().unwrap_or("the room");
    f.render_widget(
        Paragraph::new(Span::styled(format!("Planning {scene}…"), theme.accent())),
        msg,
    );
    if s.busy() {
        f.render_widget(gauge(s, theme), g);
    }
    draw_chat(s, f, chat, theme);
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

fn draw_status(s: &PlanScreen, f: &mut Frame, area: Rect, view: &PlanView, theme: Theme) {
    if s.busy() {
        f.render_widget(gauge(s, theme), area);
        return;
    }
    let line = match (&s.status, view.weights_before) {
        (Some(msg), _) => Line::from(Span::raw(msg.clone())),
        (None, Some(before)) => Line::from(vec![
            Span::styled("weights ", theme.moved()),
            Span::styled(weights_change(&before, &view.weights), theme.moved()),
            Span::raw(format!(
                "   {} moved   R {:.4}",
                view.moved.len(),
                view.reward
            )),
        ]),
        (None, None) => Line::from(vec![
            Span::raw(format!(
                "weights {}",
                weights_change(&view.weights, &view.weights)
            )),
            Span::raw(format!("   R {:.4}", view.reward)),
            Span::styled(format!("   {}", view.planner), theme.dim()),
        ]),
    };
    f.render_widget(Paragraph::new(line), area);
}

fn draw_picture(s: &PlanScreen, f: &mut Frame, area: Rect, view: &PlanView, theme: Theme) {
    let other = s.view.toggled().name();
    let title = match s.view {
        PictureView::Floor => format!(" Floor plan · v {other} "),
        PictureView::Side => format!(" Side view · v {other} "),
    };
    let block = Block::default()
        .borders(Borders::TOP)
        .border_style(theme.dim())
        .title(Span::styled(
            truncate(&title, area.width.saturating_sub(2) as usize),
            theme.accent(),
        ));
    let inner = block.inner(area);
    f.render_widget(block, area);
    picture::draw(f, inner, view, s.selected, s.view, theme);
}

fn draw_list(s: &PlanScreen, f: &mut Frame, area: Rect, view: &PlanView, theme: Theme) {
    let n = view.objects.len();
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
    let items: Vec<ListItem> = (0..n)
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
            let r = view.placement.get(i).copied().unwrap_or(0);
            let rec = view.receptacles.get(r).map_or("", String::as_str);
            ListItem::new(Line::from(vec![
                Span::styled(mark, style),
                Span::styled(
                    format!("{:<obj_w$} ", truncate(&view.objects[i], obj_w)),
                    style,
                ),
                Span::styled(truncate(rec, rec_w), theme.dim()),
            ]))
        })
        .collect();
    let selected = s.selected.min(n.saturating_sub(1));
    let mut state = ListState::default()
        .with_offset(s.list_offset.get())
        .with_selected(Some(selected));
    let border = if s.focus == Focus::List {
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
    s.list_offset.set(state.offset());
    let rows = area.height.saturating_sub(2) as usize;
    if n > rows {
        let mut bar = ScrollbarState::new(n.saturating_sub(rows)).position(state.offset());
        f.render_stateful_widget(
            Scrollbar::new(ScrollbarOrientation::VerticalRight)
                .begin_symbol(Some("↑"))
                .end_symbol(Some("↓")),
            area.inner(Margin::new(0, 1)),
            &mut bar,
        );
    }
}

/// The "Why …" panel's title and lines: the explanation first, then the numbers.
struct WhyText {
    title: String,
    lines: Vec<Line<'static>>,
}

fn why_text(view: &PlanView, selected: usize, width: usize, theme: Theme) -> WhyText {
    let Some(e) = view.explanations.get(selected) else {
        return WhyText {
            title: " Why ".into(),
            lines: vec![Line::from("No explanation.")],
        };
    };
    let name = |v: &[String], i: usize| v.get(i).cloned().unwrap_or_default();
    let obj = name(&view.objects, e.object);
    let here = name(&view.receptacles, e.receptacle);
    let verb = if view.plural.get(e.object) == Some(&true) {
        "go"
    } else {
        "goes"
    };
    let prep = view.preposition.get(e.receptacle).copied().unwrap_or("in");
    let pinned = if e.pinned { " (pinned by you)" } else { "" };
    let mut lines: Vec<Line<'static>> = wrap(&e.text, width).into_iter().map(Line::from).collect();
    match &e.runner_up {
        Some(alt) => {
            let head = format!(
                "Why not the {}? R would be {:.4} lower there:",
                name(&view.receptacles, alt.receptacle),
                e.margin
            );
            lines.extend(
                wrap(&head, width)
                    .into_iter()
                    .map(|l| Line::from(Span::styled(l, theme.accent()))),
            );
            let parts: Vec<String> = Construct::ALL
                .iter()
                .filter(|c| e.contributions[c.index()].abs() >= 0.00005)
                .map(|c| format!("{} {:+.4}", c.key(), e.contributions[c.index()]))
                .collect();
            lines.extend(
                wrap(&parts.join(" · "), width)
                    .into_iter()
                    .map(|l| Line::from(Span::styled(l, theme.dim()))),
            );
        }
        None => lines.push(Line::from(Span::styled(
            "No other receptacle is possible for it.",
            theme.dim(),
        ))),
    }
    WhyText {
        title: format!(" Why the {obj} {verb} {prep} the {here}{pinned} "),
        lines,
    }
}

fn draw_why(s: &PlanScreen, f: &mut Frame, area: Rect, why: WhyText, peek: bool, theme: Theme) {
    let rows = area.height.saturating_sub(2) as usize;
    let max = why.lines.len().saturating_sub(rows);
    s.why_max.set(max);
    let first = s.why_scroll.min(max);
    let width = area.width.saturating_sub(4) as usize;
    let mut block = Block::default()
        .borders(Borders::ALL)
        .border_style(if s.focus == Focus::List {
            theme.focused_border()
        } else {
            Style::new()
        })
        .title(Span::styled(truncate(&why.title, width), theme.accent()));
    let more = match (first > 0, first < max) {
        (true, true) => " ↑↓ PgUp/PgDn ",
        (false, true) => " ↓ PgDn: more ",
        (true, false) => " ↑ PgUp ",
        (false, false) => "",
    };
    if !more.is_empty() {
        block = block.title_bottom(Line::from(Span::styled(more, theme.accent())).right_aligned());
    }
    if peek {
        let last = s
            .chat
            .iter()
            .rev()
            .find(|l| l.who != Who::You)
            .map_or("", |l| l.text.as_str());
        let room = width.saturating_sub(more.chars().count() + 14);
        block = block.title_bottom(Line::from(Span::styled(
            format!(" Tab chat: {} ", truncate(last, room)),
            theme.dim(),
        )));
    }
    let shown: Vec<Line> = why.lines.into_iter().skip(first).take(rows).collect();
    f.render_widget(Paragraph::new(shown).block(block), area);
}

fn draw_chat(s: &PlanScreen, f: &mut Frame, area: Rect, theme: Theme) {
    let focused = matches!(s.focus, Focus::Chat | Focus::SavePath);
    let border = if focused {
        theme.focused_border()
    } else {
        Style::new()
    };
    let title = match s.focus {
        Focus::Chat => " Chat — type, Enter sends, Esc leaves ",
        Focus::SavePath => " Save the plan (JSON and SVG picture) ",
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
    for l in &s.chat {
        let (prefix, style) = match l.who {
            Who::You => ("you: ", theme.accent()),
            Who::Whereto => ("", Style::new()),
            Who::Note => ("· ", theme.dim()),
        };
        for (k, piece) in wrap(&format!("{prefix}{}", l.text), w)
            .into_iter()
            .enumerate()
        {
            let st = if k == 0 || l.who != Who::You {
                style
            } else {
                theme.accent()
            };
            lines.push(Line::from(Span::styled(piece, st)));
        }
    }
    let h = hist.height as usize;
    let max = lines.len().saturating_sub(h);
    s.chat_max.set(max);
    let end = lines.len().saturating_sub(s.chat_scroll.min(max));
    let start = end.saturating_sub(h);
    f.render_widget(Paragraph::new(lines[start..end].to_vec()), hist);
    let (prompt, field) = match s.focus {
        Focus::SavePath => ("save as: ", &s.save_input),
        _ => ("> ", &s.input),
    };
    let pw = prompt.chars().count() as u16;
    let [p, text] = Layout::horizontal([Constraint::Length(pw), Constraint::Min(1)]).areas(input);
    f.render_widget(Paragraph::new(Span::styled(prompt, theme.accent())), p);
    f.render_widget(field.widget(), text);
    if !focused {
        f.buffer_mut().set_style(text, theme.dim());
    }
}
