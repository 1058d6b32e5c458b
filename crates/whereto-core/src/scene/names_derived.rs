//! A names-only room ([`super::names_only`]) made a full scene: its priors derived from
//! how alike its names are ([`derive()`]) — the documented mappings from the sentence
//! embeddings' cosines (and WordNet's kinship) to σ and to the commonsense score,
//! Housekeep's votes where the names map onto its categories, and the one rule that says
//! when WordNet, not the embeddings, decided that two names are alike — then the scene
//! file with the provenance of every derived value ([`to_scene_file`]).

use super::SceneError;
use super::model::SceneFile;
use super::names_only::{
    DEFAULT_USAGE, NEUTRAL_ACCESSIBILITY, NamesOnly, PITCH, SPACING, head_noun, holds_things,
    receptacle_tags,
};
use super::validate::MAX_SLOTS;
use crate::dialogue::semantic::{Embeddings, cosine};
use serde_json::{Value, json};

/// Affinity σ of two objects from the cosine of their names: below 0.35 nothing, above
/// that rising linearly to 1 at 0.75; the head nouns count too ("dark purple shirt" and
/// "yellow shirt" share "shirt", at 0.9 of its weight).
pub fn sigma_from_cosine(full: f32, heads: f32) -> f64 {
    likeness_above(likeness(full, heads), 0.35)
}

/// σ's scale: how far a likeness `l` stands above `floor`, from 0 at the floor to 1 at
/// 0.40 above it. σ reads it above 0.35; the evidence of an example for an object not
/// shown, above that object's typical likeness (`learn::generalise::evidence_of_likeness`).
pub fn likeness_above(l: f64, floor: f64) -> f64 {
    ((l - floor) / 0.40).clamp(0.0, 1.0)
}

/// How alike two names are, as [`sigma_from_cosine`] reads their cosines: the whole
/// names', or the head nouns' at 0.9 of their weight, whichever is higher.
pub fn likeness(full: f32, heads: f32) -> f64 {
    f64::from(full.max(0.9 * heads))
}

/// An embedding cosine `c` of two names raised to their kinship `k` in WordNet: the
/// larger, so that the more knowing source counts (the mean, 0.8/0.2 blends, a
/// noisy-or and a 0.1·k tie-break were measured and dropped: `docs/learning.md`).
pub fn with_kinship(c: f32, k: f32) -> f32 {
    c.max(k)
}

/// Did the names' kinship in WordNet, `k`, decide how alike two objects are, rather than
/// their embeddings? It did when it is at least both cosines as [`sigma_from_cosine`]
/// counts them: the whole names', and the head nouns' at 0.9. The one rule behind every
/// "kinds of pan" an explanation or an affinity's reason claims.
pub fn kin_decides(k: f32, full: f32, heads: f32) -> bool {
    k >= full && k >= 0.9 * heads
}

