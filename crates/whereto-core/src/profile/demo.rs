//! The payload of a `demo_add` event: a demonstration by ids, `{"scene": "kitchen",
//! "placements": [{"object": "apples", "receptacle": "fridge_interior", "position":
//! [x, y, z]?}, …]}` — the form `learn::Demonstration::to_json` writes. Checked without
//! the scene (ids follow the id rule, each object once, positions finite); whether the
//! ids are still in the room is for `learn::Demonstration::parse` at plan time.

use serde_json::{Value, json};

/// One placement of a stored demonstration, by id.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoPlacement {
    pub object: String,
    pub receptacle: String,
    /// Where exactly (room frame, metres), when the person said.
    pub position: Option<[f64; 3]>,
}

/// Most placements a stored demonstration holds (the same as a demonstration file,
/// `learn::demo::MAX_PLACEMENTS`; kept apart so that this file imports nothing of
/// `learn`).
pub const MAX_DEMO_PLACEMENTS: usize = 5000;

/// A bad field: its path in the payload and what is wrong.
type Bad = (String, String);

fn bad(field: impl Into<String>, message: impl Into<String>) -> Bad {
    (field.into(), message.into())
}

/// The payload JSON.
pub(crate) fn payload(scene: &str, placements: &[DemoPlacement]) -> Value {
    let list: Vec<Value> = placements
        .iter()
        .map(|p| {
            let mut v = json!({"object": p.object, "receptacle": p.receptacle});
            if let Some(x) = p.position {
                v["position"] = json!(x);
            }
            v
        })
        .collect();
    json!({"scene": scene, "placements": list})
}

/// Read a payload: the scene id and the placements, or the first bad field.
pub(crate) fn parse(payload: &Value) -> Result<(String, Vec<DemoPlacement>), Bad> {
    let obj = payload
        .as_object()
        .ok_or_else(|| bad("", "payload must be a JSON object"))?;
    if let Some(k) = obj
        .keys()
        .find(|k| !matches!(k.as_str(), "scene" | "placements"))
    {
        return Err(bad(
            crate::text::sanitize_snippet(k, 80),
            "unknown field (expected scene, placements)",
        ));
    }
    let scene = id(payload, "scene")?;
    let list = payload["placements"]
        .as_array()
        .ok_or_else(|| bad("placements", "must be an array of placements"))?;
    if list.is_empty() {
        return Err(bad("placements", "must hold at least one placement"));
    }
    if list.len() > MAX_DEMO_PLACEMENTS {
        return Err(bad(
            "placements",
            format!("{} placements; at most {MAX_DEMO_PLACEMENTS}", list.len()),
        ));
    }
    let mut placements: Vec<DemoPlacement> = Vec::with_capacity(list.len());
    for (k, p) in list.iter().enumerate() {
        let at = |(f, m): Bad| bad(format!("placements[{k}].{f}"), m);
        let m = p
            .as_object()
            .ok_or_else(|| bad(format!("placements[{k}]"), "must be an object"))?;
        if let Some(f) = m
            .keys()
            .find(|f| !matches!(f.as_str(), "object" | "receptacle" | "position"))
        {
            return Err(at(bad(
                crate::text::sanitize_snippet(f, 80),
                "unknown field (expected object, receptacle, position)",
            )));
        }
        let object = id(p, "object").map_err(at)?;
        let receptacle = id(p, "receptacle").map_err(at)?;
        let position = match p.get("position") {
            None | Some(Value::Null) => None,
            Some(v) => Some(position(v).map_err(|m| at(bad("position", m)))?),
        };
        if placements.iter().any(|q| q.object == object) {
            return Err(at(bad("object", format!("{object} is placed twice"))));
        }
        placements.push(DemoPlacement {
            object,
            receptacle,
            position,
        });
    }
    Ok((scene, placements))
}

/// A scene, object or receptacle id ([`crate::text::is_valid_id`]).
fn id(v: &Value, field: &str) -> Result<String, Bad> {
    match v[field].as_str() {
        Some(s) if crate::text::is_valid_id(s) => Ok(s.to_string()),
        Some(s) if !s.trim().is_empty() => Err(bad(field, crate::text::id_problem(s))),
        _ => Err(bad(field, "must be a non-empty string")),
    }
}

/// `[x, y, z]` in metres: finite, within 10 km.
fn position(v: &Value) -> Result<[f64; 3], &'static str> {
    const WHAT: &str = "must be [x, y, z]: three finite numbers (metres) within 10 km";
    let a = v.as_array().filter(|a| a.len() == 3).ok_or(WHAT)?;
    let mut out = [0.0; 3];
    for (o, x) in out.iter_mut().zip(a) {
        *o = x
            .as_f64()
            .filter(|x| x.is_finite() && x.abs() <= 1e4)
            .ok_or(WHAT)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(p: Value) -> String {
        parse(&p).unwrap_err().0
    }

    #[test]
    fn a_payload_reads_back() {
        let placements = vec![
            DemoPlacement {
                object: "apples".into(),
                receptacle: "fridge_interior".into(),
                position: Some([0.5, -1.25, 0.9]),
            },
            DemoPlacement {
                object: "cutlery".into(),
                receptacle: "drawers".into(),
                position: None,
            },
        ];
        let v = payload("kitchen", &placements);
        assert_eq!(parse(&v).unwrap(), ("kitchen".to_string(), placements));
    }

    #[test]
    fn bad_payloads_name_the_field() {
        assert_eq!(field(json!({"placements": []})), "scene");
        assert_eq!(field(json!({"scene": "k", "placements": []})), "placements");
        assert_eq!(field(json!({"scene": "k", "placements": {}})), "placements");
        assert_eq!(
            field(json!({"scene": "k", "placements": [{"object": "a"}]})),
            "placements[0].receptacle"
        );
        assert_eq!(
            field(json!({"scene": "k", "placements": [
                {"object": "a", "receptacle": "r"},
                {"object": "a", "receptacle": "s"}]})),
            "placements[1].object"
        );
        for p in [
            json!([1, 2]),
            json!([1, 2, "x"]),
            json!([1e9, 0, 0]),
            json!("here"),
        ] {
            assert_eq!(
                field(json!({"scene": "k", "placements": [
                    {"object": "a", "receptacle": "r", "position": p}]})),
                "placements[0].position"
            );
        }
        assert_eq!(
            field(json!({"scene": "k", "placements": [
                {"object": "a", "receptacle": "r", "colour": "red"}]})),
            "placements[0].colour"
        );
        assert_eq!(
            field(
                json!({"scene": "k", "placements": [{"object": "a", "receptacle": "r"}], "x": 1})
            ),
            "x"
        );
        assert_eq!(
            field(
                json!({"scene": "k", "placements": [{"object": "a\u{1b}[2J", "receptacle": "r"}]})
            ),
            "placements[0].object"
        );
        assert_eq!(
            field(json!({"scene": "k", "placements": [7]})),
            "placements[0]"
        );
    }

    #[test]
    fn stored_demonstrations_hold_as_many_placements_as_files() {
        assert_eq!(MAX_DEMO_PLACEMENTS, crate::learn::demo::MAX_PLACEMENTS);
        let many: Vec<Value> = (0..=MAX_DEMO_PLACEMENTS)
            .map(|k| json!({"object": format!("o{k}"), "receptacle": "r"}))
            .collect();
        assert_eq!(
            field(json!({"scene": "k", "placements": many})),
            "placements"
        );
    }
}
