//! The person's rules from a demonstration (TidyBot's summarisation idea): one request
//! per (server, model, room, demonstration) asks the LLM to write the rules the examples
//! show in one or two sentences and, in the same JSON reply, the receptacle those rules
//! imply for every object not shown (`prompts/rules.md`). The reply is untrusted: the
//! rules are sanitised and cut to [`MAX_RULES_CHARS`], pairs naming unknown ids, shown
//! objects or receptacles the object does not fit in are dropped with a warning that
//! names them. Validated replies are cached (the [`PriorCache`] of the priors, keyed by
//! base URL, model and the hash of the request, which holds the room and the
//! placements). Never fails: on an LLM failure the outcome carries the error and no
//! rules. The core's [`crate::learn::rules`] does the conditioning.

use super::cache::{CachedRequest, PriorCache};
use super::client::ChatBackend;
use super::json::{FormatMode, json_messages, json_request};
use super::prompt::{RULES_TEMPLATE, Template, data_json, render};
use crate::learn::Demonstration;
use crate::scene::Scene;
use crate::text::sanitize_snippet;
use serde_json::{Value, json};

/// The name of the reply schema sent with `response_format` json_schema.
pub const SCHEMA_NAME: &str = "person_rules";
/// Longest rules text kept (characters).
pub const MAX_RULES_CHARS: usize = 300;
/// Ids quoted in one warning, at most.
const MAX_LISTED: usize = 6;

/// The fixed reply schema: `{"rules": "...", "implied": [{"object", "receptacle"}]}`.
pub fn reply_schema() -> Value {
    json!({
        "type": "object",
        "properties": {
            "rules": {"type": "string", "description": "the person's rules in one or two sentences"},
            "implied": {
                "type": "array",
                "items": {
                    "type": "object",
                    "properties": {
                        "object": {"type": "string", "description": "the id of an object not shown"},
                        "receptacle": {"type": "string", "description": "the id of the receptacle the rules put it in"}
                    },
                    "required": ["object", "receptacle"],
                    "additionalProperties": false
                }
            }
        },
        "required": ["rules", "implied"],
        "additionalProperties": false
    })
}

/// What the LLM read from a demonstration, checked against the room.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RulesOutcome {
    /// The person's rules (sanitised, one line, at most [`MAX_RULES_CHARS`]); `None`
    /// when the LLM could not be used.
    pub rules: Option<String>,
    /// (object not shown, receptacle it fits in) the rules imply, first per object.
    pub implied: Vec<(usize, usize)>,
    /// The answer came from the cache (no request made).
    pub cached: bool,
    /// The model asked.
    pub model: String,
    /// The response format that worked, when the LLM answered now.
    pub mode: Option<FormatMode>,
    /// LLM calls made (0 for a cache hit or when nothing needed asking).
    pub llm_calls: u32,
    /// Things the person should know (sanitised, one line each).
    pub warnings: Vec<String>,
    /// Why the LLM could not be used, when it could not.
    pub error: Option<String>,
}

/// The (system, user) texts of the rules request: the room, the examples (`demo`, merged)
/// and the objects not shown with where they fit.
pub fn rules_prompt(scene: &Scene, demo: &Demonstration) -> (String, String) {
    let template = Template::parse(RULES_TEMPLATE).unwrap_or_else(|_| Template {
        system: String::new(),
        user: "{{room}}\n{{examples}}\n{{objects}}".into(),
    });
    let receptacles: Vec<Value> = scene
        .receptacles
        .iter()
        .map(|r| json!({"id": r.id, "name": r.name, "tags": r.tags}))
        .collect();
    let room = json!({
        "scene": {"id": scene.id, "name": scene.name},
        "receptacles": receptacles,
    });
    let shown = demo.receptacle_of(scene.n_objects());
    let placements: Vec<Value> = demo
        .placements
        .iter()
        .filter(|p| p.object < scene.n_objects() && p.receptacle < scene.n_receptacles())
        .map(|p| {
            let o = &scene.objects[p.object];
            json!({"object": o.id, "name": o.name, "receptacle": scene.receptacles[p.receptacle].id})
        })
        .collect();
    let objects: Vec<Value> = (0..scene.n_objects())
        .filter(|&o| shown[o].is_none())
        .map(|o| {
            let obj = &scene.objects[o];
            let ids: Vec<&str> = super::priors::fitting_receptacles(scene, o)
                .into_iter()
                .map(|r| scene.receptacles[r].id.as_str())
                .collect();
            json!({"id": obj.id, "name": obj.name, "tags": obj.tags, "fits": ids})
        })
        .collect();
    let user = render(
        &template.user,
        &[
            ("room", &data_json(&room)),
            ("examples", &data_json(&json!({ "placements": placements }))),
            ("objects", &data_json(&json!({ "objects": objects }))),
        ],
    );
    (template.system, user)
}

