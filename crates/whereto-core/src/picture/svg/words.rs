//! The words: the weights as four bars with R, and each object's one-line reason.

use super::draw::{CHAR_W, FONT, MARGIN, SvgPlan, WIDTH, escape, n, rect_el, text_el};
use crate::constructs::Construct;
use crate::picture::{Bounds, first_sentence};
use std::fmt::Write as _;

pub(super) fn weight_bars(out: &mut String, p: &SvgPlan, top: f64) -> f64 {
    text_el(
        out,
        MARGIN,
        top,
        "h2",
        "What matters to you (the weights), and how this plan scores",
    );
    out.push_str("<g id=\"weights\">\n");
    let bar_x = MARGIN + 230.0;
    let bar_w = 420.0;
    for (k, c) in Construct::ALL.iter().enumerate() {
        let y = top + 14.0 + k as f64 * 22.0;
        let w = p.weights.get(*c);
        text_el(out, MARGIN, y + 12.0, "", c.title());
        rect_el(
            out,
            &Bounds::new(bar_x, y, bar_x + bar_w, y + 15.0),
            "barbg",
            "",
        );
        let _ = writeln!(
            out,
            r#"<rect class="bar" data-construct="{}" data-weight="{w}" x="{}" y="{}" width="{}" height="15"/>"#,
            c.key(),
            n(bar_x),
            n(y),
            n(w.clamp(0.0, 1.0) * bar_w)
        );
        text_el(
            out,
            bar_x + bar_w + 10.0,
            y + 12.0,
            "",
            &format!("w = {w:.2}   f = {:.3}", p.scores[c.index()]),
        );
    }
    let y = top + 14.0 + 4.0 * 22.0 + 14.0;
    let _ = writeln!(
        out,
        r#"<text class="h2" id="reward" data-reward="{}" x="{}" y="{}">R = Σ wₖ·fₖ = {:.4}</text>"#,
        p.reward,
        n(MARGIN),
        n(y),
        p.reward
    );
    out.push_str("</g>\n");
    y
}

/// Word-wrap to at most `width` characters per line.
pub(super) fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

pub(super) fn reasons(out: &mut String, p: &SvgPlan, top: f64) -> f64 {
    text_el(out, MARGIN, top, "h2", "Why each thing goes where it goes");
    out.push_str("<g id=\"reasons\">\n");
    let per_line = ((WIDTH - 2.0 * MARGIN - 20.0) / CHAR_W) as usize;
    let mut y = top + 20.0;
    for e in p.explanations {
        let Some(o) = p.scene.objects.get(e.object) else {
            continue;
        };
        let mut text = first_sentence(&e.text).to_string();
        if let Some(alt) = &e.runner_up
            && let Some(r) = p.scene.receptacles.get(alt.receptacle)
        {
            text.push_str(&format!(
                " (runner-up: the {}, R {:.4} lower)",
                r.name, e.margin
            ));
        }
        let _ = writeln!(
            out,
            r#"<text class="reason" data-object="{}">"#,
            escape(&o.id)
        );
        for (k, line) in wrap(&text, per_line).iter().enumerate() {
            let (x, prefix) = if k == 0 {
                (MARGIN, "• ")
            } else {
                (MARGIN + 12.0, "")
            };
            let _ = writeln!(
                out,
                r#"<tspan x="{}" y="{}">{prefix}{}</tspan>"#,
                n(x),
                n(y),
                escape(line)
            );
            y += FONT + 5.0;
        }
        out.push_str("</text>\n");
        y += 3.0;
    }
    out.push_str("</g>\n");
    y
}
