//! The room on the plan screen, drawn from the scene's geometry ([`Picture`]) with
//! ratatui's [`Canvas`] (Braille dots): the *floor plan* (from above, the back wall at
//! the top) or the *side view* (x against height, with the comfortable reach band
//! shaded `·`). Each receptacle is drawn at its real extent (every surface in the floor
//! plan; its body, shelves as lines, in the side view) and labelled; each object is a
//! mark at its planned position: `•`, a digit when several share a character cell, `*`
//! when it moved in the last replan (a line and an arrow lead from `∘`, where it was)
//! and `◉` for the selected object, whose name is always shown. The selected object's
//! receptacle is drawn twice as thick; its runner-up is a dashed outline labelled with
//! how much lower R would be there. Without colour (`NO_COLOR`) the same marks and
//! line styles carry the meaning; colour only adds to them.
//!
//! The canvas maps the picture's bounds onto the area the way ratatui does (a dot at
//! `round((x − x0)·(2·cols − 1)/w)`, `round((top − y)·(4·rows − 1)/h)`; a character
//! cell holds 2 × 4 dots); marks and labels are written on the same cells afterwards.
//! Scenes without real geometry get a grid of boxes instead (`super::boxes`).

use crate::picture::labels::{self, Metrics, Prefer, Request};
use crate::picture::{Bounds, Geometry, Picture};
use crate::tui::model::PlanView;
use crate::tui::theme::Theme;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::{self, Canvas, Painter, Shape};

/// Which picture the plan screen shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PictureView {
    /// From above.
    Floor,
    /// From the front: x against height.
    Side,
}

impl PictureView {
    pub fn toggled(self) -> PictureView {
        match self {
            PictureView::Floor => PictureView::Side,
            PictureView::Side => PictureView::Floor,
        }
    }
    /// How the help bar names it.
    pub fn name(self) -> &'static str {
        match self {
            PictureView::Floor => "floor plan",
            PictureView::Side => "side view",
        }
    }
}

/// Room coordinates → character cells of an area (as the canvas maps them).
#[derive(Debug, Clone, Copy)]
struct CellMap {
    b: Bounds,
    cols: u16,
    rows: u16,
}

impl CellMap {
    fn dots(&self) -> (f64, f64) {
        (
            f64::from(self.cols) * 2.0 - 1.0,
            f64::from(self.rows) * 4.0 - 1.0,
        )
    }
    /// The cell (column, row from the top) of a point; points outside are clamped.
    fn cell(&self, x: f64, y: f64) -> (u16, u16) {
        let (dx, dy) = self.dots();
        let w = self.b.width().max(1e-9);
        let h = self.b.height().max(1e-9);
        let px = ((x - self.b.x0) * dx / w).round().clamp(0.0, dx) as u16 / 2;
        let py = ((self.b.y1 - y) * dy / h).round().clamp(0.0, dy) as u16 / 4;
        (px.min(self.cols - 1), py.min(self.rows - 1))
    }
    /// The cells a room rectangle covers, as a cell-frame rectangle (y down).
    fn cells(&self, r: &Bounds) -> Bounds {
        let (x0, y0) = self.cell(r.x0, r.y1);
        let (x1, y1) = self.cell(r.x1, r.y0);
        Bounds::new(
            f64::from(x0),
            f64::from(y0),
            f64::from(x1) + 1.0,
            f64::from(y1) + 1.0,
        )
    }
    /// The size of one dot, in metres (x, y).
    fn dot_size(&self) -> (f64, f64) {
        let (dx, dy) = self.dots();
        (self.b.width() / dx, self.b.height() / dy)
    }
}

/// A rectangle outline drawn in dashes (2 dots on, 2 off).
struct Dashed {
    b: Bounds,
    color: Color,
}