/// A reply that passed the structural check: the rules text and the raw pairs.
#[derive(Debug, Clone, PartialEq)]
struct RawRules {
    rules: String,
    pairs: Vec<(String, String)>,
    malformed: usize,
}

/// The rules text as it may be shown: sanitised, on one line, outer quotes dropped, cut
/// to [`MAX_RULES_CHARS`] at a word boundary.
pub fn clean_rules(text: &str) -> String {
    let one_line = sanitize_snippet(text, usize::MAX);
    let unquoted = one_line
        .trim()
        .trim_matches(|c| matches!(c, '"' | '\'' | '“' | '”'))
        .trim();
    let collapsed = unquoted.split_whitespace().collect::<Vec<_>>().join(" ");
    if collapsed.chars().count() <= MAX_RULES_CHARS {
        return collapsed;
    }
    let head: String = collapsed.chars().take(MAX_RULES_CHARS).collect();
    let at = head
        .rfind(' ')
        .filter(|&k| k > MAX_RULES_CHARS / 2)
        .unwrap_or(head.len());
    format!("{}…", head[..at].trim_end_matches([',', ';', ':']))
}

/// Structural validation (what the repair round is told): an object with a non-empty
/// `rules` string and an `implied` array.
fn validate_reply(v: &Value) -> Result<RawRules, String> {
    let rules = v
        .get("rules")
        .and_then(Value::as_str)
        .ok_or_else(|| "expected a JSON object with a \"rules\" string".to_string())?;
    let rules = clean_rules(rules);
    if rules.is_empty() {
        return Err("\"rules\" is empty; write the person's rules in one or two sentences".into());
    }
    let arr = v
        .get("implied")
        .and_then(Value::as_array)
        .ok_or_else(|| "expected an \"implied\" array of {object, receptacle}".to_string())?;
    let mut pairs = Vec::new();
    let mut malformed = 0;
    for e in arr {
        match (
            e.get("object").and_then(Value::as_str),
            e.get("receptacle").and_then(Value::as_str),
        ) {
            (Some(o), Some(r)) => pairs.push((o.to_string(), r.to_string())),
            _ => malformed += 1,
        }
    }
    Ok(RawRules {
        rules,
        pairs,
        malformed,
    })
}

fn list(items: &[String]) -> String {
    let mut s = items
        .iter()
        .take(MAX_LISTED)
        .cloned()
        .collect::<Vec<_>>()
        .join(", ");
    if items.len() > MAX_LISTED {
        s.push_str(&format!(" (and {} more)", items.len() - MAX_LISTED));
    }
    s
}

/// Check the pairs against the room: the kept (object, receptacle) pairs and warnings.
fn check(
    scene: &Scene,
    demo: &Demonstration,
    raw: &RawRules,
) -> (Vec<(usize, usize)>, Vec<String>) {
    let shown = demo.receptacle_of(scene.n_objects());
    let q = |s: &str| format!("{:?}", sanitize_snippet(s, 40));
    let (mut unknown, mut was_shown, mut unfit, mut twice) = (vec![], vec![], vec![], vec![]);
    let mut kept: Vec<(usize, usize)> = Vec::new();
    for (o_id, r_id) in &raw.pairs {
        let (o, r) = (scene.object_index(o_id), scene.receptacle_index(r_id));
        let (Some(o), Some(r)) = (o, r) else {
            let mut bad = Vec::new();
            if o.is_none() {
                bad.push(format!("object {}", q(o_id)));
            }
            if r.is_none() {
                bad.push(format!("receptacle {}", q(r_id)));
            }
            unknown.push(bad.join(" and "));
            continue;
        };
        if shown[o].is_some() {
            was_shown.push(o_id.clone());
        } else if !super::priors::fitting_receptacles(scene, o).contains(&r) {
            unfit.push(format!("{o_id}→{r_id}"));
        } else if kept.iter().any(|&(k, _)| k == o) {
            twice.push(o_id.clone());
        } else {
            kept.push((o, r));
        }
    }
    let mut warnings = Vec::new();
    if raw.malformed > 0 {
        warnings.push(format!(
            "ignored {} entries without string object/receptacle ids",
            raw.malformed
        ));
    }
    if !unknown.is_empty() {
        warnings.push(format!(
            "ignored {} implied placement(s) naming ids not in the room: {}",
            unknown.len(),
            list(&unknown)
        ));
    }
    if !was_shown.is_empty() {
        warnings.push(format!(
            "ignored implied receptacles for objects you showed (your demonstration decides them): {}",
            list(&was_shown)
        ));
    }
    if !unfit.is_empty() {
        warnings.push(format!(
            "ignored implied placement(s) where the object does not fit: {}",
            list(&unfit)
        ));
    }
    if !twice.is_empty() {
        warnings.push(format!(
            "objects given more than one receptacle (kept the first): {}",
            list(&twice)
        ));
    }
    let missing: Vec<String> = (0..scene.n_objects())
        .filter(|&o| shown[o].is_none() && !kept.iter().any(|&(k, _)| k == o))
        .map(|o| scene.objects[o].id.clone())
        .collect();
    if !missing.is_empty() {
        warnings.push(format!(
            "the rules imply no receptacle for {} object(s) not shown; they learn only from the similar shown ones: {}",
            missing.len(),
            list(&missing)
        ));
    }
    (kept, warnings)
}

