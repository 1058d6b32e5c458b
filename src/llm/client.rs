//! Chat-completions backends: the synchronous [`ChatBackend`] boundary, the real
//! [`HttpBackend`] (reqwest on its own tokio runtime). Choosing a backend for `--llm` is
//! [`super::backend::build_backend`].

use super::config::LlmConfig;
use super::error::{LlmError, Problem};
use super::redact::Redactor;
use super::transport::Exchange;
use crate::text::sanitize_snippet;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use sha2::{Digest, Sha256};

/// One chat message.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChatMessage {
    pub role: String,
    pub content: String,
}

impl ChatMessage {
    pub fn system(content: impl Into<String>) -> Self {
        ChatMessage {
            role: "system".into(),
            content: content.into(),
        }
    }
    pub fn user(content: impl Into<String>) -> Self {
        ChatMessage {
            role: "user".into(),
            content: content.into(),
        }
    }
    pub fn assistant(content: impl Into<String>) -> Self {
        ChatMessage {
            role: "assistant".into(),
            content: content.into(),
        }
    }
}

/// A chat-completions request: exactly what is hashed for recordings and sent (as the
/// body of `POST {base_url}/chat/completions`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChatRequest {
    pub model: String,
    pub messages: Vec<ChatMessage>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub response_format: Option<Value>,
}

impl ChatRequest {
    /// The first user message (for error messages that name a request).
    pub fn first_user(&self) -> &str {
        self.messages
            .iter()
            .find(|m| m.role == "user")
            .map(|m| m.content.as_str())
            .unwrap_or("")
    }
}

/// The part of a chat completion whereto uses. `content` is untrusted text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChatReply {
    pub content: String,
    /// The model the server says answered (sanitised).
    #[serde(default)]
    pub model: Option<String>,
    #[serde(default)]
    pub finish_reason: Option<String>,
}

/// Something that answers chat requests, synchronously. Implementations must be usable
/// from plain threads and from inside a running tokio runtime without panicking.
pub trait ChatBackend: Send + Sync {
    fn chat(&self, req: &ChatRequest) -> Result<ChatReply, LlmError>;
    /// The server's base URL (or `replay:FILE`), for cache keys and messages.
    fn base_url(&self) -> &str;
    /// The model requests are made for.
    fn model(&self) -> &str;
}

impl<B: ChatBackend + ?Sized> ChatBackend for Box<B> {
    fn chat(&self, req: &ChatRequest) -> Result<ChatReply, LlmError> {
        (**self).chat(req)
    }
    fn base_url(&self) -> &str {
        (**self).base_url()
    }
    fn model(&self) -> &str {
        (**self).model()
    }
}

/// SHA-256 (hex) of the request body that matters: model, messages and response_format.
pub fn request_hash(req: &ChatRequest) -> String {
    let canonical = json!({
        "model": req.model,
        "messages": req.messages,
        "response_format": req.response_format,
    });
    hex_sha256(canonical.to_string().as_bytes())
}

