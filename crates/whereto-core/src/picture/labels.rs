//! Labels: the shorter forms of a name, and a placer that puts each label on or next to
//! what it names without covering a mark or another label.
//!
//! The placer works in any drawing frame with y pointing down: terminal cells (a
//! character is 1 × 1) or SVG pixels (a character is about 0.6 em wide). Labels are
//! tried in the order given (so the caller decides who wins a crowded spot), each form
//! longest first — a label is abbreviated only when no position near what it names
//! can hold a longer form.

use super::Bounds;

/// Words dropped first when a name must get shorter.
const FILLER: &[&str] = &[
    "the", "a", "an", "of", "on", "in", "at", "for", "and", "with", "to",
];

/// Shorter and shorter forms of `name`, longest first, without repeats: the name; the
/// name without filler words ("fruit bowl on the kitchen island" → "fruit bowl kitchen
/// island"); then that cut to fewer characters, ending in "…", down to `min` characters
/// before the "…". A name of at most `min` characters has only itself.
pub fn abbreviations(name: &str, min: usize) -> Vec<String> {
    let name = name.trim();
    let mut out = vec![name.to_string()];
    let words: Vec<&str> = name
        .split_whitespace()
        .filter(|w| !FILLER.contains(&w.to_lowercase().as_str()))
        .collect();
    let short = if words.is_empty() {
        name.to_string()
    } else {
        words.join(" ")
    };
    if short != name {
        out.push(short.clone());
    }
    let chars: Vec<char> = short.chars().collect();
    let min = min.max(1);
    let mut n = chars.len();
    while n > min {
        // Cut by about an eighth at a time: few forms, yet none much shorter than needed.
        n = (n - (n / 8).max(1)).max(min);
        let cut: String = chars[..n].iter().collect();
        let form = format!("{}…", cut.trim_end());
        if !out.contains(&form) {
            out.push(form);
        }
    }
    out
}

/// Character size and the lattice labels are placed on, in drawing units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// Width of one character.
    pub char_w: f64,
    /// Height of one line.
    pub line_h: f64,
    /// Distance between candidate positions (x, y).
    pub step: (f64, f64),
}

impl Metrics {
    /// Terminal cells: one character per cell, positions on whole cells.
    pub const CELLS: Metrics = Metrics {
        char_w: 1.0,
        line_h: 1.0,
        step: (1.0, 1.0),
    };
    /// Width of `text` in drawing units.
    pub fn width(&self, text: &str) -> f64 {
        text.chars().count() as f64 * self.char_w
    }
}

/// Where a label would rather be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Prefer {
    /// Inside what it names (a receptacle's outline), top left first.
    Inside,
    /// Beside what it names (a mark), to the right first.
    Beside,
}

/// One label to place.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// The forms to try, preferred (longest) first — e.g. [`abbreviations`].
    pub forms: Vec<String>,
    /// What the label names, in the drawing frame.
    pub anchor: Bounds,
    pub prefer: Prefer,
    /// How far (drawing units) from the anchor the label may go.
    pub reach: f64,
}

/// A placed label: its text and the rectangle it covers.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    pub text: String,
    pub at: Bounds,
}

/// No penalty: every free position is as good as its distance says.
pub fn no_penalty(_: &Bounds) -> f64 {
    0.0
}

