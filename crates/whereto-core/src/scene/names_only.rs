//! A room described by a plain list of names — `{"id": "laundry", "receptacles":
//! ["basket", "drawer", {"name": "top shelf", "height_m": 1.8}], "objects": ["yellow
//! shirt", {"name": "socks", "usage_per_week": 7}]}` — made into a full scene. Ids come
//! from the names (stable snake_case, unique); every derived value records where it came
//! from (`provenance`):
//!
//! - **geometry**: an abstract layout — receptacles 4 m apart in a row, each a surface
//!   with a cell for every object (so any arrangement fits), or for its `capacity` when
//!   one is given, or for its share of 5,000 cells in a home too large for that
//!   ([`super::names_layout`]), at `height_m` when given;
//! - **accessibility**: from `height_m` with the default reach model, else neutral (0.5);
//! - **usage**: `usage_per_week` when given, else 1 a week (the same for every object:
//!   habitual convenience then does not tell receptacles apart);
//! - **spatial prior**: none — f1 is neutral (every placement scores the same) unless a
//!   demonstration gives one;
//! - **affinities σ** and **commonsense** from sentence-embedding similarity of the names
//!   (and Housekeep's human votes where the names map onto its categories), computed by
//!   [`super::names_derived::derive`] from vectors the shell hands in; an LLM, when one
//!   is configured, replaces the commonsense scores afterwards as for any scene.
//!
//! This module reads the room ([`parse`]); [`super::names_derived`] derives its priors and
//! writes the full scene file.

use super::SceneError;
use super::model::Access;
use crate::dialogue::semantic::key;
use serde_json::Value;

/// Spacing of the abstract receptacles along x, in metres.
pub const SPACING: f64 = 4.0;
/// Cell pitch of the abstract surfaces, in metres.
pub const PITCH: f64 = 0.3;
/// Accessibility when no height is given.
pub const NEUTRAL_ACCESSIBILITY: f64 = 0.5;
/// Usage when none is given (uses per week).
pub const DEFAULT_USAGE: f64 = 1.0;

/// An object of a names-only scene.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedObject {
    pub id: String,
    /// Where the id came from ([`id_note`]).
    pub id_from: &'static str,
    pub name: String,
    pub usage_per_week: Option<f64>,
    pub tags: Vec<String>,
}

/// A receptacle of a names-only scene.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedReceptacle {
    pub id: String,
    /// Where the id came from ([`id_note`]).
    pub id_from: &'static str,
    pub name: String,
    pub height_m: Option<f64>,
    pub access: Option<Access>,
    pub tags: Vec<String>,
    /// How many things it holds, when the file says (`capacity`).
    pub capacity: Option<usize>,
    /// How many things it holds in the abstract layout: the capacity given, else its
    /// share of the room's cells ([`super::names_layout::capacities`]).
    pub cells: usize,
}

/// A names-only scene, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct NamesOnly {
    pub id: String,
    /// Where the scene's id came from: given, or derived from its name or file name.
    pub id_from: &'static str,
    pub name: Option<String>,
    pub description: Option<String>,
    pub objects: Vec<NamedObject>,
    pub receptacles: Vec<NamedReceptacle>,
}

/// Whether a scene file's JSON is a names-only scene: no object has a size and no
/// receptacle has surfaces (a metric scene always has both).
pub fn is_names_only(v: &Value) -> bool {
    let list = |k: &str| v.get(k).and_then(Value::as_array);
    let (Some(objects), Some(receptacles)) = (list("objects"), list("receptacles")) else {
        return false;
    };
    objects
        .iter()
        .all(|o| o.is_string() || o.get("size").is_none())
        && receptacles
            .iter()
            .all(|r| r.is_string() || r.get("surfaces").is_none())
}

