//! What a person means: the [`Intent`] of one utterance, its JSON schema for an LLM, the
//! validator of an LLM's JSON reply, and the LLM prompt (`prompts/intent.md`).

use super::names::{Kind, resolve};
use crate::constructs::Construct;
use crate::scene::Scene;
use serde_json::{Value, json};

/// The embedded LLM prompt for turning an utterance into an intent.
pub const INTENT_PROMPT: &str = include_str!("../../../../prompts/intent.md");

/// Largest usage frequency accepted, in uses per week (100 a day).
pub const MAX_PER_WEEK: f64 = 700.0;

/// Most objects an LLM's `place_group` may name.
pub const MAX_GROUP: usize = 200;

/// Which way a weight moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    More,
    Less,
}

/// One relative change of a weight ("convenience matters much more").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightChange {
    pub construct: Construct,
    pub direction: Direction,
    /// Intensifier scale: 1 plain, 2 "much"/"a lot", 0.5 "a bit".
    pub strength: f64,
    /// "don't care at all" / "ignore": set the weight to 0.
    pub zero: bool,
}

/// What one utterance asks for. Objects and receptacles are scene indices.
#[derive(Debug, Clone, PartialEq)]
pub enum Intent {
    Reweight(Vec<WeightChange>),
    SetWeight {
        construct: Construct,
        value: f64,
    },
    ResetWeights,
    Usage {
        object: usize,
        per_week: f64,
        words: String,
    },
    Pin {
        object: usize,
        receptacle: usize,
    },
    Unpin {
        object: usize,
    },
    /// "Keep all the fruit in the bowl": a rule about several objects at once (a tag or a
    /// name they share), taken as a demonstration the person states rather than shows —
    /// the objects named are put there, and the objects not named learn from them.
    PlaceGroup {
        objects: Vec<usize>,
        receptacle: usize,
    },
    /// "Never put any food in the lower cabinet": a ban of several objects at once, as
    /// one change.
    BanGroup {
        objects: Vec<usize>,
        receptacle: usize,
    },
    /// "Put the popcorn with the crisps": pin `object` to the receptacle `with` is in,
    /// in the plan as it stands.
    PinWith {
        object: usize,
        with: usize,
    },
    Ban {
        object: usize,
        receptacle: usize,
    },
    Unban {
        object: usize,
        receptacle: usize,
    },
    WhyHere {
        object: usize,
    },
    /// `object: None` = the object last discussed.
    WhyNot {
        object: Option<usize>,
        receptacle: usize,
    },
    ShowWeights,
    /// "What matters most to me?": the constructs by weight, in words.
    WhatMatters,
    /// "A is as important as B" (factor 1), "twice as important as B" (2): A's weight
    /// becomes `factor` times B's.
    Relate {
        construct: Construct,
        to: Construct,
        factor: f64,
    },
    /// "A is the most (least) important thing": A becomes the largest (smallest) weight.
    Rank {
        construct: Construct,
        top: bool,
    },
    WhatChanged,
    /// "Use what you learned": adopt the weights inferred from the person's
    /// demonstrations of the room (answered by the rules, never asked of the LLM).
    UseLearned,
    Help,
    Replan,
    Undo,
    Quit,
}

/// Refuse changes that contradict each other (one construct both more and less).
pub fn check_consistent(changes: &[WeightChange]) -> Result<(), String> {
    for (k, a) in changes.iter().enumerate() {
        for b in &changes[k + 1..] {
            if a.construct == b.construct && (a.direction != b.direction || a.zero != b.zero) {
                return Err(format!(
                    "that says both more and less about {}",
                    a.construct.title()
                ));
            }
        }
    }
    Ok(())
}

/// The intent names of the JSON form.
pub const INTENT_NAMES: &[&str] = &[
    "reweight",
    "set_weight",
    "reset_weights",
    "usage",
    "pin",
    "unpin",
    "ban",
    "unban",
    "place_group",
    "why_here",
    "why_not",
    "show_weights",
    "what_changed",
    "help",
    "replan",
    "undo",
    "quit",
    "unknown",
];

