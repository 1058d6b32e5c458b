//! Events: every answer, weight change and fact about a person is one row of `events`.
//!
//! A row is `(kind, payload JSON)`; [`Change`] is its typed form and converts both ways.

use super::demo::{self, DemoPlacement};
use crate::constructs::{Construct, Weights, WeightsError};
use crate::questionnaire::{self, ITEMS};
use serde_json::{Value, json};
use std::fmt;

/// Row id of an event.
pub type EventId = i64;

/// Who or what caused an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Source {
    /// An answer typed in `whereto questionnaire`.
    Questionnaire,
    /// Said in a conversation; the event's `words` hold what the person said.
    Conversation,
    /// Set by hand (`whereto profile set-weights`, the TUI).
    Manual,
    /// Read from a profile file (`whereto profile import`).
    Import,
    /// Done by whereto itself.
    System,
}

impl Source {
    /// All sources, as stored in the `source` column.
    pub const ALL: [Source; 5] = [
        Source::Questionnaire,
        Source::Conversation,
        Source::Manual,
        Source::Import,
        Source::System,
    ];

    /// The stored name: `questionnaire|conversation|manual|import|system`.
    pub fn as_str(self) -> &'static str {
        match self {
            Source::Questionnaire => "questionnaire",
            Source::Conversation => "conversation",
            Source::Manual => "manual",
            Source::Import => "import",
            Source::System => "system",
        }
    }

    /// Inverse of [`Source::as_str`].
    pub fn parse(s: &str) -> Option<Source> {
        Source::ALL.into_iter().find(|x| x.as_str() == s)
    }
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// What an event changes, i.e. its `kind` and `payload`.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// `answer {item, value}`: the answer (1–5) to one questionnaire item.
    Answer { item: &'static str, value: u8 },
    /// `questionnaire_restart {}`: forget the answers of this scope (rows stay).
    QuestionnaireRestart,
    /// `weights_set {weights}`: explicit weights, overriding the questionnaire's.
    WeightsSet { weights: Weights },
    /// `weights_reset {}`: back to the questionnaire's weights.
    WeightsReset,
    /// `usage_set {object, usage}`: how often the person uses an object (≥ 0).
    UsageSet { object: String, usage: f64 },
    /// `pin {object, receptacle}`: the object always goes there.
    Pin { object: String, receptacle: String },
    /// `unpin {object}`: remove a pin.
    Unpin { object: String },
    /// `ban {object, receptacle}`: the object never goes there.
    Ban { object: String, receptacle: String },
    /// `unban {object, receptacle}`: lift a ban.
    Unban { object: String, receptacle: String },
    /// `ban_all {objects, receptacle}`: none of the objects goes there ("never put any
    /// food in the lower cabinet"): one change, undone whole; each ban may be lifted
    /// alone by an `unban`.
    BanAll {
        objects: Vec<String>,
        receptacle: String,
    },
    /// `undo {}`: reverts the event in the row's `undoes` column (chosen by the store:
    /// the latest not-yet-undone undoable event of the user). Not itself undoable.
    Undo,
    /// `imported {description, events}`: marks a profile import. Not undoable; changes
    /// nothing in the derived state.
    Imported {
        description: Option<String>,
        events: usize,
    },
    /// `demo_add {scene, placements}`: how the person arranges (part of) a room — a
    /// demonstration by ids (the form of `learn::Demonstration::to_json`). Scoped to
    /// that scene; the event id is the demonstration's id.
    DemoAdd {
        scene: String,
        placements: Vec<DemoPlacement>,
    },
    /// `demo_delete {of}`: the demonstration added by event `of` no longer counts.
    DemoDelete { of: EventId },
}

/// Why a stored or imported `(kind, payload)` is not a valid [`Change`]; `field` is the
/// payload key at fault (empty for the kind itself).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ChangeError {
    pub field: String,
    pub message: String,
}

fn bad(field: &str, message: impl Into<String>) -> ChangeError {
    ChangeError {
        field: field.to_string(),
        message: message.into(),
    }
}

