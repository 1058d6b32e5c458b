//! A room described by a plain list of names — `{"id": "laundry", "receptacles":
//! ["basket", "drawer", {"name": "top shelf", "height_m": 1.8}], "objects": ["yellow
//! shirt", {"name": "socks", "usage_per_week": 7}]}` — made into a full scene. Ids come
//! from the names (stable snake_case, unique); every derived value records where it came
//! from (`provenance`):
//!
//! - **geometry**: an abstract layout — receptacles 4 m apart in a row, each a surface
//!   with a cell for every object (so any arrangement fits), at `height_m` when given;
//! - **accessibility**: from `height_m` with the default reach model, else neutral (0.5);
//! - **usage**: `usage_per_week` when given, else 1 a week (the same for every object:
//!   habitual convenience then does not tell receptacles apart);
//! - **spatial prior**: none — f1 is neutral (every placement scores the same) unless a
//!   demonstration gives one;
//! - **affinities σ** and **commonsense** from sentence-embedding similarity of the names
//!   (and Housekeep's human votes where the names map onto its categories), computed by
//!   [`derive`] from vectors the shell hands in; an LLM, when one is configured, replaces
//!   the commonsense scores afterwards as for any scene.

use super::SceneError;
use super::model::{Access, SceneFile};
use crate::dialogue::semantic::{Embeddings, key};
use serde_json::{Value, json};

pub use super::cosines::{commonsense_from_cosines, kin_decides, sigma_from_cosine, with_kinship};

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
}

/// A names-only scene, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct NamesOnly {
    pub id: String,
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
    let id = v
        .get("id")
        .and_then(Value::as_str)
        .map(str::to_string)
        .ok_or_else(|| r.err("id", "expected the scene's id (a string)"))?;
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
        r.keys(&field, o, &["name", "id", "height_m", "access", "tags"])?;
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
            name,
        });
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
fn receptacle_tags(r: &NamedReceptacle) -> Vec<String> {
    let mut tags = r.tags.clone();
    if holds_things(&r.name) && !tags.iter().any(|t| t == "container") {
        tags.push("container".into());
    }
    tags
}

/// The source of a commonsense score read from the names' similarity alone.
pub const NAME_SIMILARITY: &str = "name similarity";

/// Priors derived for a names-only scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// (object, object, σ, reason) for the non-zero affinities.
    pub affinities: Vec<(usize, usize, f64, String)>,
    /// Commonsense per (object, receptacle), object-major, with where it came from.
    pub commonsense: Vec<Vec<(f64, String)>>,
}

/// Derive σ and commonsense from the vectors in `e` (see [`texts_needed`]) and
/// Housekeep's votes where the names map onto its categories; without vectors, σ is 0
/// and commonsense the votes or neutral (0.5), said so in the provenance.
pub fn derive(n: &NamesOnly, e: &Embeddings) -> Derived {
    derive_with(n, e, true)
}