impl Shape for Dashed {
    fn draw(&self, painter: &mut Painter) {
        let (Some((x0, y1)), Some((x1, y0))) = (
            painter.get_point(self.b.x0, self.b.y0),
            painter.get_point(self.b.x1, self.b.y1),
        ) else {
            return;
        };
        let mut k = 0usize;
        let mut dot = |p: &mut Painter, x: usize, y: usize| {
            if k % 4 < 2 {
                p.paint(x, y, self.color);
            }
            k += 1;
        };
        for x in x0..=x1 {
            dot(painter, x, y0);
        }
        for y in y0..=y1 {
            dot(painter, x1, y);
        }
        for x in (x0..=x1).rev() {
            dot(painter, x, y1);
        }
        for y in (y0..=y1).rev() {
            dot(painter, x0, y);
        }
    }
}

/// What the canvas draws, in order (later shapes win a shared cell's colour).
enum Stroke {
    Rect(Bounds, Color),
    Dashed(Bounds, Color),
    Line(f64, f64, f64, f64, Color),
}

/// Who the highlights are for: the selected object, its receptacle, its runner-up.
struct Focus {
    object: Option<usize>,
    receptacle: Option<usize>,
    runner_up: Option<(usize, f64)>,
}

fn focus(view: &PlanView, selected: usize) -> Focus {
    let e = view.explanations.get(selected);
    Focus {
        object: (selected < view.objects.len()).then_some(selected),
        receptacle: view.placement.get(selected).copied(),
        runner_up: e.and_then(|e| e.runner_up.as_ref().map(|a| (a.receptacle, e.margin))),
    }
}

/// Draw the picture of `view` in `area`.
pub fn draw(
    f: &mut Frame,
    area: Rect,
    view: &PlanView,
    selected: usize,
    mode: PictureView,
    theme: Theme,
) {
    if area.width < 4 || area.height < 2 {
        return;
    }
    match view.picture.geometry {
        Geometry::Metric => metric(f, area, view, selected, mode, theme),
        Geometry::Abstract => super::boxes::draw(f, area, view, selected, theme),
    }
}

/// Where an object's mark goes: its placement point (floor plan), or the middle of its
/// height on its surface (side view).
fn mark_point(mode: PictureView, p: [f64; 3], size: [f64; 3]) -> (f64, f64) {
    match mode {
        PictureView::Floor => (p[0], p[1]),
        PictureView::Side => (p[0], p[2] + size[2] / 2.0),
    }
}

/// The rectangle a label of receptacle `r` is placed against: its largest surface
/// (floor plan) or its body (side view).
fn anchor(pic: &Picture, r: usize, mode: PictureView) -> Bounds {
    let shape = &pic.receptacles[r];
    match mode {
        PictureView::Side => shape.side,
        PictureView::Floor => shape
            .surfaces
            .iter()
            .map(|s| s.rect)
            .max_by(|a, b| (a.width() * a.height()).total_cmp(&(b.width() * b.height())))
            .unwrap_or(shape.footprint),
    }
}

fn strokes(
    pic: &Picture,
    fo: &Focus,
    mode: PictureView,
    map: &CellMap,
    theme: Theme,
) -> Vec<Stroke> {
    let mut out = Vec::new();
    let (ddx, ddy) = map.dot_size();
    let plain = theme.ink(Color::Blue);
    let outline = |r: usize, color: Color, out: &mut Vec<Stroke>, thick: bool| {
        let shape = &pic.receptacles[r];
        let rects: Vec<Bounds> = match mode {
            PictureView::Floor => shape.surfaces.iter().map(|s| s.rect).collect(),
            // The space above each surface, up to its clearance (the surface itself is
            // a line, below).
            PictureView::Side => shape
                .surfaces
                .iter()
                .filter(|s| s.clearance.is_some())
                .map(|s| s.side())
                .collect(),
        };
        for b in rects {
            out.push(Stroke::Rect(b, color));
            if thick && b.width() > 3.0 * ddx && b.height() > 3.0 * ddy {
                let inner = Bounds::new(b.x0 + ddx, b.y0 + ddy, b.x1 - ddx, b.y1 - ddy);
                out.push(Stroke::Rect(inner, color));
            }
        }
        if mode == PictureView::Side {
            for s in &shape.surfaces {
                out.push(Stroke::Line(s.rect.x0, s.z, s.rect.x1, s.z, color));
            }
        }
    };
    let special = |r: usize| Some(r) == fo.receptacle || fo.runner_up.map(|u| u.0) == Some(r);
    for r in (0..pic.receptacles.len()).filter(|&r| !special(r)) {
        outline(r, plain, &mut out, false);
    }
    if let Some((r, _)) = fo.runner_up {
        let b = match mode {
            PictureView::Floor => pic.receptacles[r].footprint,
            PictureView::Side => pic.receptacles[r].side,
        };
        out.push(Stroke::Dashed(b, theme.ink(Color::Magenta)));
    }
    if let Some(r) = fo.receptacle {
        outline(r, theme.ink(Color::Cyan), &mut out, true);
    }
    for m in &pic.objects {
        if let Some(from) = m.from {
            let (x1, y1) = mark_point(mode, from, m.size);
            let (x2, y2) = mark_point(mode, m.position, m.size);
            out.push(Stroke::Line(x1, y1, x2, y2, theme.ink(Color::Yellow)));
        }
    }
    out
}