impl Change {
    /// Every kind, as stored in the `kind` column.
    pub const KINDS: [&'static str; 14] = [
        "answer",
        "questionnaire_restart",
        "weights_set",
        "weights_reset",
        "usage_set",
        "pin",
        "unpin",
        "ban",
        "unban",
        "ban_all",
        "undo",
        "imported",
        "demo_add",
        "demo_delete",
    ];

    /// The stored kind name.
    pub fn kind(&self) -> &'static str {
        match self {
            Change::Answer { .. } => "answer",
            Change::QuestionnaireRestart => "questionnaire_restart",
            Change::WeightsSet { .. } => "weights_set",
            Change::WeightsReset => "weights_reset",
            Change::UsageSet { .. } => "usage_set",
            Change::Pin { .. } => "pin",
            Change::Unpin { .. } => "unpin",
            Change::Ban { .. } => "ban",
            Change::Unban { .. } => "unban",
            Change::BanAll { .. } => "ban_all",
            Change::Undo => "undo",
            Change::Imported { .. } => "imported",
            Change::DemoAdd { .. } => "demo_add",
            Change::DemoDelete { .. } => "demo_delete",
        }
    }

    /// Whether an `undo` may revert this event (every change but `undo` and
    /// `imported`, demonstrations and their deletion included).
    pub fn undoable(&self) -> bool {
        !matches!(self, Change::Undo | Change::Imported { .. })
    }

    /// The stored payload JSON.
    pub fn payload(&self) -> Value {
        match self {
            Change::Answer { item, value } => json!({"item": item, "value": value}),
            Change::WeightsSet { weights } => json!({"weights": weights.to_json()}),
            Change::UsageSet { object, usage } => json!({"object": object, "usage": usage}),
            Change::Pin { object, receptacle }
            | Change::Ban { object, receptacle }
            | Change::Unban { object, receptacle } => {
                json!({"object": object, "receptacle": receptacle})
            }
            Change::Unpin { object } => json!({"object": object}),
            Change::BanAll {
                objects,
                receptacle,
            } => json!({"objects": objects, "receptacle": receptacle}),
            Change::Imported {
                description,
                events,
            } => json!({"description": description, "events": events}),
            Change::DemoAdd { scene, placements } => demo::payload(scene, placements),
            Change::DemoDelete { of } => json!({"of": of}),
            Change::QuestionnaireRestart | Change::WeightsReset | Change::Undo => json!({}),
        }
    }

    /// Parse a stored or imported `(kind, payload)`, validating every field.
    pub fn from_parts(kind: &str, payload: &Value) -> Result<Change, ChangeError> {
        if !payload.is_object() {
            return Err(bad("", "payload must be a JSON object"));
        }
        Ok(match kind {
            "answer" => parse_answer(payload)?,
            "questionnaire_restart" => Change::QuestionnaireRestart,
            "weights_set" => Change::WeightsSet {
                weights: weights_from_json(&payload["weights"])
                    .map_err(|(sub, m)| bad(&format!("weights{sub}"), m))?,
            },
            "weights_reset" => Change::WeightsReset,
            "usage_set" => Change::UsageSet {
                object: text(payload, "object")?,
                usage: usage(payload)?,
            },
            "pin" => Change::Pin {
                object: text(payload, "object")?,
                receptacle: text(payload, "receptacle")?,
            },
            "unpin" => Change::Unpin {
                object: text(payload, "object")?,
            },
            "ban" => Change::Ban {
                object: text(payload, "object")?,
                receptacle: text(payload, "receptacle")?,
            },
            "unban" => Change::Unban {
                object: text(payload, "object")?,
                receptacle: text(payload, "receptacle")?,
            },
            "ban_all" => parse_ban_all(payload)?,
            "undo" => Change::Undo,
            "imported" => parse_imported(payload)?,
            "demo_add" => {
                let (scene, placements) =
                    demo::parse(payload).map_err(|(field, message)| bad(&field, message))?;
                Change::DemoAdd { scene, placements }
            }
            "demo_delete" => Change::DemoDelete {
                of: payload["of"]
                    .as_i64()
                    .filter(|&id| id > 0)
                    .ok_or_else(|| bad("of", "must be the id of a demo_add event"))?,
            },
            other => {
                return Err(bad(
                    "",
                    format!(
                        "unknown event kind '{other}' (known: {})",
                        Change::KINDS.join(", ")
                    ),
                ));
            }
        })
    }

    /// One line saying what the event changes, for `profile history`.
    pub fn describe(&self) -> String {
        match self {
            Change::Answer { item, value } => {
                let label = questionnaire::LIKERT[usize::from(*value).saturating_sub(1).min(4)];
                format!("answered {item} = {value} ({label})")
            }
            Change::QuestionnaireRestart => "restarted the questionnaire".into(),
            Change::WeightsSet { weights } => format!("set weights {weights}"),
            Change::WeightsReset => "reset weights to the questionnaire's".into(),
            Change::UsageSet { object, usage } => format!("usage of {object} = {usage}"),
            Change::Pin { object, receptacle } => format!("pinned {object} to {receptacle}"),
            Change::Unpin { object } => format!("unpinned {object}"),
            Change::Ban { object, receptacle } => format!("banned {object} from {receptacle}"),
            Change::Unban { object, receptacle } => {
                format!("lifted ban of {object} from {receptacle}")
            }
            Change::BanAll {
                objects,
                receptacle,
            } => format!("banned {} from {receptacle}", objects.join(", ")),
            Change::Undo => "undo".into(),
            Change::Imported {
                description,
                events,
            } => match description {
                Some(d) => format!("imported profile ({events} events): {d}"),
                None => format!("imported profile ({events} events)"),
            },
            Change::DemoAdd { scene, placements } => {
                let n = placements.len();
                let s = if n == 1 { "" } else { "s" };
                format!("added a demonstration of {scene} ({n} placement{s})")
            }
            Change::DemoDelete { of } => format!("deleted demonstration #{of}"),
        }
    }
}