/// [`derive`], with Housekeep's votes used or not (`housekeep: false`: the names alone,
/// for measuring what the votes add).
pub fn derive_with(n: &NamesOnly, e: &Embeddings, housekeep: bool) -> Derived {
    let objects: Vec<&str> = n.objects.iter().map(|o| o.name.as_str()).collect();
    let heads: Vec<String> = n.objects.iter().map(|o| head_noun(&o.name)).collect();
    let kin = crate::learn::wordnet::Kinship::of(&objects);
    let mut affinities = Vec::new();
    for i in 0..objects.len() {
        for j in i + 1..objects.len() {
            // The names' cosines, each raised to their kinship in WordNet where that is
            // higher; the reason names the kinship where it decided.
            let full = e.similarity(objects[i], objects[j]);
            let k = kin.get(i, j).map(|k| k as f32);
            let h = e.similarity(&heads[i], &heads[j]).unwrap_or(0.0);
            let raised = match (full, k) {
                (Some(c), Some(k)) => with_kinship(c, k),
                (Some(c), None) => c,
                (None, Some(k)) => k,
                (None, None) => continue,
            };
            let by_kin = k.is_some_and(|k| kin_decides(k, full.unwrap_or(0.0), h));
            let c = if by_kin {
                raised
            } else {
                full.unwrap_or(raised)
            };
            let s = sigma_from_cosine(raised, k.map_or(h, |k| with_kinship(h, k)));
            if s <= 0.0 {
                continue;
            }
            let why = match kin.reason(i, j).filter(|_| by_kin) {
                Some(r) => format!("{r} ({c:.2})"),
                None => format!("similar names (cosine {c:.2})"),
            };
            affinities.push((i, j, (s * 1000.0).round() / 1000.0, why));
        }
    }
    let hk = crate::learn::housekeep::table();
    let commonsense = n
        .objects
        .iter()
        .map(|o| {
            let cos: Vec<f32> = n
                .receptacles
                .iter()
                .map(|r| e.similarity(&o.name, &r.name).unwrap_or(0.0))
                .collect();
            let have_vectors = e.similarity(&o.name, &n.receptacles[0].name).is_some();
            let from_names = commonsense_from_cosines(&cos);
            let category = if housekeep {
                hk.category_of(&o.name)
            } else {
                None
            };
            n.receptacles
                .iter()
                .zip(from_names)
                .map(|(r, emb)| {
                    let votes = category
                        .as_ref()
                        .and_then(|c| hk.kind_of(&r.name).map(|k| (c, k)))
                        .and_then(|(c, k)| hk.score(c, &k).map(|s| (c.clone(), k, s)));
                    match (votes, have_vectors) {
                        (Some((c, k, s)), true) => (
                            ((0.6 * s + 0.4 * emb) * 1000.0).round() / 1000.0,
                            format!("housekeep:{c}×{k} with name similarity"),
                        ),
                        (Some((c, k, s)), false) => {
                            ((s * 1000.0).round() / 1000.0, format!("housekeep:{c}×{k}"))
                        }
                        (None, true) => {
                            ((emb * 1000.0).round() / 1000.0, NAME_SIMILARITY.to_string())
                        }
                        (None, false) => (0.5, "neutral (no vectors)".to_string()),
                    }
                })
                .collect()
        })
        .collect();
    Derived {
        affinities,
        commonsense,
    }
}

/// Where every value of the derived scene came from, per object, receptacle and
/// commonsense pair (`provenance.values`: `{"objects": {id: {field: source}},
/// "receptacles": {…}, "commonsense": {object: {receptacle: source}}}`).
pub fn value_provenance(n: &NamesOnly, d: &Derived) -> Value {
    let objects: serde_json::Map<String, Value> = n
        .objects
        .iter()
        .map(|o| {
            let usage = match o.usage_per_week {
                Some(_) => "given (usage_per_week)".to_string(),
                None => format!("default: {DEFAULT_USAGE} a week"),
            };
            let v = json!({
                "id": o.id_from,
                "name": "given",
                "usage": usage,
                "size": "abstract: a 0.1 m cube (fits every cell)",
                "spatial_prior": "none: f1 is neutral until a demonstration gives one",
                "tags": if o.tags.is_empty() { "none given" } else { "given" },
            });
            (o.id.clone(), v)
        })
        .collect();
    let receptacles: serde_json::Map<String, Value> = n
        .receptacles
        .iter()
        .map(|r| {
            let (accessibility, height) = match r.height_m {
                Some(h) => (
                    format!("derived: from height_m {h} with the default reach model"),
                    format!("given (height_m {h})"),
                ),
                None => (
                    format!("neutral ({NEUTRAL_ACCESSIBILITY}): no height_m given"),
                    "default: 0.9 m".to_string(),
                ),
            };
            let v = json!({
                "id": r.id_from,
                "name": "given",
                "accessibility": accessibility,
                "access": if r.access.is_some() { "given" } else { "default: open" },
                "surface": format!("abstract: one surface {SPACING} m from the next, with a cell for every object"),
                "height": height,
                "tags": match (r.tags.is_empty(), holds_things(&r.name)) {
                    (_, true) if !r.tags.iter().any(|t| t == "container") => {
                        "'container' derived from the name (things go in it)"
                    }
                    (true, _) => "none given",
                    (false, _) => "given",
                },
            });
            (r.id.clone(), v)
        })
        .collect();
    let commonsense: serde_json::Map<String, Value> = n
        .objects
        .iter()
        .zip(&d.commonsense)
        .map(|(o, row)| {
            let per: serde_json::Map<String, Value> = n
                .receptacles
                .iter()
                .zip(row)
                .map(|(r, (_, why))| (r.id.clone(), json!(why)))
                .collect();
            (o.id.clone(), Value::Object(per))
        })
        .collect();
    json!({"objects": objects, "receptacles": receptacles, "commonsense": commonsense})
}