fn paint(ctx: &mut canvas::Context, strokes: &[Stroke]) {
    for s in strokes {
        match *s {
            Stroke::Rect(b, color) => ctx.draw(&canvas::Rectangle {
                x: b.x0,
                y: b.y0,
                width: b.width(),
                height: b.height(),
                color,
            }),
            Stroke::Dashed(b, color) => ctx.draw(&Dashed { b, color }),
            Stroke::Line(x1, y1, x2, y2, color) => ctx.draw(&canvas::Line {
                x1,
                y1,
                x2,
                y2,
                color,
            }),
        }
    }
}

/// The arrow glyph for travelling from `a` to `b` (cells, y down).
fn arrow(a: (i32, i32), b: (i32, i32)) -> (char, (i32, i32)) {
    let (dx, dy) = ((b.0 - a.0).signum(), (b.1 - a.1).signum());
    // Only diagonal when both directions are substantial.
    let (ax, ay) = ((b.0 - a.0).abs(), (b.1 - a.1).abs());
    let dx = if ay > 2 * ax { 0 } else { dx };
    let dy = if ax > 2 * ay { 0 } else { dy };
    let c = match (dx, dy) {
        (1, 0) => '→',
        (-1, 0) => '←',
        (0, -1) => '↑',
        (0, 1) => '↓',
        (1, -1) => '↗',
        (-1, -1) => '↖',
        (1, 1) => '↘',
        _ => '↙',
    };
    (c, (b.0 - dx, b.1 - dy))
}

/// The cells inside a rectangle's outline, when it has an inside (3 × 3 cells or more).
fn interior(b: Bounds) -> Bounds {
    if b.width() >= 3.0 && b.height() >= 3.0 {
        Bounds::new(b.x0 + 1.0, b.y0 + 1.0, b.x1 - 1.0, b.y1 - 1.0)
    } else {
        b
    }
}

/// One cell's content, written after the canvas.
struct Glyph {
    at: (u16, u16),
    text: String,
    style: Style,
}

