//! Structured JSON requests: ask with `response_format` json_schema, fall back to
//! json_object and then to prompt-only when a server refuses, extract the JSON from the
//! reply, validate it locally and allow one repair round that tells the model what was
//! wrong. The working mode is remembered per (base URL, model) for the process.

use super::client::{ChatBackend, ChatMessage, ChatRequest, mentions_response_format};
use super::error::{LlmError, Problem};
use crate::text::sanitize_snippet;
use serde_json::{Value, json};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// How the reply format was asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FormatMode {
    /// `response_format: {"type": "json_schema", ...}` (strict structured output).
    JsonSchema,
    /// `response_format: {"type": "json_object"}` (JSON mode).
    JsonObject,
    /// No `response_format`; the schema is only in the prompt.
    PromptOnly,
}

impl FormatMode {
    pub fn as_str(self) -> &'static str {
        match self {
            FormatMode::JsonSchema => "json_schema",
            FormatMode::JsonObject => "json_object",
            FormatMode::PromptOnly => "prompt-only",
        }
    }
    fn next(self) -> Option<FormatMode> {
        match self {
            FormatMode::JsonSchema => Some(FormatMode::JsonObject),
            FormatMode::JsonObject => Some(FormatMode::PromptOnly),
            FormatMode::PromptOnly => None,
        }
    }
    /// The `response_format` value for this mode.
    pub fn response_format(self, schema_name: &str, schema: &Value) -> Option<Value> {
        match self {
            FormatMode::JsonSchema => Some(json!({
                "type": "json_schema",
                "json_schema": {"name": schema_name, "schema": schema, "strict": true}
            })),
            FormatMode::JsonObject => Some(json!({"type": "json_object"})),
            FormatMode::PromptOnly => None,
        }
    }
}

impl std::fmt::Display for FormatMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// How a [`json_request`] went.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JsonMeta {
    pub mode_used: FormatMode,
    /// Chat calls made (format fallbacks and the repair round included).
    pub attempts: u32,
    /// The model that answered (as the server reports it, sanitised), else the model
    /// asked for.
    pub model: String,
    /// Whether the repair round was needed.
    pub repaired: bool,
}

fn modes() -> &'static Mutex<HashMap<(String, String), FormatMode>> {
    static MODES: OnceLock<Mutex<HashMap<(String, String), FormatMode>>> = OnceLock::new();
    MODES.get_or_init(|| Mutex::new(HashMap::new()))
}

/// The format mode known to work for a server and model in this process, if any.
pub fn remembered_mode(base_url: &str, model: &str) -> Option<FormatMode> {
    let m = modes().lock().unwrap_or_else(|p| p.into_inner());
    m.get(&(base_url.to_string(), model.to_string())).copied()
}

fn remember_mode(base_url: &str, model: &str, mode: FormatMode) {
    let mut m = modes().lock().unwrap_or_else(|p| p.into_inner());
    m.insert((base_url.to_string(), model.to_string()), mode);
}

/// The messages [`json_request`] sends: the system text followed by the schema (so the
/// prompt-only mode still knows the shape), then the user text.
pub fn json_messages(system: &str, user: &str, schema: &Value) -> Vec<ChatMessage> {
    let schema_text = serde_json::to_string_pretty(schema).unwrap_or_else(|_| schema.to_string());
    vec![
        ChatMessage::system(format!(
            "{}\n\nReply with exactly one JSON object and nothing else (no prose, no code fences). It must match this JSON Schema:\n{}",
            system.trim_end(),
            schema_text
        )),
        ChatMessage::user(user),
    ]
}

/// Does this error mean "the server cannot do this response_format"?
fn refuses_format(e: &LlmError) -> Option<(u16, String)> {
    let Some(Problem::Status {
        status,
        body,
        detail,
        ..
    }) = e.problem()
    else {
        return None;
    };
    let s = *status;
    let mentioned = mentions_response_format(body);
    let refuses = (matches!(s, 400 | 422 | 500) && mentioned)
        || ((400..500).contains(&s) && !matches!(s, 401 | 403 | 404 | 429));
    refuses.then(|| (s, detail.clone()))
}

