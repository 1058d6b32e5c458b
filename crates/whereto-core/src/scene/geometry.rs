//! Geometry: placement slots on surfaces and the ergonomic reach model.

use super::model::{Access, ReachFile};
use super::objects::{Object, Receptacle};
use nalgebra::Vector3;

/// One cell of a surface's placement grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub receptacle: usize,
    pub surface: usize,
    /// Grid index [ix, iy] on the surface (x inner, y outer).
    pub index: [usize; 2],
    /// The cell centre on the surface plane.
    pub position: Vector3<f64>,
    /// Cell size [w, d].
    pub size: [f64; 2],
}

/// One placement: a block of `span[0] × span[1]` adjacent cells of one surface (a single
/// cell for most objects). An object in a slot occupies all of the slot's cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Slot {
    pub receptacle: usize,
    pub surface: usize,
    /// Placement point: the centre of the block on the surface plane.
    pub position: Vector3<f64>,
    /// Block size [w, d] (the cell size for a one-cell slot).
    pub cell: [f64; 2],
    /// Grid index [ix, iy] of the block's first (lowest x, lowest y) cell.
    pub origin: [usize; 2],
    /// Block extent in cells [kx, ky].
    pub span: [usize; 2],
    /// The cells the block covers (indices into `Scene::cells`), ascending.
    pub cells: Vec<usize>,
}

impl Slot {
    /// Do two slots share a cell? (Same surface and overlapping blocks.)
    pub fn overlaps(&self, other: &Slot) -> bool {
        self.receptacle == other.receptacle
            && self.surface == other.surface
            && (0..2).all(|k| {
                self.origin[k] < other.origin[k] + other.span[k]
                    && other.origin[k] < self.origin[k] + self.span[k]
            })
    }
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

const EPS: f64 = 1e-9;

/// Does a footprint `[w, d]` with height `h` fit in a cell (optionally turned by 90°)?
pub fn fits(size: [f64; 3], cell: [f64; 2], clearance: Option<f64>) -> bool {
    let [w, d, h] = size;
    if let Some(c) = clearance
        && h > c + EPS
    {
        return false;
    }
    (w <= cell[0] + EPS && d <= cell[1] + EPS) || (d <= cell[0] + EPS && w <= cell[1] + EPS)
}

/// The shape an object takes in a slot: its size as it stands there (folded or not) and
/// whether its footprint is turned by 90°.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    pub size: [f64; 3],
    pub folded: bool,
    pub rotated: bool,
}

/// The shape of an object of `size` (and `folded` size, when it folds) in a block of
/// size `block` under `clearance`: as it is when that fits, else folded; `None` when
/// neither fits.
pub fn shape_in(
    size: [f64; 3],
    folded: Option<[f64; 3]>,
    block: [f64; 2],
    clearance: Option<f64>,
) -> Option<Shape> {
    let take = |size: [f64; 3], folded: bool| {
        let tall = clearance.is_some_and(|c| size[2] > c + EPS);
        let rotated = orientation(size, block).filter(|_| !tall)?;
        Some(Shape {
            size,
            folded,
            rotated,
        })
    };
    take(size, false).or_else(|| take(folded?, true))
}

/// The orientation of an object's footprint in a block of size `block`: `Some(false)` as
/// given (w along x), `Some(true)` turned by 90°, `None` when it does not fit either way.
/// As given is preferred when both fit.
pub fn orientation(size: [f64; 3], block: [f64; 2]) -> Option<bool> {
    let [w, d, _] = size;
    if w <= block[0] + EPS && d <= block[1] + EPS {
        Some(false)
    } else if d <= block[0] + EPS && w <= block[1] + EPS {
        Some(true)
    } else {
        None
    }
}