/// The (object, receptacle) pairs whose derived commonsense is the names' similarity
/// alone, for [`crate::scene::Scene::commonsense_from_names`] (indices as in `n`, which
/// are the scene's).
pub fn scored_by_names(d: &Derived) -> std::collections::BTreeSet<(usize, usize)> {
    d.commonsense
        .iter()
        .enumerate()
        .flat_map(|(i, row)| {
            row.iter()
                .enumerate()
                .filter(|(_, (_, why))| why == NAME_SIMILARITY)
                .map(move |(j, _)| (i, j))
        })
        .collect()
}

/// The full scene file of a names-only scene with its derived priors.
pub fn to_scene_file(n: &NamesOnly, d: &Derived, source: &str) -> Result<SceneFile, SceneError> {
    let count = n.objects.len();
    let side = (count as f64).sqrt().ceil().max(1.0) as usize;
    let extent = side as f64 * PITCH;
    let reach = super::geometry::Reach::default();
    let objects: Vec<Value> = n
        .objects
        .iter()
        .map(|o| {
            json!({
                "id": o.id,
                "name": o.name,
                "size": [0.1, 0.1, 0.1],
                "usage": o.usage_per_week.unwrap_or(DEFAULT_USAGE),
                "spatial_prior": null,
                "tags": o.tags,
            })
        })
        .collect();
    let receptacles: Vec<Value> = n
        .receptacles
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let z = r.height_m.unwrap_or(0.9);
            let access = r.access.unwrap_or_default();
            let accessibility = match r.height_m {
                Some(h) => super::geometry::reach_accessibility(&reach, access, &[h]),
                None => NEUTRAL_ACCESSIBILITY,
            };
            json!({
                "id": r.id,
                "name": r.name,
                "access": access,
                "accessibility": (accessibility * 1000.0).round() / 1000.0,
                "surfaces": [{
                    "center": [k as f64 * (SPACING + extent), 0.0, z],
                    "extent": [extent, extent],
                    "slots": [side, side],
                }],
                "tags": receptacle_tags(r),
            })
        })
        .collect();
    let affinities: Vec<Value> = d
        .affinities
        .iter()
        .map(|(i, j, s, why)| {
            json!({"a": n.objects[*i].id, "b": n.objects[*j].id, "value": s, "reason": why})
        })
        .collect();
    let mut commonsense = Vec::new();
    let mut sources = serde_json::Map::new();
    for (i, row) in d.commonsense.iter().enumerate() {
        for (j, (score, why)) in row.iter().enumerate() {
            commonsense.push(json!({
                "object": n.objects[i].id,
                "receptacle": n.receptacles[j].id,
                "score": score,
            }));
            *sources.entry(why.clone()).or_insert(json!(0)) =
                json!(sources.get(why).and_then(Value::as_u64).unwrap_or(0) + 1);
        }
    }
    let file = json!({
        "id": n.id,
        "name": n.name.clone().unwrap_or_else(|| n.id.replace('_', " ")),
        "description": n.description,
        "slot_pitch": PITCH,
        "objects": objects,
        "receptacles": receptacles,
        "affinities": affinities,
        "commonsense": commonsense,
        "provenance": {
            "format": "names-only",
            "geometry": format!("abstract: receptacles {SPACING} m apart in a row, each a {side}×{side} grid of {PITCH} m cells (room for every object)"),
            "ids": "derived from the names (snake_case, made unique)",
            "accessibility": format!("from height_m with the default reach model where given, else neutral ({NEUTRAL_ACCESSIBILITY})"),
            "usage": format!("usage_per_week where given, else {DEFAULT_USAGE} a week"),
            "spatial_prior": "none: f1 is neutral until a demonstration gives one",
            "affinities": "sentence-embedding similarity of the names, or their kinship in WordNet where higher (learn::wordnet): sigma = clamp((max(cos(names), 0.9 cos(head nouns)) - 0.35) / 0.40, 0, 1)",
            "commonsense": Value::Object(sources),
            "values": value_provenance(n, d),
        },
    });
    serde_json::from_value(file).map_err(|e| SceneError::Parse {
        source_name: source.to_string(),
        error: format!("deriving the names-only scene: {e}"),
    })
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