/// Commonsense of an object on a receptacle from the cosine of their names (typically
/// 0.1–0.5 for MiniLM): 0.5 at the object's mean over the room's receptacles, ±0.15 of
/// cosine moving it ±0.5, clamped to [0.05, 0.95].
pub fn commonsense_from_cosines(cos: &[f32]) -> Vec<f64> {
    let mean = cos.iter().map(|&c| f64::from(c)).sum::<f64>() / cos.len().max(1) as f64;
    cos.iter()
        .map(|&c| (0.5 + (f64::from(c) - mean) / 0.3).clamp(0.05, 0.95))
        .collect()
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

/// Derive σ and commonsense from the vectors in `e` (see [`super::names_only::texts_needed`]) and
/// Housekeep's votes where the names map onto its categories; without vectors, σ is 0
/// and commonsense the votes or neutral (0.5), said so in the provenance.
pub fn derive(n: &NamesOnly, e: &Embeddings) -> Derived {
    derive_with(n, e, true)
}

/// [`derive()`], with Housekeep's votes used or not (`housekeep: false`: the names alone,
/// for measuring what the votes add).
pub fn derive_with(n: &NamesOnly, e: &Embeddings, housekeep: bool) -> Derived {
    let objects: Vec<&str> = n.objects.iter().map(|o| o.name.as_str()).collect();
    let heads: Vec<String> = n.objects.iter().map(|o| head_noun(&o.name)).collect();
    let kin = crate::learn::wordnet::Kinship::of(&objects);
    // Each name's vector looked up once: a whole home has half a million pairs.
    let name_vectors: Vec<Option<&[f32]>> = objects.iter().map(|o| e.get(o)).collect();
    let head_vectors: Vec<Option<&[f32]>> = heads.iter().map(|h| e.get(h)).collect();
    let cos = |v: &[Option<&[f32]>], i: usize, j: usize| Some(cosine(v[i]?, v[j]?));
    let mut affinities = Vec::new();
    for i in 0..objects.len() {
        for j in i + 1..objects.len() {
            // The names' cosines, each raised to their kinship in WordNet where that is
            // higher; the reason names the kinship where it decided.
            let full = cos(&name_vectors, i, j);
            let k = kin.get(i, j).map(|k| k as f32);
            let h = cos(&head_vectors, i, j).unwrap_or(0.0);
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
            // The reason quotes the cosine σ counted: the head nouns' where they decided
            // ("tinned tuna" ~ "rice" through "tuna" ~ "rice").
            let why = match kin.reason(i, j).filter(|_| by_kin) {
                Some(r) => format!("{r}, kinship {c:.2}"),
                None if likeness(0.0, h) > f64::from(raised) => format!(
                    "similar head nouns {} and {}, cosine {h:.2}",
                    heads[i], heads[j]
                ),
                None => format!("similar names, cosine {c:.2}"),
            };
            affinities.push((i, j, (s * 1000.0).round() / 1000.0, why));
        }
    }
    let hk = crate::learn::housekeep::table();
    let receptacle_names: Vec<&str> = n.receptacles.iter().map(|r| r.name.as_str()).collect();
    let groups = super::place_names::PlaceGroups::of(&receptacle_names);
    let receptacle_vectors: Vec<Option<&[f32]>> =
        n.receptacles.iter().map(|r| e.get(&r.name)).collect();
    let commonsense = n
        .objects
        .iter()
        .zip(&name_vectors)
        .map(|(o, &ov)| {
            let to = |r: usize| Some(cosine(ov?, receptacle_vectors[r]?));
            let mut cos: Vec<f32> = (0..n.receptacles.len())
                .map(|r| to(r).unwrap_or(0.0))
                .collect();
            // Receptacles named by where they are do not differ in what they hold.
            groups.pool(&mut cos);
            let have_vectors = to(0).is_some();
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

/// The objects whose `usage_per_week` the file gives, for
/// [`crate::scene::Scene::usage_stated`] (indices as in `n`, which are the scene's).
pub fn usage_stated(n: &NamesOnly) -> std::collections::BTreeSet<usize> {
    n.objects
        .iter()
        .enumerate()
        .filter(|(_, o)| o.usage_per_week.is_some())
        .map(|(i, _)| i)
        .collect()
}

/// The receptacles without a `height_m`, for [`crate::scene::Scene::accessibility_unknown`].
pub fn accessibility_unknown(n: &NamesOnly) -> std::collections::BTreeSet<usize> {
    n.receptacles
        .iter()
        .enumerate()
        .filter(|(_, r)| r.height_m.is_none())
        .map(|(i, _)| i)
        .collect()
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
    let receptacle_names: Vec<&str> = n.receptacles.iter().map(|r| r.name.as_str()).collect();
    let by_place = super::place_names::PlaceGroups::of(&receptacle_names);
    let receptacles: serde_json::Map<String, Value> = n
        .receptacles
        .iter()
        .enumerate()
        .map(|(i, r)| {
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
            let mut v = json!({
                "id": r.id_from,
                "name": "given",
                "accessibility": accessibility,
                "access": if r.access.is_some() { "given" } else { "default: open" },
                "surface": surface_note(n, r),
                "height": height,
                "tags": match (r.tags.is_empty(), holds_things(&r.name)) {
                    (_, true) if !r.tags.iter().any(|t| t == "container") => {
                        "'container' derived from the name (things go in it)"
                    }
                    (true, _) => "none given",
                    (false, _) => "given",
                },
            });
            let alike = by_place.others(i);
            if !alike.is_empty() {
                let names: Vec<&str> = alike.iter().map(|&q| receptacle_names[q]).collect();
                v["named_by_place"] = json!(format!(
                    "its name differs from {}'s only in where it is: the names' commonsense \
                     is the same for them (scene::place_names)",
                    names.join("'s and ")
                ));
            }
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

/// What the provenance says of one receptacle's abstract surface.
fn surface_note(n: &NamesOnly, r: &super::names_only::NamedReceptacle) -> String {
    let count = n.objects.len();
    match r.capacity {
        Some(c) if c >= count => format!(
            "abstract, {SPACING} m from the next: capacity {c} given, a cell for every object"
        ),
        Some(c) => format!("abstract, {SPACING} m from the next: capacity {c} given"),
        None if r.cells >= count => {
            format!("abstract: one surface {SPACING} m from the next, with a cell for every object")
        }
        None => format!(
            "abstract, {SPACING} m from the next: cells for {} things, its even share of a \
             room's {MAX_SLOTS} (a cell for every object in each of {} receptacles would be \
             more); a capacity says how many it holds",
            r.cells,
            n.receptacles.len()
        ),
    }
}

/// What the provenance says of the whole abstract layout.
fn geometry_note(n: &NamesOnly) -> String {
    let count = n.objects.len();
    let all = n.receptacles.iter().all(|r| r.cells >= count);
    let given = n
        .receptacles
        .iter()
        .filter(|r| r.capacity.is_some())
        .count();
    let mut note =
        format!("abstract: receptacles {SPACING} m apart in a row, each a grid of {PITCH} m cells");
    note.push_str(if all {
        " (room for every object in each)"
    } else {
        " (as many cells as each holds: scene::names_layout)"
    });
    match given {
        0 => {}
        1 => note.push_str("; a capacity given for 1 receptacle"),
        _ => note.push_str(&format!("; capacities given for {given} receptacles")),
    }
    note
}

/// The full scene file of a names-only scene with its derived priors.
pub fn to_scene_file(n: &NamesOnly, d: &Derived, source: &str) -> Result<SceneFile, SceneError> {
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
    // Receptacles in a row along x, SPACING apart edge to edge.
    let mut x = 0.0;
    let mut last_half = 0.0;
    let receptacles: Vec<Value> = n
        .receptacles
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let (blocks, width) = super::names_layout::blocks(r.cells, PITCH);
            if k > 0 {
                x += last_half + SPACING + width / 2.0;
            }
            last_half = width / 2.0;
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
                "surfaces": blocks.iter().map(|b| json!({
                    "center": [x + b.center[0], b.center[1], z],
                    "extent": b.extent,
                    "slots": b.slots,
                })).collect::<Vec<_>>(),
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
            "geometry": geometry_note(n),
            "ids": "derived from the names (snake_case, made unique)",
            "scene_id": n.id_from,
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
    use super::*;

    #[test]
    fn sigma_rises_from_0_35_to_0_75_and_the_head_counts_at_0_9() {
        assert_eq!(sigma_from_cosine(0.35, 0.0), 0.0);
        assert!((sigma_from_cosine(0.55, 0.0) - 0.5).abs() < 1e-6);
        assert_eq!(sigma_from_cosine(0.9, 0.0), 1.0);
        // "dark purple shirt" ~ "yellow shirt": the heads are the same word.
        assert!((sigma_from_cosine(0.2, 1.0) - 1.0).abs() < 1e-6);
        assert!((sigma_from_cosine(0.2, 0.5) - 0.25).abs() < 1e-6);
    }

    #[test]
    fn wordnet_decides_only_where_it_is_at_least_both_cosines() {
        // "wok" ~ "frying pan": MiniLM 0.18, WordNet 0.65.
        assert!(kin_decides(0.65, 0.18, 0.18));
        // Two shirts: the same head noun (0.9 · 1.0) says more than the kinship.
        assert!(!kin_decides(0.65, 0.18, 1.0));
        // The whole names are nearer than WordNet finds them.
        assert!(!kin_decides(0.5, 0.6, 0.1));
        assert!(kin_decides(0.5, 0.5, 0.0), "a tie goes to the kinship");
    }

    #[test]
    fn an_affinity_quotes_the_cosine_that_made_it() {
        use crate::dialogue::{Embeddings, VectorKind};
        // "tinned tuna" is at 0.31 to "rice", below σ's 0.35; its head noun "tuna" at
        // 0.45, which at 0.9 counts 0.405: the heads made σ, and the reason says so.
        let mut e = Embeddings::new(VectorKind::Model);
        let (a, b) = (0.31f32, 0.45f32);
        e.insert("rice", vec![1.0, 0.0, 0.0]);
        e.insert("tinned tuna", vec![a, (1.0 - a * a).sqrt(), 0.0]);
        e.insert("tuna", vec![b, 0.0, (1.0 - b * b).sqrt()]);
        e.insert("pasta", vec![0.8, 0.6, 0.0]);
        e.insert("shelf", vec![0.0, 0.0, 1.0]);
        let room = serde_json::json!({"id": "pantry", "receptacles": ["shelf"],
            "objects": ["tinned tuna", "rice", "pasta"]});
        let parsed = super::super::names_only::parse(&room, "test").expect("a room");
        let d = derive_with(&parsed, &e, false);
        let reason = |x: usize, y: usize| {
            d.affinities
                .iter()
                .find(|p| (p.0, p.1) == (x, y))
                .map(|p| p.3.clone())
        };
        assert_eq!(
            reason(0, 1).as_deref(),
            Some("similar head nouns tuna and rice, cosine 0.45")
        );
        // Where the whole names decide, their cosine is quoted (rice ~ pasta: 0.80).
        assert_eq!(reason(1, 2).as_deref(), Some("similar names, cosine 0.80"));
    }

    #[test]
    fn commonsense_centres_each_object_on_its_mean_cosine() {
        let c = commonsense_from_cosines(&[0.2, 0.35, 0.5]);
        assert!((c[1] - 0.5).abs() < 1e-6);
        assert!(
            (c[0] - 0.05).abs() < 1e-6 && (c[2] - 0.95).abs() < 1e-6,
            "{c:?}"
        );
        assert!(commonsense_from_cosines(&[]).is_empty());
    }
}
