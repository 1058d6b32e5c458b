//! The room: the floor plan and the elevation from the picture's geometry, or a grid of
//! boxes for a scene without it.

use super::draw::{
    CHAR_W, Frame, LABEL, MARGIN, PANEL_H, PANEL_TOP, PANEL_W, SvgPlan, WIDTH, by_size, escape,
    floor_frame, label_el, largest_surface, n, panel, rect_el, side_frame, text_el,
};
use crate::picture::labels::{self, Prefer, Request};
use crate::picture::{Bounds, grid};
use std::fmt::Write as _;

pub(super) fn floor_plan(out: &mut String, p: &SvgPlan) {
    let pic = p.picture;
    let f = floor_frame(pic);
    panel(
        out,
        MARGIN,
        "Floor plan (from above; the back wall at the top)",
    );
    let _ = writeln!(out, r#"<g id="floor-plan" {}>"#, f.attrs());
    let marks: Vec<(usize, (f64, f64))> = pic
        .objects
        .iter()
        .map(|m| (m.object, f.px(m.position[0], m.position[1])))
        .collect();
    let obstacles: Vec<Bounds> = marks
        .iter()
        .map(|(_, (x, y))| Bounds::centred(*x, *y, 10.0, 10.0))
        .collect();
    let area = Bounds::new(
        MARGIN,
        PANEL_TOP - 4.0,
        MARGIN + PANEL_W,
        PANEL_TOP + PANEL_H + 4.0,
    );
    let order = by_size(
        pic,
        |b| b.width() * b.height(),
        |r| pic.receptacles[r].footprint,
    );
    let mut requests: Vec<Request> = order
        .iter()
        .map(|&r| Request {
            forms: labels::abbreviations(&p.scene.receptacles[r].name, 4),
            anchor: f.rect(&largest_surface(&pic.receptacles[r])),
            prefer: Prefer::Inside,
            reach: 36.0,
        })
        .collect();
    requests.extend(marks.iter().map(|(i, (x, y))| Request {
        forms: labels::abbreviations(&p.scene.objects[*i].name, 4),
        anchor: Bounds::centred(*x, *y, 10.0, 10.0),
        prefer: Prefer::Beside,
        reach: 28.0,
    }));
    let placed = labels::place(&requests, &obstacles, area, LABEL, &labels::no_penalty);
    // Receptacles, largest first so that small ones stay visible on top.
    for &r in order.iter().rev() {
        let shape = &pic.receptacles[r];
        let rec = &p.scene.receptacles[r];
        let _ = writeln!(
            out,
            r#"<g class="receptacle" data-id="{}"><title>{}</title>"#,
            escape(&rec.id),
            escape(&rec.name)
        );
        // Each surface at its extent (stacked shelves share one rectangle).
        let mut drawn: Vec<Bounds> = Vec::new();
        for s in &shape.surfaces {
            if !drawn.iter().any(|d| same_rect(d, &s.rect)) {
                rect_el(out, &f.rect(&s.rect), "rec", "");
                drawn.push(s.rect);
            }
        }
        out.push_str("</g>\n");
    }
    for m in &pic.objects {
        if let Some(from) = m.from {
            let (x1, y1) = f.px(from[0], from[1]);
            let (x2, y2) = f.px(m.position[0], m.position[1]);
            let _ = writeln!(
                out,
                r#"<line class="move" x1="{}" y1="{}" x2="{}" y2="{}" marker-end="url(#arrow)"/>"#,
                n(x1),
                n(y1),
                n(x2),
                n(y2)
            );
        }
    }
    for m in &pic.objects {
        let (x, y) = f.px(m.position[0], m.position[1]);
        let o = &p.scene.objects[m.object];
        let class = if m.from.is_some() { "o moved" } else { "o" };
        let _ = writeln!(
            out,
            r#"<g class="object" data-id="{}" data-receptacle="{}"><title>{} — {}</title><circle class="{class}" cx="{}" cy="{}" r="5.5"/></g>"#,
            escape(&o.id),
            escape(&p.scene.receptacles[m.receptacle].id),
            escape(&o.name),
            escape(&p.scene.receptacles[m.receptacle].name),
            n(x),
            n(y)
        );
    }
    // Things stacked on shelves at one spot: how many, on the mark.
    let mut stacks: Vec<((f64, f64), usize)> = Vec::new();
    for (_, (x, y)) in &marks {
        match stacks
            .iter_mut()
            .find(|((a, b), _)| (a - x).abs() < 0.5 && (b - y).abs() < 0.5)
        {
            Some((_, k)) => *k += 1,
            None => stacks.push(((*x, *y), 1)),
        }
    }
    for ((x, y), k) in stacks.into_iter().filter(|(_, k)| *k > 1) {
        let _ = writeln!(
            out,
            r#"<text class="stack" x="{}" y="{}">{k}</text>"#,
            n(x),
            n(y + 3.0)
        );
    }
    for (k, &r) in order.iter().enumerate() {
        let a = f.rect(&largest_surface(&pic.receptacles[r]));
        label_el(
            out,
            &placed[k],
            (a.x0 + 2.0, a.y0),
            &p.scene.receptacles[r].name,
        );
    }
    // An object with no room beside its mark keeps its name in its title (shown on
    // hover) and in the reasons below.
    for pl in placed[order.len()..].iter().flatten() {
        text_el(
            out,
            pl.at.x0,
            pl.at.y0 + LABEL.line_h - 3.0,
            "obj",
            &pl.text,
        );
    }
    scale_bar(out, &f, area);
    out.push_str("</g>\n");
}

fn same_rect(a: &Bounds, b: &Bounds) -> bool {
    const E: f64 = 1e-6;
    (a.x0 - b.x0).abs() < E
        && (a.x1 - b.x1).abs() < E
        && (a.y0 - b.y0).abs() < E
        && (a.y1 - b.y1).abs() < E
}

fn scale_bar(out: &mut String, f: &Frame, area: Bounds) {
    let (x, y) = (area.x0 + 4.0, area.y1 - 2.0);
    let _ = writeln!(
        out,
        r#"<line class="floor" x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
        n(x),
        n(y),
        n(x + f.scale),
        n(y)
    );
    text_el(out, x + f.scale + 6.0, y + 4.0, "dim", "1 m");
}

pub(super) fn elevation(out: &mut String, p: &SvgPlan) {
    let pic = p.picture;
    let f = side_frame(pic);
    let x = f.ox;
    panel(out, x, "Elevation (from the front: height against x)");
    let _ = writeln!(out, r#"<g id="elevation" {}>"#, f.attrs());
    let [lo, hi] = pic.reach;
    let band = f.rect(&Bounds::new(pic.side.x0, lo, pic.side.x1, hi));
    rect_el(out, &band, "reach", "");
    let (fx0, fy) = f.px(pic.side.x0, 0.0);
    let (fx1, _) = f.px(pic.side.x1, 0.0);
    let _ = writeln!(
        out,
        r#"<line class="floor" x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
        n(fx0),
        n(fy),
        n(fx1),
        n(fy)
    );
    let order = by_size(
        pic,
        |b| b.width() * b.height().max(0.05),
        |r| pic.receptacles[r].side,
    );
    for &r in order.iter().rev() {
        let shape = &pic.receptacles[r];
        let rec = &p.scene.receptacles[r];
        let _ = writeln!(
            out,
            r#"<g class="receptacle" data-id="{}"><title>{}</title>"#,
            escape(&rec.id),
            escape(&rec.name)
        );
        // Each surface: the space above it (up to its clearance) and the surface itself.
        let mut drawn: Vec<Bounds> = Vec::new();
        for s in shape.surfaces.iter().filter(|s| s.clearance.is_some()) {
            let b = s.side();
            if !drawn.iter().any(|d| same_rect(d, &b)) {
                rect_el(out, &f.rect(&b), "rec", "");
                drawn.push(b);
            }
        }
        for s in &shape.surfaces {
            let (xa, ya) = f.px(s.rect.x0, s.z);
            let (xb, _) = f.px(s.rect.x1, s.z);
            let _ = writeln!(
                out,
                r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#4a6b8a" stroke-width="2"/>"##,
                n(xa),
                n(ya),
                n(xb),
                n(ya)
            );
        }
        out.push_str("</g>\n");
    }
    let obstacles: Vec<Bounds> = pic
        .objects
        .iter()
        .map(|m| {
            f.rect(&Bounds::new(
                m.position[0] - m.size[0] / 2.0,
                m.position[2],
                m.position[0] + m.size[0] / 2.0,
                m.position[2] + m.size[2],
            ))
        })
        .collect();
    for (m, b) in pic.objects.iter().zip(&obstacles) {
        let o = &p.scene.objects[m.object];
        let _ = writeln!(
            out,
            r#"<g class="object" data-id="{}"><title>{}</title>"#,
            escape(&o.id),
            escape(&o.name)
        );
        rect_el(out, b, "o", "");
        out.push_str("</g>\n");
        if let Some(from) = m.from {
            let (x1, y1) = f.px(from[0], from[2] + m.size[2] / 2.0);
            let (x2, y2) = f.px(m.position[0], m.position[2] + m.size[2] / 2.0);
            let _ = writeln!(
                out,
                r#"<line class="move" x1="{}" y1="{}" x2="{}" y2="{}" marker-end="url(#arrow)"/>"#,
                n(x1),
                n(y1),
                n(x2),
                n(y2)
            );
        }
    }
    let area = Bounds::new(x, PANEL_TOP - 4.0, x + PANEL_W, PANEL_TOP + PANEL_H + 4.0);
    let mut requests: Vec<Request> = order
        .iter()
        .map(|&r| Request {
            forms: labels::abbreviations(&p.scene.receptacles[r].name, 4),
            anchor: f.rect(&pic.receptacles[r].side),
            prefer: Prefer::Inside,
            reach: 40.0,
        })
        .collect();
    let band_label = format!("comfortable reach {lo:.2}–{hi:.2} m");
    requests.push(Request {
        forms: vec![band_label.clone(), format!("reach {lo:.2}–{hi:.2} m")],
        anchor: band,
        prefer: Prefer::Inside,
        reach: 0.0,
    });
    requests.extend(pic.objects.iter().zip(&obstacles).map(|(m, b)| Request {
        forms: labels::abbreviations(&p.scene.objects[m.object].name, 4),
        anchor: *b,
        prefer: Prefer::Beside,
        reach: 24.0,
    }));
    let placed = labels::place(&requests, &obstacles, area, LABEL, &labels::no_penalty);
    for pl in placed[order.len() + 1..].iter().flatten() {
        text_el(
            out,
            pl.at.x0,
            pl.at.y0 + LABEL.line_h - 3.0,
            "obj",
            &pl.text,
        );
    }
    for (k, &r) in order.iter().enumerate() {
        let a = f.rect(&pic.receptacles[r].side);
        label_el(
            out,
            &placed[k],
            (a.x0 + 2.0, a.y0 - LABEL.line_h),
            &p.scene.receptacles[r].name,
        );
    }
    if let Some(pl) = &placed[order.len()] {
        text_el(
            out,
            pl.at.x0,
            pl.at.y0 + LABEL.line_h - 3.0,
            "dim",
            &pl.text,
        );
    }
    out.push_str("</g>\n");
}

/// Scenes without geometry: a grid of boxes, one per receptacle, holding its objects.
pub(super) fn boxes(out: &mut String, p: &SvgPlan) -> f64 {
    let pic = p.picture;
    let (cw, lh) = (CHAR_W, 16.0);
    let width = WIDTH - 2.0 * MARGIN;
    let sizes: Vec<(f64, f64)> = pic
        .receptacles
        .iter()
        .map(|r| {
            let lines: Vec<usize> = pic
                .in_receptacle(r.receptacle)
                .map(|m| p.scene.objects[m.object].name.chars().count() + 2)
                .collect();
            let (w, h) = grid::content_box(
                p.scene.receptacles[r.receptacle].name.chars().count(),
                &lines,
            );
            (w * cw, h * lh)
        })
        .collect();
    let (rects, total) = grid::shelf(&sizes, width, 12.0);
    let top = PANEL_TOP;
    text_el(
        out,
        MARGIN,
        top - 12.0,
        "h2",
        "Receptacles and what goes in them (this scene has no real geometry to draw)",
    );
    out.push_str("<g id=\"boxes\">\n");
    for (shape, b) in pic.receptacles.iter().zip(&rects) {
        let b = Bounds::new(b.x0 + MARGIN, b.y0 + top, b.x1 + MARGIN, b.y1 + top);
        let rec = &p.scene.receptacles[shape.receptacle];
        let _ = writeln!(
            out,
            r#"<g class="receptacle" data-id="{}"><title>{}</title>"#,
            escape(&rec.id),
            escape(&rec.name)
        );
        rect_el(out, &b, "rec", "");
        text_el(out, b.x0 + cw, b.y0 + lh - 3.0, "label", &rec.name);
        out.push_str("</g>\n");
        for (k, m) in pic.in_receptacle(shape.receptacle).enumerate() {
            let o = &p.scene.objects[m.object];
            let y = b.y0 + lh * (k as f64 + 1.0);
            let _ = writeln!(
                out,
                r#"<g class="object" data-id="{}"><title>{}</title><circle class="o" cx="{}" cy="{}" r="4"/>"#,
                escape(&o.id),
                escape(&o.name),
                n(b.x0 + cw * 1.5),
                n(y + lh / 2.0)
            );
            text_el(out, b.x0 + cw * 2.5, y + lh - 4.0, "obj", &o.name);
            out.push_str("</g>\n");
        }
    }
    out.push_str("</g>\n");
    top + total
}
