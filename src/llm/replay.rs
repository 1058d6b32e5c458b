//! Recorded LLM calls: [`RecordingBackend`] appends every request/reply pair to a JSONL
//! file; [`ReplayBackend`] answers from such a file by request hash and fails loudly,
//! naming the request, on a miss.
//!
//! One line per call: `{"hash": "<sha256 of model+messages+response_format>",
//! "base_url": "...", "request": {model, messages, response_format?},
//! "reply": {"content": "...", "model": "...", "finish_reason": "..."}}`, or for a
//! refused request `"reply": {"error": {"status": 500, "body": "..."}}` — so the
//! response-format fallback replays too.

use super::client::{ChatBackend, ChatReply, ChatRequest, request_hash};
use super::error::{LlmError, Problem};
use super::transport::error_detail;
use crate::text::sanitize_snippet;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

#[derive(Debug, Clone, Serialize, Deserialize)]
struct RecordedError {
    status: u16,
    #[serde(default)]
    body: String,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum RecordedReply {
    Error { error: RecordedError },
    Ok(ChatReply),
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Line {
    hash: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    base_url: Option<String>,
    request: ChatRequest,
    reply: RecordedReply,
}

/// Largest recording read by [`ReplayBackend::open`].
pub const MAX_RECORDING_BYTES: u64 = 64 * 1024 * 1024;

/// Answers from a recording. Several recordings of the same request are replayed in
/// order (the last one repeats).
pub struct ReplayBackend {
    file: String,
    ident: String,
    model: String,
    replies: HashMap<String, Vec<RecordedReply>>,
    used: Mutex<HashMap<String, usize>>,
}

impl ReplayBackend {
    /// Load `path`. The model of requests is `model` when given, else that of the first
    /// recording.
    pub fn open(path: &Path, model: Option<&str>) -> Result<Self, LlmError> {
        let file = path.display().to_string();
        let err = |detail: String| LlmError::Recording {
            file: file.clone(),
            detail,
        };
        let text = crate::input::read_text(path, MAX_RECORDING_BYTES)
            .map_err(|e| err(format!("cannot read it: {e}")))?;
        let mut replies: HashMap<String, Vec<RecordedReply>> = HashMap::new();
        let mut first_model = None;
        for (n, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let l: Line = serde_json::from_str(line)
                .map_err(|e| err(format!("line {} is not a recording: {e}", n + 1)))?;
            // The stored hash is informational: the key is recomputed from the request.
            let hash = request_hash(&l.request);
            first_model.get_or_insert_with(|| l.request.model.clone());
            replies.entry(hash).or_default().push(l.reply);
        }
        let model = model
            .map(str::to_string)
            .or(first_model)
            .ok_or_else(|| err("it holds no recordings".into()))?;
        Ok(ReplayBackend {
            ident: format!("replay:{file}"),
            file,
            model,
            replies,
            used: Mutex::new(HashMap::new()),
        })
    }

    /// Number of distinct requests recorded.
    pub fn len(&self) -> usize {
        self.replies.len()
    }

    pub fn is_empty(&self) -> bool {
        self.replies.is_empty()
    }
}

impl ChatBackend for ReplayBackend {
    fn chat(&self, req: &ChatRequest) -> Result<ChatReply, LlmError> {
        let hash = request_hash(req);
        let Some(list) = self.replies.get(&hash) else {
            return Err(LlmError::ReplayMiss {
                file: self.file.clone(),
                hash,
                first_user: sanitize_snippet(req.first_user(), 80),
            });
        };
        let idx = {
            let mut used = self.used.lock().unwrap_or_else(|p| p.into_inner());
            let k = used.entry(hash.clone()).or_insert(0);
            let idx = (*k).min(list.len().saturating_sub(1));
            *k += 1;
            idx
        };
        match list.get(idx) {
            Some(RecordedReply::Ok(r)) => Ok(r.clone()),
            Some(RecordedReply::Error { error }) => Err(LlmError::Server {
                server: self.ident.clone(),
                model: req.model.clone(),
                problem: Problem::Status {
                    status: error.status,
                    detail: error_detail(&error.body),
                    body: error.body.clone(),
                    attempts: 1,
                },
            }),
            None => Err(LlmError::ReplayMiss {
                file: self.file.clone(),
                hash,
                first_user: sanitize_snippet(req.first_user(), 80),
            }),
        }
    }
    fn base_url(&self) -> &str {
        &self.ident
    }
    fn model(&self) -> &str {
        &self.model
    }
}

/// Wraps a backend and appends every call (a reply, or a refusal with its HTTP status) to
/// a JSONL file. Timeouts and connection failures are not recorded.
pub struct RecordingBackend<B> {
    inner: B,
    path: PathBuf,
    lock: Mutex<()>,
}

impl<B: ChatBackend> RecordingBackend<B> {
    pub fn new(inner: B, path: &Path) -> Result<Self, LlmError> {
        // Append only to a regular file (or a new one): never to a device, a FIFO or
        // through a symlink.
        if let Ok(m) = std::fs::symlink_metadata(path)
            && !m.is_file()
        {
            let kind = if m.file_type().is_symlink() {
                "a symbolic link"
            } else {
                crate::input::kind_of(m.file_type())
            };
            return Err(LlmError::Recording {
                file: path.display().to_string(),
                detail: format!("it is {kind}, not a regular file"),
            });
        }
        // Fail now, not after a paid request, when the file cannot be written.
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| LlmError::Recording {
                file: path.display().to_string(),
                detail: format!("cannot open it for appending: {e}"),
            })?;
        Ok(RecordingBackend {
            inner,
            path: path.to_path_buf(),
            lock: Mutex::new(()),
        })
    }

    pub fn inner(&self) -> &B {
        &self.inner
    }

    fn append(&self, req: &ChatRequest, reply: RecordedReply) -> Result<(), LlmError> {
        let line = Line {
            hash: request_hash(req),
            base_url: Some(self.inner.base_url().to_string()),
            request: req.clone(),
            reply,
        };
        let err = |detail: String| LlmError::Recording {
            file: self.path.display().to_string(),
            detail,
        };
        let text = serde_json::to_string(&line).map_err(|e| err(e.to_string()))?;
        let _guard = self.lock.lock().unwrap_or_else(|p| p.into_inner());
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&self.path)
            .map_err(|e| err(format!("cannot open it for appending: {e}")))?;
        writeln!(f, "{text}").map_err(|e| err(format!("cannot append: {e}")))
    }
}

impl<B: ChatBackend> ChatBackend for RecordingBackend<B> {
    fn chat(&self, req: &ChatRequest) -> Result<ChatReply, LlmError> {
        let result = self.inner.chat(req);
        match &result {
            Ok(reply) => self.append(req, RecordedReply::Ok(reply.clone()))?,
            Err(LlmError::Server {
                problem: Problem::Status { status, body, .. },
                ..
            }) => self.append(
                req,
                RecordedReply::Error {
                    error: RecordedError {
                        status: *status,
                        body: body.clone(),
                    },
                },
            )?,
            Err(LlmError::Server {
                problem: Problem::Quota { detail },
                ..
            }) => self.append(
                req,
                RecordedReply::Error {
                    error: RecordedError {
                        status: 429,
                        body: format!(
                            "{{\"error\":{{\"code\":\"insufficient_quota\",\"message\":{}}}}}",
                            serde_json::Value::String(detail.clone())
                        ),
                    },
                },
            )?,
            Err(_) => {}
        }
        result
    }
    fn base_url(&self) -> &str {
        self.inner.base_url()
    }
    fn model(&self) -> &str {
        self.inner.model()
    }
}