/// Ask `backend` for a JSON object matching `schema` and validate it with `validate`
/// (which returns the typed value, or what was wrong for the repair round).
///
/// Returns the value, warnings for the person (format fallbacks, prose around the JSON,
/// a repair) and [`JsonMeta`]. Errors name the server and what happened.
pub fn json_request<T>(
    backend: &dyn ChatBackend,
    system: &str,
    user: &str,
    schema_name: &str,
    schema: &Value,
    validate: impl Fn(&Value) -> Result<T, String>,
) -> Result<(T, Vec<String>, JsonMeta), LlmError> {
    let base = backend.base_url().to_string();
    let model = backend.model().to_string();
    let messages = json_messages(system, user, schema);
    let mut warnings = Vec::new();
    let mut mode = remembered_mode(&base, &model).unwrap_or(FormatMode::JsonSchema);
    let mut attempts = 0u32;
    let (req, reply) = loop {
        let req = ChatRequest {
            model: model.clone(),
            messages: messages.clone(),
            response_format: mode.response_format(schema_name, schema),
        };
        attempts += 1;
        match backend.chat(&req) {
            Ok(reply) => {
                remember_mode(&base, &model, mode);
                break (req, reply);
            }
            Err(e) => match (refuses_format(&e), mode.next()) {
                (Some((status, detail)), Some(next)) => {
                    let detail = if detail.is_empty() {
                        String::new()
                    } else {
                        format!(": {detail}")
                    };
                    warnings.push(format!(
                        "{base} refused response_format {mode} (HTTP {status}{detail}); falling back to {next}"
                    ));
                    mode = next;
                }
                _ => return Err(e),
            },
        }
    };
    if reply.finish_reason.as_deref() == Some("length") {
        warnings.push(format!("{base}: the reply was cut off at the token limit"));
    }
    let meta_model = reply
        .model
        .clone()
        .filter(|m| !m.is_empty())
        .unwrap_or_else(|| model.clone());
    let first_problem = match parse_validate(&reply.content, &validate, &mut warnings) {
        Ok(v) => {
            let meta = JsonMeta {
                mode_used: mode,
                attempts,
                model: meta_model,
                repaired: false,
            };
            return Ok((v, warnings, meta));
        }
        Err(p) => p,
    };
    // One repair round: show the model its reply and what was wrong with it.
    let mut repair = req.clone();
    let previous: String = reply.content.chars().take(16_000).collect();
    repair.messages.push(ChatMessage::assistant(previous));
    repair.messages.push(ChatMessage::user(format!(
        "Your previous reply could not be used: {first_problem}. Reply again with only the corrected JSON object, matching the schema exactly: no prose, no code fences."
    )));
    attempts += 1;
    let reply2 = backend.chat(&repair)?;
    let mut w2 = Vec::new();
    match parse_validate(&reply2.content, &validate, &mut w2) {
        Ok(v) => {
            warnings.push(format!(
                "{base}: the first reply was unusable ({first_problem}); the repair round fixed it"
            ));
            warnings.extend(w2);
            let meta = JsonMeta {
                mode_used: mode,
                attempts,
                model: reply2.model.filter(|m| !m.is_empty()).unwrap_or(meta_model),
                repaired: true,
            };
            Ok((v, warnings, meta))
        }
        Err(second) => Err(LlmError::Server {
            server: base,
            model,
            problem: Problem::Invalid {
                detail: format!("first reply ({mode}): {first_problem}; after repair: {second}"),
            },
        }),
    }
}

fn parse_validate<T>(
    content: &str,
    validate: &impl Fn(&Value) -> Result<T, String>,
    warnings: &mut Vec<String>,
) -> Result<T, String> {
    let (value, note) = extract_json(content)?;
    let v = validate(&value).map_err(|e| sanitize_snippet(&e, 600))?;
    if let Some(n) = note {
        warnings.push(n);
    }
    Ok(v)
}