fn parse_answer(payload: &Value) -> Result<Change, ChangeError> {
    let id = payload["item"]
        .as_str()
        .ok_or_else(|| bad("item", "must be a questionnaire item id string"))?;
    let item = ITEMS
        .iter()
        .find(|it| it.id == id)
        .map(|it| it.id)
        .ok_or_else(|| {
            bad(
                "item",
                format!(
                    "unknown questionnaire item '{}'",
                    crate::text::sanitize_snippet(id, 80)
                ),
            )
        })?;
    let value = likert_value(&payload["value"]).map_err(|m| bad("value", m))?;
    Ok(Change::Answer { item, value })
}

/// Most objects one `ban_all` names.
pub const MAX_BAN_ALL: usize = 5000;

fn parse_ban_all(payload: &Value) -> Result<Change, ChangeError> {
    let list = payload["objects"]
        .as_array()
        .ok_or_else(|| bad("objects", "must be a list of object ids"))?;
    if list.is_empty() || list.len() > MAX_BAN_ALL {
        return Err(bad(
            "objects",
            format!("{} objects; 1 to {MAX_BAN_ALL}", list.len()),
        ));
    }
    let mut objects: Vec<String> = Vec::with_capacity(list.len());
    for (k, item) in list.iter().enumerate() {
        let field = format!("objects[{k}]");
        let id = match item.as_str() {
            Some(s) if crate::text::is_valid_id(s) => s.to_string(),
            Some(s) if !s.trim().is_empty() => return Err(bad(&field, crate::text::id_problem(s))),
            _ => return Err(bad(&field, "must be a non-empty string")),
        };
        if objects.contains(&id) {
            return Err(bad(&field, format!("'{id}' is named twice")));
        }
        objects.push(id);
    }
    Ok(Change::BanAll {
        objects,
        receptacle: text(payload, "receptacle")?,
    })
}

fn parse_imported(payload: &Value) -> Result<Change, ChangeError> {
    let description = match &payload["description"] {
        Value::Null => None,
        Value::String(s) => Some(s.clone()),
        _ => return Err(bad("description", "must be a string or null")),
    };
    let events = payload["events"]
        .as_u64()
        .ok_or_else(|| bad("events", "must be a non-negative integer"))?;
    Ok(Change::Imported {
        description,
        events: usize::try_from(events).unwrap_or(usize::MAX),
    })
}

