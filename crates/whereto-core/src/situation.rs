//! The situation a plan is made in: one room (with the priors in force), one person's
//! preferences for it (weights and facts), and what follows from them — the scene with
//! their usage applied and the hard constraints of their pins and bans. A [`Situation`]
//! owns the preferences; changing them goes through [`Situation::apply`], which checks
//! that the result can still be planned and otherwise changes nothing.

use crate::constructs::Weights;
use crate::planner::{Constraints, PlanError, Problem};
use crate::profile::{Change, Facts, Preferences};
use crate::scene::{Scene, SceneError};
use std::sync::Arc;

#[derive(Debug, Clone)]
pub struct Situation {
    base: Arc<Scene>,
    questionnaire: Option<Weights>,
    preferences: Preferences,
    /// `base` with the person's usage applied: what the planner sees.
    scene: Scene,
    constraints: Constraints,
}

/// What applying preferences to a scene gives: the scene with usage applied, the
/// constraints, and a notice for every fact whose id the scene does not have.
struct Derived {
    scene: Scene,
    constraints: Constraints,
    notices: Vec<String>,
}

fn derive(base: &Scene, facts: &Facts) -> Result<Derived, SceneError> {
    let (scene, unknown) = base.with_usage(&facts.usage)?;
    let mut notices: Vec<String> = unknown
        .iter()
        .map(|id| {
            format!(
                "ignored a stored usage for '{id}': not an object of {}",
                base.id
            )
        })
        .collect();
    let mut resolve = |pairs: Vec<(&String, &String)>, what: &str, arrow: &str| {
        let mut out = Vec::new();
        for (oid, rid) in pairs {
            match (scene.object_index(oid), scene.receptacle_index(rid)) {
                (Some(o), Some(r)) => out.push((o, r)),
                _ => notices.push(format!(
                    "ignored a stored {what} '{oid}' {arrow} '{rid}': unknown id in {}",
                    base.id
                )),
            }
        }
        out
    };
    let pins = resolve(facts.pins.iter().collect(), "pin", "→");
    let bans = resolve(facts.bans.iter().map(|(o, r)| (o, r)).collect(), "ban", "✗");
    Ok(Derived {
        scene,
        constraints: Constraints { pins, bans },
        notices,
    })
}

impl Situation {
    /// The situation of `preferences` in `base`. Facts naming ids the scene does not
    /// have are kept in the preferences but not applied; each gets a notice.
    pub fn new(
        base: Arc<Scene>,
        preferences: Preferences,
    ) -> Result<(Situation, Vec<String>), SceneError> {
        let d = derive(&base, &preferences.facts)?;
        Ok((
            Situation {
                base,
                questionnaire: None,
                preferences,
                scene: d.scene,
                constraints: d.constraints,
            },
            d.notices,
        ))
    }

    /// The situation of `weights` and no facts (a validated scene always has something
    /// used, so nothing can fail).
    pub fn without_facts(base: Arc<Scene>, weights: Weights) -> Situation {
        Situation {
            scene: (*base).clone(),
            base,
            questionnaire: None,
            preferences: Preferences::new(weights),
            constraints: Constraints::default(),
        }
    }

    /// The weights the person's questionnaire answers give (what "reset" goes back to).
    pub fn with_questionnaire(mut self, questionnaire: Option<Weights>) -> Situation {
        self.questionnaire = questionnaire;
        self
    }

    /// The room with the priors in force, before the person's usage.
    pub fn base(&self) -> &Arc<Scene> {
        &self.base
    }
    /// The room as the planner sees it (the person's usage applied).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }
    pub fn weights(&self) -> Weights {
        self.preferences.weights
    }
    pub fn facts(&self) -> &Facts {
        &self.preferences.facts
    }
    pub fn preferences(&self) -> &Preferences {
        &self.preferences
    }
    pub fn constraints(&self) -> &Constraints {
        &self.constraints
    }
    pub fn questionnaire(&self) -> Option<Weights> {
        self.questionnaire
    }

