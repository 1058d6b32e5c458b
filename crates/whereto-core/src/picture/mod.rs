//! Pictures of a plan: the room seen from above (the *floor plan*, x against y) and from
//! the front (the *elevation*, x against height z), computed from the scene's metric
//! geometry. The TUI's canvas and the SVG file both draw a [`Picture`]; nothing here
//! knows about terminals or files.
//!
//! # Frames
//! Everything is in the room frame, in metres: x to the right, y into the room (larger
//! y is the back wall), z up from the floor. A receptacle's *footprint* is the bounding
//! box of its surfaces' x/y rectangles (centre ± extent/2); its *side box* spans the same
//! x range from its lowest surface to its highest top (a surface's height plus its
//! clearance, if it has one). An object is drawn at its slot's placement point (the same
//! `position` that `plan --json` reports), its box `size` standing on the surface.
//! Drawers hide under counters and cupboards hang above them, so footprints overlap in
//! the floor plan; the elevation separates them by height.
//!
//! # Scenes without geometry
//! [`has_real_geometry`] is the rule: a scene has **no real geometry** when it was given
//! as a list of names (`scene::names_only`: its receptacles stand in an abstract row), or
//! when it has at least two receptacles and every surface of every receptacle has its
//! centre at the same (x, y) point (to 1 mm), as a scene file that leaves every surface
//! at the default position does. Such a picture is [`Geometry::Abstract`]: drawers
//! show a tidy grid of boxes ([`grid`]), one per receptacle, sized to its contents,
//! instead of a floor plan that would stack everything on one spot.
//!
//! Labels are fitted by [`labels`] (abbreviated only when they must be) and the SVG text
//! is made by [`svg`].

pub mod grid;
pub mod labels;
pub mod svg;

use crate::scene::Scene;

/// The comfortable reach band (metres) when a scene has no reach model.
pub const DEFAULT_REACH: [f64; 2] = [0.75, 1.35];

/// Surfaces whose centres are closer than this (metres) count as one spot.
pub const SAME_SPOT: f64 = 0.001;

/// An axis-aligned rectangle: `x0 ≤ x1`, `y0 ≤ y1` (in the floor plan y is the room's y;
/// in the elevation it is the height z; in a drawing frame it is whatever that frame uses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Bounds {
    /// The rectangle spanned by two corners (in any order).
    pub fn new(xa: f64, ya: f64, xb: f64, yb: f64) -> Bounds {
        Bounds {
            x0: xa.min(xb),
            y0: ya.min(yb),
            x1: xa.max(xb),
            y1: ya.max(yb),
        }
    }
    /// A `w × h` rectangle centred on (cx, cy).
    pub fn centred(cx: f64, cy: f64, w: f64, h: f64) -> Bounds {
        Bounds::new(cx - w / 2.0, cy - h / 2.0, cx + w / 2.0, cy + h / 2.0)
    }
    /// A point.
    pub fn point(x: f64, y: f64) -> Bounds {
        Bounds::new(x, y, x, y)
    }
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }
    pub fn centre(&self) -> (f64, f64) {
        ((self.x0 + self.x1) / 2.0, (self.y0 + self.y1) / 2.0)
    }
    /// The smallest rectangle holding both.
    pub fn union(&self, o: &Bounds) -> Bounds {
        Bounds {
            x0: self.x0.min(o.x0),
            y0: self.y0.min(o.y0),
            x1: self.x1.max(o.x1),
            y1: self.y1.max(o.y1),
        }
    }
    /// Grown by `m` on every side.
    pub fn expand(&self, m: f64) -> Bounds {
        Bounds {
            x0: self.x0 - m,
            y0: self.y0 - m,
            x1: self.x1 + m,
            y1: self.y1 + m,
        }
    }
    /// Whether the two share interior (touching edges do not count).
    pub fn overlaps(&self, o: &Bounds) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    /// Whether `o` lies inside (edges included).
    pub fn contains(&self, o: &Bounds) -> bool {
        o.x0 >= self.x0 && o.x1 <= self.x1 && o.y0 >= self.y0 && o.y1 <= self.y1
    }
    /// Distance between the two rectangles (0 when they touch or overlap).
    pub fn distance(&self, o: &Bounds) -> f64 {
        let dx = (o.x0 - self.x1).max(self.x0 - o.x1).max(0.0);
        let dy = (o.y0 - self.y1).max(self.y0 - o.y1).max(0.0);
        dx.hypot(dy)
    }
}

