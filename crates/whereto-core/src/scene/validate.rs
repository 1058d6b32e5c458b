//! Loading and validating scene files. Every error names the file and the field.

use super::affinity::Affinity;
use super::error::SceneError;
use super::geometry::{self, Cell, Reach, Slot};
use super::matching::{ARRANGE_NODES, Arranged, arrange};
use super::model::*;
use super::objects::{AccessibilitySource, Object, Receptacle, Surface};
use super::room::Scene;
use nalgebra::Vector3;
use std::collections::{BTreeMap, HashMap};

/// Upper bounds that keep every later table (objects × slots) small enough.
pub const MAX_OBJECTS: usize = 1000;
pub const MAX_RECEPTACLES: usize = 500;
/// Placement slots (cells plus blocks) and, separately, cells.
pub const MAX_SLOTS: usize = 5000;
/// Scene files are read up to this size. The largest scene `scene synthetic` writes
/// (MAX_OBJECTS × MAX_RECEPTACLES, see `synthetic::synthetic`) fits well under it.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Parse and validate a scene file's bytes (a UTF-8 byte-order mark is allowed);
/// `source_name` is what errors call the file.
pub fn from_json_bytes(bytes: &[u8], source_name: &str) -> Result<Scene, SceneError> {
    let text = std::str::from_utf8(bytes).map_err(|e| SceneError::Parse {
        source_name: source_name.to_string(),
        error: format!("not UTF-8 text ({e})"),
    })?;
    from_json_str(text, source_name)
}

pub fn from_json_str(text: &str, source_name: &str) -> Result<Scene, SceneError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let file: SceneFile = serde_json::from_str(text).map_err(|e| SceneError::Parse {
        source_name: source_name.to_string(),
        error: match locate_error(text) {
            Some(item) => format!("{item}: {e}"),
            None => e.to_string(),
        },
    })?;
    validate(file, source_name)
}

/// Which item of a scene file that is valid JSON but not a valid scene the problem is
/// in ("objects[3] (bananas)"), found by reading each item of the lists on its own.
fn locate_error(text: &str) -> Option<String> {
    use super::model::{AffinityFile, CommonsenseFile, ObjectFile, ReceptacleFile};
    use serde::de::DeserializeOwned;
    fn first_bad<T: DeserializeOwned>(v: &serde_json::Value, key: &str) -> Option<String> {
        v.get(key)?
            .as_array()?
            .iter()
            .enumerate()
            .find(|(_, item)| serde_json::from_value::<T>((*item).clone()).is_err())
            .map(|(i, item)| match item.get("id").and_then(|x| x.as_str()) {
                Some(id) => format!("{key}[{i}] ({})", crate::text::sanitize_snippet(id, 40)),
                None => format!("{key}[{i}]"),
            })
    }
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    first_bad::<ObjectFile>(&v, "objects")
        .or_else(|| first_bad::<ReceptacleFile>(&v, "receptacles"))
        .or_else(|| first_bad::<AffinityFile>(&v, "affinities"))
        .or_else(|| first_bad::<CommonsenseFile>(&v, "commonsense"))
}

struct Ctx<'a> {
    source: &'a str,
}

impl Ctx<'_> {
    fn err(&self, field: impl Into<String>, problem: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            source_name: self.source.to_string(),
            field: field.into(),
            problem: problem.into(),
        }
    }
    fn finite(&self, field: &str, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(field, format!("expected a finite number, got {v}")))
        }
    }
    fn range(&self, field: &str, v: f64, lo: f64, hi: f64) -> Result<f64, SceneError> {
        let v = self.finite(field, v)?;
        if v < lo || v > hi {
            return Err(self.err(field, format!("expected a value in [{lo}, {hi}], got {v}")));
        }
        Ok(v)
    }
    fn positive(&self, field: &str, v: f64) -> Result<f64, SceneError> {
        let v = self.finite(field, v)?;
        if v <= 0.0 {
            return Err(self.err(field, format!("expected a number > 0, got {v}")));
        }
        Ok(v)
    }
    fn id(&self, field: &str, id: &str) -> Result<(), SceneError> {
        let ok = !id.is_empty()
            && id.len() <= 64
            && id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
        if ok {
            Ok(())
        } else {
            Err(self.err(
                field,
                format!("expected an id of 1-64 characters from [A-Za-z0-9_.-], got {id:?}"),
            ))
        }
    }
}

