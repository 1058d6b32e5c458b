//! The profile file (`whereto profile export` / `import`), documented in
//! `profiles/README.md`. Parsing validates every field and names the JSON path of the
//! first bad one; nothing is written before the whole file has been accepted.

use super::derive::derive;
use super::event::{Change, Event, EventId, Source, weights_from_json};
use super::time::is_rfc3339;
use super::user_name::validate_user_name;
use crate::constructs::Weights;
use crate::questionnaire::{Answers, item_index};
use serde_json::{Map, Value};
use std::collections::BTreeMap;

/// The `format` field of a profile file.
pub const FORMAT: &str = "whereto-profile";
/// The profile-file `version` this build reads and writes.
pub const VERSION: u64 = 1;

const TOP_KEYS: [&str; 8] = [
    "format",
    "version",
    "user",
    "description",
    "exported_at",
    "weights",
    "answers",
    "events",
];
const EVENT_KEYS: [&str; 8] = [
    "id", "at", "kind", "scope", "source", "words", "payload", "undoes",
];

/// A validated profile file.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileFile {
    pub user: String,
    pub description: Option<String>,
    pub weights: Option<Weights>,
    /// Answer sets by scope (`None` = general / all rooms).
    pub answers: BTreeMap<Option<String>, Answers>,
    /// The full history, if the file carries one. Ids are 1..=n in file order and
    /// `undoes` refers to them.
    pub events: Option<Vec<Event>>,
}

/// A bad field: its JSON path and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldError {
    pub field: String,
    pub message: String,
}

fn err<T>(field: impl Into<String>, message: impl Into<String>) -> Result<T, FieldError> {
    Err(FieldError {
        field: field.into(),
        message: message.into(),
    })
}

/// Validate a profile file.
pub fn parse(v: &Value) -> Result<ProfileFile, FieldError> {
    let obj = v.as_object().ok_or_else(|| FieldError {
        field: "(top level)".into(),
        message: "must be a JSON object".into(),
    })?;
    check_keys(obj, &TOP_KEYS, "")?;
    check_header(obj)?;
    let user = match obj.get("user").and_then(Value::as_str) {
        Some(u) => validate_user_name(u).map_err(|reason| FieldError {
            field: "user".into(),
            message: reason.into(),
        })?,
        None => return err("user", "missing or not a string"),
    };
    let description = optional_string(obj.get("description"), "description")?;
    let weights = match obj.get("weights") {
        None | Some(Value::Null) => None,
        Some(w) => Some(weights_from_json(w).map_err(|(sub, message)| FieldError {
            field: format!("weights{sub}"),
            message,
        })?),
    };
    let answers = match obj.get("answers") {
        None | Some(Value::Null) => BTreeMap::new(),
        Some(a) => parse_answer_sets(a)?,
    };
    let events = match obj.get("events") {
        None | Some(Value::Null) => None,
        Some(e) => Some(parse_events(e)?),
    };
    let file = ProfileFile {
        user,
        description,
        weights,
        answers,
        events,
    };
    if file.weights.is_none() && file.answers.is_empty() && file.events.is_none() {
        return err(
            "weights",
            "missing: a profile needs weights, answers or events",
        );
    }
    check_consistency(&file)?;
    Ok(file)
}

fn check_keys(obj: &Map<String, Value>, allowed: &[&str], prefix: &str) -> Result<(), FieldError> {
    match obj.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => err(
            format!("{prefix}{}", crate::text::sanitize_snippet(k, 80)),
            format!("unknown field (allowed: {})", allowed.join(", ")),
        ),
        None => Ok(()),
    }
}