pub(crate) fn hex_sha256(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

/// The real client: OpenAI-compatible chat completions over reqwest, with timeouts and
/// retries (429 and 5xx with exponential backoff honouring `Retry-After`; never 401/403
/// or `insufficient_quota`; a timeout once).
pub struct HttpBackend {
    config: LlmConfig,
    redactor: Redactor,
    client: reqwest::Client,
    rt: Option<tokio::runtime::Runtime>,
}

/// Largest reply body read from a server; a longer one is refused (and never held in
/// memory whole).
pub const MAX_REPLY_BYTES: usize = 8 * 1024 * 1024;

impl std::fmt::Debug for HttpBackend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HttpBackend")
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

impl HttpBackend {
    pub fn new(config: LlmConfig) -> Result<Self, LlmError> {
        let redactor = Redactor::new(
            &config.base_url,
            config.api_key.as_ref().map(|k| k.expose()),
        );
        let err = |detail: String| LlmError::Server {
            server: redactor.shown_url().to_string(),
            model: config.model.clone(),
            problem: Problem::Transport { detail },
        };
        let client = crate::http::client_builder()
            .connect_timeout(config.connect_timeout)
            .read_timeout(config.read_timeout)
            .build()
            .map_err(|e| err(redactor.text(&format!("cannot build the HTTP client: {e}"))))?;
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .thread_name("whereto-llm")
            .enable_all()
            .build()
            .map_err(|e| err(format!("cannot start the async runtime: {e}")))?;
        Ok(HttpBackend {
            config,
            redactor,
            client,
            rt: Some(rt),
        })
    }

    pub fn config(&self) -> &LlmConfig {
        &self.config
    }

    fn error(&self, problem: Problem) -> LlmError {
        LlmError::Server {
            server: self.redactor.shown_url().to_string(),
            model: self.config.model.clone(),
            problem,
        }
    }
}

impl Drop for HttpBackend {
    fn drop(&mut self) {
        // Dropping a runtime blocks, which panics inside another runtime; this does not.
        if let Some(rt) = self.rt.take() {
            rt.shutdown_background();
        }
    }
}

impl ChatBackend for HttpBackend {
    fn chat(&self, req: &ChatRequest) -> Result<ChatReply, LlmError> {
        let Some(rt) = &self.rt else {
            return Err(self.error(Problem::Transport {
                detail: "the client was shut down".into(),
            }));
        };
        let fut = send_with_retries(
            self.client.clone(),
            self.config.clone(),
            self.redactor.clone(),
            req.clone(),
        );
        // Run on our own runtime and wait on a plain channel: works from a plain thread and
        // from inside another runtime (no nested block_on).
        let (tx, rx) = std::sync::mpsc::channel();
        rt.spawn(async move {
            let _ = tx.send(fut.await);
        });
        match rx.recv() {
            Ok(r) => r.map_err(|p| self.error(p)),
            Err(_) => Err(self.error(Problem::Transport {
                detail: "the request task ended unexpectedly".into(),
            })),
        }
    }
    /// The base URL without its user name, password or secret query values: what
    /// messages, cache keys and recordings see.
    fn base_url(&self) -> &str {
        self.redactor.shown_url()
    }
    fn model(&self) -> &str {
        &self.config.model
    }
}

/// Does an error body say the server refused the requested response format?
pub(crate) fn mentions_response_format(body: &str) -> bool {
    let b = body.to_ascii_lowercase();
    [
        "response_format",
        "json_schema",
        "json schema",
        "response format",
        "json_object",
    ]
    .iter()
    .any(|k| b.contains(k))
}

async fn send_with_retries(
    client: reqwest::Client,
    config: LlmConfig,
    redactor: Redactor,
    req: ChatRequest,
) -> Result<ChatReply, Problem> {
    let url = format!("{}/chat/completions", config.base_url);
    // The body: the request (what recordings hash) plus transport settings.
    let mut body = serde_json::to_value(&req).unwrap_or(Value::Null);
    if let (Some(n), Some(obj)) = (config.max_tokens, body.as_object_mut()) {
        obj.insert("max_tokens".into(), json!(n));
    }
    let exchange = Exchange {
        client,
        config,
        redactor,
        url,
        max_bytes: MAX_REPLY_BYTES,
        what: "chat completion",
    };
    // A server that cannot do the requested response format is not going to learn it by
    // being asked again: let the caller fall back at once.
    let asks_format = req.response_format.is_some();
    let text = exchange
        .post(body, |text| {
            !(asks_format && mentions_response_format(text))
        })
        .await?;
    parse_completion(&text)
}

/// Parse a chat-completions body; never indexes `choices[0]` unchecked.
pub(crate) fn parse_completion(body: &str) -> Result<ChatReply, Problem> {
    let v: Value = serde_json::from_str(body).map_err(|e| Problem::BadReply {
        detail: format!(
            "the body is not valid JSON ({e}); it may have been cut off: {}",
            sanitize_snippet(body, 120)
        ),
    })?;
    let choice = v
        .get("choices")
        .and_then(Value::as_array)
        .and_then(|c| c.first())
        .ok_or_else(|| Problem::BadReply {
            detail: "no choices in the completion".into(),
        })?;
    let message = choice.get("message");
    let content = message
        .and_then(|m| m.get("content"))
        .and_then(Value::as_str);
    let Some(content) = content else {
        let refusal = message
            .and_then(|m| m.get("refusal"))
            .and_then(Value::as_str)
            .map(|r| format!("the model refused: {}", sanitize_snippet(r, 200)));
        return Err(Problem::BadReply {
            detail: refusal.unwrap_or_else(|| "the first choice has no message content".into()),
        });
    };
    Ok(ChatReply {
        content: content.to_string(),
        model: v
            .get("model")
            .and_then(Value::as_str)
            .map(|m| sanitize_snippet(m, 120)),
        finish_reason: choice
            .get("finish_reason")
            .and_then(Value::as_str)
            .map(|m| sanitize_snippet(m, 40)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_completions_defensively() {
        let ok = r#"{"model":"m\u001b[31m","choices":[{"message":{"role":"assistant","content":"hi"},"finish_reason":"stop"}]}"#;
        let r = parse_completion(ok).unwrap();
        assert_eq!(r.content, "hi");
        assert_eq!(r.model.as_deref(), Some("m"));
        assert!(matches!(
            parse_completion(r#"{"choices":[]}"#),
            Err(Problem::BadReply { .. })
        ));
        assert!(matches!(
            parse_completion(r#"{"choices":[{"message":{}}]}"#),
            Err(Problem::BadReply { .. })
        ));
        assert!(matches!(
            parse_completion(r#"{"choices":[{"mess"#),
            Err(Problem::BadReply { .. })
        ));
        let refused = r#"{"choices":[{"message":{"content":null,"refusal":"no"}}]}"#;
        assert!(
            parse_completion(refused)
                .unwrap_err()
                .to_string()
                .contains("refused")
        );
    }

    #[test]
    fn hash_depends_on_model_messages_and_format() {
        let a = ChatRequest {
            model: "m".into(),
            messages: vec![ChatMessage::user("x")],
            response_format: None,
        };
        let mut b = a.clone();
        assert_eq!(request_hash(&a), request_hash(&b));
        b.response_format = Some(json!({"type": "json_object"}));
        assert_ne!(request_hash(&a), request_hash(&b));
        let mut c = a.clone();
        c.model = "n".into();
        assert_ne!(request_hash(&a), request_hash(&c));
        assert_eq!(request_hash(&a).len(), 64);
    }
}