/// A Likert answer 1–5 from JSON.
pub(crate) fn likert_value(v: &Value) -> Result<u8, String> {
    match v.as_u64() {
        Some(n @ 1..=5) => Ok(n as u8),
        _ => Err(format!(
            "must be an integer from 1 to 5, got {}",
            crate::text::sanitize_snippet(&v.to_string(), 80)
        )),
    }
}

/// Weights from `{"spatial": .., "habitual": .., "semantic": .., "commonsense": ..}`,
/// validated and normalised by [`Weights::new`]. The error is `(sub-path, message)`,
/// the sub-path being `""` or `".habitual"` etc.
pub(crate) fn weights_from_json(v: &Value) -> Result<Weights, (String, String)> {
    let whole = |m: &str| (String::new(), m.to_string());
    let obj = v
        .as_object()
        .ok_or_else(|| whole("must be an object {spatial, habitual, semantic, commonsense}"))?;
    if let Some(k) = obj.keys().find(|k| Construct::from_key(k).is_none()) {
        return Err((
            format!(".{k}"),
            "unknown construct (expected spatial, habitual, semantic, commonsense)".into(),
        ));
    }
    let mut raw = [0.0; 4];
    for c in Construct::ALL {
        raw[c.index()] = obj.get(c.key()).and_then(Value::as_f64).ok_or_else(|| {
            (
                format!(".{}", c.key()),
                "missing or not a number".to_string(),
            )
        })?;
    }
    Weights::new(raw).map_err(|e| {
        let sub = match &e {
            WeightsError::NotANumber(k) | WeightsError::Negative(k, _) => format!(".{k}"),
            _ => String::new(),
        };
        (sub, e.to_string())
    })
}

/// An object or receptacle id: a non-empty string following the id rule
/// ([`crate::text::is_valid_id`]), so no control character reaches the store.
fn text(payload: &Value, field: &'static str) -> Result<String, ChangeError> {
    match payload[field].as_str() {
        Some(s) if crate::text::is_valid_id(s) => Ok(s.to_string()),
        Some(s) if !s.trim().is_empty() => Err(bad(field, crate::text::id_problem(s))),
        _ => Err(bad(field, "must be a non-empty string")),
    }
}

fn usage(payload: &Value) -> Result<f64, ChangeError> {
    match payload["usage"].as_f64() {
        Some(u) if u.is_finite() && u >= 0.0 => Ok(u),
        _ => Err(bad("usage", "must be a number >= 0")),
    }
}

/// A stored event.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub id: EventId,
    /// RFC 3339 UTC time, e.g. `2025-03-01T12:00:00.250Z`.
    pub at: String,
    /// `None` = all rooms; else the scene id the event applies to.
    pub scope: Option<String>,
    pub source: Source,
    /// The person's own words (conversation), if any.
    pub words: Option<String>,
    pub change: Change,
    /// For `undo`: the event it reverts.
    pub undoes: Option<EventId>,
}

impl Event {
    /// The event as JSON (the profile-file form, plus `id`/`undoes`).
    pub fn to_json(&self) -> Value {
        json!({
            "id": self.id,
            "at": self.at,
            "kind": self.change.kind(),
            "scope": self.scope,
            "source": self.source.as_str(),
            "words": self.words,
            "payload": self.change.payload(),
            "undoes": self.undoes,
        })
    }
}

/// An event to record; the store adds id, time and (for `undo`) the target.
#[derive(Debug, Clone, PartialEq)]
pub struct NewEvent {
    pub change: Change,
    pub scope: Option<String>,
    pub source: Source,
    pub words: Option<String>,
}

impl NewEvent {
    /// An event for all rooms with no words.
    pub fn new(change: Change, source: Source) -> NewEvent {
        NewEvent {
            change,
            scope: None,
            source,
            words: None,
        }
    }

    /// Restrict it to one scene (`None` = all rooms).
    pub fn scoped(mut self, scope: Option<&str>) -> NewEvent {
        self.scope = scope.map(str::to_string);
        self
    }

