//! The on-disk scene format (serde) — untrusted input, validated into [`super::Scene`].
//!
//! The schema is documented in `scenes/README.md`. Unknown fields are rejected so that a
//! misspelt prior never silently falls back to a default.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub id: String,
    #[serde(default)]
    pub name: Option<String>,
    #[serde(default)]
    pub description: Option<String>,
    /// Ergonomic reach model used to derive accessibility when a receptacle omits it.
    #[serde(default)]
    pub reach: Option<ReachFile>,
    /// Default placement-slot pitch in metres (cells per surface = floor(extent / pitch)).
    #[serde(default)]
    pub slot_pitch: Option<f64>,
    pub objects: Vec<ObjectFile>,
    pub receptacles: Vec<ReceptacleFile>,
    #[serde(default)]
    pub affinities: Vec<AffinityFile>,
    pub commonsense: Vec<CommonsenseFile>,
    /// The same scores as a table: object id → one score per receptacle, in the order of
    /// `receptacles` (compact for large scenes). A pair may be given here or in
    /// `commonsense`, never in both.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub commonsense_rows: Option<BTreeMap<String, Vec<f64>>>,
    /// Optional starting arrangement: object id → receptacle id (the study's Task 2).
    #[serde(default)]
    pub initial: Option<BTreeMap<String, String>>,
    /// Free-form provenance of every prior (source, method, date).
    #[serde(default)]
    pub provenance: BTreeMap<String, serde_json::Value>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReachFile {
    /// Height band (metres) of the primary reach zone, accessibility 1 inside it.
    pub comfortable: [f64; 2],
    /// Accessibility at floor level (z = 0).
    #[serde(default)]
    pub floor: Option<f64>,
    /// Height (metres) at which accessibility reaches `overhead_min`.
    #[serde(default)]
    pub overhead: Option<f64>,
    #[serde(default)]
    pub overhead_min: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectFile {
    pub id: String,
    #[serde(default)]
    pub name: Option<String>,
    /// [w, d, h] in metres; footprint w along x, d along y.
    pub size: [f64; 3],
    /// [w, d, h] when folded, for soft goods (a tea towel hangs 0.4 m tall but folds
    /// flat into a drawer): the object may go wherever either shape fits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub folded: Option<[f64; 3]>,
    /// Usage frequency uᵢ (uses per week).
    pub usage: f64,
    /// Spatial prior location v*ᵢ in the room frame (metres); `null` when the object
    /// has none (f1 is then neutral for it: every placement scores the same).
    pub spatial_prior: Option<[f64; 3]>,
    /// Where the spatial prior comes from (e.g. the anchor it is used at).
    #[serde(default)]
    pub spatial_anchor: Option<String>,
    /// Descriptive tags used by explanations (e.g. "food", "perishable", "cleaning").
    #[serde(default)]
    pub tags: Vec<String>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReceptacleFile {
    pub id: String,
    #[serde(default)]
    pub name: Option<String>,
    /// How the contents are reached: open surface, drawer, door (cupboard/fridge), rail/hook.
    #[serde(default)]
    pub access: Option<Access>,
    /// Accessibility αⱼ ∈ [0, 1]; derived from the reach model when absent.
    #[serde(default)]
    pub accessibility: Option<f64>,
    pub surfaces: Vec<SurfaceFile>,
    #[serde(default)]
    pub tags: Vec<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Access {
    #[default]
    Open,
    Drawer,
    Door,
    Rail,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceFile {
    #[serde(default)]
    pub name: Option<String>,
    /// Centre [x, y, z] of the placement rectangle (z = the surface height).
    pub center: [f64; 3],
    /// Extent [w, d] along x and y.
    pub extent: [f64; 2],
    /// Free height above the surface (objects taller than this do not fit).
    #[serde(default)]
    pub clearance: Option<f64>,
    /// Placement grid [nx, ny]; computed from the slot pitch when absent.
    #[serde(default)]
    pub slots: Option<[usize; 2]>,
    /// May an object take a block of several adjacent cells (default true)? `false` for a
    /// bowl or a divided tray, whose cells do not join into one flat area.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spanning: Option<bool>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AffinityFile {
    pub a: String,
    pub b: String,
    pub value: f64,
    #[serde(default)]
    pub reason: Option<String>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommonsenseFile {
    pub object: String,
    pub receptacle: String,
    pub score: f64,
    /// Short, human wording of why (used as evidence by explanations).
    #[serde(default)]
    pub note: Option<String>,
}