/// A stable snake_case id from a name ("Top shelf" → `top_shelf`).
pub fn id_from_name(name: &str) -> String {
    let mut id = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            id.push(c.to_ascii_lowercase());
        } else if !id.ends_with('_') && !id.is_empty() {
            id.push('_');
        }
    }
    let id = id.trim_end_matches('_').to_string();
    let mut id: String = id.chars().take(56).collect();
    if id.is_empty() {
        id = "item".into();
    }
    id
}

/// Where an id came from: given in the file or derived from the name, and whether it
/// had to be made unique (`shirt_2`).
pub fn id_note(given: bool, made_unique: bool) -> &'static str {
    match (given, made_unique) {
        (true, false) => "given",
        (true, true) => "given, made unique",
        (false, false) => "derived from the name",
        (false, true) => "derived from the name, made unique",
    }
}

/// Make every id unique (`shirt`, `shirt_2`, …).
fn unique(ids: &mut [String], taken: &mut Vec<String>) {
    for id in ids.iter_mut() {
        let base = id.clone();
        let mut k = 2;
        while taken.contains(id) {
            *id = format!("{base}_{k}");
            k += 1;
        }
        taken.push(id.clone());
    }
}

struct Reader<'a> {
    source: &'a str,
}

impl Reader<'_> {
    fn err(&self, field: impl Into<String>, problem: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            source_name: self.source.to_string(),
            field: field.into(),
            problem: problem.into(),
        }
    }

    fn name(&self, field: &str, v: &Value) -> Result<String, SceneError> {
        let raw = match v {
            Value::String(s) => s.as_str(),
            Value::Object(m) => m
                .get("name")
                .and_then(Value::as_str)
                .ok_or_else(|| self.err(format!("{field}.name"), "expected a name (a string)"))?,
            _ => return Err(self.err(field, "expected a name, or an object with a \"name\"")),
        };
        let clean = super::validate::clean_name(raw);
        if clean.is_empty() {
            return Err(self.err(field, "expected a non-empty name"));
        }
        Ok(clean)
    }

    fn keys(&self, field: &str, v: &Value, allowed: &[&str]) -> Result<(), SceneError> {
        if let Value::Object(m) = v {
            for k in m.keys() {
                if !allowed.contains(&k.as_str()) {
                    return Err(self.err(
                        format!("{field}.{k}"),
                        format!("unknown field (expected {})", allowed.join(", ")),
                    ));
                }
            }
        }
        Ok(())
    }

    fn number(
        &self,
        field: &str,
        v: &Value,
        key: &str,
        lo: f64,
        hi: f64,
    ) -> Result<Option<f64>, SceneError> {
        match v.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(x) => {
                let x = x
                    .as_f64()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| self.err(format!("{field}.{key}"), "expected a number"))?;
                if x < lo || x > hi {
                    return Err(self.err(
                        format!("{field}.{key}"),
                        format!("expected a value in [{lo}, {hi}], got {x}"),
                    ));
                }
                Ok(Some(x))
            }
        }
    }

    /// A whole number of things in [1, `hi`] (`capacity`).
    fn count(
        &self,
        field: &str,
        v: &Value,
        key: &str,
        hi: usize,
    ) -> Result<Option<usize>, SceneError> {
        match v.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(x) => match x.as_u64() {
                Some(c) if c >= 1 && c <= hi as u64 => Ok(Some(c as usize)),
                _ => Err(self.err(
                    format!("{field}.{key}"),
                    format!(
                        "expected how many things it holds, a whole number in [1, {hi}], got {x}"
                    ),
                )),
            },
        }
    }

    fn tags(&self, field: &str, v: &Value) -> Result<Vec<String>, SceneError> {
        match v.get("tags") {
            None | Some(Value::Null) => Ok(Vec::new()),
            Some(Value::Array(a)) => a
                .iter()
                .map(|t| {
                    t.as_str()
                        .map(super::validate::clean_name)
                        .ok_or_else(|| self.err(format!("{field}.tags"), "expected strings"))
                })
                .collect(),
            Some(_) => Err(self.err(format!("{field}.tags"), "expected a list of strings")),
        }
    }
}

