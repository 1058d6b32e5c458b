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

mod affinity;
mod error;
mod geometry;
pub mod matching;
pub mod model;
pub mod names_derived;
pub mod names_layout;
pub mod names_only;
mod objects;
pub mod place_names;
mod reference;
mod room;
pub mod synthetic;
mod usage;
mod validate;

pub use affinity::Affinity;
pub use error::SceneError;
pub use geometry::{Cell, Shape, Slot, orientation, reach_accessibility, shape_in};
pub use model::{Access, SceneFile};
pub use objects::{AccessibilitySource, Object, Receptacle, Surface};
#[cfg(test)]
pub(crate) use reference::loaded_reference;
pub use reference::{REFERENCE_SCENES, not_found, reference};
pub use room::Scene;
pub use validate::{
    MAX_FILE_BYTES, MAX_OBJECTS, MAX_RECEPTACLES, MAX_SLOTS, from_json_bytes, from_json_str,
    from_scene_file,
};