/// One placement surface, as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceShape {
    /// The surface's x/y rectangle.
    pub rect: Bounds,
    /// Its height.
    pub z: f64,
    /// Free height above it, if the scene gives one.
    pub clearance: Option<f64>,
}

impl SurfaceShape {
    /// Its side box (x range, from its height up by its clearance; flat without one).
    pub fn side(&self) -> Bounds {
        Bounds::new(
            self.rect.x0,
            self.z,
            self.rect.x1,
            self.z + self.clearance.unwrap_or(0.0),
        )
    }
}

/// A receptacle, as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceptacleShape {
    pub receptacle: usize,
    /// Bounding box of the surfaces' x/y rectangles.
    pub footprint: Bounds,
    /// x range of the footprint, from the lowest surface (y0) to the highest top (y1 =
    /// a surface's height plus its clearance).
    pub side: Bounds,
    pub surfaces: Vec<SurfaceShape>,
}

/// A placed object, as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectMark {
    pub object: usize,
    pub receptacle: usize,
    pub slot: usize,
    /// The slot's placement point [x, y, z] (z = the surface height).
    pub position: [f64; 3],
    /// [w, d, h] in metres.
    pub size: [f64; 3],
    /// Where it was before the last replan, when it moved to another receptacle.
    pub from: Option<[f64; 3]>,
}

/// Whether the scene's positions describe a room.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Geometry {
    /// Real extents and positions: draw the floor plan and the elevation.
    Metric,
    /// No real geometry ([`has_real_geometry`]): draw a grid of boxes.
    Abstract,
}

/// Everything needed to draw a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Picture {
    pub geometry: Geometry,
    /// What the floor plan shows (x, y): every footprint and object, plus a margin.
    pub floor: Bounds,
    /// What the elevation shows (x, z): the floor plan's x range, z from the floor to
    /// above the highest top, object and reach band.
    pub side: Bounds,
    /// The comfortable reach band [low, high] (metres) of the scene's reach model.
    pub reach: [f64; 2],
    /// One per receptacle, in scene order.
    pub receptacles: Vec<ReceptacleShape>,
    /// One per placed object, in scene order.
    pub objects: Vec<ObjectMark>,
}

/// The rule for "no real geometry" (see the module documentation): a room given as a
/// list of names (its layout is abstract: a row of receptacles, not where they stand), or
/// at least two receptacles with every surface centre at one (x, y) point.
pub fn has_real_geometry(scene: &Scene) -> bool {
    if scene.is_names_only() {
        return false;
    }
    let mut centres = scene
        .receptacles
        .iter()
        .flat_map(|r| r.surfaces.iter())
        .map(|s| (s.center.x, s.center.y));
    let Some((x, y)) = centres.next() else {
        return false;
    };
    let all_same = centres.all(|(a, b)| (a - x).abs() < SAME_SPOT && (b - y).abs() < SAME_SPOT);
    !(all_same && scene.receptacles.len() >= 2)
}

/// The comfortable reach band of the scene's reach model, else [`DEFAULT_REACH`].
pub fn reach_band(scene: &Scene) -> [f64; 2] {
    scene
        .file
        .reach
        .as_ref()
        .map_or(DEFAULT_REACH, |r| r.comfortable)
}