/// Find the JSON object in a model's reply: the whole text, else the first code fence,
/// else the first balanced `{...}` that parses. Returns the value and a note when text
/// around it was ignored, or what was wrong (for the repair round).
pub fn extract_json(content: &str) -> Result<(Value, Option<String>), String> {
    let text = content.trim();
    if text.is_empty() {
        return Err("the reply was empty".into());
    }
    if let Ok(v) = serde_json::from_str::<Value>(text) {
        return Ok((v, None));
    }
    if let Some(inner) = fenced(text)
        && let Ok(v) = serde_json::from_str::<Value>(inner.trim())
    {
        return Ok((
            v,
            Some("the reply wrapped its JSON in a code fence (ignored the fence)".into()),
        ));
    }
    let mut unclosed = false;
    let mut tried = 0;
    for (start, _) in text.match_indices('{') {
        tried += 1;
        if tried > 64 {
            break;
        }
        match balanced_end(&text[start..]) {
            Some(end) => {
                if let Ok(v) = serde_json::from_str::<Value>(&text[start..start + end]) {
                    return Ok((
                        v,
                        Some("the reply had text around its JSON (ignored it)".into()),
                    ));
                }
            }
            None => {
                unclosed = true;
                break;
            }
        }
    }
    if unclosed {
        Err(format!(
            "the JSON in the reply is incomplete (it was cut off after {} characters)",
            text.chars().count()
        ))
    } else if text.contains('{') {
        Err("the reply holds no valid JSON object".into())
    } else {
        Err(format!(
            "the reply holds no JSON object; it starts: {:?}",
            sanitize_snippet(text, 60)
        ))
    }
}

fn fenced(text: &str) -> Option<&str> {
    let start = text.find("```")?;
    let after = &text[start + 3..];
    let body_start = after.find('\n')? + 1;
    let body = &after[body_start..];
    let end = body.find("```")?;
    Some(&body[..end])
}

/// Byte length of the balanced `{...}` at the start of `s` (string-aware), if it closes.
fn balanced_end(s: &str) -> Option<usize> {
    let mut depth = 0usize;
    let mut in_str = false;
    let mut esc = false;
    for (i, c) in s.char_indices() {
        if in_str {
            if esc {
                esc = false;
            } else if c == '\\' {
                esc = true;
            } else if c == '"' {
                in_str = false;
            }
            continue;
        }
        match c {
            '"' => in_str = true,
            '{' | '[' => depth += 1,
            '}' | ']' => {
                depth = depth.checked_sub(1)?;
                if depth == 0 {
                    return Some(i + c.len_utf8());
                }
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extracts_plain_fenced_and_embedded_json() {
        assert_eq!(
            extract_json(r#" {"a":1} "#).unwrap(),
            (json!({"a":1}), None)
        );
        let (v, note) = extract_json("Sure!\n```json\n{\"a\": 2}\n```\nHope it helps").unwrap();
        assert_eq!(v, json!({"a": 2}));
        assert!(note.unwrap().contains("code fence"));
        let (v, note) =
            extract_json("Here you go: {\"a\": \"}{\", \"b\": [1, {\"c\": 3}]} bye").unwrap();
        assert_eq!(v, json!({"a": "}{", "b": [1, {"c": 3}]}));
        assert!(note.unwrap().contains("around"));
        let (v, _) = extract_json("use {braces} like {\"a\":1}").unwrap();
        assert_eq!(v, json!({"a": 1}));
    }

    #[test]
    fn reports_truncated_and_missing_json() {
        let e = extract_json("{\"scores\": [{\"object\": \"a\", \"rec").unwrap_err();
        assert!(e.contains("incomplete"), "{e}");
        let e = extract_json("I cannot help with that.").unwrap_err();
        assert!(e.contains("no JSON object"), "{e}");
        assert!(extract_json("   ").unwrap_err().contains("empty"));
    }
}