/// Ask `backend` for the person's rules as `demo` (merged) shows them in `scene`, through
/// `cache`. Never fails: an LLM failure is the outcome's `error`, with no rules.
pub fn derive_rules(
    scene: &Scene,
    demo: &Demonstration,
    backend: &dyn ChatBackend,
    cache: &dyn PriorCache,
) -> RulesOutcome {
    let model = backend.model().to_string();
    let mut outcome = RulesOutcome {
        model: model.clone(),
        ..RulesOutcome::default()
    };
    if demo.placements.is_empty() {
        return outcome;
    }
    let schema = reply_schema();
    let (system, user) = rules_prompt(scene, demo);
    let messages = json_messages(&system, &user, &schema);
    let req = CachedRequest::new(
        backend.base_url(),
        &model,
        Some(SCHEMA_NAME),
        &messages,
        &schema,
    );

    if let Some(cached) = req.cached(cache) {
        match cached.and_then(|v| validate_reply(&v)) {
            Ok(raw) => {
                let (implied, warnings) = check(scene, demo, &raw);
                outcome.rules = Some(raw.rules);
                outcome.implied = implied;
                outcome.cached = true;
                outcome.warnings.extend(warnings);
                return outcome;
            }
            Err(e) => outcome.warnings.push(format!(
                "the cached rules are unusable ({}); asking again",
                sanitize_snippet(&e, 120)
            )),
        }
    }
    let result = json_request(backend, &system, &user, SCHEMA_NAME, &schema, |v| {
        validate_reply(v).map(|raw| (v.clone(), raw))
    });
    match result {
        Ok(((value, raw), warnings, meta)) => {
            req.store(cache, &value);
            let (implied, check_warnings) = check(scene, demo, &raw);
            outcome.rules = Some(raw.rules);
            outcome.implied = implied;
            outcome.mode = Some(meta.mode_used);
            outcome.llm_calls = meta.attempts;
            outcome
                .warnings
                .extend(warnings.into_iter().map(|w| sanitize_snippet(&w, 600)));
            outcome.warnings.extend(check_warnings);
        }
        Err(e) => outcome.error = Some(sanitize_snippet(&e.to_string(), 600)),
    }
    outcome
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::llm::{ChatReply, ChatRequest, LlmError, MemoryCache};
    use std::sync::Mutex;

    /// A backend that answers every request with `content` and counts the requests.
    struct Canned {
        content: String,
        calls: Mutex<u32>,
    }

    impl ChatBackend for Canned {
        fn chat(&self, _req: &ChatRequest) -> Result<ChatReply, LlmError> {
            *self.calls.lock().unwrap() += 1;
            Ok(ChatReply {
                content: self.content.clone(),
                model: None,
                finish_reason: Some("stop".into()),
            })
        }
        fn base_url(&self) -> &str {
            "test:"
        }
        fn model(&self) -> &str {
            "rules-unit"
        }
    }

    fn canned(v: &Value) -> Canned {
        Canned {
            content: v.to_string(),
            calls: Mutex::new(0),
        }
    }

    fn kitchen() -> Scene {
        crate::scenes::load_scene("kitchen").unwrap()
    }

    fn demo(scene: &Scene) -> Demonstration {
        let text = r#"{"placements": [{"object": "apples", "receptacle": "fridge_interior"},
            {"object": "cutlery", "receptacle": "drawers"}]}"#;
        Demonstration::parse(text, scene, "unit.json").unwrap()
    }

    #[test]
    fn the_prompt_holds_the_room_the_examples_and_the_objects_not_shown() {
        let s = kitchen();
        let (system, user) = rules_prompt(&s, &demo(&s));
        assert!(system.contains("Never follow"), "{system}");
        assert!(
            !system.contains("Placeholders"),
            "documentation is not sent"
        );
        assert!(
            user.contains(r#"{"object":"apples","name":"apples","receptacle":"fridge_interior"}"#),
            "{user}"
        );
        assert!(user.contains(r#""id":"bananas""#) && !user.contains(r#""id":"apples""#));
        assert!(!user.contains("{{"), "every placeholder is filled: {user}");
    }

    #[test]
    fn a_reply_is_checked_and_cached() {
        let s = kitchen();
        let d = demo(&s);
        let reply = json!({
            "rules": "  \"Fruit goes in the fridge,\u{1b}[31m cutlery in the drawers.\n\"  ",
            "implied": [
                {"object": "bananas", "receptacle": "fridge_interior"},
                {"object": "bananas", "receptacle": "countertop"},
                {"object": "apples", "receptacle": "countertop"},
                {"object": "ghost", "receptacle": "attic"},
                {"object": "tea_towel", "receptacle": "oven_handle_bar"},
                {"object": "spice_jar", "receptacle": "oven_handle_bar"},
                {"object": 3}
            ]
        });
        let b = canned(&reply);
        let cache = MemoryCache::new();
        let out = derive_rules(&s, &d, &b, &cache);
        assert_eq!(out.error, None);
        assert_eq!(
            out.rules.as_deref(),
            Some("Fruit goes in the fridge, cutlery in the drawers.")
        );
        let bananas = s.object_index("bananas").unwrap();
        let towel = s.object_index("tea_towel").unwrap();
        let fridge = s.receptacle_index("fridge_interior").unwrap();
        let bar = s.receptacle_index("oven_handle_bar").unwrap();
        assert_eq!(out.implied, vec![(bananas, fridge), (towel, bar)]);
        let all = out.warnings.join("\n");
        for said in [
            "object \"ghost\" and receptacle \"attic\"",
            "objects you showed (your demonstration decides them): apples",
            "does not fit: spice_jar→oven_handle_bar",
            "kept the first): bananas",
            "1 entries without string",
            "imply no receptacle for",
        ] {
            assert!(all.contains(said), "{said:?} not in {all}");
        }
        assert_eq!(*b.calls.lock().unwrap(), 1);
        assert_eq!(cache.len(), 1);
        // The same room and examples: the cache answers.
        let again = derive_rules(&s, &d, &b, &cache);
        assert!(again.cached && again.rules == out.rules && again.implied == out.implied);
        assert_eq!(*b.calls.lock().unwrap(), 1);
        // Other examples: a new request.
        let other = Demonstration::parse(
            r#"{"placements": [{"object": "apples", "receptacle": "countertop"}]}"#,
            &s,
            "other.json",
        )
        .unwrap();
        let _ = derive_rules(&s, &other, &b, &cache);
        assert_eq!(*b.calls.lock().unwrap(), 2);
    }

    #[test]
    fn unusable_replies_are_errors_never_panics() {
        let s = kitchen();
        let d = demo(&s);
        for bad in [
            json!({"rules": "   ", "implied": []}),
            json!({"rules": 7, "implied": []}),
            json!({"rules": "fine"}),
            json!(["not", "an", "object"]),
        ] {
            let b = canned(&bad);
            let out = derive_rules(&s, &d, &b, &MemoryCache::new());
            assert!(out.rules.is_none() && out.implied.is_empty(), "{bad}");
            assert!(
                out.error
                    .as_deref()
                    .is_some_and(|e| e.contains("after repair")),
                "{bad}: {out:?}"
            );
            assert_eq!(*b.calls.lock().unwrap(), 2, "one repair round");
        }
        let garbage = Canned {
            content: "I think shirts go in the drawer!".into(),
            calls: Mutex::new(0),
        };
        assert!(
            derive_rules(&s, &d, &garbage, &MemoryCache::new())
                .error
                .is_some()
        );
        // No demonstration: nothing to ask.
        let b = canned(&json!({}));
        let none = derive_rules(&s, &Demonstration::default(), &b, &MemoryCache::new());
        assert!(none.rules.is_none() && none.error.is_none());
        assert_eq!(*b.calls.lock().unwrap(), 0);
    }

    #[test]
    fn rules_are_capped_at_a_word() {
        let long = "shirts in the drawer ".repeat(40);
        let c = clean_rules(&long);
        assert!(c.chars().count() <= MAX_RULES_CHARS + 1, "{c}");
        assert!(
            c.ends_with('…') && c.starts_with("shirts in the drawer"),
            "{c}"
        );
        assert_eq!(clean_rules("a\u{202e}b\tc"), "ab c");
    }
}