/// JSON schema of an intent (the LLM must reply with one object matching it).
pub fn intent_schema() -> Value {
    let construct =
        json!({"type": "string", "enum": ["spatial", "habitual", "semantic", "commonsense"]});
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "whereto chat intent",
        "type": "object",
        "required": ["intent"],
        "additionalProperties": false,
        "properties": {
            "intent": {"type": "string", "enum": INTENT_NAMES},
            "changes": {
                "type": "array", "minItems": 1, "maxItems": 4,
                "items": {
                    "type": "object", "additionalProperties": false,
                    "required": ["construct", "direction"],
                    "properties": {
                        "construct": construct,
                        "direction": {"type": "string", "enum": ["more", "less"]},
                        "strength": {"type": "number", "minimum": 0.25, "maximum": 3},
                        "zero": {"type": "boolean"}
                    }
                }
            },
            "construct": construct,
            "value": {"type": "number", "minimum": 0, "maximum": 1},
            "object": {"type": "string", "description": "object id or name"},
            "receptacle": {"type": "string", "description": "receptacle id or name"},
            "objects": {
                "type": "array", "minItems": 2, "maxItems": MAX_GROUP,
                "items": {"type": "string", "description": "object id or name"}
            },
            "per_week": {"type": "number", "minimum": 0, "maximum": MAX_PER_WEEK},
            "reason": {"type": "string", "description": "for intent=unknown: why"}
        }
    })
}

/// The prompt for the LLM: the template of `prompts/intent.md` filled with the scene's
/// objects and receptacles, the schema and the utterance. Names come from scene files
/// and the utterance from the person: all of it goes in JSON-escaped inside fenced data
/// blocks ([`crate::text::fence_safe_json`]), as the commonsense prompt does, so nothing
/// can close a fence or pass for an instruction.
pub fn intent_prompt(scene: &Scene, utterance: &str) -> String {
    let list = |items: Vec<(&str, &str)>| {
        let lines: Vec<String> = items
            .iter()
            .map(|(id, name)| serde_json::json!({"id": id, "name": name}).to_string())
            .collect();
        crate::text::fence_safe_json(&format!("[\n  {}\n]", lines.join(",\n  ")))
    };
    let objects = list(
        scene
            .objects
            .iter()
            .map(|o| (o.id.as_str(), o.name.as_str()))
            .collect(),
    );
    let receptacles = list(
        scene
            .receptacles
            .iter()
            .map(|r| (r.id.as_str(), r.name.as_str()))
            .collect(),
    );
    let schema = serde_json::to_string_pretty(&intent_schema()).unwrap_or_default();
    let message =
        crate::text::fence_safe_json(&Value::String(crate::text::sanitize(utterance)).to_string());
    let body = INTENT_PROMPT
        .split("<!-- prompt -->")
        .nth(1)
        .unwrap_or(INTENT_PROMPT);
    crate::explain::templates::fill(
        body.trim(),
        &[
            ("objects", &objects),
            ("receptacles", &receptacles),
            ("schema", &schema),
            ("utterance", &message),
        ],
    )
}

fn field<'a>(v: &'a Value, key: &str) -> Option<&'a Value> {
    v.get(key).filter(|x| !x.is_null())
}

fn str_field<'a>(v: &'a Value, key: &str) -> Result<&'a str, String> {
    field(v, key)
        .ok_or_else(|| format!("missing \"{key}\""))?
        .as_str()
        .ok_or_else(|| format!("\"{key}\" must be a string"))
}

fn num_field(v: &Value, key: &str) -> Result<f64, String> {
    let x = field(v, key)
        .ok_or_else(|| format!("missing \"{key}\""))?
        .as_f64()
        .ok_or_else(|| format!("\"{key}\" must be a number"))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("\"{key}\" must be finite"))
    }
}

fn construct_field(v: &Value, key: &str) -> Result<Construct, String> {
    let s = str_field(v, key)?;
    Construct::from_key(s).ok_or_else(|| format!("unknown construct \"{s}\""))
}

/// Resolve an id exactly, else a name fuzzily.
fn entity_field(v: &Value, key: &str, kind: Kind, scene: &Scene) -> Result<usize, String> {
    entity_named(str_field(v, key)?, kind, scene)
}

/// The entity of `kind` an id names exactly, else a name fuzzily.
fn entity_named(s: &str, kind: Kind, scene: &Scene) -> Result<usize, String> {
    let exact = match kind {
        Kind::Object => scene.object_index(s),
        Kind::Receptacle => scene.receptacle_index(s),
    };
    match exact {
        Some(i) => Ok(i),
        None => resolve(scene, kind, s).map_err(|e| e.to_string()),
    }
}

