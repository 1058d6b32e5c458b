//! The plan as an SVG picture a person can keep: the floor plan and the elevation with
//! every receptacle labelled and every object at its position, the weights as four bars
//! with R, and each object's one-line reason. Self-contained (no fonts, scripts, links or
//! images from elsewhere: a generic `sans-serif` family and inline styles). Every name
//! comes from a scene file and is untrusted: it is stripped of control characters (and
//! of characters XML cannot hold) and XML-escaped, in text and in attributes alike.
//!
//! # Transforms (pixels, y down)
//! The floor-plan group `<g id="floor-plan">` carries `data-x0`, `data-top`,
//! `data-scale`, `data-ox`, `data-oy`; a room point (x, y) is drawn at
//!
//! ```text
//! X = ox + (x − x0) · scale        Y = oy + (top − y) · scale
//! ```
//!
//! with `x0`, `top` the floor plan's left and back edges ([`super::Picture::floor`]).
//! The elevation `<g id="elevation">` carries the same attributes for (x, z), `top`
//! being the elevation's highest z ([`super::Picture::side`]). Each object is a
//! `<g class="object" data-id="…">` whose floor-plan `<circle>` is centred on its
//! placement point; in the elevation it is a `<rect>` of its width × height standing on
//! its surface (bottom edge at z, centred on x). Receptacles are
//! `<g class="receptacle" data-id="…">` with their footprint `<rect>` (floor plan) or side
//! box (elevation) and a `<text>` label. Both carry a `<title>` with the full name.

mod draw;
mod room;
mod words;

pub use draw::{Frame, SvgPlan, WIDTH, escape, floor_frame, side_frame};

use crate::constructs::Construct;
use crate::picture::Geometry;
use draw::{MARGIN, PANEL_H, PANEL_TOP, STYLE, text_el};
use room::{boxes, elevation, floor_plan};
use std::fmt::Write as _;
use words::{reasons, weight_bars};

/// The SVG document of a plan.
pub fn render(p: &SvgPlan) -> String {
    let scene = p.scene;
    let pic = p.picture;
    let mut body = String::new();
    let title = match p.person {
        Some(who) => format!("{} — where things go, for {who}", scene.name),
        None => format!("{} — where things go", scene.name),
    };
    text_el(&mut body, MARGIN, 36.0, "h1", &title);
    let w = p.weights;
    text_el(
        &mut body,
        MARGIN,
        60.0,
        "dim",
        &format!(
            "weights: spatial {:.2} · habitual {:.2} · semantic {:.2} · commonsense {:.2}  ·  R = {:.4}",
            w.get(Construct::Spatial),
            w.get(Construct::Habitual),
            w.get(Construct::Semantic),
            w.get(Construct::Commonsense),
            p.reward
        ),
    );
    let bottom = match pic.geometry {
        Geometry::Metric => {
            floor_plan(&mut body, p);
            elevation(&mut body, p);
            PANEL_TOP + PANEL_H + 16.0
        }
        Geometry::Abstract => boxes(&mut body, p),
    };
    let bottom = weight_bars(&mut body, p, bottom + 24.0);
    let bottom = reasons(&mut body, p, bottom + 24.0);
    let height = (bottom + MARGIN).ceil();
    let mut out = String::with_capacity(body.len() + 2048);
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}">"#
    );
    let _ = writeln!(out, "<title>{}</title>", escape(&title));
    let _ = writeln!(out, "<style>{STYLE}</style>");
    out.push_str(
        "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" \
         markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\" \
         fill=\"#c0392b\"/></marker></defs>\n",
    );
    let _ = writeln!(
        out,
        r##"<rect width="{WIDTH}" height="{height}" fill="#ffffff"/>"##
    );
    out.push_str(&body);
    out.push_str("</svg>\n");
    out
}
#[cfg(test)]
mod tests {
    use super::draw::Frame;
    use super::words::wrap;
    use super::*;
    use crate::picture::Bounds;

    #[test]
    fn escape_makes_names_safe_text_and_attributes() {
        assert_eq!(
            escape(r#"<b>"Tom's" & co</b>"#),
            "&lt;b&gt;&quot;Tom&apos;s&quot; &amp; co&lt;/b&gt;"
        );
        assert_eq!(escape("a\u{1b}[31mb\u{0}c\u{fffe}d"), "abcd");
    }

    #[test]
    fn frame_maps_the_back_wall_to_the_top() {
        let f = Frame::fit(&Bounds::new(0.0, 0.0, 4.0, 2.0), 10.0, 20.0, 400.0, 400.0);
        assert_eq!(f.scale, 100.0);
        assert_eq!(f.px(0.0, 2.0), (10.0, 20.0));
        assert_eq!(f.px(4.0, 0.0), (410.0, 220.0));
    }

    #[test]
    fn wrap_keeps_every_word() {
        let text = "one two three four five six";
        let lines = wrap(text, 9);
        assert!(lines.iter().all(|l| l.chars().count() <= 9));
        assert_eq!(lines.join(" "), text);
    }
}