    /// The planning problem.
    pub fn problem(&self) -> Result<Problem<'_>, PlanError> {
        Problem::new(
            &self.scene,
            self.preferences.weights,
            self.constraints.clone(),
        )
    }

    /// Apply one change if the planner can still satisfy the result (a pin or ban that
    /// leaves some object nowhere to go, or usage that is invalid, is refused with the
    /// reason and nothing changes).
    pub fn apply(&mut self, change: &Change) -> Result<(), String> {
        let mut preferences = self.preferences.clone();
        preferences.apply(change);
        let d = derive(&self.base, &preferences.facts).map_err(|e| e.to_string())?;
        Problem::new(&d.scene, preferences.weights, d.constraints.clone())
            .map_err(|e| e.to_string())?;
        self.preferences = preferences;
        self.scene = d.scene;
        self.constraints = d.constraints;
        Ok(())
    }

    /// Replace the preferences (e.g. with the state the store derives after an undo);
    /// returns the notices of [`Situation::new`].
    pub fn replace(&mut self, preferences: Preferences) -> Result<Vec<String>, SceneError> {
        let d = derive(&self.base, &preferences.facts)?;
        self.preferences = preferences;
        self.scene = d.scene;
        self.constraints = d.constraints;
        Ok(d.notices)
    }

    /// Replace the room's priors (e.g. with the ones learned from a demonstration); the
    /// person's preferences stay and are applied again. Returns the notices of
    /// [`Situation::new`].
    pub fn rebase(&mut self, base: Scene) -> Result<Vec<String>, SceneError> {
        let d = derive(&base, &self.preferences.facts)?;
        self.base = Arc::new(base);
        self.scene = d.scene;
        self.constraints = d.constraints;
        Ok(d.notices)
    }

    /// Replace the weights (weights inferred from a demonstration, say).
    pub fn set_weights(&mut self, weights: Weights) {
        self.preferences.weights = weights;
    }

    /// Replace the questionnaire's weights (after an undo of an answer, say).
    pub fn set_questionnaire(&mut self, questionnaire: Option<Weights>) {
        self.questionnaire = questionnaire;
    }

    /// Replace commonsense priors of the room (object, receptacle, score ∈ [0, 1]), e.g.
    /// with scores an LLM derived; the person's usage stays applied.
    pub fn set_commonsense(&mut self, scores: &[(usize, usize, f64)]) {
        let base = Arc::make_mut(&mut self.base);
        for &(o, r, s) in scores {
            base.replace_commonsense(o, r, s);
            self.scene.replace_commonsense(o, r, s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kitchen() -> Arc<Scene> {
        Arc::new(
            crate::scene::reference("kitchen")
                .expect("a reference scene")
                .expect("loads"),
        )
    }

    #[test]
    fn usage_and_pins_apply_and_unknown_ids_are_noticed() {
        let base = kitchen();
        let kettle = base.object_index("electric_kettle").expect("kettle");
        let mut prefs = Preferences::new(Weights::uniform());
        prefs.facts.usage.insert("electric_kettle".into(), 0.5);
        prefs.facts.usage.insert("unicorn".into(), 3.0);
        prefs
            .facts
            .pins
            .insert("electric_kettle".into(), "kitchen_island".into());
        let (s, notices) = Situation::new(base.clone(), prefs).expect("applies");
        assert_eq!(s.scene().objects[kettle].usage, 0.5);
        assert_ne!(base.objects[kettle].usage, 0.5);
        assert_eq!(s.constraints().pins.len(), 1);
        assert_eq!(notices.len(), 1, "{notices:?}");
        assert!(notices[0].contains("unicorn"));
        assert_eq!(s.facts().usage.len(), 2, "unknown facts are kept");
    }

    #[test]
    fn a_refused_change_changes_nothing() {
        let base = kitchen();
        let (mut s, _) =
            Situation::new(base.clone(), Preferences::new(Weights::uniform())).expect("applies");
        let before = s.preferences().clone();
        let mut ids = base.objects.iter().map(|o| o.id.clone());
        let all_zero = ids.try_for_each(|id| {
            s.apply(&Change::UsageSet {
                object: id,
                usage: 0.0,
            })
        });
        assert!(all_zero.is_err(), "the last zero must be refused");
        assert!(s.scene().usage_max() > 0.0);
        assert_ne!(s.preferences(), &before, "the earlier zeros were applied");
        let n = s.facts().usage.len();
        assert_eq!(n, base.n_objects() - 1);
    }
}
