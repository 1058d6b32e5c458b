//! The pieces every part of the picture is made of: its size and panels, the panel
//! transform ([`Frame`]), escaping, and the elements (rectangles, text, labels).

use crate::constructs::Weights;
use crate::explain::Explanation;
use crate::picture::labels::{self, Metrics};
use crate::picture::{Bounds, Picture, ReceptacleShape};
use crate::scene::Scene;
use std::fmt::Write as _;

/// Width of the picture (pixels).
pub const WIDTH: f64 = 1400.0;
pub(super) const MARGIN: f64 = 24.0;
pub(super) const PANEL_W: f64 = 660.0;
pub(super) const PANEL_H: f64 = 440.0;
pub(super) const PANEL_TOP: f64 = 96.0;
/// Left edge of the elevation panel.
pub(super) const SIDE_X: f64 = MARGIN + PANEL_W + 32.0;
pub(super) const FONT: f64 = 12.0;
/// Approximate advance of one character of the 12 px sans-serif text.
pub(super) const CHAR_W: f64 = 6.3;
pub(super) const LABEL: Metrics = Metrics {
    char_w: 6.2,
    line_h: 14.0,
    step: (3.0, 3.5),
};

/// What the picture shows.
#[derive(Debug, Clone, Copy)]
pub struct SvgPlan<'a> {
    pub scene: &'a Scene,
    pub picture: &'a Picture,
    pub weights: &'a Weights,
    /// f1–f4 of the plan.
    pub scores: [f64; 4],
    pub reward: f64,
    /// One per object (may be empty when the arrangement could not be explained).
    pub explanations: &'a [Explanation],
    /// Whose plan it is, if a stored person's.
    pub person: Option<&'a str>,
}

/// Text for XML: untrusted text stripped of control characters and of characters XML
/// 1.0 cannot hold, then `&`, `<`, `>`, `"` and `'` escaped (safe in attributes too).
pub fn escape(s: &str) -> String {
    let clean = crate::text::sanitize_line(s);
    let mut out = String::with_capacity(clean.len());
    for c in clean.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..='\u{10FFFF}' => {
                out.push(c)
            }
            _ => {}
        }
    }
    out
}

/// A number for an attribute: two decimals.
pub(super) fn n(v: f64) -> String {
    format!("{v:.2}")
}

/// The transform of one panel (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub x0: f64,
    pub top: f64,
    pub scale: f64,
    pub ox: f64,
    pub oy: f64,
}

impl Frame {
    /// The largest scale that shows `b` in a `w × h` panel at (ox, oy), aspect kept.
    pub fn fit(b: &Bounds, ox: f64, oy: f64, w: f64, h: f64) -> Frame {
        let scale = (w / b.width().max(1e-6)).min(h / b.height().max(1e-6));
        Frame {
            x0: b.x0,
            top: b.y1,
            scale,
            ox,
            oy,
        }
    }
    /// A room point in pixels.
    pub fn px(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.ox + (x - self.x0) * self.scale,
            self.oy + (self.top - y) * self.scale,
        )
    }
    /// A room rectangle in pixels.
    pub fn rect(&self, b: &Bounds) -> Bounds {
        let (xa, ya) = self.px(b.x0, b.y0);
        let (xb, yb) = self.px(b.x1, b.y1);
        Bounds::new(xa, ya, xb, yb)
    }
    pub(super) fn attrs(&self) -> String {
        format!(
            r#"data-x0="{}" data-top="{}" data-scale="{}" data-ox="{}" data-oy="{}""#,
            self.x0, self.top, self.scale, self.ox, self.oy
        )
    }
}

/// The floor-plan transform of a picture (as [`super::render`] uses it).
pub fn floor_frame(p: &Picture) -> Frame {
    Frame::fit(&p.floor, MARGIN, PANEL_TOP, PANEL_W, PANEL_H)
}

