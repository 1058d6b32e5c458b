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

/// A reference scene that must load (for the core's unit tests).
#[cfg(test)]
pub(crate) fn loaded_reference(id: &str) -> Scene {
    reference(id).expect("a reference scene").expect("it loads")
}

/// The error for a name that is neither a reference scene nor a file.
pub fn not_found(name: &str) -> SceneError {
    SceneError::NotFound {
        // A scene argument is untrusted and may be huge: quote at most 80 characters.
        name: crate::text::sanitize_snippet(name, 80),
        known: REFERENCE_SCENES
            .iter()
            .map(|(id, _)| id.to_string())
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_unknown_scene_name_is_quoted_short_and_clean() {
        let name = format!("\u{1b}[31m{}", "x".repeat(5000));
        let msg = not_found(&name).to_string();
        assert!(msg.len() < 300, "{} bytes", msg.len());
        assert!(!msg.contains('\u{1b}'));
        assert!(msg.contains('…') && msg.contains("kitchen"));
    }
}