/// The smallest blocks `[kx, ky]` of cells of size `cell` on a grid `grid` that an object
/// of `size` needs, one per orientation, leaving out a block that needs at least as many
/// cells along both axes as the other. Empty when the object is too tall (`clearance`) or
/// too big for the surface. `[[1, 1]]` when it fits one cell.
pub fn blocks_for(
    size: [f64; 3],
    cell: [f64; 2],
    grid: [usize; 2],
    clearance: Option<f64>,
) -> Vec<[usize; 2]> {
    let [w, d, h] = size;
    if clearance.is_some_and(|c| h > c + EPS) {
        return Vec::new();
    }
    if fits(size, cell, clearance) {
        return vec![[1, 1]];
    }
    let need = |len: f64, c: f64| -> usize {
        let k = ((len - EPS) / c).ceil().max(1.0) as usize;
        // Guard against rounding: the smallest k with len <= k·c (+ EPS).
        if len <= (k as f64 - 1.0) * c + EPS && k > 1 {
            k - 1
        } else if len > k as f64 * c + EPS {
            k + 1
        } else {
            k
        }
    };
    let mut out: Vec<[usize; 2]> = Vec::new();
    for (a, b) in [(w, d), (d, w)] {
        let k = [need(a, cell[0]), need(b, cell[1])];
        if k[0] <= grid[0] && k[1] <= grid[1] {
            out.push(k);
        }
    }
    if out.len() == 2 {
        let (p, q) = (out[0], out[1]);
        if q[0] >= p[0] && q[1] >= p[1] {
            out.truncate(1);
        } else if p[0] >= q[0] && p[1] >= q[1] {
            out.remove(0);
        }
    }
    out
}