fn check_header(obj: &Map<String, Value>) -> Result<(), FieldError> {
    match obj.get("format") {
        Some(Value::String(f)) if f == FORMAT => {}
        Some(f) => {
            let got = crate::text::sanitize_snippet(&f.to_string(), 80);
            return err("format", format!("must be \"{FORMAT}\", got {got}"));
        }
        None => return err("format", format!("missing; must be \"{FORMAT}\"")),
    }
    match obj.get("version").map(|v| (v, v.as_u64())) {
        Some((_, Some(VERSION))) => Ok(()),
        Some((_, Some(n))) if n > VERSION => err(
            "version",
            format!("{n} is from a newer whereto; this one reads version {VERSION}"),
        ),
        Some((v, _)) => err(
            "version",
            format!(
                "must be {VERSION}, got {}",
                crate::text::sanitize_snippet(&v.to_string(), 80)
            ),
        ),
        None => err("version", format!("missing; must be {VERSION}")),
    }
}

fn optional_string(v: Option<&Value>, field: &str) -> Result<Option<String>, FieldError> {
    match v {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        Some(_) => err(field, "must be a string or null"),
    }
}

fn parse_scope(v: Option<&Value>, field: &str) -> Result<Option<String>, FieldError> {
    match optional_string(v, field)? {
        Some(s) if s.trim().is_empty() => {
            err(field, "must be a scene id or null, not an empty string")
        }
        Some(s) if !crate::text::is_valid_id(&s) => err(field, crate::text::id_problem(&s)),
        s => Ok(s),
    }
}

fn parse_answer_sets(v: &Value) -> Result<BTreeMap<Option<String>, Answers>, FieldError> {
    let obj = v.as_object().ok_or_else(|| FieldError {
        field: "answers".into(),
        message: "must be an object".into(),
    })?;
    let mut out = BTreeMap::new();
    for (scope, set) in obj {
        let path = format!("answers.{}", crate::text::sanitize_snippet(scope, 80));
        if scope.trim().is_empty() {
            return err(path, "scene id must not be empty");
        }
        if !crate::text::is_valid_id(scope) {
            return err(path, crate::text::id_problem(scope));
        }
        let key = (scope != "general").then(|| scope.clone());
        out.insert(key, parse_answer_set(set, &path)?);
    }
    Ok(out)
}

fn parse_answer_set(v: &Value, path: &str) -> Result<Answers, FieldError> {
    let obj = v.as_object().ok_or_else(|| FieldError {
        field: path.into(),
        message: "must be an object {item id: 1..5}".into(),
    })?;
    let mut a = Answers::new();
    for (id, value) in obj {
        let field = format!("{path}.{id}");
        if item_index(id).is_none() {
            return err(
                field,
                "unknown questionnaire item (expected spatial_1..3, habitual_1..3, semantic_1..3, commonsense_1..3)",
            );
        }
        let n = super::event::likert_value(value).map_err(|m| FieldError {
            field: field.clone(),
            message: m,
        })?;
        a.set(id, n).map_err(|e| FieldError {
            field,
            message: e.to_string(),
        })?;
    }
    Ok(a)
}

fn parse_events(v: &Value) -> Result<Vec<Event>, FieldError> {
    let arr = v.as_array().ok_or_else(|| FieldError {
        field: "events".into(),
        message: "must be an array".into(),
    })?;
    let mut file_ids: BTreeMap<i64, EventId> = BTreeMap::new();
    let mut out: Vec<Event> = Vec::with_capacity(arr.len());
    for (k, e) in arr.iter().enumerate() {
        let path = format!("events[{k}]");
        let ev = parse_event(e, &path, k as EventId + 1, &file_ids, &out)?;
        if let Some(fid) = e.get("id").and_then(Value::as_i64)
            && file_ids.insert(fid, ev.id).is_some()
        {
            return err(format!("{path}.id"), format!("duplicate event id {fid}"));
        }
        out.push(ev);
    }
    Ok(out)
}

