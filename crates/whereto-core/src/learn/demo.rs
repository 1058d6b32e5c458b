//! Demonstrations: how a person arranges (part of) a room — the study's Task 1. A file
//! `{"scene": "kitchen", "placements": [{"object": "apples", "receptacle":
//! "fridge_interior", "position": [x, y, z]?}, …]}` may be partial; objects and
//! receptacles are named by id or by name (case-insensitive), and a name that is not in
//! the scene is a clear error suggesting the nearest names.

use crate::dialogue::names::{Kind, entities, nearest};
use crate::dialogue::semantic::key;
use crate::scene::Scene;
use crate::scene::names_only::id_from_name;
use nalgebra::Vector3;
use serde_json::Value;

/// One object the person put somewhere.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    pub object: usize,
    pub receptacle: usize,
    /// Where exactly, when the person said (room frame, metres).
    pub position: Option<Vector3<f64>>,
    /// The person said it goes there (a rule stated in the chat, "keep all the fruit in
    /// the bowl") rather than putting it there; explanations say so.
    pub said: bool,
}

/// How the person told where a shown thing goes, for explanations: "you put it" (a
/// demonstration), or "you said it goes" (`said`: a rule stated in the chat). `subject`
/// is "it", "them" or a name such as "the bananas".
pub fn you_put(said: bool, subject: &str, plural: bool) -> String {
    if !said {
        return format!("you put {subject}");
    }
    let subject = if subject == "them" { "they" } else { subject };
    format!("you said {subject} {}", if plural { "go" } else { "goes" })
}

/// "which you put there", or "which you said go there" for a rule stated in the chat.
pub fn which_you_put_there(said: bool, plural: bool) -> &'static str {
    match (said, plural) {
        (false, _) => "which you put there",
        (true, true) => "which you said go there",
        (true, false) => "which you said goes there",
    }
}

/// A person's (partial) arrangement of one room.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Demonstration {
    pub placements: Vec<Placement>,
    /// Where it came from (a file, `stored`, `tui`), for provenance.
    pub source: String,
}

/// Why a demonstration could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{source_name}: {field}: {problem}")]
pub struct DemoError {
    pub source_name: String,
    pub field: String,
    pub problem: String,
}

/// Largest number of placements a demonstration may hold.
pub const MAX_PLACEMENTS: usize = 5000;

/// The object or receptacle `text` names: its id or its name (case and spacing do not
/// matter), else the name's snake_case id ("Fridge-interior" for `fridge_interior`), else
/// the same without a leading article ("the drawer"). Ids are unique, so each step finds
/// at most one.
fn lookup(scene: &Scene, kind: Kind, text: &str) -> Option<usize> {
    let items = entities(scene, kind);
    let find = |t: &str| {
        let k = key(t);
        items
            .iter()
            .position(|(id, name)| *id == t || key(name) == k)
            .or_else(|| {
                let id = id_from_name(t);
                items.iter().position(|(i, _)| *i == id)
            })
    };
    let t = text.trim();
    find(t).or_else(|| {
        let lower = t.to_lowercase();
        ["the ", "a ", "an ", "my "]
            .iter()
            .find_map(|a| lower.strip_prefix(a))
            .and_then(|rest| find(rest.trim()))
    })
}

/// The object or receptacle `text` names in `scene`, as a demonstration names it (its id
/// or name, case, spacing, `-` or `_` and a leading article aside), else what to say: "no
/// object 'aples' in kitchen; the nearest are: apples, …".
pub fn resolve(scene: &Scene, kind: Kind, text: &str) -> Result<usize, String> {
    lookup(scene, kind, text).ok_or_else(|| {
        format!(
            "no {} '{}' in {}; the nearest are: {}",
            match kind {
                Kind::Object => "object",
                Kind::Receptacle => "receptacle",
            },
            crate::text::sanitize_snippet(text, 80),
            scene.id,
            nearest(scene, kind, text, 3).join(", ")
        )
    })
}

/// Whether a demonstration's `scene` names `scene`: its id or its name, case-insensitive,
/// or the name's snake_case id ("Laundry corner" for `laundry_corner`).
fn names_scene(text: &str, scene: &Scene) -> bool {
    let k = key(text);
    k == key(&scene.id) || k == key(&scene.name) || id_from_name(text) == scene.id
}

