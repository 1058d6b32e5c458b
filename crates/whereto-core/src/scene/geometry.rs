//! Geometry: placement slots on surfaces and the ergonomic reach model.

use super::Access;
use super::model::ReachFile;
use nalgebra::Vector3;

/// One placement cell on one surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Slot {
    pub receptacle: usize,
    pub surface: usize,
    /// Placement point: the cell centre on the surface plane.
    pub position: Vector3<f64>,
    /// Cell size [w, d].
    pub cell: [f64; 2],
}

/// Default slot pitch (metres): a cell is at least this wide where the surface allows.
pub const DEFAULT_SLOT_PITCH: f64 = 0.30;

/// Grid of a surface of extent `[w, d]` for a pitch: at least one cell per axis.
pub fn grid_for(extent: [f64; 2], pitch: f64) -> [usize; 2] {
    let n = |len: f64| ((len / pitch).floor() as usize).clamp(1, 64);
    [n(extent[0]), n(extent[1])]
}

/// The cells of a surface, row by row (y outer, x inner).
pub fn cells(
    center: Vector3<f64>,
    extent: [f64; 2],
    grid: [usize; 2],
) -> Vec<(Vector3<f64>, [f64; 2])> {
    let (nx, ny) = (grid[0].max(1), grid[1].max(1));
    let cw = extent[0] / nx as f64;
    let cd = extent[1] / ny as f64;
    let x0 = center.x - extent[0] / 2.0;
    let y0 = center.y - extent[1] / 2.0;
    let mut out = Vec::with_capacity(nx * ny);
    for iy in 0..ny {
        for ix in 0..nx {
            let p = Vector3::new(
                x0 + cw * (ix as f64 + 0.5),
                y0 + cd * (iy as f64 + 0.5),
                center.z,
            );
            out.push((p, [cw, cd]));
        }
    }
    out
}

/// Does a footprint `[w, d]` with height `h` fit in a cell (optionally turned by 90°)?
pub fn fits(size: [f64; 3], cell: [f64; 2], clearance: Option<f64>) -> bool {
    const EPS: f64 = 1e-9;
    let [w, d, h] = size;
    if let Some(c) = clearance
        && h > c + EPS
    {
        return false;
    }
    (w <= cell[0] + EPS && d <= cell[1] + EPS) || (d <= cell[0] + EPS && w <= cell[1] + EPS)
}

/// Reach-zone parameters with their documented defaults (standing adult; see scenes/README.md).
#[derive(Debug, Clone, Copy)]
pub struct Reach {
    pub comfortable: [f64; 2],
    pub floor: f64,
    pub overhead: f64,
    pub overhead_min: f64,
}

impl Default for Reach {
    fn default() -> Self {
        Reach {
            comfortable: [0.75, 1.35],
            floor: 0.2,
            overhead: 1.9,
            overhead_min: 0.3,
        }
    }
}

impl From<&ReachFile> for Reach {
    fn from(r: &ReachFile) -> Self {
        let d = Reach::default();
        Reach {
            comfortable: r.comfortable,
            floor: r.floor.unwrap_or(d.floor),
            overhead: r.overhead.unwrap_or(d.overhead),
            overhead_min: r.overhead_min.unwrap_or(d.overhead_min),
        }
    }
}

/// Height factor of the reach model: 1 inside the comfortable band, falling linearly to
/// `floor` at z = 0 and to `overhead_min` at `overhead` (constant beyond).
pub fn height_factor(reach: &Reach, z: f64) -> f64 {
    let [lo, hi] = reach.comfortable;
    let v = if z < lo {
        if lo <= 0.0 {
            1.0
        } else {
            reach.floor + (1.0 - reach.floor) * (z.max(0.0) / lo)
        }
    } else if z <= hi {
        1.0
    } else if reach.overhead <= hi {
        reach.overhead_min
    } else {
        let t = ((z - hi) / (reach.overhead - hi)).min(1.0);
        1.0 - (1.0 - reach.overhead_min) * t
    };
    v.clamp(0.0, 1.0)
}

/// How much opening a door or drawer costs, as a factor on reach.
pub fn access_factor(access: Access) -> f64 {
    match access {
        Access::Open | Access::Rail => 1.0,
        Access::Drawer => 0.9,
        Access::Door => 0.85,
    }
}

/// Accessibility αⱼ of a receptacle derived from its surfaces' heights: the mean height
/// factor of its surfaces times its access factor.
pub fn reach_accessibility(reach: &Reach, access: Access, surface_heights: &[f64]) -> f64 {
    if surface_heights.is_empty() {
        return 0.0;
    }
    let mean = surface_heights
        .iter()
        .map(|&z| height_factor(reach, z))
        .sum::<f64>()
        / surface_heights.len() as f64;
    (mean * access_factor(access)).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn height_factor_is_one_in_band_and_falls_outside() {
        let r = Reach::default();
        assert_eq!(height_factor(&r, 1.0), 1.0);
        assert!((height_factor(&r, 0.0) - 0.2).abs() < 1e-12);
        // halfway up to the band: 0.2 + 0.8 * 0.5
        assert!((height_factor(&r, 0.375) - 0.6).abs() < 1e-12);
        assert!((height_factor(&r, 1.9) - 0.3).abs() < 1e-12);
        assert!((height_factor(&r, 2.5) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn cells_tile_the_surface() {
        let c = cells(Vector3::new(1.0, 2.0, 0.9), [0.9, 0.6], [3, 2]);
        assert_eq!(c.len(), 6);
        assert!((c[0].0.x - 0.7).abs() < 1e-12 && (c[0].0.y - 1.85).abs() < 1e-12);
        assert!((c[5].0.x - 1.3).abs() < 1e-12 && (c[5].0.y - 2.15).abs() < 1e-12);
        assert!((c[0].1[0] - 0.3).abs() < 1e-12);
    }

    #[test]
    fn fit_allows_rotation_and_respects_clearance() {
        assert!(fits([0.4, 0.2, 0.1], [0.25, 0.45], None));
        assert!(!fits([0.4, 0.5, 0.1], [0.25, 0.45], None));
        assert!(!fits([0.1, 0.1, 0.3], [0.25, 0.45], Some(0.2)));
    }
}
