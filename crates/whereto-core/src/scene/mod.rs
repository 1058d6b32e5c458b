//! Scenes: the model of a room (objects, receptacles, surfaces, priors), loading from
//! untrusted JSON, validation, and the discrete placement slots the planner acts on.
//!
//! Feasibility design: every surface is tiled into a grid of disjoint cells. A slot (a
//! placement) is a block of `kx × ky` adjacent cells of one surface — one cell for most
//! objects. An object may take a slot when its footprint (possibly turned by 90°) fits
//! inside the block, the block is the smallest it needs for that orientation, and its
//! height fits under the surface's clearance. No two objects share a cell. Because cells
//! are disjoint and footprints lie inside their blocks, any arrangement whose slots share
//! no cell satisfies surface containment and non-overlap by construction
//! ([`Scene::check_arrangement`] checks exactly that).

mod geometry;
pub mod matching;
pub mod model;
pub mod names_only;
pub mod synthetic;
mod usage;
mod validate;

pub use geometry::{Cell, Slot, orientation, reach_accessibility};
pub use model::{Access, SceneFile};
pub use validate::{
    MAX_FILE_BYTES, MAX_OBJECTS, MAX_RECEPTACLES, SceneError, from_json_bytes, from_json_str,
    from_scene_file,
};

use nalgebra::Vector3;
use std::collections::BTreeMap;

/// A validated object.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    pub id: String,
    pub name: String,
    pub size: [f64; 3],
    pub usage: f64,
    /// v*ᵢ; `None` when the object has none (f1 neutral for it).
    pub spatial_prior: Option<Vector3<f64>>,
    pub spatial_anchor: Option<String>,
    pub tags: Vec<String>,
}

/// A validated surface of a receptacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    pub name: Option<String>,
    pub center: Vector3<f64>,
    pub extent: [f64; 2],
    pub clearance: Option<f64>,
    pub grid: [usize; 2],
}

/// Where an accessibility value came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AccessibilitySource {
    Given,
    Derived,
}

/// A validated receptacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Receptacle {
    pub id: String,
    pub name: String,
    pub access: Access,
    pub accessibility: f64,
    pub accessibility_source: AccessibilitySource,
    pub surfaces: Vec<Surface>,
    pub tags: Vec<String>,
}

/// A validated scene: indices everywhere, dense prior tables, precomputed slots.
#[derive(Debug, Clone)]
pub struct Scene {
    pub id: String,
    pub name: String,
    pub description: Option<String>,
    /// Where the scene came from (`embedded:kitchen` or a path), for error messages.
    pub source: String,
    pub objects: Vec<Object>,
    pub receptacles: Vec<Receptacle>,
    /// The non-zero affinities σ as symmetric adjacency lists (see [`Affinity`]).
    pub affinity: Affinity,
    /// Reasons given for affinities, keyed by (min, max) object index.
    pub affinity_reasons: BTreeMap<(usize, usize), String>,
    /// N×M commonsense scores (row-major, object-major).
    pub commonsense: Vec<f64>,
    pub commonsense_notes: BTreeMap<(usize, usize), String>,
    /// All cells of all surfaces (surface by surface, row by row).
    pub cells: Vec<Cell>,
    /// All placement slots: first one slot per cell (in the order of `cells`), then the
    /// blocks of several cells that some object needs.
    pub slots: Vec<Slot>,
    /// For every object, the slots it can take (ascending): the placements that are
    /// physically possible for it, whatever else is in the room.
    pub fits: Vec<Vec<usize>>,
    /// Optional initial arrangement: receptacle index per object.
    pub initial: Option<Vec<usize>>,
    pub provenance: BTreeMap<String, serde_json::Value>,
    /// The file as given (kept so a scene can be re-written with new priors).
    pub file: SceneFile,
}

impl Object {
    /// The f1 term of this object at `position`: 1 / (1 + ‖v − v*‖), or
    /// [`crate::constructs::NEUTRAL_SPATIAL`] when it has no spatial prior.
    pub fn spatial_term(&self, position: &Vector3<f64>) -> f64 {
        match &self.spatial_prior {
            Some(prior) => crate::constructs::terms::spatial_term(position, prior),
            None => crate::constructs::terms::NEUTRAL_SPATIAL,
        }
    }
}