/// Place `requests` in order inside `area`, never over an `obstacle` (marks) or an
/// earlier label (with one character of space between labels on a line). A label that
/// finds no place is `None`. Each label tries every form close to its anchor (touching a
/// mark; within one line of an outline) before it tries any form further away (up to its
/// `reach`). `penalty` adds to
/// the cost of a position (e.g. for covering lines already drawn there; [`no_penalty`]).
pub fn place(
    requests: &[Request],
    obstacles: &[Bounds],
    area: Bounds,
    m: Metrics,
    penalty: &dyn Fn(&Bounds) -> f64,
) -> Vec<Option<Placed>> {
    let mut placed: Vec<Placed> = Vec::new();
    let mut out = Vec::with_capacity(requests.len());
    for req in requests {
        // Near: touching a mark, or within a line of an outline.
        let near = match req.prefer {
            Prefer::Beside => 0.0,
            Prefer::Inside => m.line_h.min(req.reach),
        };
        let found = [near, req.reach].iter().find_map(|&reach| {
            req.forms.iter().find_map(|form| {
                let w = m.width(form);
                best_position(req, w, reach, obstacles, &placed, area, m, penalty).map(|at| {
                    Placed {
                        text: form.clone(),
                        at,
                    }
                })
            })
        });
        if let Some(p) = &found {
            placed.push(p.clone());
        }
        out.push(found);
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn best_position(
    req: &Request,
    w: f64,
    reach: f64,
    obstacles: &[Bounds],
    placed: &[Placed],
    area: Bounds,
    m: Metrics,
    penalty: &dyn Fn(&Bounds) -> f64,
) -> Option<Bounds> {
    let h = m.line_h;
    if w <= 0.0 || w > area.width() + 1e-9 || h > area.height() + 1e-9 {
        return None;
    }
    let a = req.anchor;
    let (sx, sy) = (m.step.0.max(1e-6), m.step.1.max(1e-6));
    // Candidate corners on the lattice anchored at the area's corner.
    let snap = |v: f64, origin: f64, step: f64| origin + ((v - origin) / step).floor() * step;
    let x_lo = snap((a.x0 - w - reach).max(area.x0), area.x0, sx);
    let x_hi = (a.x1 + reach).min(area.x1 - w);
    let y_lo = snap((a.y0 - h - reach).max(area.y0), area.y0, sy);
    let y_hi = (a.y1 + reach).min(area.y1 - h);
    let mut best: Option<(f64, Bounds)> = None;
    let mut y = y_lo;
    while y <= y_hi + 1e-9 {
        let mut x = x_lo;
        while x <= x_hi + 1e-9 {
            let at = Bounds::new(x, y, x + w, y + h);
            let d = a.distance(&at);
            if d <= reach + 1e-9 {
                let c = cost(req, &at, d, m);
                if best.is_none_or(|(b, _)| c < b)
                    && free(&at, req.prefer, obstacles, placed, m)
                    && best.is_none_or(|(b, _)| c + penalty(&at) < b)
                {
                    let c = c + penalty(&at);
                    best = Some((c, at));
                }
            }
            x += sx;
        }
        y += sy;
    }
    best.map(|(_, at)| at)
}

fn cost(req: &Request, at: &Bounds, d: f64, m: Metrics) -> f64 {
    let a = req.anchor;
    let lines = d / m.line_h;
    let dx = (at.x0 - a.x0).abs() / m.char_w;
    let dy = (at.y0 - a.y0).abs() / m.line_h;
    match req.prefer {
        Prefer::Inside => {
            // The share of the label outside what it names.
            let ix = (at.x1.min(a.x1) - at.x0.max(a.x0)).max(0.0);
            let iy = (at.y1.min(a.y1) - at.y0.max(a.y0)).max(0.0);
            let inside = ix * iy / (at.width() * at.height()).max(1e-9);
            3.0 * (1.0 - inside) + 10.0 * lines + 0.3 * dy + 0.01 * dx
        }
        Prefer::Beside => {
            // Right of the mark on its line is best, then left, then the lines around it.
            let left = if at.x1 <= a.x0 + 1e-9 { 0.5 } else { 0.0 };
            let (_, cy) = a.centre();
            let off_line = ((at.y0 + at.y1) / 2.0 - cy).abs() / m.line_h;
            left + 3.0 * off_line + lines + 0.01 * dx
        }
    }
}

fn free(at: &Bounds, prefer: Prefer, obstacles: &[Bounds], placed: &[Placed], m: Metrics) -> bool {
    // One character of space between labels on the same line, and between a
    // receptacle's label and a mark (a mark's own label may touch it).
    let spaced = Bounds::new(at.x0 - m.char_w, at.y0, at.x1 + m.char_w, at.y1);
    let clear = if prefer == Prefer::Inside {
        &spaced
    } else {
        at
    };
    if obstacles
        .iter()
        .any(|o| o.overlaps(clear) || contains_point(clear, o))
    {
        return false;
    }
    !placed.iter().any(|p| p.at.overlaps(&spaced))
}

/// A zero-size obstacle (a point) inside the label also blocks it.
fn contains_point(at: &Bounds, o: &Bounds) -> bool {
    o.width() == 0.0
        && o.height() == 0.0
        && o.x0 >= at.x0
        && o.x0 < at.x1
        && o.y0 >= at.y0
        && o.y0 < at.y1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn abbreviations_drop_filler_then_cut() {
        let a = abbreviations("fruit bowl on the kitchen island", 3);
        assert_eq!(a[0], "fruit bowl on the kitchen island");
        assert_eq!(a[1], "fruit bowl kitchen island");
        assert!(a[2].ends_with('…') && a[2].chars().count() < a[1].chars().count() + 1);
        assert_eq!(a.last().unwrap(), "fru…");
        // Each form is no longer than the one before.
        for w in a.windows(2) {
            assert!(w[1].chars().count() <= w[0].chars().count());
        }
        assert_eq!(abbreviations("sofa", 4), vec!["sofa"]);
    }

    fn req(text: &str, anchor: Bounds, prefer: Prefer) -> Request {
        Request {
            forms: abbreviations(text, 3),
            anchor,
            prefer,
            reach: 3.0,
        }
    }

    #[test]
    fn labels_go_inside_first_and_never_overlap() {
        let area = Bounds::new(0.0, 0.0, 40.0, 10.0);
        let box_a = Bounds::new(0.0, 0.0, 20.0, 4.0);
        let box_b = Bounds::new(2.0, 1.0, 18.0, 3.0);
        let out = place(
            &[
                req("kitchen island", box_a, Prefer::Inside),
                req("fruit bowl", box_b, Prefer::Inside),
            ],
            &[],
            area,
            Metrics::CELLS,
            &no_penalty,
        );
        let a = out[0].as_ref().unwrap();
        assert_eq!(a.text, "kitchen island");
        assert_eq!((a.at.x0, a.at.y0), (0.0, 0.0));
        let b = out[1].as_ref().unwrap();
        assert_eq!(b.text, "fruit bowl");
        assert!(!a.at.overlaps(&b.at));
        assert!(box_b.contains(&b.at));
    }

    #[test]
    fn marks_are_never_covered_and_crowded_labels_get_shorter() {
        let area = Bounds::new(0.0, 0.0, 12.0, 1.0);
        let mark = Bounds::new(0.0, 0.0, 1.0, 1.0);
        let out = place(
            &[req("upper cupboards", area, Prefer::Inside)],
            &[mark],
            area,
            Metrics::CELLS,
            &no_penalty,
        );
        let p = out[0].as_ref().unwrap();
        assert!(!p.at.overlaps(&mark));
        assert!(p.text.ends_with('…'), "{}", p.text);
        assert!(p.at.x1 <= 12.0);
        // No room at all: None.
        let tiny = Bounds::new(0.0, 0.0, 2.0, 1.0);
        let out = place(
            &[req("sofa", tiny, Prefer::Inside)],
            &[],
            tiny,
            Metrics::CELLS,
            &no_penalty,
        );
        assert!(out[0].is_none());
    }

    #[test]
    fn a_mark_label_goes_to_the_right_of_its_mark() {
        let area = Bounds::new(0.0, 0.0, 30.0, 5.0);
        let mark = Bounds::new(5.0, 2.0, 6.0, 3.0);
        let out = place(
            &[req("bananas", mark, Prefer::Beside)],
            &[mark],
            area,
            Metrics::CELLS,
            &no_penalty,
        );
        let p = out[0].as_ref().unwrap();
        assert_eq!((p.at.x0, p.at.y0), (6.0, 2.0));
    }
}
