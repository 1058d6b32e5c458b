//! The fallback for scenes without real geometry: one box per receptacle, sized to its
//! contents (its name on the border, one object per line), laid out left to right in
//! rows, in the scene's order. Units are characters and lines; a drawing scales them.

use super::Bounds;

/// The size (characters × lines, borders included) of a box titled `title` holding
/// lines of the given lengths: wide enough for the longest of them, one line per entry
/// (at least one line, for "empty").
pub fn content_box(title: usize, lines: &[usize]) -> (f64, f64) {
    let widest = lines.iter().copied().chain([title, 1]).max().unwrap_or(1);
    (widest as f64 + 2.0, lines.len().max(1) as f64 + 2.0)
}

/// Lay boxes of the given sizes out left to right in rows at most `width` wide, `gap`
/// apart (between boxes and between rows), top-left at (0, 0), y down. A box wider than
/// `width` is narrowed to it. Returns every box's rectangle and the total height.
pub fn shelf(sizes: &[(f64, f64)], width: f64, gap: f64) -> (Vec<Bounds>, f64) {
    let mut out = Vec::with_capacity(sizes.len());
    let (mut x, mut y, mut row_h) = (0.0_f64, 0.0_f64, 0.0_f64);
    for &(w, h) in sizes {
        let w = w.min(width);
        if x > 0.0 && x + w > width + 1e-9 {
            x = 0.0;
            y += row_h + gap;
            row_h = 0.0;
        }
        out.push(Bounds::new(x, y, x + w, y + h));
        x += w + gap;
        row_h = row_h.max(h);
    }
    let total = if sizes.is_empty() { 0.0 } else { y + row_h };
    (out, total)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_fit_their_contents() {
        assert_eq!(content_box(7, &[3, 12]), (14.0, 4.0));
        assert_eq!(content_box(4, &[]), (6.0, 3.0));
    }

    #[test]
    fn shelf_wraps_rows_and_never_overlaps() {
        let sizes = [(10.0, 3.0), (10.0, 5.0), (10.0, 4.0), (30.0, 3.0)];
        let (boxes, h) = shelf(&sizes, 22.0, 1.0);
        assert_eq!(boxes[0], Bounds::new(0.0, 0.0, 10.0, 3.0));
        assert_eq!(boxes[1], Bounds::new(11.0, 0.0, 21.0, 5.0));
        assert_eq!(boxes[2], Bounds::new(0.0, 6.0, 10.0, 10.0));
        assert_eq!(boxes[3], Bounds::new(0.0, 11.0, 22.0, 14.0));
        assert_eq!(h, 14.0);
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                assert!(!a.overlaps(b));
            }
        }
    }
}