impl Demonstration {
    /// Read a demonstration of `scene` from JSON text; `source` names it in errors.
    pub fn parse(text: &str, scene: &Scene, source: &str) -> Result<Demonstration, DemoError> {
        let err = |field: &str, problem: String| DemoError {
            source_name: source.to_string(),
            field: field.to_string(),
            problem,
        };
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let v: Value =
            serde_json::from_str(text).map_err(|e| err("(file)", format!("not JSON: {e}")))?;
        let obj = v.as_object().ok_or_else(|| {
            err(
                "(file)",
                "expected a JSON object with \"placements\"".into(),
            )
        })?;
        for key in obj.keys() {
            if !matches!(
                key.as_str(),
                "scene" | "placements" | "description" | "person"
            ) {
                return Err(err(
                    key,
                    "unknown field (expected scene, placements, description, person)".into(),
                ));
            }
        }
        if let Some(s) = obj.get("scene") {
            let s = s.as_str().ok_or_else(|| {
                err(
                    "scene",
                    "expected the scene's id or name as a string".into(),
                )
            })?;
            if !names_scene(s, scene) {
                return Err(err(
                    "scene",
                    format!(
                        "this demonstration is of the scene '{}', not '{}'{}",
                        crate::text::sanitize_snippet(s, 80),
                        scene.id,
                        if key(&scene.name) == key(&scene.id) {
                            String::new()
                        } else {
                            format!(" (\"{}\")", crate::text::sanitize_snippet(&scene.name, 80))
                        }
                    ),
                ));
            }
        }
        let list = obj
            .get("placements")
            .and_then(Value::as_array)
            .ok_or_else(|| err("placements", "expected an array of placements".into()))?;
        if list.len() > MAX_PLACEMENTS {
            return Err(err(
                "placements",
                format!("{} placements; at most {MAX_PLACEMENTS}", list.len()),
            ));
        }
        let mut placements: Vec<Placement> = Vec::with_capacity(list.len());
        for (k, p) in list.iter().enumerate() {
            let field = |f: &str| format!("placements[{k}].{f}");
            let name = |f: &str| -> Result<&str, DemoError> {
                p.get(f)
                    .and_then(Value::as_str)
                    .ok_or_else(|| err(&field(f), "expected a name or id (a string)".into()))
            };
            let o_text = name("object")?;
            let object =
                resolve(scene, Kind::Object, o_text).map_err(|p| err(&field("object"), p))?;
            let r_text = name("receptacle")?;
            let receptacle = resolve(scene, Kind::Receptacle, r_text)
                .map_err(|p| err(&field("receptacle"), p))?;
            let position = match p.get("position") {
                None | Some(Value::Null) => None,
                Some(v) => {
                    let a: [f64; 3] = serde_json::from_value(v.clone()).map_err(|_| {
                        err(&field("position"), "expected [x, y, z] in metres".into())
                    })?;
                    if a.iter().any(|x| !x.is_finite() || x.abs() > 1e4) {
                        return Err(err(
                            &field("position"),
                            "expected finite coordinates within 10 km".into(),
                        ));
                    }
                    Some(Vector3::new(a[0], a[1], a[2]))
                }
            };
            for f in p
                .as_object()
                .map(|m| m.keys().cloned().collect::<Vec<_>>())
                .unwrap_or_default()
            {
                if !matches!(f.as_str(), "object" | "receptacle" | "position") {
                    return Err(err(
                        &field(&f),
                        "unknown field (expected object, receptacle, position)".into(),
                    ));
                }
            }
            if placements.iter().any(|q| q.object == object) {
                return Err(err(
                    &field("object"),
                    format!(
                        "the {} is placed twice; a demonstration puts each object in one place",
                        scene.objects[object].name
                    ),
                ));
            }
            placements.push(Placement {
                object,
                receptacle,
                position,
                said: false,
            });
        }
        Ok(Demonstration {
            placements,
            source: source.to_string(),
        })
    }

    /// The JSON form (ids), as stored and exported.
    pub fn to_json(&self, scene: &Scene) -> Value {
        let placements: Vec<Value> = self
            .placements
            .iter()
            .map(|p| {
                let mut v = serde_json::json!({
                    "object": scene.objects[p.object].id,
                    "receptacle": scene.receptacles[p.receptacle].id,
                });
                if let Some(x) = p.position {
                    v["position"] = serde_json::json!([x.x, x.y, x.z]);
                }
                v
            })
            .collect();
        serde_json::json!({"scene": scene.id, "placements": placements})
    }