fn parse_event(
    v: &Value,
    path: &str,
    id: EventId,
    file_ids: &BTreeMap<i64, EventId>,
    earlier: &[Event],
) -> Result<Event, FieldError> {
    let obj = v.as_object().ok_or_else(|| FieldError {
        field: path.into(),
        message: "must be an object".into(),
    })?;
    check_keys(obj, &EVENT_KEYS, &format!("{path}."))?;
    let f = |name: &str| format!("{path}.{name}");
    if obj.get("id").is_some_and(|i| !i.is_i64()) {
        return err(f("id"), "must be an integer");
    }
    let at = match obj.get("at").and_then(Value::as_str) {
        Some(s) if is_rfc3339(s) => s.to_string(),
        _ => {
            return err(
                f("at"),
                "must be an RFC 3339 time such as 2025-03-01T12:00:00Z",
            );
        }
    };
    let kind = obj
        .get("kind")
        .and_then(Value::as_str)
        .ok_or_else(|| FieldError {
            field: f("kind"),
            message: "missing or not a string".into(),
        })?;
    let source = match obj
        .get("source")
        .and_then(Value::as_str)
        .and_then(Source::parse)
    {
        Some(s) => s,
        None => {
            return err(
                f("source"),
                "must be one of questionnaire, conversation, manual, import, system",
            );
        }
    };
    let payload = obj
        .get("payload")
        .cloned()
        .unwrap_or_else(|| Value::Object(Map::new()));
    let change = Change::from_parts(kind, &payload).map_err(|e| FieldError {
        field: if e.field.is_empty() && payload.is_object() {
            f("kind")
        } else if e.field.is_empty() {
            f("payload")
        } else {
            f(&format!("payload.{}", e.field))
        },
        message: e.message,
    })?;
    let undoes = parse_undoes(obj.get("undoes"), &change, &f("undoes"), file_ids, earlier)?;
    let scope = parse_scope(obj.get("scope"), &f("scope"))?;
    let change = check_demo(change, scope.as_deref(), &f, file_ids, earlier)?;
    Ok(Event {
        id,
        at,
        scope,
        source,
        words: optional_string(obj.get("words"), &f("words"))?,
        change,
        undoes,
    })
}

/// A `demo_add` is scoped to its own scene; a `demo_delete` names an earlier `demo_add`
/// by its file id (turned into the event's place in the file, as `undoes` is).
fn check_demo(
    change: Change,
    scope: Option<&str>,
    f: &dyn Fn(&str) -> String,
    file_ids: &BTreeMap<i64, EventId>,
    earlier: &[Event],
) -> Result<Change, FieldError> {
    match change {
        Change::DemoAdd { ref scene, .. } if scope != Some(scene.as_str()) => err(
            f("scope"),
            format!(
                "a demo_add must be scoped to its scene, \"{}\"",
                crate::text::sanitize_snippet(scene, 80)
            ),
        ),
        Change::DemoDelete { of } => {
            let id = file_ids
                .get(&of)
                .copied()
                .filter(|id| {
                    earlier
                        .iter()
                        .any(|e| e.id == *id && matches!(e.change, Change::DemoAdd { .. }))
                })
                .ok_or_else(|| FieldError {
                    field: f("payload.of"),
                    message: format!("no earlier demo_add event has id {of}"),
                })?;
            Ok(Change::DemoDelete { of: id })
        }
        other => Ok(other),
    }
}

/// An `undo` must name an earlier, undoable, not yet undone event by its file id; other
/// kinds must not name one.
fn parse_undoes(
    v: Option<&Value>,
    change: &Change,
    field: &str,
    file_ids: &BTreeMap<i64, EventId>,
    earlier: &[Event],
) -> Result<Option<EventId>, FieldError> {
    let target = match v {
        None | Some(Value::Null) => None,
        Some(t) => Some(t.as_i64().ok_or_else(|| FieldError {
            field: field.into(),
            message: "must be an event id".into(),
        })?),
    };
    match (change, target) {
        (Change::Undo, None) => err(field, "an undo event must name the event it undoes"),
        (Change::Undo, Some(t)) => {
            let id = *file_ids.get(&t).ok_or_else(|| FieldError {
                field: field.into(),
                message: format!("no earlier event has id {t}"),
            })?;
            let already = earlier.iter().any(|e| e.undoes == Some(id));
            let undoable = earlier.iter().any(|e| e.id == id && e.change.undoable());
            if already || !undoable {
                return err(
                    field,
                    format!(
                        "event {t} cannot be undone (already undone, or an undo/import marker)"
                    ),
                );
            }
            Ok(Some(id))
        }
        (_, None) => Ok(None),
        (_, Some(_)) => err(field, "only undo events may name an event they undo"),
    }
}