impl Scene {
    pub fn n_objects(&self) -> usize {
        self.objects.len()
    }
    pub fn n_receptacles(&self) -> usize {
        self.receptacles.len()
    }
    /// Affinity σᵢⱼ (0 for pairs not given).
    pub fn sigma(&self, i: usize, j: usize) -> f64 {
        self.affinity.get(i, j)
    }
    /// The objects with a non-zero affinity to object `i`, ascending, with σ.
    pub fn partners(&self, i: usize) -> &[(usize, f64)] {
        self.affinity.row(i)
    }
    /// Do slots `a` and `b` share a cell?
    pub fn slots_overlap(&self, a: usize, b: usize) -> bool {
        self.slots[a].overlaps(&self.slots[b])
    }
    /// Is object `object` turned by 90° in slot `slot` (its footprint's w along the
    /// surface's y axis)? `None` when it does not fit there.
    pub fn rotated(&self, object: usize, slot: usize) -> Option<bool> {
        geometry::orientation(self.objects[object].size, self.slots[slot].cell)
    }
    /// Check that an arrangement (slot per object) is feasible: every object in a slot it
    /// fits, and no two objects sharing a cell. The error names the first problem.
    pub fn check_arrangement(&self, arrangement: &[usize]) -> Result<(), String> {
        if arrangement.len() != self.objects.len() {
            return Err(format!(
                "{} placements for {} objects",
                arrangement.len(),
                self.objects.len()
            ));
        }
        let mut owner: Vec<Option<usize>> = vec![None; self.cells.len()];
        for (i, &s) in arrangement.iter().enumerate() {
            if s >= self.slots.len() {
                return Err(format!("{}: slot {s} does not exist", self.objects[i].id));
            }
            if self.fits[i].binary_search(&s).is_err() {
                return Err(format!("{} does not fit slot {s}", self.objects[i].id));
            }
            for &c in &self.slots[s].cells {
                if let Some(j) = owner[c] {
                    return Err(format!(
                        "{} and {} share cell {c}",
                        self.objects[j].id, self.objects[i].id
                    ));
                }
                owner[c] = Some(i);
            }
        }
        Ok(())
    }
    pub fn commonsense_score(&self, object: usize, receptacle: usize) -> f64 {
        self.commonsense[object * self.receptacles.len() + receptacle]
    }
    pub fn object_index(&self, id: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.id == id)
    }
    pub fn receptacle_index(&self, id: &str) -> Option<usize> {
        self.receptacles.iter().position(|r| r.id == id)
    }
    /// Largest usage frequency u_max (> 0 by validation).
    pub fn usage_max(&self) -> f64 {
        self.objects.iter().map(|o| o.usage).fold(0.0, f64::max)
    }
    /// Replace the commonsense table (e.g. with LLM-derived priors). Values are clamped
    /// to [0,1]; the caller is responsible for having validated ids.
    pub fn set_commonsense(&mut self, object: usize, receptacle: usize, score: f64) {
        let m = self.receptacles.len();
        self.commonsense[object * m + receptacle] = score.clamp(0.0, 1.0);
    }
    /// Override one object's usage frequency (a person's stated habit). Negative or
    /// non-finite values are rejected.
    pub fn set_usage(&mut self, object: usize, usage: f64) -> Result<(), SceneError> {
        if !usage.is_finite() || usage < 0.0 {
            return Err(SceneError::Invalid {
                source_name: self.source.clone(),
                field: format!("objects[{}].usage", self.objects[object].id),
                problem: format!("expected a finite number >= 0, got {usage}"),
            });
        }
        self.objects[object].usage = usage;
        Ok(())
    }
}

/// Symmetric sparse affinities: for every object the partners with σ ≠ 0, ascending.
/// Memory grows with N + pairs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Affinity {
    offsets: Vec<usize>,
    entries: Vec<(usize, f64)>,
}

impl Affinity {
    /// From unordered pairs (i, j, σ), i ≠ j, each pair once; zeros are dropped.
    pub fn from_pairs(n: usize, pairs: &[(usize, usize, f64)]) -> Affinity {
        let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        for &(i, j, v) in pairs {
            if v != 0.0 && i != j && i < n && j < n {
                rows[i].push((j, v));
                rows[j].push((i, v));
            }
        }
        let mut offsets = Vec::with_capacity(n + 1);
        let mut entries = Vec::with_capacity(2 * pairs.len());
        offsets.push(0);
        for mut r in rows {
            r.sort_by_key(|e| e.0);
            r.dedup_by_key(|e| e.0);
            entries.extend(r);
            offsets.push(entries.len());
        }
        Affinity { offsets, entries }
    }
    /// σᵢⱼ (0 when not given or out of range).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let row = self.row(i);
        row.binary_search_by_key(&j, |e| e.0)
            .map_or(0.0, |k| row[k].1)
    }
    /// Object i's partners (j, σᵢⱼ), ascending in j.
    pub fn row(&self, i: usize) -> &[(usize, f64)] {
        match (self.offsets.get(i), self.offsets.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.entries[a..b],
            _ => &[],
        }
    }
    /// Number of unordered pairs with σ ≠ 0.
    pub fn n_pairs(&self) -> usize {
        self.entries.len() / 2
    }
    /// Every unordered pair (i, j, σ) with i < j, in (i, j) order.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.offsets.len().saturating_sub(1)).flat_map(move |i| {
            self.row(i)
                .iter()
                .filter(move |e| e.0 > i)
                .map(move |&(j, v)| (i, j, v))
        })
    }
}

/// The reference scenes shipped with whereto (embedded at compile time).
pub const REFERENCE_SCENES: &[(&str, &str)] = &[
    ("kitchen", include_str!("../../../../scenes/kitchen.json")),
    (
        "living_room",
        include_str!("../../../../scenes/living_room.json"),
    ),
];

/// A reference scene by id (`kitchen`, `living_room`); `None` for any other name.
pub fn reference(id: &str) -> Option<Result<Scene, SceneError>> {
    REFERENCE_SCENES
        .iter()
        .find(|(known, _)| *known == id)
        .map(|(id, text)| from_json_str(text, &format!("embedded:{id}")))
}

/// The error for a name that is neither a reference scene nor a file.
pub fn not_found(name: &str) -> SceneError {
    SceneError::NotFound {
        name: name.to_string(),
        known: REFERENCE_SCENES
            .iter()
            .map(|(id, _)| id.to_string())
            .collect(),
    }
}
