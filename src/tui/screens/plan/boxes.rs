//! The picture of a scene without real geometry ([`crate::picture::has_real_geometry`]):
//! a box per receptacle holding its objects, sized to its contents
//! ([`crate::picture::grid`]), in the scene's order.

use crate::picture::grid;
use crate::tui::model::PlanView;
use crate::tui::text::truncate;
use crate::tui::theme::Theme;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph};

/// Scenes without real geometry: a box per receptacle holding its objects, in the
/// scene's order; boxes get shorter (the selected object always kept) when they do not
/// all fit, and become one line per receptacle when even that is not enough.
pub fn draw(f: &mut Frame, area: Rect, view: &PlanView, selected: usize, theme: Theme) {
    let m = view.receptacles.len();
    let contents: Vec<Vec<usize>> = (0..m)
        .map(|r| {
            (0..view.objects.len())
                .filter(|&i| view.placement.get(i) == Some(&r))
                .collect()
        })
        .collect();
    let sizes: Vec<(f64, f64)> = (0..m)
        .map(|r| {
            let lines: Vec<usize> = contents[r]
                .iter()
                .map(|&i| view.objects[i].chars().count())
                .collect();
            grid::content_box(view.receptacles[r].chars().count(), &lines)
        })
        .collect();
    let (w, h) = (f64::from(area.width), f64::from(area.height));
    let tallest = sizes.iter().map(|s| s.1).fold(3.0, f64::max) as u16;
    let layout = (3..=tallest).rev().find_map(|cap| {
        let capped: Vec<(f64, f64)> = sizes
            .iter()
            .map(|&(bw, bh)| (bw, bh.min(f64::from(cap))))
            .collect();
        let (rects, total) = grid::shelf(&capped, w, 0.0);
        (total <= h).then_some(rects)
    });
    let sel_r = view.placement.get(selected).copied();
    let style_of = |i: usize| {
        if i == selected {
            theme.selected()
        } else if view.moved.contains(&i) {
            theme.moved()
        } else {
            Style::new()
        }
    };
    let Some(rects) = layout else {
        // One line per receptacle, scrolled so the selected object's is on show.
        let first = sel_r.map_or(0, |r| (r + 1).saturating_sub(area.height as usize));
        let lines: Vec<Line> = (first..m)
            .map(|r| {
                let mut spans = vec![Span::styled(
                    format!("{}: ", view.receptacles[r]),
                    theme.accent(),
                )];
                // The selected object first, so a line cut at the edge still shows it.
                let mut objs = contents[r].clone();
                objs.sort_by_key(|&i| i != selected);
                for (k, &i) in objs.iter().enumerate() {
                    if k > 0 {
                        spans.push(Span::raw(", "));
                    }
                    spans.push(Span::styled(view.objects[i].clone(), style_of(i)));
                }
                Line::from(spans)
            })
            .collect();
        f.render_widget(Paragraph::new(lines), area);
        return;
    };
    for (r, b) in rects.iter().enumerate() {
        let rect = Rect::new(
            area.x + b.x0 as u16,
            area.y + b.y0 as u16,
            (b.width() as u16).min(area.width),
            b.height() as u16,
        );
        let inner_w = rect.width.saturating_sub(2) as usize;
        let rows = rect.height.saturating_sub(2) as usize;
        let objs = &contents[r];
        // The objects on show: all of them, or the first few and "+n" — with the
        // selected object always among those shown.
        let mut shown: Vec<usize> = if objs.len() <= rows {
            objs.clone()
        } else {
            objs.iter().take(rows.saturating_sub(1)).copied().collect()
        };
        if objs.contains(&selected) && !shown.contains(&selected) {
            shown.pop();
            shown.push(selected);
        }
        let mut lines: Vec<Line> = shown
            .iter()
            .map(|&i| {
                Line::from(Span::styled(
                    truncate(&view.objects[i], inner_w),
                    style_of(i),
                ))
            })
            .collect();
        if objs.len() > shown.len() {
            lines.push(Line::from(Span::styled(
                format!("+{} more", objs.len() - shown.len()),
                theme.dim(),
            )));
        }
        if objs.is_empty() {
            lines.push(Line::from(Span::styled("—", theme.dim())));
        }
        let border = if Some(r) == sel_r {
            theme.focused_border()
        } else {
            theme.dim()
        };
        f.render_widget(
            Paragraph::new(lines).block(
                Block::default()
                    .borders(Borders::ALL)
                    .border_style(border)
                    .title(Span::styled(
                        truncate(&view.receptacles[r], inner_w),
                        theme.accent(),
                    )),
            ),
            rect,
        );
    }
}