    /// A random part of `arrangement` shown, the rest held out (the study's measure:
    /// show part of a person's placements, predict the rest): `round(fraction · n)`
    /// placements, at least one and leaving at least one, chosen by a seeded shuffle that
    /// is the same on every machine ([`crate::seeded`]). The shown part keeps the
    /// arrangement's order; `None` for fewer than two placements or a fraction outside
    /// (0, 1).
    pub fn split(
        arrangement: &[(usize, usize)],
        fraction: f64,
        seed: u64,
        source: &str,
    ) -> Option<(Demonstration, Vec<(usize, usize)>)> {
        let n = arrangement.len();
        if n < 2 || !(fraction > 0.0 && fraction < 1.0) {
            return None;
        }
        let k = ((fraction * n as f64).round() as usize).clamp(1, n - 1);
        let mut order: Vec<usize> = (0..n).collect();
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed);
        crate::seeded::shuffle(&mut order, &mut rng);
        let mut shown = order[..k].to_vec();
        shown.sort_unstable();
        let placements = shown
            .iter()
            .map(|&i| Placement {
                object: arrangement[i].0,
                receptacle: arrangement[i].1,
                position: None,
                said: false,
            })
            .collect();
        let held = (0..n)
            .filter(|i| !shown.contains(i))
            .map(|i| arrangement[i])
            .collect();
        Some((
            Demonstration {
                placements,
                source: source.to_string(),
            },
            held,
        ))
    }

    /// Several demonstrations as one: a later one's placement of an object replaces an
    /// earlier one's.
    pub fn merge(demos: &[Demonstration]) -> Demonstration {
        let mut out = Demonstration {
            placements: Vec::new(),
            source: demos
                .iter()
                .map(|d| d.source.as_str())
                .collect::<Vec<_>>()
                .join(" + "),
        };
        for d in demos {
            for p in &d.placements {
                out.placements.retain(|q| q.object != p.object);
                out.placements.push(p.clone());
            }
        }
        out.placements.sort_by_key(|p| p.object);
        out
    }

    /// The receptacle each object was put in (`None` for objects not shown).
    pub fn receptacle_of(&self, n_objects: usize) -> Vec<Option<usize>> {
        let mut out = vec![None; n_objects];
        for p in &self.placements {
            if p.object < n_objects {
                out[p.object] = Some(p.receptacle);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_split_shows_part_and_holds_out_the_rest_the_same_way_every_time() {
        let arrangement: Vec<(usize, usize)> = (0..10).map(|o| (o, o % 3)).collect();
        let (shown, held) = Demonstration::split(&arrangement, 0.5, 3, "t").unwrap();
        assert_eq!(shown.placements.len(), 5);
        assert_eq!(held.len(), 5);
        let mut all: Vec<usize> = shown.placements.iter().map(|p| p.object).collect();
        all.extend(held.iter().map(|h| h.0));
        all.sort_unstable();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
        for p in &shown.placements {
            assert_eq!(p.receptacle, p.object % 3);
        }
        let again = Demonstration::split(&arrangement, 0.5, 3, "t").unwrap();
        assert_eq!(again.0, shown);
        let other = Demonstration::split(&arrangement, 0.5, 4, "t").unwrap();
        assert_ne!(other.1, held, "another seed, another split");
        // At least one shown and one held out; nothing to split below two.
        assert_eq!(
            Demonstration::split(&arrangement, 0.01, 0, "t")
                .unwrap()
                .0
                .placements
                .len(),
            1
        );
        assert_eq!(
            Demonstration::split(&arrangement, 0.99, 0, "t")
                .unwrap()
                .1
                .len(),
            1
        );
        assert!(Demonstration::split(&arrangement[..1], 0.5, 0, "t").is_none());
        for f in [0.0, 1.0, f64::NAN, -0.5] {
            assert!(
                Demonstration::split(&arrangement, f, 0, "t").is_none(),
                "{f}"
            );
        }
    }

    #[test]
    fn names_are_found_by_id_name_spelling_and_without_an_article() {
        let scene = crate::scene::reference("kitchen").unwrap().unwrap();
        let fridge = lookup(&scene, Kind::Receptacle, "fridge_interior").unwrap();
        for text in [
            "fridge interior",
            "Fridge  Interior",
            "fridge-interior",
            "the fridge interior",
            "The Fridge_Interior",
        ] {
            assert_eq!(
                lookup(&scene, Kind::Receptacle, text),
                Some(fridge),
                "{text}"
            );
        }
        let apples = lookup(&scene, Kind::Object, "apples").unwrap();
        assert_eq!(lookup(&scene, Kind::Object, "my Apples"), Some(apples));
        for text in ["fridge", "the", "", "theapples", "apple"] {
            assert_eq!(lookup(&scene, Kind::Object, text), None, "{text}");
        }
    }
}
