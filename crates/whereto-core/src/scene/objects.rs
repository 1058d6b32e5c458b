//! The validated parts of a scene: objects, and receptacles with their surfaces.

use super::model::Access;
use nalgebra::Vector3;

/// A validated object.
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    pub id: String,
    pub name: String,
    pub size: [f64; 3],
    /// The size when folded (soft goods), when it can be.
    pub folded: Option<[f64; 3]>,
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