/// The scene's id: the given `id`, else derived from its `name`, else from the file name
/// in `source` (`rooms/Laundry corner.json` → `laundry_corner`), with where it came from.
fn scene_id(r: &Reader, v: &Value) -> Result<(String, &'static str), SceneError> {
    let text = |k: &str| match v.get(k) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) if !super::validate::clean_name(s).is_empty() => {
            Ok(Some(super::validate::clean_name(s)))
        }
        Some(_) => Err(r.err(k, format!("expected the scene's {k} (a non-empty string)"))),
    };
    if let Some(id) = text("id")? {
        return Ok((id, "given"));
    }
    if let Some(name) = text("name")? {
        return Ok((id_from_name(&name), "derived from the name"));
    }
    let file = r.source.rsplit(['/', '\\']).next().unwrap_or(r.source);
    let stem = file.rsplit_once('.').map_or(file, |(stem, _)| stem);
    if stem.chars().any(|c| c.is_ascii_alphanumeric()) {
        return Ok((id_from_name(stem), "derived from the file name"));
    }
    Err(r.err("id", "expected the scene's id or name (a string)"))
}

/// Read a names-only scene (already known to be one, see [`is_names_only`]).
pub fn parse(v: &Value, source: &str) -> Result<NamesOnly, SceneError> {
    let r = Reader { source };
    r.keys(
        "(file)",
        v,
        &[
            "id",
            "name",
            "description",
            "objects",
            "receptacles",
            "provenance",
        ],
    )?;
    let (id, id_from) = scene_id(&r, v)?;
    let objects = v
        .get("objects")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    let receptacles = v
        .get("receptacles")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    if objects.is_empty() {
        return Err(r.err("objects", "expected at least one object"));
    }
    if receptacles.is_empty() {
        return Err(r.err("receptacles", "expected at least one receptacle"));
    }
    if objects.len() > super::MAX_OBJECTS || receptacles.len() > super::MAX_RECEPTACLES {
        return Err(r.err(
            "objects",
            format!(
                "at most {} objects and {} receptacles",
                super::MAX_OBJECTS,
                super::MAX_RECEPTACLES
            ),
        ));
    }
    let mut taken = Vec::new();
    let mut objs = Vec::with_capacity(objects.len());
    for (k, o) in objects.iter().enumerate() {
        let field = format!("objects[{k}]");
        r.keys(&field, o, &["name", "id", "usage_per_week", "tags"])?;
        let name = r.name(&field, o)?;
        let given = o.get("id").and_then(Value::as_str).map(str::to_string);
        objs.push(NamedObject {
            id_from: id_note(given.is_some(), false),
            id: given.unwrap_or_else(|| id_from_name(&name)),
            usage_per_week: r.number(&field, o, "usage_per_week", 0.0, 700.0)?,
            tags: r.tags(&field, o)?,
            name,
        });
    }
    let mut recs = Vec::with_capacity(receptacles.len());
    for (k, o) in receptacles.iter().enumerate() {
        let field = format!("receptacles[{k}]");
        r.keys(
            &field,
            o,
            &["name", "id", "height_m", "access", "tags", "capacity"],
        )?;
        let name = r.name(&field, o)?;
        let access = match o.get("access") {
            None | Some(Value::Null) => None,
            Some(a) => Some(serde_json::from_value::<Access>(a.clone()).map_err(|_| {
                r.err(
                    format!("{field}.access"),
                    "expected open, drawer, door or rail",
                )
            })?),
        };
        let given = o.get("id").and_then(Value::as_str).map(str::to_string);
        recs.push(NamedReceptacle {
            id_from: id_note(given.is_some(), false),
            id: given.unwrap_or_else(|| id_from_name(&name)),
            height_m: r.number(&field, o, "height_m", 0.0, 3.0)?,
            access,
            tags: r.tags(&field, o)?,
            capacity: r.count(&field, o, "capacity", super::MAX_SLOTS)?,
            cells: 0,
            name,
        });
    }
    let given: Vec<Option<usize>> = recs.iter().map(|r| r.capacity).collect();
    let cells = super::names_layout::capacities(objs.len(), &given)
        .map_err(|problem| r.err("receptacles", problem))?;
    for (rec, c) in recs.iter_mut().zip(cells) {
        rec.cells = c;
    }
    let mut ids: Vec<String> = objs.iter().map(|o| o.id.clone()).collect();
    unique(&mut ids, &mut taken);
    for (o, id) in objs.iter_mut().zip(ids) {
        if o.id != id {
            o.id_from = id_note(o.id_from == id_note(true, false), true);
        }
        o.id = id;
    }
    let mut ids: Vec<String> = recs.iter().map(|o| o.id.clone()).collect();
    unique(&mut ids, &mut taken);
    for (o, id) in recs.iter_mut().zip(ids) {
        if o.id != id {
            o.id_from = id_note(o.id_from == id_note(true, false), true);
        }
        o.id = id;
    }
    Ok(NamesOnly {
        id,
        id_from,
        name: v.get("name").and_then(Value::as_str).map(str::to_string),
        description: v
            .get("description")
            .and_then(Value::as_str)
            .map(str::to_string),
        objects: objs,
        receptacles: recs,
    })
}

