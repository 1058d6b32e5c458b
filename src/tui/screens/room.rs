//! The room sketch: receptacles as labelled boxes holding their objects, laid out by
//! where they are in the room (x to the right, larger y — the back wall — at the top),
//! scaled into the area. When boxes of a useful size would overlap, a compact grid in
//! the same reading order is used; when even that does not fit, one line per receptacle.

use crate::tui::app::App;
use crate::tui::ui::{Theme, truncate};
use crate::tui::worker::PlanView;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph};

/// Smallest box: a border and one line of contents.
const MIN_BOX_W: u16 = 12;
const MIN_BOX_H: u16 = 3;

/// How the boxes were laid out.
#[derive(Debug, Clone, PartialEq)]
pub enum Layout {
    /// Boxes at their scaled room positions (receptacle, rect).
    Scaled(Vec<(usize, Rect)>),
    /// A grid in reading order (back wall first, left to right).
    Grid(Vec<(usize, Rect)>),
    /// One line per receptacle, in reading order.
    Lines(Vec<usize>),
}

/// Reading order: by y descending (in 0.5 m bands), then x.
fn reading_order(view: &PlanView) -> Vec<usize> {
    let mut order: Vec<usize> = (0..view.receptacles.len()).collect();
    order.sort_by(|&a, &b| {
        let (xa, ya) = view.receptacle_xy[a];
        let (xb, yb) = view.receptacle_xy[b];
        let (ba, bb) = ((ya / 0.5).round() as i64, (yb / 0.5).round() as i64);
        bb.cmp(&ba).then(xa.total_cmp(&xb))
    });
    order
}

fn contents(view: &PlanView, r: usize) -> Vec<usize> {
    (0..view.objects.len())
        .filter(|&i| view.placement[i] == r)
        .collect()
}

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height
}

/// Lay the receptacles out in `area`.
pub fn layout(view: &PlanView, area: Rect) -> Layout {
    let m = view.receptacles.len();
    if m == 0 {
        return Layout::Lines(Vec::new());
    }
    if let Some(boxes) = scaled(view, area) {
        return Layout::Scaled(boxes);
    }
    let order = reading_order(view);
    for cols in 1..=m as u16 {
        let rows = (m as u16).div_ceil(cols);
        let (bw, bh) = (area.width / cols, area.height / rows);
        if bw >= MIN_BOX_W && bh >= MIN_BOX_H {
            let boxes = order
                .iter()
                .enumerate()
                .map(|(k, &r)| {
                    let (c, row) = (k as u16 % cols, k as u16 / cols);
                    (r, Rect::new(area.x + c * bw, area.y + row * bh, bw, bh))
                })
                .collect();
            return Layout::Grid(boxes);
        }
    }
    Layout::Lines(order)
}

/// Boxes at scaled positions, each big enough for its name and contents; None if any
/// two would overlap or a box would not fit.
fn scaled(view: &PlanView, area: Rect) -> Option<Vec<(usize, Rect)>> {
    let m = view.receptacles.len();
    let sizes: Vec<(u16, u16)> = (0..m)
        .map(|r| {
            let objs = contents(view, r);
            let longest = objs
                .iter()
                .map(|&i| view.objects[i].chars().count())
                .chain([view.receptacles[r].chars().count()])
                .max()
                .unwrap_or(0);
            let w = (longest as u16 + 2).clamp(MIN_BOX_W, 20);
            let h = objs.len().max(1) as u16 + 2;
            (w, h)
        })
        .collect();
    let (xs, ys): (Vec<f64>, Vec<f64>) = view.receptacle_xy.iter().copied().unzip();
    let (x0, x1) = (
        xs.iter().copied().fold(f64::INFINITY, f64::min),
        xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let (y0, y1) = (
        ys.iter().copied().fold(f64::INFINITY, f64::min),
        ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let mut boxes: Vec<(usize, Rect)> = Vec::with_capacity(m);
    for (r, &(w, h)) in sizes.iter().enumerate() {
        if w > area.width || h > area.height {
            return None;
        }
        let (x, y) = view.receptacle_xy[r];
        let fx = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.5 };
        let fy = if y1 > y0 { (y1 - y) / (y1 - y0) } else { 0.5 };
        let bx = area.x + (fx * f64::from(area.width - w)).round() as u16;
        let by = area.y + (fy * f64::from(area.height - h)).round() as u16;
        let rect = Rect::new(bx, by, w, h);
        if boxes.iter().any(|(_, b)| overlaps(b, &rect)) {
            return None;
        }
        boxes.push((r, rect));
    }
    Some(boxes)
}

fn object_style(app: &App, view: &PlanView, i: usize, theme: Theme) -> Style {
    if i == app.selected {
        theme.selected()
    } else if view.moved.contains(&i) {
        theme.moved()
    } else {
        Style::new()
    }
}

/// Draw the sketch.
pub fn draw(f: &mut Frame, area: Rect, app: &App, view: &PlanView, theme: Theme) {
    let selected_r = view.placement.get(app.selected).copied();
    match layout(view, area) {
        Layout::Scaled(boxes) | Layout::Grid(boxes) => {
            for (r, rect) in boxes {
                let objs = contents(view, r);
                let (w, h) = (
                    rect.width.saturating_sub(2) as usize,
                    rect.height.saturating_sub(2) as usize,
                );
                // One object per line; when they do not all fit, the last line says how
                // many more there are ("cracker box +2").
                let mut lines: Vec<Line> = Vec::new();
                for (k, &i) in objs.iter().enumerate() {
                    let left = objs.len() - k;
                    if lines.len() + 1 == h && left > 1 {
                        let more = format!(" +{}", left - 1);
                        let name = truncate(&view.objects[i], w.saturating_sub(more.len()));
                        lines.push(Line::from(vec![
                            Span::styled(name, object_style(app, view, i, theme)),
                            Span::styled(more, theme.dim()),
                        ]));
                        break;
                    }
                    lines.push(Line::from(Span::styled(
                        truncate(&view.objects[i], w),
                        object_style(app, view, i, theme),
                    )));
                }
                if objs.is_empty() {
                    lines.push(Line::from(Span::styled("—", theme.dim())));
                }
                let border = if Some(r) == selected_r {
                    theme.focused_border()
                } else {
                    theme.dim()
                };
                let title = truncate(&view.receptacles[r], w);
                f.render_widget(
                    Paragraph::new(lines).block(
                        Block::default()
                            .borders(Borders::ALL)
                            .border_style(border)
                            .title(Span::styled(title, theme.accent())),
                    ),
                    rect,
                );
            }
        }
        Layout::Lines(order) => {
            let lines: Vec<Line> = order
                .iter()
                .map(|&r| {
                    let mut spans = vec![Span::styled(
                        format!("{}: ", view.receptacles[r]),
                        theme.accent(),
                    )];
                    for (k, i) in contents(view, r).into_iter().enumerate() {
                        if k > 0 {
                            spans.push(Span::raw(", "));
                        }
                        spans.push(Span::styled(
                            view.objects[i].clone(),
                            object_style(app, view, i, theme),
                        ));
                    }
                    Line::from(spans)
                })
                .collect();
            f.render_widget(Paragraph::new(lines), area);
        }
    }
}