fn change(v: &Value) -> Result<WeightChange, String> {
    let construct = construct_field(v, "construct")?;
    let direction = match str_field(v, "direction")? {
        "more" => Direction::More,
        "less" => Direction::Less,
        other => return Err(format!("unknown direction \"{other}\"")),
    };
    let strength = match field(v, "strength") {
        None => 1.0,
        Some(_) => num_field(v, "strength")?,
    };
    if !(0.25..=3.0).contains(&strength) {
        return Err(format!("strength {strength} is outside 0.25..3"));
    }
    let zero = match field(v, "zero") {
        None => false,
        Some(z) => z.as_bool().ok_or("\"zero\" must be true or false")?,
    };
    Ok(WeightChange {
        construct,
        direction,
        strength,
        zero,
    })
}

/// Validate an LLM's JSON intent against the scene (ids, names, ranges). `words` is the
/// person's utterance (kept with usage facts). `intent: "unknown"` is an error carrying
/// the model's reason.
pub fn parse_intent_json(v: &Value, scene: &Scene, words: &str) -> Result<Intent, String> {
    if !v.is_object() {
        return Err("the reply is not a JSON object".into());
    }
    let name = str_field(v, "intent")?;
    let object = |key| entity_field(v, key, Kind::Object, scene);
    let receptacle = || entity_field(v, "receptacle", Kind::Receptacle, scene);
    Ok(match name {
        "reweight" => {
            let items = field(v, "changes")
                .and_then(Value::as_array)
                .ok_or("\"changes\" must be a non-empty array")?;
            if items.is_empty() || items.len() > 4 {
                return Err("\"changes\" must have 1 to 4 items".into());
            }
            let changes = items.iter().map(change).collect::<Result<Vec<_>, _>>()?;
            check_consistent(&changes)?;
            Intent::Reweight(changes)
        }
        "set_weight" => {
            let value = num_field(v, "value")?;
            if !(0.0..=1.0).contains(&value) {
                return Err(format!("weight {value} is outside 0..1"));
            }
            Intent::SetWeight {
                construct: construct_field(v, "construct")?,
                value,
            }
        }
        "reset_weights" => Intent::ResetWeights,
        "usage" => {
            let per_week = num_field(v, "per_week")?;
            if !(0.0..=MAX_PER_WEEK).contains(&per_week) {
                return Err(format!(
                    "usage {per_week} per week is outside 0..{MAX_PER_WEEK}"
                ));
            }
            Intent::Usage {
                object: object("object")?,
                per_week,
                words: crate::text::sanitize(words),
            }
        }
        "pin" => Intent::Pin {
            object: object("object")?,
            receptacle: receptacle()?,
        },
        "unpin" => Intent::Unpin {
            object: object("object")?,
        },
        "ban" => Intent::Ban {
            object: object("object")?,
            receptacle: receptacle()?,
        },
        "unban" => Intent::Unban {
            object: object("object")?,
            receptacle: receptacle()?,
        },
        "place_group" => {
            let items = field(v, "objects")
                .and_then(Value::as_array)
                .ok_or("\"objects\" must be an array of object ids or names")?;
            if items.is_empty() || items.len() > MAX_GROUP {
                return Err(format!("\"objects\" must have 1 to {MAX_GROUP} items"));
            }
            let mut objects = items
                .iter()
                .enumerate()
                .map(|(k, item)| {
                    let text = item
                        .as_str()
                        .ok_or_else(|| format!("objects[{k}] must be a string"))?;
                    entity_named(text, Kind::Object, scene)
                        .map_err(|e| format!("objects[{k}]: {e}"))
                })
                .collect::<Result<Vec<usize>, String>>()?;
            objects.sort_unstable();
            objects.dedup();
            let receptacle = receptacle()?;
            match objects.as_slice() {
                [object] => Intent::Pin {
                    object: *object,
                    receptacle,
                },
                _ => Intent::PlaceGroup {
                    objects,
                    receptacle,
                },
            }
        }
        "why_here" => Intent::WhyHere {
            object: object("object")?,
        },
        "why_not" => Intent::WhyNot {
            object: match field(v, "object") {
                None => None,
                Some(_) => Some(object("object")?),
            },
            receptacle: receptacle()?,
        },
        "show_weights" => Intent::ShowWeights,
        "what_changed" => Intent::WhatChanged,
        "help" => Intent::Help,
        "replan" => Intent::Replan,
        "undo" => Intent::Undo,
        "quit" => Intent::Quit,
        "unknown" => {
            let reason = field(v, "reason")
                .and_then(Value::as_str)
                .unwrap_or("no reason given");
            return Err(format!(
                "the model did not understand ({})",
                crate::text::sanitize(reason)
            ));
        }
        other => {
            return Err(format!(
                "unknown intent \"{}\"",
                crate::text::sanitize(other)
            ));
        }
    })
}