pub use crate::text::head_noun;

/// The texts whose vectors [`derive`] reads: the names and their head nouns.
pub fn texts_needed(n: &NamesOnly) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for o in &n.objects {
        out.push(o.name.clone());
        out.push(head_noun(&o.name));
    }
    for r in &n.receptacles {
        out.push(r.name.clone());
    }
    let mut seen = std::collections::BTreeSet::new();
    out.retain(|t| !t.is_empty() && seen.insert(key(t)));
    out
}

/// Does a receptacle's name say that things go *in* it (a basket, a drawer, a bin), so
/// that explanations say "in the darks basket" rather than "on"?
pub fn holds_things(name: &str) -> bool {
    let head = crate::text::head_noun(name);
    let one = head
        .strip_suffix("es")
        .filter(|h| h.ends_with('x') || h.ends_with("sh"));
    let one = one.or_else(|| head.strip_suffix('s')).unwrap_or(&head);
    matches!(
        one,
        "basket"
            | "bin"
            | "box"
            | "bowl"
            | "bag"
            | "drawer"
            | "cupboard"
            | "cabinet"
            | "wardrobe"
            | "closet"
            | "fridge"
            | "freezer"
            | "chest"
            | "crate"
            | "jar"
            | "cup"
            | "caddy"
            | "hamper"
            | "tub"
            | "bucket"
            | "pot"
            | "tin"
            | "case"
            | "pantry"
            | "locker"
            | "trunk"
            | "sack"
            | "pouch"
            | "container"
            | "dresser"
    )
}

/// A receptacle's tags: the given ones, plus `container` when its name holds things.
pub(crate) fn receptacle_tags(r: &NamedReceptacle) -> Vec<String> {
    let mut tags = r.tags.clone();
    if holds_things(&r.name) && !tags.iter().any(|t| t == "container") {
        tags.push("container".into());
    }
    tags
}

#[cfg(test)]
mod tests {
    use super::holds_things;

    #[test]
    fn things_go_in_baskets_and_drawers_and_on_shelves() {
        for name in [
            "darks basket",
            "Top drawer",
            "boxes",
            "toy box",
            "under-sink cupboard",
        ] {
            assert!(holds_things(name), "{name}");
        }
        for name in [
            "top shelf",
            "bedside table",
            "towel rail",
            "shoe rack",
            "boxing ring",
        ] {
            assert!(!holds_things(name), "{name}");
        }
    }
}
