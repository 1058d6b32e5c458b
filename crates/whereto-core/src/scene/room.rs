//! The validated scene: indices everywhere, dense prior tables, precomputed slots.

use super::affinity::Affinity;
use super::error::SceneError;
use super::geometry::{self, Cell, Slot};
use super::model::SceneFile;
use super::objects::{Object, Receptacle};
use std::collections::{BTreeMap, BTreeSet};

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
    /// The (object, receptacle) pairs whose commonsense score was read from the names'
    /// similarity alone (a names-only room, where neither Housekeep's votes nor an LLM
    /// gave it): explanations then say "going by the names", not "most people".
    pub commonsense_from_names: BTreeSet<(usize, usize)>,
    /// The objects whose commonsense scores blend the room's with what the person
    /// showed (objects not shown, after a demonstration: `learn::generalise`):
    /// explanations then say "going by your examples and …", not the room's alone.
    pub commonsense_learned: BTreeSet<usize>,
    /// The objects whose usage the person gave in the scene file itself (a names-only
    /// room's `usage_per_week`): a demonstration does not overrule it.
    pub usage_stated: BTreeSet<usize>,
    /// The objects whose usage was learned from where the person put them
    /// (`learn::reach`): explanations then say so. Setting a usage forgets it.
    pub usage_learned: BTreeSet<usize>,
    /// The receptacles whose accessibility is a placeholder, not a measure (a names-only
    /// room's receptacle without `height_m`: the neutral 0.5): where something was put
    /// there says nothing about how often it is used.
    pub accessibility_unknown: BTreeSet<usize>,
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
    /// Does object `object` fit some slot of receptacle `receptacle`? (`false` for ids out
    /// of range.)
    pub fn fits_in(&self, object: usize, receptacle: usize) -> bool {
        self.fits.get(object).into_iter().flatten().any(|&s| {
            self.slots
                .get(s)
                .is_some_and(|slot| slot.receptacle == receptacle)
        })
    }
    /// Is object `object` turned by 90° in slot `slot` (its footprint's w along the
    /// surface's y axis)? `None` when it does not fit there.
    pub fn rotated(&self, object: usize, slot: usize) -> Option<bool> {
        self.shape(object, slot).map(|s| s.rotated)
    }
    /// The shape object `object` takes in slot `slot`: as it is when it fits, else
    /// folded (soft goods), and turned or not. `None` when it does not fit there.
    pub fn shape(&self, object: usize, slot: usize) -> Option<geometry::Shape> {
        let (o, s) = (self.objects.get(object)?, self.slots.get(slot)?);
        let clearance = self
            .receptacles
            .get(s.receptacle)
            .and_then(|r| r.surfaces.get(s.surface))
            .and_then(|sf| sf.clearance);
        geometry::shape_in(o.size, o.folded, s.cell, clearance)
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
    /// Was the room given as a list of names (`scene::names_only`)? Its priors are derived
    /// and its layout is abstract.
    pub fn is_names_only(&self) -> bool {
        self.provenance.get("format").and_then(|f| f.as_str()) == Some("names-only")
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
    /// The receptacle of the slot among `slots` nearest to `point` (`None`: no slots).
    pub fn receptacle_nearest(
        &self,
        point: nalgebra::Vector3<f64>,
        slots: impl IntoIterator<Item = usize>,
    ) -> Option<usize> {
        slots
            .into_iter()
            .filter_map(|s| self.slots.get(s))
            .map(|s| (s.receptacle, (s.position - point).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(r, _)| r)
    }
    /// Largest usage frequency u_max (> 0 by validation).
    pub fn usage_max(&self) -> f64 {
        self.objects.iter().map(|o| o.usage).fold(0.0, f64::max)
    }
    /// Replace the commonsense table (e.g. with LLM-derived priors). Values are clamped
    /// to [0, 1]; the caller is responsible for having validated ids.
    pub fn set_commonsense(&mut self, object: usize, receptacle: usize, score: f64) {
        let m = self.receptacles.len();
        self.commonsense[object * m + receptacle] = score.clamp(0.0, 1.0);
    }
    /// [`Scene::set_commonsense`] with a score from another source than the names (an
    /// LLM's): the pair is no longer [`Scene::commonsense_from_names`].
    pub fn replace_commonsense(&mut self, object: usize, receptacle: usize, score: f64) {
        self.set_commonsense(object, receptacle, score);
        self.commonsense_from_names.remove(&(object, receptacle));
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
        self.usage_learned.remove(&object);
        Ok(())
    }
}