    /// Attach the person's own words.
    pub fn with_words(mut self, words: Option<&str>) -> NewEvent {
        self.words = words.map(str::to_string);
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn roundtrip(c: Change) {
        assert_eq!(Change::from_parts(c.kind(), &c.payload()).unwrap(), c);
    }

    #[test]
    fn changes_roundtrip_through_kind_and_payload() {
        roundtrip(Change::Answer {
            item: "semantic_3",
            value: 2,
        });
        roundtrip(Change::QuestionnaireRestart);
        roundtrip(Change::WeightsSet {
            weights: Weights::new([0.5, 0.25, 0.125, 0.125]).unwrap(),
        });
        roundtrip(Change::WeightsReset);
        roundtrip(Change::UsageSet {
            object: "mug".into(),
            usage: 3.5,
        });
        roundtrip(Change::Pin {
            object: "mug".into(),
            receptacle: "shelf".into(),
        });
        roundtrip(Change::Unpin {
            object: "mug".into(),
        });
        roundtrip(Change::BanAll {
            objects: vec!["apples".into(), "bananas".into()],
            receptacle: "lower_cabinet".into(),
        });
        roundtrip(Change::Ban {
            object: "mug".into(),
            receptacle: "sink".into(),
        });
        roundtrip(Change::Unban {
            object: "mug".into(),
            receptacle: "sink".into(),
        });
        roundtrip(Change::Undo);
        roundtrip(Change::Imported {
            description: Some("x".into()),
            events: 3,
        });
        roundtrip(Change::DemoAdd {
            scene: "kitchen".into(),
            placements: vec![
                DemoPlacement {
                    object: "apples".into(),
                    receptacle: "fridge_interior".into(),
                    position: None,
                },
                DemoPlacement {
                    object: "cutlery".into(),
                    receptacle: "drawers".into(),
                    position: Some([0.5, -1.25, 0.9]),
                },
            ],
        });
        roundtrip(Change::DemoDelete { of: 12 });
    }

    #[test]
    fn demonstration_deletes_name_an_event() {
        let e = Change::from_parts("demo_delete", &json!({"of": "seven"})).unwrap_err();
        assert_eq!(e.field, "of");
        assert!(Change::from_parts("demo_delete", &json!({"of": 0})).is_err());
        assert!(Change::DemoDelete { of: 3 }.undoable());
        let e = Change::from_parts(
            "demo_add",
            &json!({"scene": "k", "placements": [{"object": "a"}]}),
        )
        .unwrap_err();
        assert_eq!(e.field, "placements[0].receptacle");
    }

    #[test]
    fn bad_payloads_name_the_field() {
        let e =
            Change::from_parts("answer", &json!({"item": "spatial_1", "value": 6})).unwrap_err();
        assert_eq!(e.field, "value");
        let e =
            Change::from_parts("answer", &json!({"item": "spatial_7", "value": 3})).unwrap_err();
        assert_eq!(e.field, "item");
        let e = Change::from_parts(
            "weights_set",
            &json!({"weights": {"spatial": -1, "habitual": 1, "semantic": 1, "commonsense": 1}}),
        )
        .unwrap_err();
        assert_eq!(e.field, "weights.spatial");
        assert!(e.message.contains("negative"), "{}", e.message);
        let e = Change::from_parts(
            "weights_set",
            &json!({"weights": {"spatial": 0, "habitual": 0, "semantic": 0, "commonsense": 0}}),
        )
        .unwrap_err();
        assert!(e.message.contains("zero"), "{}", e.message);
        let e = Change::from_parts("teleport", &json!({})).unwrap_err();
        assert!(e.message.contains("unknown event kind 'teleport'"));
        assert_eq!(
            Change::from_parts("usage_set", &json!({"object": "mug", "usage": -1}))
                .unwrap_err()
                .field,
            "usage"
        );
        assert_eq!(
            Change::from_parts("pin", &json!({"object": "mug"}))
                .unwrap_err()
                .field,
            "receptacle"
        );
        let e = Change::from_parts("pin", &json!({"object": "mug\u{1b}[2J", "receptacle": "x"}))
            .unwrap_err();
        assert_eq!(e.field, "object");
        assert!(!e.message.contains('\u{1b}'), "{}", e.message);
        assert!(Change::from_parts("undo", &json!([])).is_err());
    }

    #[test]
    fn sources_parse() {
        for s in Source::ALL {
            assert_eq!(Source::parse(s.as_str()), Some(s));
        }
        assert_eq!(Source::parse("telepathy"), None);
    }
}