/// The slots each object fits (ascending), given the cells and one-cell slots already
/// made; per surface (receptacle, surface, first cell, spanning) the block slots some
/// object needs are appended to `slots` (block shapes in order, positions row by row).
pub(crate) fn fit_slots(
    objects: &[Object],
    receptacles: &[Receptacle],
    cells: &[Cell],
    surfaces: &[(usize, usize, usize, bool)],
    slots: &mut Vec<Slot>,
) -> Vec<Vec<usize>> {
    let n = objects.len();
    let n_surfaces = surfaces.len();
    let mut shapes: Vec<Vec<Vec<[usize; 2]>>> = vec![Vec::with_capacity(n_surfaces); n];
    let mut needed: Vec<Vec<[usize; 2]>> = vec![Vec::new(); n_surfaces];
    for (i, o) in objects.iter().enumerate() {
        for (g, &(j, s, first, spanning)) in surfaces.iter().enumerate() {
            let sf = &receptacles[j].surfaces[s];
            // Either shape the object can take (as it is, or folded).
            let mut b = blocks_for(o.size, cells[first].size, sf.grid, sf.clearance);
            if let Some(folded) = o.folded {
                for k in blocks_for(folded, cells[first].size, sf.grid, sf.clearance) {
                    if !b.contains(&k) {
                        b.push(k);
                    }
                }
                if b.contains(&[1, 1]) {
                    b = vec![[1, 1]];
                }
            }
            if !spanning && b != [[1, 1]] {
                b.clear();
            }
            for &k in &b {
                if k != [1, 1] && !needed[g].contains(&k) {
                    needed[g].push(k);
                }
            }
            shapes[i].push(b);
        }
    }
    // Slots of each (surface, block shape).
    let mut block_slots: Vec<Vec<([usize; 2], Vec<usize>)>> = vec![Vec::new(); n_surfaces];
    for (g, &(j, s, first, _)) in surfaces.iter().enumerate() {
        let grid = receptacles[j].surfaces[s].grid;
        let mut ks = needed[g].clone();
        ks.sort();
        for k in ks {
            let mut ids = Vec::new();
            for iy in 0..=grid[1] - k[1] {
                for ix in 0..=grid[0] - k[0] {
                    let covered: Vec<usize> = (iy..iy + k[1])
                        .flat_map(|y| (ix..ix + k[0]).map(move |x| first + y * grid[0] + x))
                        .collect();
                    let (a, b) = (&cells[covered[0]], &cells[covered[covered.len() - 1]]);
                    ids.push(slots.len());
                    slots.push(Slot {
                        receptacle: j,
                        surface: s,
                        position: (a.position + b.position) / 2.0,
                        cell: [a.size[0] * k[0] as f64, a.size[1] * k[1] as f64],
                        origin: [ix, iy],
                        span: k,
                        cells: covered,
                    });
                }
            }
            block_slots[g].push((k, ids));
        }
    }
    (0..n)
        .map(|i| {
            let mut f = Vec::new();
            for (g, &(_, _, first, _)) in surfaces.iter().enumerate() {
                let end = surfaces.get(g + 1).map_or(cells.len(), |x| x.2);
                for k in &shapes[i][g] {
                    if *k == [1, 1] {
                        f.extend(first..end);
                    } else if let Some((_, ids)) = block_slots[g].iter().find(|(b, _)| b == k) {
                        f.extend(ids.iter().copied());
                    }
                }
            }
            f.sort_unstable();
            f
        })
        .collect()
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
    fn blocks_are_the_smallest_per_orientation() {
        // A 45 × 45 cm pillow on a 45 × 45 cm top of two 22.5 cm cells takes both.
        assert_eq!(
            blocks_for([0.45, 0.45, 0.15], [0.225, 0.45], [2, 1], None),
            vec![[2, 1]]
        );
        // Fits one cell: one cell, whatever the grid.
        assert_eq!(
            blocks_for([0.1, 0.1, 0.1], [0.3, 0.3], [4, 4], None),
            vec![[1, 1]]
        );
        // 0.5 × 0.2 on 0.3 cells: 2×1 as given, 1×2 turned.
        assert_eq!(
            blocks_for([0.5, 0.2, 0.1], [0.3, 0.3], [3, 3], None),
            vec![[2, 1], [1, 2]]
        );
        // Only one row: only the block along x.
        assert_eq!(
            blocks_for([0.5, 0.2, 0.1], [0.3, 0.3], [3, 1], None),
            vec![[2, 1]]
        );
        // Too tall, too big.
        assert!(blocks_for([0.1, 0.1, 0.5], [0.3, 0.3], [3, 3], Some(0.3)).is_empty());
        assert!(blocks_for([1.0, 1.0, 0.1], [0.3, 0.3], [3, 3], None).is_empty());
        // Exact multiples need exactly that many cells.
        assert_eq!(
            blocks_for([0.6, 0.3, 0.1], [0.3, 0.3], [3, 3], None),
            vec![[2, 1], [1, 2]]
        );
        assert_eq!(orientation([0.5, 0.2, 0.1], [0.3, 0.6]), Some(true));
        assert_eq!(orientation([0.2, 0.5, 0.1], [0.3, 0.6]), Some(false));
        assert_eq!(orientation([0.7, 0.5, 0.1], [0.3, 0.6]), None);
    }

    #[test]
    fn soft_goods_take_the_shape_that_fits() {
        // A tea towel hangs 0.4 m tall and folds to 3 cm.
        let (hanging, folded) = ([0.25, 0.03, 0.4], Some([0.25, 0.18, 0.03]));
        // A drawer (12 cm of room): folded only, and turned to fit a 0.2 × 0.3 cell.
        let s = shape_in(hanging, folded, [0.2, 0.3], Some(0.12)).expect("fits folded");
        assert!(s.folded && s.rotated, "{s:?}");
        assert_eq!(s.size, [0.25, 0.18, 0.03]);
        // A rail (4 cm deep, 45 cm of room): as it is, hanging.
        let s = shape_in(hanging, folded, [0.3, 0.04], Some(0.45)).expect("hangs");
        assert!(!s.folded && !s.rotated);
        // Where both fit, it stays as it is; where neither does, nothing.
        assert!(
            !shape_in(hanging, folded, [0.3, 0.3], None)
                .expect("fits")
                .folded
        );
        assert_eq!(shape_in(hanging, folded, [0.1, 0.1], Some(0.12)), None);
        assert_eq!(shape_in(hanging, None, [0.2, 0.3], Some(0.12)), None);
    }

    #[test]
    fn fit_allows_rotation_and_respects_clearance() {
        assert!(fits([0.4, 0.2, 0.1], [0.25, 0.45], None));
        assert!(!fits([0.4, 0.5, 0.1], [0.25, 0.45], None));
        assert!(!fits([0.1, 0.1, 0.3], [0.25, 0.45], Some(0.2)));
    }
}