impl Picture {
    /// The picture of `arrangement` (a slot per object). Slots that do not exist are left
    /// out rather than trusted.
    pub fn new(scene: &Scene, arrangement: &[usize]) -> Picture {
        let receptacles: Vec<ReceptacleShape> = scene
            .receptacles
            .iter()
            .enumerate()
            .map(|(r, rec)| {
                let surfaces: Vec<SurfaceShape> = rec
                    .surfaces
                    .iter()
                    .map(|s| SurfaceShape {
                        rect: Bounds::centred(s.center.x, s.center.y, s.extent[0], s.extent[1]),
                        z: s.center.z,
                        clearance: s.clearance,
                    })
                    .collect();
                let footprint = surfaces
                    .iter()
                    .map(|s| s.rect)
                    .reduce(|a, b| a.union(&b))
                    .unwrap_or(Bounds::point(0.0, 0.0));
                let low = surfaces.iter().map(|s| s.z).fold(f64::INFINITY, f64::min);
                let high = surfaces
                    .iter()
                    .map(|s| s.z + s.clearance.unwrap_or(0.0))
                    .fold(f64::NEG_INFINITY, f64::max);
                let (low, high) = if low.is_finite() {
                    (low, high)
                } else {
                    (0.0, 0.0)
                };
                ReceptacleShape {
                    receptacle: r,
                    footprint,
                    side: Bounds::new(footprint.x0, low, footprint.x1, high),
                    surfaces,
                }
            })
            .collect();
        let objects: Vec<ObjectMark> = arrangement
            .iter()
            .enumerate()
            .filter_map(|(i, &s)| {
                let slot = scene.slots.get(s)?;
                let object = scene.objects.get(i)?;
                Some(ObjectMark {
                    object: i,
                    receptacle: slot.receptacle,
                    slot: s,
                    position: [slot.position.x, slot.position.y, slot.position.z],
                    size: scene.shape(i, s).map_or(object.size, |x| x.size),
                    from: None,
                })
            })
            .collect();
        let mut picture = Picture {
            geometry: if has_real_geometry(scene) {
                Geometry::Metric
            } else {
                Geometry::Abstract
            },
            floor: Bounds::point(0.0, 0.0),
            side: Bounds::point(0.0, 0.0),
            reach: reach_band(scene),
            receptacles,
            objects,
        };
        picture.fit_bounds();
        picture
    }

    /// Mark the objects in `moved` as moved in the last replan, from where they were in
    /// `previous` (a slot per object of the same scene).
    pub fn with_moves(mut self, scene: &Scene, previous: &[usize], moved: &[usize]) -> Picture {
        for m in &mut self.objects {
            if !moved.contains(&m.object) {
                continue;
            }
            if let Some(slot) = previous.get(m.object).and_then(|&s| scene.slots.get(s)) {
                m.from = Some([slot.position.x, slot.position.y, slot.position.z]);
            }
        }
        self.fit_bounds();
        self
    }

    /// The object marks in receptacle `r`.
    pub fn in_receptacle(&self, r: usize) -> impl Iterator<Item = &ObjectMark> {
        self.objects.iter().filter(move |m| m.receptacle == r)
    }

    /// The mark of object `i`, if it is placed.
    pub fn object(&self, i: usize) -> Option<&ObjectMark> {
        self.objects.iter().find(|m| m.object == i)
    }

    fn fit_bounds(&mut self) {
        let mut floor: Option<Bounds> = None;
        let mut add = |b: Bounds| floor = Some(floor.map_or(b, |f| f.union(&b)));
        for r in &self.receptacles {
            add(r.footprint);
        }
        for m in &self.objects {
            add(Bounds::point(m.position[0], m.position[1]));
            if let Some(f) = m.from {
                add(Bounds::point(f[0], f[1]));
            }
        }
        let floor = floor.unwrap_or(Bounds::new(0.0, 0.0, 1.0, 1.0));
        let margin = (floor.width().max(floor.height()) * 0.03).max(0.05);
        self.floor = floor.expand(margin);
        let top = self
            .receptacles
            .iter()
            .map(|r| r.side.y1)
            .chain(self.objects.iter().map(|m| m.position[2] + m.size[2]))
            .chain([self.reach[1]])
            .fold(0.0, f64::max);
        self.side = Bounds::new(self.floor.x0, 0.0, self.floor.x1, top + margin.max(0.1));
    }
}

