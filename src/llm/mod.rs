//! The LLM shell: an OpenAI-compatible chat-completions client (with recording and
//! replay), structured JSON requests with local validation, and the commonsense priors
//! (f4) derived from a JSON graph of the scene, and the person's rules read from a
//! demonstration ([`rules`]).
//!
//! Everything here is synchronous at the boundary ([`ChatBackend::chat`] blocks), so the
//! pure core and the CLI need no async; [`HttpBackend`] drives reqwest on its own tokio
//! runtime and is safe to call from inside another runtime or from a TUI thread.
//!
//! Nothing a server returns is trusted: replies are parsed and validated locally,
//! every string that may reach a terminal goes through [`crate::text::sanitize`], the
//! API key is a [`Secret`] that never prints, and the base URL's user:password and
//! secret query values never leave [`redact`].

pub mod backend;
pub mod cache;
pub mod client;
pub mod config;
mod error;
pub mod intent;
pub mod json;
pub mod priors;
pub mod prompt;
pub mod redact;
pub mod replay;
pub mod rules;
pub(crate) mod transport;

pub use backend::{SharedBackend, build_backend};
pub use cache::{MemoryCache, PriorCache, cache_key};
pub use client::{ChatBackend, ChatMessage, ChatReply, ChatRequest, HttpBackend, request_hash};
pub use config::{LlmChoice, LlmConfig, LlmOptions, ResolvedLlm, Secret};
pub use error::{LlmError, Problem};
pub use intent::LlmIntent;
pub use json::{FormatMode, JsonMeta, extract_json, json_request};
pub use priors::{PriorSource, PriorsOptions, PriorsOutcome, derive_priors, scene_graph};
pub use replay::{RecordingBackend, ReplayBackend};
pub use rules::{RulesOutcome, derive_rules};
