//! A person's own usage frequencies applied to a scene: the one place a usage rule
//! takes effect.

use super::error::SceneError;
use super::room::Scene;
use std::collections::BTreeMap;

impl Scene {
    /// This scene with the usage overrides (object id → uses per week) applied; ids not
    /// in the scene are skipped and returned, never guessed. Refuses a negative or
    /// non-finite usage, and overrides that leave nothing used at all (f2 compares usage
    /// with the most used object).
    pub fn with_usage(
        &self,
        usage: &BTreeMap<String, f64>,
    ) -> Result<(Scene, Vec<String>), SceneError> {
        let mut scene = self.clone();
        let mut unknown = Vec::new();
        for (id, &u) in usage {
            match scene.object_index(id) {
                Some(o) => scene.set_usage(o, u)?,
                None => unknown.push(id.clone()),
            }
        }
        if scene.usage_max() <= 0.0 {
            return Err(SceneError::Invalid {
                source_name: scene.source.clone(),
                field: "usage".into(),
                problem: "at least one object must be used sometimes (all usage is 0)".into(),
            });
        }
        Ok((scene, unknown))
    }
}