fn metric(
    f: &mut Frame,
    area: Rect,
    view: &PlanView,
    selected: usize,
    mode: PictureView,
    theme: Theme,
) {
    let pic = &view.picture;
    let fo = focus(view, selected);
    let b = match mode {
        PictureView::Floor => pic.floor,
        PictureView::Side => pic.side,
    };
    let map = CellMap {
        b,
        cols: area.width,
        rows: area.height,
    };
    let strokes = strokes(pic, &fo, mode, &map, theme);
    f.render_widget(
        Canvas::default()
            .marker(Marker::Braille)
            .x_bounds([b.x0, b.x1])
            .y_bounds([b.y0, b.y1])
            .paint(|ctx| paint(ctx, &strokes)),
        area,
    );
    let mut band_rows = None;
    if mode == PictureView::Side {
        let [lo, hi] = pic.reach;
        let (_, top) = map.cell(b.x0, hi);
        let (_, bottom) = map.cell(b.x0, lo);
        band_rows = Some((top, bottom));
    }
    // Where the canvas drew: labels would rather not cover it.
    let ink: Vec<bool> = {
        let buf = f.buffer_mut();
        (0..area.height)
            .flat_map(|y| (0..area.width).map(move |x| (x, y)))
            .map(|(x, y)| buf[(area.x + x, area.y + y)].symbol() != " ")
            .collect()
    };
    if let Some((top, bottom)) = band_rows {
        // A light texture: a dot in every fourth column of the band's empty cells.
        let buf = f.buffer_mut();
        let style = Style::new().patch(theme.dim()).fg(theme.ink(Color::Green));
        for y in top..=bottom {
            for x in (0..area.width).filter(|x| (x + y) % 4 == 0) {
                let cell = &mut buf[(area.x + x, area.y + y)];
                if cell.symbol() == " " {
                    cell.set_symbol("·").set_style(style);
                }
            }
        }
    }
    // Marks: where everything is, then where moved things were and their arrows.
    let mut counts = std::collections::BTreeMap::<(u16, u16), Vec<usize>>::new();
    for m in &pic.objects {
        let (x, y) = mark_point(mode, m.position, m.size);
        counts.entry(map.cell(x, y)).or_default().push(m.object);
    }
    let mut glyphs: Vec<Glyph> = Vec::new();
    for (&at, objs) in &counts {
        let moved = objs
            .iter()
            .any(|&i| pic.object(i).is_some_and(|m| m.from.is_some()));
        let (text, style) = if fo.object.is_some_and(|s| objs.contains(&s)) {
            ("◉".to_string(), theme.selected())
        } else if objs.len() > 1 {
            (objs.len().min(9).to_string(), Style::new())
        } else if moved {
            ("*".to_string(), theme.moved())
        } else {
            ("•".to_string(), Style::new())
        };
        glyphs.push(Glyph { at, text, style });
    }
    for m in &pic.objects {
        let Some(from) = m.from else { continue };
        let (fx, fy) = mark_point(mode, from, m.size);
        let (tx, ty) = mark_point(mode, m.position, m.size);
        let a = map.cell(fx, fy);
        let to = map.cell(tx, ty);
        if !counts.contains_key(&a) {
            glyphs.push(Glyph {
                at: a,
                text: "∘".into(),
                style: theme.moved(),
            });
        }
        let (head, at) = arrow(
            (i32::from(a.0), i32::from(a.1)),
            (i32::from(to.0), i32::from(to.1)),
        );
        if at != (i32::from(a.0), i32::from(a.1))
            && let (Ok(x), Ok(y)) = (u16::try_from(at.0), u16::try_from(at.1))
            && x < area.width
            && y < area.height
            && !counts.contains_key(&(x, y))
        {
            glyphs.push(Glyph {
                at: (x, y),
                text: head.to_string(),
                style: theme.moved(),
            });
        }
    }
    // Labels, most important first: the selected object, its receptacle, the runner-up,
    // the other receptacles (smallest first: they have the fewest places), the reach
    // band. Other objects are marks only (the list names them; selecting one names it
    // here).
    let cell_of = |g: &Glyph| {
        Bounds::new(
            f64::from(g.at.0),
            f64::from(g.at.1),
            f64::from(g.at.0) + 1.0,
            f64::from(g.at.1) + 1.0,
        )
    };
    let obstacles: Vec<Bounds> = glyphs.iter().map(cell_of).collect();
    let mut requests: Vec<(Request, Style)> = Vec::new();
    let object_request = |i: usize, reach: f64| {
        pic.object(i).map(|m| {
            let (x, y) = mark_point(mode, m.position, m.size);
            let (cx, cy) = map.cell(x, y);
            Request {
                forms: labels::abbreviations(&view.objects[i], 3),
                anchor: Bounds::new(
                    f64::from(cx),
                    f64::from(cy),
                    f64::from(cx) + 1.0,
                    f64::from(cy) + 1.0,
                ),
                prefer: Prefer::Beside,
                reach,
            }
        })
    };
    if let Some(r) = fo.object.and_then(|i| object_request(i, 4.0)) {
        requests.push((r, theme.selected()));
    }
    let receptacle_request = |r: usize, suffix: &str| Request {
        forms: labels::abbreviations(&view.receptacles[r], 3)
            .into_iter()
            .map(|s| format!("{s}{suffix}"))
            .chain((!suffix.is_empty()).then(|| suffix.trim().to_string()))
            .collect(),
        anchor: interior(map.cells(&anchor(pic, r, mode))),
        prefer: Prefer::Inside,
        reach: 2.0,
    };
    if let Some(r) = fo.receptacle {
        requests.push((receptacle_request(r, ""), theme.accent()));
    }
    if let Some((r, margin)) = fo.runner_up {
        requests.push((
            receptacle_request(r, &format!(" R−{margin:.3}")),
            theme.runner_up(),
        ));
    }
    let mut rest: Vec<usize> = (0..pic.receptacles.len())
        .filter(|&r| Some(r) != fo.receptacle && fo.runner_up.map(|u| u.0) != Some(r))
        .collect();
    rest.sort_by(|&a, &b| {
        let area = |r: usize| {
            let c = map.cells(&anchor(pic, r, mode));
            c.width() * c.height()
        };
        area(a).total_cmp(&area(b))
    });
    for r in rest {
        requests.push((receptacle_request(r, ""), theme.label()));
    }
    if let Some((top, bottom)) = band_rows {
        let [lo, hi] = pic.reach;
        requests.push((
            Request {
                forms: vec![
                    format!("comfortable reach {lo:.2}–{hi:.2} m"),
                    format!("reach {lo:.2}–{hi:.2} m"),
                    "reach".into(),
                ],
                anchor: Bounds::new(
                    0.0,
                    f64::from(top),
                    f64::from(area.width),
                    f64::from(bottom) + 1.0,
                ),
                prefer: Prefer::Inside,
                reach: 0.0,
            },
            theme.dim(),
        ));
    }
    let (reqs, styles): (Vec<Request>, Vec<Style>) = requests.into_iter().unzip();
    let cells = Bounds::new(0.0, 0.0, f64::from(area.width), f64::from(area.height));
    let width = usize::from(area.width);
    let covered = |b: &Bounds| {
        let (x0, x1) = (b.x0.max(0.0) as usize, (b.x1.max(0.0) as usize).min(width));
        let y = b.y0.max(0.0) as usize;
        (x0..x1)
            .filter(|&x| ink.get(y * width + x) == Some(&true))
            .count() as f64
            * 0.15
    };
    let placed = labels::place(&reqs, &obstacles, cells, Metrics::CELLS, &covered);
    let buf = f.buffer_mut();
    for (p, style) in placed.iter().zip(styles) {
        if let Some(p) = p {
            buf.set_string(
                area.x + p.at.x0 as u16,
                area.y + p.at.y0 as u16,
                &p.text,
                style,
            );
        }
    }
    for g in glyphs {
        buf.set_string(area.x + g.at.0, area.y + g.at.1, &g.text, g.style);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_follow_the_canvas_rounding() {
        let map = CellMap {
            b: Bounds::new(0.0, 0.0, 4.0, 2.0),
            cols: 40,
            rows: 10,
        };
        assert_eq!(map.cell(0.0, 2.0), (0, 0));
        assert_eq!(map.cell(4.0, 0.0), (39, 9));
        assert_eq!(map.cell(2.0, 1.0), (20, 5));
        // Outside: clamped to the edge.
        assert_eq!(map.cell(-1.0, 5.0), (0, 0));
        let c = map.cells(&Bounds::new(1.0, 0.5, 2.0, 1.5));
        assert_eq!((c.x0, c.y0, c.x1, c.y1), (10.0, 2.0, 21.0, 8.0));
    }

    #[test]
    fn arrows_point_the_way_things_moved() {
        assert_eq!(arrow((0, 0), (5, 0)), ('→', (4, 0)));
        assert_eq!(arrow((5, 5), (5, 1)), ('↑', (5, 2)));
        assert_eq!(arrow((0, 0), (4, 3)), ('↘', (3, 2)));
    }
}
