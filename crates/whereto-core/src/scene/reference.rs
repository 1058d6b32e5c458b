//! The reference scenes shipped with whereto, and the error for an unknown name.

use super::error::SceneError;
use super::room::Scene;
use super::validate::from_json_str;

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