/// Remove control characters (including ESC) from a display name and bound its length.
pub fn clean_name(s: &str) -> String {
    s.chars()
        .filter(|c| !c.is_control())
        .take(240)
        .collect::<String>()
        .trim()
        .to_string()
}

/// "tea_towel" → "tea towel".
pub fn name_from_id(id: &str) -> String {
    id.replace(['_', '-'], " ")
}

fn validate(file: SceneFile, source: &str) -> Result<Scene, SceneError> {
    let cx = Ctx { source };
    cx.id("id", &file.id)?;
    let n = file.objects.len();
    let m = file.receptacles.len();
    if n == 0 {
        return Err(cx.err("objects", "expected at least one object"));
    }
    if m == 0 {
        return Err(cx.err("receptacles", "expected at least one receptacle"));
    }
    if n > MAX_OBJECTS {
        return Err(cx.err(
            "objects",
            format!("{n} objects; at most {MAX_OBJECTS} are supported"),
        ));
    }
    if m > MAX_RECEPTACLES {
        return Err(cx.err(
            "receptacles",
            format!("{m} receptacles; at most {MAX_RECEPTACLES} are supported"),
        ));
    }
    let pitch = match file.slot_pitch {
        Some(p) => cx.positive("slot_pitch", p)?,
        None => geometry::DEFAULT_SLOT_PITCH,
    };
    let reach = match &file.reach {
        None => Reach::default(),
        Some(r) => {
            cx.range("reach.comfortable[0]", r.comfortable[0], 0.0, 3.0)?;
            cx.range(
                "reach.comfortable[1]",
                r.comfortable[1],
                r.comfortable[0],
                3.0,
            )?;
            if let Some(f) = r.floor {
                cx.range("reach.floor", f, 0.0, 1.0)?;
            }
            if let Some(o) = r.overhead {
                cx.range("reach.overhead", o, r.comfortable[1], 5.0)?;
            }
            if let Some(o) = r.overhead_min {
                cx.range("reach.overhead_min", o, 0.0, 1.0)?;
            }
            Reach::from(r)
        }
    };

    // Objects.
    let mut obj_index: HashMap<&str, usize> = HashMap::new();
    let mut objects = Vec::with_capacity(n);
    for (i, o) in file.objects.iter().enumerate() {
        let f = |name: &str| format!("objects[{i}] ({}).{name}", o.id);
        cx.id(&format!("objects[{i}].id"), &o.id)?;
        if obj_index.insert(o.id.as_str(), i).is_some() {
            return Err(cx.err(
                format!("objects[{i}].id"),
                format!("duplicate object id '{}'", o.id),
            ));
        }
        for (k, v) in o.size.iter().enumerate() {
            cx.positive(&f(&format!("size[{k}]")), *v)?;
            cx.range(&f(&format!("size[{k}]")), *v, 0.0, 10.0)?;
        }
        for (k, v) in o.folded.iter().flatten().enumerate() {
            cx.positive(&f(&format!("folded[{k}]")), *v)?;
            cx.range(&f(&format!("folded[{k}]")), *v, 0.0, 10.0)?;
        }
        let usage = cx.finite(&f("usage"), o.usage)?;
        if usage < 0.0 {
            return Err(cx.err(
                f("usage"),
                format!("expected a usage frequency >= 0, got {usage}"),
            ));
        }
        let prior = match o.spatial_prior {
            None => None,
            Some(p) => {
                let mut prior = [0.0; 3];
                for (k, slot) in prior.iter_mut().enumerate() {
                    *slot = cx.range(&f(&format!("spatial_prior[{k}]")), p[k], -1000.0, 1000.0)?;
                }
                Some(Vector3::from(prior))
            }
        };
        let name = o
            .name
            .as_deref()
            .map(clean_name)
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| name_from_id(&o.id));
        objects.push(Object {
            id: o.id.clone(),
            name,
            size: o.size,
            folded: o.folded,
            usage,
            spatial_prior: prior,
            spatial_anchor: o.spatial_anchor.as_deref().map(clean_name),
            tags: o.tags.iter().map(|t| clean_name(t)).collect(),
        });
    }
    if objects.iter().all(|o| o.usage == 0.0) {
        return Err(cx.err(
            "objects[*].usage",
            "at least one object needs a usage frequency > 0 (u_max normalises f2)",
        ));
    }

    // Receptacles and cells (one one-cell slot per cell; blocks come later).
    let mut rec_index: HashMap<&str, usize> = HashMap::new();
    let mut receptacles = Vec::with_capacity(m);
    let mut cells: Vec<Cell> = Vec::new();
    let mut slots: Vec<Slot> = Vec::new();
    // Per surface (receptacle, surface, first cell, spanning).
    let mut surface_cells: Vec<(usize, usize, usize, bool)> = Vec::new();
    for (j, r) in file.receptacles.iter().enumerate() {
        let f = |name: &str| format!("receptacles[{j}] ({}).{name}", r.id);
        cx.id(&format!("receptacles[{j}].id"), &r.id)?;
        if rec_index.insert(r.id.as_str(), j).is_some() {
            return Err(cx.err(
                format!("receptacles[{j}].id"),
                format!("duplicate receptacle id '{}'", r.id),
            ));
        }
        if obj_index.contains_key(r.id.as_str()) {
            return Err(cx.err(
                format!("receptacles[{j}].id"),
                format!("'{}' is already an object id", r.id),
            ));
        }
        if r.surfaces.is_empty() {
            return Err(cx.err(f("surfaces"), "expected at least one placement surface"));
        }
        let access = r.access.unwrap_or_default();
        let mut surfaces = Vec::with_capacity(r.surfaces.len());
        for (s, sf) in r.surfaces.iter().enumerate() {
            let g = |name: &str| f(&format!("surfaces[{s}].{name}"));
            let mut c = [0.0; 3];
            for (k, slot) in c.iter_mut().enumerate() {
                *slot = cx.range(&g(&format!("center[{k}]")), sf.center[k], -1000.0, 1000.0)?;
            }
            for k in 0..2 {
                cx.positive(&g(&format!("extent[{k}]")), sf.extent[k])?;
                cx.range(&g(&format!("extent[{k}]")), sf.extent[k], 0.0, 100.0)?;
            }
            if let Some(h) = sf.clearance {
                cx.positive(&g("clearance"), h)?;
            }
            let grid = match sf.slots {
                Some([nx, ny]) => {
                    if !(1..=64).contains(&nx) || !(1..=64).contains(&ny) {
                        return Err(cx.err(
                            g("slots"),
                            format!("expected [nx, ny] with each in 1..=64, got [{nx}, {ny}]"),
                        ));
                    }
                    [nx, ny]
                }
                None => geometry::grid_for(sf.extent, pitch),
            };
            let center = Vector3::from(c);
            surface_cells.push((j, s, cells.len(), sf.spanning != Some(false)));
            for (k, (position, size)) in geometry::cells(center, sf.extent, grid)
                .into_iter()
                .enumerate()
            {
                let index = [k % grid[0], k / grid[0]];
                slots.push(Slot {
                    receptacle: j,
                    surface: s,
                    position,
                    cell: size,
                    origin: index,
                    span: [1, 1],
                    cells: vec![cells.len()],
                });
                cells.push(Cell {
                    receptacle: j,
                    surface: s,
                    index,
                    position,
                    size,
                });
            }
            if slots.len() > MAX_SLOTS {
                return Err(cx.err(
                    g("slots"),
                    format!("the scene has more than {MAX_SLOTS} placement slots"),
                ));
            }
            surfaces.push(Surface {
                name: sf.name.as_deref().map(clean_name),
                center,
                extent: sf.extent,
                clearance: sf.clearance,
                grid,
            });
        }
        let (accessibility, accessibility_source) = match r.accessibility {
            Some(a) => (
                cx.range(&f("accessibility"), a, 0.0, 1.0)?,
                AccessibilitySource::Given,
            ),
            None => {
                let heights: Vec<f64> = surfaces.iter().map(|s| s.center.z).collect();
                (
                    geometry::reach_accessibility(&reach, access, &heights),
                    AccessibilitySource::Derived,
                )
            }
        };
        let name = r
            .name
            .as_deref()
            .map(clean_name)
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| name_from_id(&r.id));
        receptacles.push(Receptacle {
            id: r.id.clone(),
            name,
            access,
            accessibility,
            accessibility_source,
            surfaces,
            tags: r.tags.iter().map(|t| clean_name(t)).collect(),
        });
    }

    // Affinities: symmetric, optional (missing = 0), stored sparse.
    let mut pairs: Vec<(usize, usize, f64)> = Vec::with_capacity(file.affinities.len());
    let mut affinity_reasons = BTreeMap::new();
    let mut seen_pairs = HashMap::new();
    for (k, a) in file.affinities.iter().enumerate() {
        let f = |name: &str| format!("affinities[{k}].{name}");
        let i = *obj_index
            .get(a.a.as_str())
            .ok_or_else(|| cx.err(f("a"), format!("unknown object id '{}'", a.a)))?;
        let j = *obj_index
            .get(a.b.as_str())
            .ok_or_else(|| cx.err(f("b"), format!("unknown object id '{}'", a.b)))?;
        if i == j {
            return Err(cx.err(
                f("b"),
                format!("an object has no affinity with itself ('{}')", a.a),
            ));
        }
        let v = cx.range(&f("value"), a.value, -1.0, 1.0)?;
        let key = (i.min(j), i.max(j));
        if let Some(prev) = seen_pairs.insert(key, k) {
            return Err(cx.err(
                f("a"),
                format!(
                    "duplicate affinity for ('{}', '{}'), first given at affinities[{prev}]",
                    a.a, a.b
                ),
            ));
        }
        pairs.push((i, j, v));
        if let Some(reason) = &a.reason {
            affinity_reasons.insert(key, clean_name(reason));
        }
    }
    let affinity = Affinity::from_pairs(n, &pairs);

    // Commonsense: every pair exactly once.
    let mut commonsense = vec![f64::NAN; n * m];
    let mut commonsense_notes = BTreeMap::new();
    for (k, c) in file.commonsense.iter().enumerate() {
        let f = |name: &str| format!("commonsense[{k}].{name}");
        let i = *obj_index
            .get(c.object.as_str())
            .ok_or_else(|| cx.err(f("object"), format!("unknown object id '{}'", c.object)))?;
        let j = *rec_index.get(c.receptacle.as_str()).ok_or_else(|| {
            cx.err(
                f("receptacle"),
                format!("unknown receptacle id '{}'", c.receptacle),
            )
        })?;
        let v = cx.range(&f("score"), c.score, 0.0, 1.0)?;
        if !commonsense[i * m + j].is_nan() {
            return Err(cx.err(
                f("object"),
                format!(
                    "duplicate commonsense score for ('{}', '{}')",
                    c.object, c.receptacle
                ),
            ));
        }
        commonsense[i * m + j] = v;
        if let Some(note) = &c.note {
            commonsense_notes.insert((i, j), clean_name(note));
        }
    }
    if let Some(rows) = &file.commonsense_rows {
        for (oid, row) in rows {
            let f = format!("commonsense_rows.{oid}");
            let i = *obj_index
                .get(oid.as_str())
                .ok_or_else(|| cx.err(&f, format!("unknown object id '{oid}'")))?;
            if row.len() != m {
                return Err(cx.err(
                    &f,
                    format!(
                        "expected one score per receptacle ({m}, in the order of receptacles), got {}",
                        row.len()
                    ),
                ));
            }
            for (j, &score) in row.iter().enumerate() {
                let v = cx.range(&format!("{f}[{j}]"), score, 0.0, 1.0)?;
                if !commonsense[i * m + j].is_nan() {
                    return Err(cx.err(
                        &f,
                        format!(
                            "duplicate commonsense score for ('{oid}', '{}')",
                            receptacles[j].id
                        ),
                    ));
                }
                commonsense[i * m + j] = v;
            }
        }
    }
    let missing: Vec<String> = (0..n * m)
        .filter(|&k| commonsense[k].is_nan())
        .map(|k| format!("({}, {})", objects[k / m].id, receptacles[k % m].id))
        .collect();
    if !missing.is_empty() {
        let shown: Vec<_> = missing.iter().take(5).cloned().collect();
        return Err(cx.err(
            "commonsense",
            format!(
                "expected a score for every (object, receptacle) pair; {} missing: {}{}",
                missing.len(),
                shown.join(", "),
                if missing.len() > 5 { ", ..." } else { "" }
            ),
        ));
    }

    // Fit: per surface, the smallest blocks each object needs; blocks of several cells
    // become slots of their own (after all one-cell slots).
    let fits = geometry::fit_slots(&objects, &receptacles, &cells, &surface_cells, &mut slots);
    if slots.len() > MAX_SLOTS {
        return Err(cx.err(
            "receptacles",
            format!(
                "the scene has more than {MAX_SLOTS} placement slots (cells and the blocks of cells large objects need)"
            ),
        ));
    }
    for (i, f) in fits.iter().enumerate() {
        if f.is_empty() {
            let o = &objects[i];
            return Err(cx.err(
                format!("objects[{i}] ({}).size", o.id),
                format!(
                    "object of size {:?} fits on no receptacle: no placement slot is large enough, not even a block of adjacent cells (slot pitch {pitch} m)",
                    o.size
                ),
            ));
        }
    }
    if cells.len() < n {
        return Err(cx.err(
            "receptacles",
            format!("more objects ({n}) than placement slots ({})", cells.len()),
        ));
    }
    match arrange(&fits, &slots, cells.len(), &[], ARRANGE_NODES) {
        Arranged::Found(_) => {}
        Arranged::Impossible(unmatched) => {
            let ids: Vec<&str> = unmatched.iter().map(|&i| objects[i].id.as_str()).collect();
            return Err(cx.err(
                "receptacles",
                format!(
                    "more objects than space: no arrangement gives every object a slot; left over: {}",
                    ids.join(", ")
                ),
            ));
        }
        Arranged::Undecided => {
            return Err(cx.err(
                "receptacles",
                format!(
                    "could not find an arrangement that gives every object room within {ARRANGE_NODES} search steps (large objects need blocks of cells); the room may be too full"
                ),
            ));
        }
    }

    // Initial arrangement.
    let initial = match &file.initial {
        None => None,
        Some(map) => {
            let mut init = vec![usize::MAX; n];
            for (oid, rid) in map {
                let i = *obj_index.get(oid.as_str()).ok_or_else(|| {
                    cx.err(
                        format!("initial.{oid}"),
                        format!("unknown object id '{oid}'"),
                    )
                })?;
                let j = *rec_index.get(rid.as_str()).ok_or_else(|| {
                    cx.err(
                        format!("initial.{oid}"),
                        format!("unknown receptacle id '{rid}'"),
                    )
                })?;
                init[i] = j;
            }
            if let Some(i) = init.iter().position(|&j| j == usize::MAX) {
                return Err(cx.err(
                    "initial",
                    format!(
                        "object '{}' has no initial receptacle (give all or none)",
                        objects[i].id
                    ),
                ));
            }
            let cands: Vec<Vec<usize>> = (0..n)
                .map(|i| {
                    fits[i]
                        .iter()
                        .copied()
                        .filter(|&s| slots[s].receptacle == init[i])
                        .collect()
                })
                .collect();
            let failed = match arrange(&cands, &slots, cells.len(), &[], ARRANGE_NODES) {
                Arranged::Found(_) => None,
                Arranged::Impossible(un) => Some(un[0]),
                Arranged::Undecided => Some(0),
            };
            if let Some(i) = failed {
                return Err(cx.err(
                    format!("initial.{}", objects[i].id),
                    format!(
                        "'{}' does not fit in '{}' (with the other initial objects there)",
                        objects[i].id, receptacles[init[i]].id
                    ),
                ));
            }
            Some(init)
        }
    };

    let file = normalised(file, &commonsense);
    Ok(Scene {
        id: file.id.clone(),
        name: file
            .name
            .as_deref()
            .map(clean_name)
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| name_from_id(&file.id)),
        description: file.description.as_deref().map(clean_name),
        source: source.to_string(),
        objects,
        receptacles,
        affinity,
        affinity_reasons,
        commonsense,
        commonsense_notes,
        commonsense_from_names: Default::default(),
        commonsense_learned: Default::default(),
        usage_stated: Default::default(),
        usage_learned: Default::default(),
        accessibility_unknown: Default::default(),
        cells,
        slots,
        fits,
        initial,
        provenance: file.provenance.clone(),
        file,
    })
}

/// The file as kept by the scene: a `commonsense_rows` table becomes `commonsense`
/// entries, so that re-writing the scene with new priors replaces every score.
fn normalised(mut file: SceneFile, table: &[f64]) -> SceneFile {
    let Some(rows) = file.commonsense_rows.take() else {
        return file;
    };
    let m = file.receptacles.len();
    let index: HashMap<&str, usize> = file
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| (o.id.as_str(), i))
        .collect();
    let mut extra = Vec::with_capacity(rows.len() * m);
    for oid in rows.keys() {
        if let Some(&i) = index.get(oid.as_str()) {
            for (j, r) in file.receptacles.iter().enumerate() {
                extra.push(CommonsenseFile {
                    object: oid.clone(),
                    receptacle: r.id.clone(),
                    score: table[i * m + j],
                    note: None,
                });
            }
        }
    }
    file.commonsense.extend(extra);
    file
}

/// Validate an in-memory scene file (e.g. a synthetic one).
pub fn from_scene_file(file: SceneFile, source_name: &str) -> Result<Scene, SceneError> {
    validate(file, source_name)
}
