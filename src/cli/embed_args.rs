//! The `--embed` options, for `#[command(flatten)]` into any command that embeds text
//! (`chat`, `tui`, `model similarity`).

use std::path::PathBuf;
use whereto::embed::{EmbedChoice, EmbedSettings};

/// Which embedding backend to use (for `#[command(flatten)]`).
#[derive(clap::Args, Debug, Clone, Default, PartialEq)]
pub struct EmbedArgs {
    /// Sentence embeddings: local | openai | ollama | lexical [env: WHERETO_EMBED; config
    /// key `embed`; default local, falling back to lexical when the model is not installed].
    #[arg(long = "embed", value_name = "BACKEND")]
    pub embed: Option<EmbedChoice>,
    /// Embedding model of openai/ollama [config key `embed_model`; default
    /// text-embedding-3-small, nomic-embed-text for ollama].
    #[arg(long = "embed-model", value_name = "MODEL")]
    pub embed_model: Option<String>,
    /// Base URL of the OpenAI-compatible embeddings server [env: OPENAI_BASE_URL].
    #[arg(long = "embed-base-url", value_name = "URL")]
    pub embed_base_url: Option<String>,
}

impl EmbedArgs {
    /// The library's settings; `config` is the config file (`--llm-config`/`WHERETO_CONFIG`).
    pub fn settings(&self, config: Option<PathBuf>) -> EmbedSettings {
        EmbedSettings {
            choice: self.embed,
            model: self.embed_model.clone(),
            base_url: self.embed_base_url.clone(),
            config,
        }
    }
}
