//! Errors of the LLM shell. Every failure reads as one clear message naming the server
//! (base URL and model) and what happened; nothing from a server is quoted unsanitised.

use std::fmt;

/// What went wrong talking to one server.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// A non-success HTTP status (after any retries). `body` is the raw body, kept for
    /// fallback decisions; `detail` is its sanitised one-line summary.
    Status {
        status: u16,
        body: String,
        detail: String,
        attempts: u32,
    },
    /// HTTP 429 with `insufficient_quota`: never retried.
    Quota { detail: String },
    /// No reply within the read timeout (after one retry).
    Timeout { secs: u64, attempts: u32 },
    /// Could not connect at all.
    Connect { detail: String },
    /// A 2xx reply that is not a chat completion (truncated or malformed body, no choices,
    /// no content).
    BadReply { detail: String },
    /// The content did not validate against the requested schema, even after the one
    /// repair round.
    Invalid { detail: String },
    /// Any other transport error.
    Transport { detail: String },
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::Status {
                status,
                detail,
                attempts,
                ..
            } => {
                write!(f, "HTTP {status}")?;
                if let Some(reason) = reqwest::StatusCode::from_u16(*status)
                    .ok()
                    .and_then(|s| s.canonical_reason())
                {
                    write!(f, " {reason}")?;
                }
                if *attempts > 1 {
                    write!(f, " after {attempts} attempts")?;
                }
                if !detail.is_empty() {
                    write!(f, ": {detail}")?;
                }
                match status {
                    401 | 403 => {
                        write!(f, " — check OPENAI_API_KEY (or api_key in the config file)")
                    }
                    404 => write!(
                        f,
                        " — check the base URL (OPENAI_BASE_URL / --llm-base-url) and the model (WHERETO_LLM_MODEL / --llm-model)"
                    ),
                    429 => write!(f, " — rate limited; try again later"),
                    s if *s >= 500 => write!(f, " — the server failed; try again later"),
                    _ => Ok(()),
                }
            }
            Problem::Quota { detail } => {
                write!(f, "HTTP 429 insufficient_quota")?;
                if !detail.is_empty() {
                    write!(f, ": {detail}")?;
                }
                write!(f, " — the account has no quota left (not retried)")
            }
            Problem::Timeout { secs, attempts } => write!(
                f,
                "no reply within {secs} s ({attempts} attempts) — raise --llm-timeout / timeout_secs, or check the server"
            ),
            Problem::Connect { detail } => {
                write!(f, "could not connect ({detail}) — is the server running?")
            }
            Problem::BadReply { detail } => write!(f, "unusable reply: {detail}"),
            Problem::Invalid { detail } => {
                write!(
                    f,
                    "the reply did not match the schema, even after a repair round: {detail}"
                )
            }
            Problem::Transport { detail } => write!(f, "request failed: {detail}"),
        }
    }
}

/// An error of the LLM shell.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LlmError {
    #[error("LLM server {server} (model {model}): {problem}")]
    Server {
        server: String,
        model: String,
        problem: Problem,
    },
    #[error(
        "replay {file} has no recording for request {hash} (first user message starts: {first_user:?})"
    )]
    ReplayMiss {
        file: String,
        hash: String,
        first_user: String,
    },
    #[error("recording {file}: {detail}")]
    Recording { file: String, detail: String },
    #[error("LLM configuration: {0}")]
    Config(String),
}

impl LlmError {
    /// The server problem, when this is one.
    pub fn problem(&self) -> Option<&Problem> {
        match self {
            LlmError::Server { problem, .. } => Some(problem),
            _ => None,
        }
    }
}