/// With a history, the summary fields must agree with it.
fn check_consistency(file: &ProfileFile) -> Result<(), FieldError> {
    let Some(events) = &file.events else {
        return Ok(());
    };
    if let Some(w) = &file.weights {
        let derived = derive(events, None).weights;
        let same = derived.is_some_and(|d| {
            d.as_array()
                .iter()
                .zip(w.as_array())
                .all(|(a, b)| (a - b).abs() < 1e-6)
        });
        if !same {
            let got = derived.map_or("none".to_string(), |d| d.to_string());
            return err(
                "weights",
                format!("do not match the weights the events give ({got})"),
            );
        }
    }
    for (scope, answers) in &file.answers {
        let st = derive(events, scope.as_deref());
        if st.own_answers() != answers {
            return err(
                format!("answers.{}", scope.as_deref().unwrap_or("general")),
                "do not match the answers the events give",
            );
        }
    }
    Ok(())
}

/// Build the export JSON for a user's history.
pub fn export(user: &str, events: &[Event], exported_at: &str) -> Value {
    let mut answers = Map::new();
    let general = derive(events, None);
    if !general.general.is_empty() {
        answers.insert("general".into(), general.general.to_json());
    }
    let scopes: std::collections::BTreeSet<&str> =
        events.iter().filter_map(|e| e.scope.as_deref()).collect();
    for s in scopes {
        let st = derive(events, Some(s));
        if !st.own_answers().is_empty() {
            answers.insert(s.to_string(), st.own_answers().to_json());
        }
    }
    let mut out = Map::new();
    out.insert("format".into(), FORMAT.into());
    out.insert("version".into(), VERSION.into());
    out.insert("user".into(), user.into());
    out.insert("exported_at".into(), exported_at.into());
    if let Some(w) = general.weights {
        out.insert("weights".into(), w.to_json());
    }
    out.insert("answers".into(), Value::Object(answers));
    out.insert(
        "events".into(),
        Value::Array(events.iter().map(Event::to_json).collect()),
    );
    Value::Object(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn minimal() -> Value {
        json!({"format": "whereto-profile", "version": 1, "user": "spatial-dominant",
               "weights": {"spatial": 0.37, "habitual": 0.29, "semantic": 0.17, "commonsense": 0.17}})
    }

    fn field_of(v: Value) -> String {
        parse(&v).unwrap_err().field
    }

    #[test]
    fn minimal_form_parses() {
        let f = parse(&minimal()).unwrap();
        assert_eq!(f.user, "spatial-dominant");
        assert_eq!(
            f.weights
                .unwrap()
                .as_array()
                .map(|x| (x * 100.0).round() / 100.0),
            [0.37, 0.29, 0.17, 0.17]
        );
        assert!(f.events.is_none());
    }

    #[test]
    fn bad_fields_are_named() {
        let with = |k: &str, v: Value| {
            let mut m = minimal();
            m[k] = v;
            m
        };
        assert_eq!(field_of(with("format", json!("other"))), "format");
        assert_eq!(field_of(with("version", json!(2))), "version");
        assert_eq!(field_of(with("user", json!(""))), "user");
        assert_eq!(field_of(with("weigths", json!({}))), "weigths");
        let e = parse(&with(
            "weights",
            json!({"spatial": -1, "habitual": 1, "semantic": 1, "commonsense": 1}),
        ))
        .unwrap_err();
        assert_eq!(e.field, "weights.spatial");
        assert!(e.message.contains("negative"));
        let bad_h = json!({"spatial": 1, "habitual": "a", "semantic": 1, "commonsense": 1});
        assert_eq!(field_of(with("weights", bad_h)), "weights.habitual");
        let zero = json!({"spatial": 0, "habitual": 0, "semantic": 0, "commonsense": 0});
        assert_eq!(field_of(with("weights", zero)), "weights");
        assert_eq!(
            field_of(with("answers", json!({"general": {"spatial_1": 7}}))),
            "answers.general.spatial_1"
        );
        assert_eq!(
            field_of(with("answers", json!({"kitchen": {"spatial_9": 3}}))),
            "answers.kitchen.spatial_9"
        );
        assert_eq!(
            field_of(with(
                "events",
                json!([{"at": "2025-01-01T00:00:00Z", "kind": "warp", "source": "manual"}])
            )),
            "events[0].kind"
        );
        assert_eq!(
            field_of(with(
                "events",
                json!([{"at": "noon", "kind": "undo", "source": "manual"}])
            )),
            "events[0].at"
        );
        let ev = json!([{"at": "2025-01-01T00:00:00Z", "kind": "answer", "source": "manual", "payload": {"item": "spatial_1", "value": 0}}]);
        assert_eq!(field_of(with("events", ev)), "events[0].payload.value");
        let ev = json!([{"id": 1, "at": "2025-01-01T00:00:00Z", "kind": "undo", "source": "manual", "undoes": 5}]);
        assert_eq!(field_of(with("events", ev)), "events[0].undoes");
        assert_eq!(parse(&json!([1])).unwrap_err().field, "(top level)");
        let none = json!({"format": "whereto-profile", "version": 1, "user": "x"});
        assert_eq!(field_of(none), "weights");
    }

    #[test]
    fn demonstration_events_are_checked_and_renumbered() {
        let demo = |id: i64, scope: Value| {
            json!({"id": id, "at": "2025-01-01T00:00:00Z", "kind": "demo_add", "source": "manual",
                   "scope": scope, "words": "mine.json",
                   "payload": {"scene": "kitchen", "placements": [{"object": "apples", "receptacle": "fridge_interior"}]}})
        };
        let delete = |id: i64, of: i64| {
            json!({"id": id, "at": "2025-01-01T00:00:01Z", "kind": "demo_delete", "source": "manual",
                   "scope": "kitchen", "payload": {"of": of}})
        };
        let mut f = minimal();
        f["weights"] = Value::Null;
        f["events"] = json!([demo(40, json!("kitchen")), delete(41, 40)]);
        let parsed = parse(&f).unwrap();
        let events = parsed.events.unwrap();
        assert_eq!(events[1].change, Change::DemoDelete { of: 1 });
        assert!(super::super::derive::demonstrations(&events, None).is_empty());
        f["events"] = json!([demo(40, json!("living_room"))]);
        assert_eq!(field_of(f.clone()), "events[0].scope");
        f["events"] = json!([demo(40, Value::Null)]);
        assert_eq!(field_of(f.clone()), "events[0].scope");
        f["events"] = json!([delete(41, 40), demo(40, json!("kitchen"))]);
        assert_eq!(field_of(f.clone()), "events[0].payload.of");
        f["events"] = json!([demo(40, json!("kitchen")), delete(41, 41)]);
        assert_eq!(field_of(f), "events[1].payload.of");
    }

    #[test]
    fn summary_must_match_history() {
        let mut f = minimal();
        f["events"] = json!([{"id": 1, "at": "2025-01-01T00:00:00Z", "kind": "weights_set", "source": "manual",
            "payload": {"weights": {"spatial": 1, "habitual": 0, "semantic": 0, "commonsense": 0}}}]);
        assert_eq!(field_of(f.clone()), "weights");
        f["weights"] = json!({"spatial": 1, "habitual": 0, "semantic": 0, "commonsense": 0});
        assert!(parse(&f).is_ok());
    }
}
