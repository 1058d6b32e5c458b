//! The `--llm` option and the server flags, for `#[command(flatten)]` into any command
//! that may call the LLM (`priors`, `plan`, `chat`, `tui`). The library knows nothing of
//! clap: these convert into [`whereto::llm::LlmOptions`].

use std::path::PathBuf;
use whereto::llm::{LlmChoice, LlmError, LlmOptions, ResolvedLlm};

#[derive(clap::Args, Debug, Clone, Default, PartialEq)]
pub struct LlmArgs {
    /// Where commonsense priors come from: openai | ollama | replay:FILE | record:FILE | off
    /// [default: off, or `llm` in the config file].
    #[arg(
        long = "llm",
        value_name = "BACKEND",
        env = "WHERETO_LLM",
        hide_env_values = true
    )]
    pub llm: Option<LlmChoice>,
    /// Base URL of the OpenAI-compatible server [env: OPENAI_BASE_URL; default
    /// https://api.openai.com/v1, or http://127.0.0.1:11434/v1 for ollama].
    #[arg(long = "llm-base-url", value_name = "URL")]
    pub base_url: Option<String>,
    /// Model name sent to the server [default gpt-4o-mini; llama3.2 for ollama].
    #[arg(
        long = "llm-model",
        value_name = "MODEL",
        env = "WHERETO_LLM_MODEL",
        hide_env_values = true
    )]
    pub model: Option<String>,
    /// Read timeout in seconds, at least 1 [default 60; 300 for a server on this
    /// machine]. Each request also has an overall deadline of connect + read timeout.
    #[arg(
        long = "llm-timeout",
        value_name = "SECS",
        env = "WHERETO_LLM_TIMEOUT",
        hide_env_values = true
    )]
    pub timeout_secs: Option<u64>,
    /// Connect timeout in seconds, at least 1 [default 10].
    #[arg(long = "llm-connect-timeout", value_name = "SECS")]
    pub connect_timeout_secs: Option<u64>,
    /// Retries for HTTP 429 and 5xx [default 3].
    #[arg(long = "llm-retries", value_name = "N")]
    pub max_retries: Option<u32>,
    /// Cap on reply tokens (`max_tokens`) [default 4096 for a server on this machine,
    /// unset otherwise; 0 = never send it].
    #[arg(long = "llm-max-tokens", value_name = "N")]
    pub max_tokens: Option<u32>,
    /// Config file [default: $XDG_CONFIG_HOME/whereto/config.toml].
    #[arg(
        long = "llm-config",
        value_name = "FILE",
        env = "WHERETO_CONFIG",
        hide_env_values = true
    )]
    pub config: Option<PathBuf>,
}

impl From<&LlmArgs> for LlmOptions {
    fn from(a: &LlmArgs) -> LlmOptions {
        LlmOptions {
            llm: a.llm.clone(),
            base_url: a.base_url.clone(),
            model: a.model.clone(),
            timeout_secs: a.timeout_secs,
            connect_timeout_secs: a.connect_timeout_secs,
            max_retries: a.max_retries,
            max_tokens: a.max_tokens,
            config: a.config.clone(),
        }
    }
}

impl LlmArgs {
    /// Resolve against the process environment and the default config file.
    pub fn resolve(&self) -> Result<ResolvedLlm, LlmError> {
        LlmOptions::from(self).resolve()
    }
}