/// The first sentence of an explanation (its one-line reason): up to the first ". ",
/// "! " or "? " that ends a sentence, or all of it.
pub fn first_sentence(text: &str) -> &str {
    let text = text.trim();
    let bytes = text.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        if matches!(b, b'.' | b'!' | b'?')
            && bytes.get(i + 1) == Some(&b' ')
            && bytes
                .get(i + 2)
                .is_some_and(|c| c.is_ascii_uppercase() || !c.is_ascii())
        {
            return &text[..=i];
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kitchen() -> Scene {
        crate::scene::loaded_reference("kitchen")
    }

    #[test]
    fn reference_scenes_have_real_geometry_and_names_only_do_not() {
        assert!(has_real_geometry(&kitchen()));
        let living = crate::scene::loaded_reference("living_room");
        assert!(has_real_geometry(&living));
        // Every surface at the same spot: no real geometry.
        let mut file = kitchen().file.clone();
        for r in &mut file.receptacles {
            for s in &mut r.surfaces {
                s.center = [0.0, 0.0, 0.9];
            }
        }
        let flat = crate::scene::from_scene_file(file, "test").unwrap();
        assert!(!has_real_geometry(&flat));
        let p = Picture::new(&flat, &vec![0; flat.n_objects()]);
        assert_eq!(p.geometry, Geometry::Abstract);
        // A room given as names: its row of receptacles is not where they stand.
        use crate::dialogue::{Embeddings, VectorKind};
        use crate::scene::{names_derived, names_only};
        let v = serde_json::json!({"id": "shed", "receptacles": ["bench", "rack"],
            "objects": ["saw", "rope"]});
        let parsed = names_only::parse(&v, "t").unwrap();
        let derived =
            names_derived::derive_with(&parsed, &Embeddings::new(VectorKind::None), false);
        let file = names_derived::to_scene_file(&parsed, &derived, "t").unwrap();
        let names = crate::scene::from_scene_file(file, "t").unwrap();
        assert!(!has_real_geometry(&names));
    }

    #[test]
    fn picture_follows_the_slots_and_bounds_hold_everything() {
        let scene = kitchen();
        let arrangement: Vec<usize> = (0..scene.n_objects()).map(|i| scene.fits[i][0]).collect();
        let p = Picture::new(&scene, &arrangement);
        assert_eq!(p.geometry, Geometry::Metric);
        assert_eq!(p.receptacles.len(), scene.n_receptacles());
        assert_eq!(p.objects.len(), scene.n_objects());
        assert_eq!(p.reach, DEFAULT_REACH);
        for m in &p.objects {
            let s = &scene.slots[arrangement[m.object]];
            assert_eq!(m.position, [s.position.x, s.position.y, s.position.z]);
            assert!(
                p.floor
                    .contains(&Bounds::point(m.position[0], m.position[1]))
            );
            assert!(p.side.y1 > m.position[2]);
        }
        for r in &p.receptacles {
            assert!(p.floor.contains(&r.footprint));
            assert!(r.side.y0 <= r.side.y1);
        }
        // The fridge: three shelves of 0.6 × 0.5 m at x 3.65, y 3.2; top shelf 1.2 + 0.28.
        let fridge = &p.receptacles[scene.receptacle_index("fridge_interior").unwrap()];
        assert!((fridge.footprint.x0 - 3.35).abs() < 1e-9);
        assert!((fridge.footprint.y1 - 3.45).abs() < 1e-9);
        assert!((fridge.side.y0 - 0.5).abs() < 1e-9 && (fridge.side.y1 - 1.48).abs() < 1e-9);
    }

    #[test]
    fn moves_remember_where_objects_were() {
        let scene = kitchen();
        let now: Vec<usize> = (0..scene.n_objects()).map(|i| scene.fits[i][0]).collect();
        let mut before = now.clone();
        before[2] = *scene.fits[2].last().unwrap();
        let p = Picture::new(&scene, &now).with_moves(&scene, &before, &[2]);
        let s = &scene.slots[before[2]].position;
        assert_eq!(p.objects[2].from, Some([s.x, s.y, s.z]));
        assert!(p.objects.iter().filter(|m| m.from.is_some()).count() == 1);
        // Bad slot numbers are left out, never indexed.
        let q = Picture::new(&scene, &[usize::MAX, 0]);
        assert_eq!(q.objects.len(), 1);
    }

    #[test]
    fn living_room_reads_its_reach_model() {
        let living = crate::scene::loaded_reference("living_room");
        let p = Picture::new(&living, &[]);
        assert_eq!(p.reach, [0.4, 1.35]);
    }

    #[test]
    fn first_sentence_stops_at_the_end_of_the_first_sentence() {
        assert_eq!(
            first_sentence("Apples → bowl, mainly for x: e.g. this. The rest is here."),
            "Apples → bowl, mainly for x: e.g. this."
        );
        assert_eq!(first_sentence("  One only "), "One only");
        assert_eq!(first_sentence("R 0.5 vs. 0.4. Next"), "R 0.5 vs. 0.4.");
    }

    #[test]
    fn bounds_arithmetic() {
        let a = Bounds::new(1.0, 1.0, 0.0, 0.0);
        assert_eq!((a.x0, a.y1), (0.0, 1.0));
        let b = Bounds::new(2.0, 0.0, 3.0, 1.0);
        assert!(!a.overlaps(&b));
        assert!((a.distance(&b) - 1.0).abs() < 1e-12);
        assert!(a.union(&b).contains(&b));
    }
}
