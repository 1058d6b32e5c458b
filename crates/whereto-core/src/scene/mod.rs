//! Scenes: the model of a room (objects, receptacles, surfaces, priors), loading from
//! untrusted JSON, validation, and the discrete placement slots the planner acts on.
//!
//! Feasibility design: every surface is tiled into a grid of disjoint cells (slots). An
//! object may occupy a slot when its footprint (possibly turned by 90°) fits inside the
//! cell and its height fits under the surface's clearance. One object per slot. Because
//! cells are disjoint and footprints lie inside their cells, any arrangement with unique
//! slots satisfies surface containment and non-overlap by construction.

mod geometry;
pub mod matching;
pub mod model;
pub mod synthetic;
mod usage;
mod validate;

pub use geometry::{Slot, reach_accessibility};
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
    pub spatial_prior: Vector3<f64>,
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
    /// Symmetric N×N affinity matrix σ (row-major), zero diagonal.
    pub affinity: Vec<f64>,
    /// Reasons given for affinities, keyed by (min, max) object index.
    pub affinity_reasons: BTreeMap<(usize, usize), String>,
    /// N×M commonsense scores (row-major, object-major).
    pub commonsense: Vec<f64>,
    pub commonsense_notes: BTreeMap<(usize, usize), String>,
    /// All placement slots of all surfaces.
    pub slots: Vec<Slot>,
    /// For every object, the slots it fits in (ascending).
    pub fits: Vec<Vec<usize>>,
    /// Optional initial arrangement: receptacle index per object.
    pub initial: Option<Vec<usize>>,
    pub provenance: BTreeMap<String, serde_json::Value>,
    /// The file as given (kept so a scene can be re-written with new priors).
    pub file: SceneFile,
}

impl Scene {
    pub fn n_objects(&self) -> usize {
        self.objects.len()
    }
    pub fn n_receptacles(&self) -> usize {
        self.receptacles.len()
    }
    pub fn sigma(&self, i: usize, j: usize) -> f64 {
        self.affinity[i * self.objects.len() + j]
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