/// The elevation transform of a picture (as [`super::render`] uses it): the floor at the
/// bottom of its panel.
pub fn side_frame(p: &Picture) -> Frame {
    let mut f = Frame::fit(&p.side, SIDE_X, PANEL_TOP, PANEL_W, PANEL_H);
    f.oy += (PANEL_H - p.side.height() * f.scale).max(0.0);
    f
}

pub(super) fn rect_el(out: &mut String, b: &Bounds, class: &str, extra: &str) {
    let _ = writeln!(
        out,
        r#"<rect class="{class}" x="{}" y="{}" width="{}" height="{}"{extra}/>"#,
        n(b.x0),
        n(b.y0),
        n(b.width().max(0.5)),
        n(b.height().max(0.5))
    );
}

pub(super) fn text_el(out: &mut String, x: f64, y: f64, class: &str, text: &str) {
    let _ = writeln!(
        out,
        r#"<text class="{class}" x="{}" y="{}">{}</text>"#,
        n(x),
        n(y),
        escape(text)
    );
}

/// A label placed by [`labels::place`] (its rectangle's top-left; text baseline below).
pub(super) fn label_el(
    out: &mut String,
    placed: &Option<labels::Placed>,
    fallback: (f64, f64),
    full: &str,
) {
    let (x, y, text) = match placed {
        Some(p) => (p.at.x0, p.at.y0, p.text.as_str()),
        None => (fallback.0, fallback.1, full),
    };
    text_el(out, x, y + LABEL.line_h - 3.0, "label", text);
}

pub(super) const STYLE: &str = "text{font-family:sans-serif;font-size:12px;fill:#222}\
.h1{font-size:20px;font-weight:bold}.h2{font-size:14px;font-weight:bold}\
.dim{fill:#666}.label{font-size:11px;fill:#1f3b57}.obj{font-size:11px;fill:#7a3d00}\
rect.panel{fill:#fafafa;stroke:#ccc}rect.rec{fill:#e8eff6;fill-opacity:0.55;stroke:#4a6b8a;stroke-width:1.5}\
rect.surface{fill:none;stroke:#8fb0c9;stroke-width:0.8;stroke-dasharray:3 2}\
rect.reach{fill:#dff3dc}circle.o{fill:#d9822b;stroke:#7a3d00}circle.moved{fill:#c0392b}\
rect.o{fill:#f0b27a;stroke:#7a3d00;stroke-width:0.8}line.move{stroke:#c0392b;stroke-width:1.5}\
line.floor{stroke:#555;stroke-width:1.5}\
.stack{font-size:8px;font-weight:bold;fill:#fff;text-anchor:middle}rect.bar{fill:#4a6b8a}rect.barbg{fill:#e4e4e4}";

pub(super) fn panel(out: &mut String, x: f64, heading: &str) {
    rect_el(
        out,
        &Bounds::new(
            x - 8.0,
            PANEL_TOP - 30.0,
            x + PANEL_W + 8.0,
            PANEL_TOP + PANEL_H + 8.0,
        ),
        "panel",
        "",
    );
    text_el(out, x, PANEL_TOP - 12.0, "h2", heading);
}

/// The largest surface of a receptacle: where its label goes in the floor plan.
pub(super) fn largest_surface(shape: &ReceptacleShape) -> Bounds {
    shape
        .surfaces
        .iter()
        .map(|s| s.rect)
        .max_by(|a, b| (a.width() * a.height()).total_cmp(&(b.width() * b.height())))
        .unwrap_or(shape.footprint)
}

/// Receptacle order for labels: the smallest first (they have the fewest places to go).
pub(super) fn by_size(
    pic: &Picture,
    size: impl Fn(&Bounds) -> f64,
    shape: impl Fn(usize) -> Bounds,
) -> Vec<usize> {
    let mut order: Vec<usize> = (0..pic.receptacles.len()).collect();
    order.sort_by(|&a, &b| size(&shape(a)).total_cmp(&size(&shape(b))));
    order
}
