//! Choosing the chat backend for a resolved `--llm` choice, and sharing one. Kept apart from
//! [`super::client`] and [`super::replay`] so neither imports the other's module for it.

use super::client::{ChatBackend, HttpBackend};
use super::config::{LlmChoice, ResolvedLlm};
use super::error::LlmError;
use super::replay::{RecordingBackend, ReplayBackend};

/// The backend for a resolved `--llm` choice; `None` for `off`.
pub fn build_backend(resolved: &ResolvedLlm) -> Result<Option<Box<dyn ChatBackend>>, LlmError> {
    let cfg = &resolved.config;
    Ok(match &resolved.choice {
        LlmChoice::Off => None,
        LlmChoice::OpenAi | LlmChoice::Ollama => Some(Box::new(HttpBackend::new(cfg.clone())?)),
        LlmChoice::Replay(path) => {
            let model = cfg.model_given.then_some(cfg.model.as_str());
            Some(Box::new(ReplayBackend::open(path, model)?))
        }
        LlmChoice::Record(path) => Some(Box::new(RecordingBackend::new(
            HttpBackend::new(cfg.clone())?,
            path,
        )?)),
    })
}

/// A chat backend shared by a session and whoever built it: cheap to clone, and it
/// prints as its server and model (never a key).
#[derive(Clone)]
pub struct SharedBackend(pub std::sync::Arc<dyn ChatBackend>);

impl SharedBackend {
    pub fn new(backend: Box<dyn ChatBackend>) -> Self {
        SharedBackend(std::sync::Arc::from(backend))
    }
}

/// One backend for several users (the session's rules, the chat's intents).
impl ChatBackend for SharedBackend {
    fn chat(
        &self,
        req: &super::client::ChatRequest,
    ) -> Result<super::client::ChatReply, super::error::LlmError> {
        self.0.chat(req)
    }
    fn base_url(&self) -> &str {
        self.0.base_url()
    }
    fn model(&self) -> &str {
        self.0.model()
    }
}

impl std::fmt::Debug for SharedBackend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SharedBackend")
            .field("base_url", &self.0.base_url())
            .field("model", &self.0.model())
            .finish()
    }
}
