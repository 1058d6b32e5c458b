//! Choosing the backend: `--embed local|openai|ollama|lexical`, else `WHERETO_EMBED`,
//! else the config file's `embed` key (the TOML file of the LLM configuration), else
//! `local` — which falls back to `lexical`, with a notice, when the model is not
//! installed. The embedding model of `openai`/`ollama` is `--embed-model`, else the
//! config key `embed_model`, else `text-embedding-3-small` / `nomic-embed-text`; the
//! server settings (base URL, `OPENAI_API_KEY`, timeouts, retries) are the chat
//! client's, resolved the same way.

use super::cache::{CachedEmbedder, process_memo};
use super::embedder::Embedder;
use super::error::EmbedError;
use super::lexical::{LexicalEmbedder, fallback_notice};
use super::local::{LocalEmbedder, MODEL_NAME, model_dir};
use super::openai::{DEFAULT_OLLAMA_MODEL, DEFAULT_OPENAI_MODEL, OpenAiEmbedder};
use crate::llm::config::default_config_path;
use crate::llm::{LlmChoice, LlmConfig, LlmOptions};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The environment variable that chooses the backend.
pub const EMBED_ENV: &str = "WHERETO_EMBED";

/// An embedding backend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EmbedChoice {
    /// all-MiniLM-L6-v2 in-process (the default).
    #[default]
    Local,
    /// An OpenAI-compatible server (`OPENAI_BASE_URL`, default the OpenAI API).
    OpenAi,
    /// A local Ollama server at `http://127.0.0.1:11434/v1`, no key.
    Ollama,
    /// Shared words and synonyms, no model.
    Lexical,
}

impl FromStr for EmbedChoice {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "local" => Ok(EmbedChoice::Local),
            "openai" => Ok(EmbedChoice::OpenAi),
            "ollama" => Ok(EmbedChoice::Ollama),
            "lexical" => Ok(EmbedChoice::Lexical),
            other => Err(format!(
                "unknown embedding backend {other:?}: expected local, openai, ollama or lexical"
            )),
        }
    }
}

impl fmt::Display for EmbedChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EmbedChoice::Local => "local",
            EmbedChoice::OpenAi => "openai",
            EmbedChoice::Ollama => "ollama",
            EmbedChoice::Lexical => "lexical",
        })
    }
}

/// What the command line said (clap lives in the CLI; this is plain data).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EmbedSettings {
    /// `--embed`.
    pub choice: Option<EmbedChoice>,
    /// `--embed-model` (openai/ollama).
    pub model: Option<String>,
    /// `--embed-base-url` (openai; else `OPENAI_BASE_URL`, the config's `base_url`, the
    /// OpenAI API).
    pub base_url: Option<String>,
    /// The config file named on the command line (`--llm-config` / `WHERETO_CONFIG`);
    /// `None` reads the default one if it exists.
    pub config: Option<PathBuf>,
}

/// The outcome of [`EmbedSettings::resolve`].
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedEmbed {
    pub choice: EmbedChoice,
    /// Chosen by flag, environment or config file (not the default): a `local` that
    /// cannot load is then an error instead of the lexical fallback.
    pub explicit: bool,
    /// The model directory (`local`), `None` on a platform without a data directory.
    pub model_dir: Option<PathBuf>,
    /// The server settings (`openai`, `ollama`); `model` is the embedding model.
    pub http: Option<LlmConfig>,
    pub warnings: Vec<String>,
}

#[derive(Debug, Default, Deserialize)]
struct ConfigKeys {
    embed: Option<String>,
    embed_model: Option<String>,
}

impl EmbedSettings {
    /// Resolve against the process environment and the default config file.
    pub fn resolve(&self) -> Result<ResolvedEmbed, EmbedError> {
        self.resolve_with(&|k| std::env::var(k).ok(), default_config_path().as_deref())
    }

    /// Resolve with an explicit environment and default config path (for tests).
    pub fn resolve_with(
        &self,
        env: &dyn Fn(&str) -> Option<String>,
        default_config: Option<&Path>,
    ) -> Result<ResolvedEmbed, EmbedError> {
        let config_path = self
            .config
            .clone()
            .or_else(|| default_config.map(Path::to_path_buf));
        let keys = match &config_path {
            Some(p) => read_keys(p, self.config.is_some())?,
            None => ConfigKeys::default(),
        };
        let from_env = env(EMBED_ENV).filter(|v| !v.trim().is_empty());
        let (choice, explicit) = match (self.choice, from_env, &keys.embed) {
            (Some(c), _, _) => (c, true),
            (None, Some(v), _) => (
                v.parse()
                    .map_err(|e| EmbedError::Config(format!("{EMBED_ENV}: {e}")))?,
                true,
            ),
            (None, None, Some(v)) => (
                v.parse().map_err(|e| {
                    let file = config_path
                        .as_ref()
                        .map(|p| p.display().to_string())
                        .unwrap_or_default();
                    EmbedError::Config(format!("{file}: embed: {e}"))
                })?,
                true,
            ),
            (None, None, None) => (EmbedChoice::Local, false),
        };
        let mut warnings = Vec::new();
        let http = match choice {
            EmbedChoice::OpenAi | EmbedChoice::Ollama => {
                let ollama = choice == EmbedChoice::Ollama;
                // The chat client's resolution (flag > OPENAI_* > config file > default).
                let args = LlmOptions {
                    llm: Some(if ollama {
                        LlmChoice::Ollama
                    } else {
                        LlmChoice::OpenAi
                    }),
                    base_url: self.base_url.clone(),
                    config: self.config.clone(),
                    ..LlmOptions::default()
                };
                let r = args
                    .resolve_with(env, default_config)
                    .map_err(|e| EmbedError::Config(e.to_string()))?;
                warnings.extend(r.warnings);
                let mut config = r.config;
                config.model = self
                    .model
                    .clone()
                    .or(keys.embed_model.clone())
                    .unwrap_or_else(|| {
                        if ollama {
                            DEFAULT_OLLAMA_MODEL
                        } else {
                            DEFAULT_OPENAI_MODEL
                        }
                        .to_string()
                    });
                config.model_given = true;
                Some(config)
            }
            _ => None,
        };
        Ok(ResolvedEmbed {
            choice,
            explicit,
            model_dir: model_dir(env),
            http,
            warnings,
        })
    }
}

fn read_keys(path: &Path, required: bool) -> Result<ConfigKeys, EmbedError> {
    match std::fs::read_to_string(path) {
        Ok(text) => toml::from_str(&text)
            .map_err(|_| EmbedError::Config(format!("{} is not valid TOML", path.display()))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound && !required => {
            Ok(ConfigKeys::default())
        }
        Err(e) => Err(EmbedError::Config(format!(
            "cannot read {}: {e}",
            path.display()
        ))),
    }
}

/// A backend that can be shared with other threads.
pub type SharedEmbedder = Box<dyn Embedder + Send + Sync>;

/// The backend for `resolved`, and the notices to show the person once (e.g. that
/// whereto fell back to the lexical backend, and how to install the model). Builds no
/// connection: a server backend first talks to its server on the first `embed`.
pub fn build_embedder(
    resolved: &ResolvedEmbed,
) -> Result<(SharedEmbedder, Vec<String>), EmbedError> {
    let mut notices = resolved.warnings.clone();
    let backend: SharedEmbedder = match resolved.choice {
        EmbedChoice::Lexical => Box::new(LexicalEmbedder::new()),
        EmbedChoice::OpenAi | EmbedChoice::Ollama => {
            let config = resolved
                .http
                .clone()
                .ok_or_else(|| EmbedError::Config("no server settings were resolved".into()))?;
            Box::new(OpenAiEmbedder::new(config)?)
        }
        EmbedChoice::Local => {
            let loaded = match &resolved.model_dir {
                Some(dir) => LocalEmbedder::shared(dir),
                None => Err(EmbedError::Config(
                    "this platform has no data directory; set WHERETO_EMBED_MODEL".into(),
                )),
            };
            match loaded {
                // In front of the model, the process's memo of what it already embedded.
                Ok(m) => Box::new(CachedEmbedder::new(m, process_memo())),
                Err(e) if resolved.explicit => return Err(e),
                Err(e) => {
                    let reason = match (&e, &resolved.model_dir) {
                        (EmbedError::NotInstalled { .. }, Some(dir)) => {
                            format!(
                                "{MODEL_NAME} is not installed (looked in {})",
                                dir.display()
                            )
                        }
                        _ => format!("the local model could not be loaded ({e})"),
                    };
                    notices.push(fallback_notice(&reason));
                    Box::new(LexicalEmbedder::new())
                }
            }
        }
    };
    Ok((backend, notices))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn env_of(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> + use<> {
        let m: HashMap<String, String> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k| m.get(k).cloned()
    }

    #[test]
    fn precedence_flag_env_file_default() {
        let dir = tempfile::tempdir().unwrap();
        let cfg = dir.path().join("config.toml");
        std::fs::write(
            &cfg,
            "embed = \"ollama\"\nembed_model = \"all-minilm\"\nllm = \"off\"\n",
        )
        .unwrap();
        let none = EmbedSettings::default();
        let r = none.resolve_with(&env_of(&[]), None).unwrap();
        assert_eq!((r.choice, r.explicit), (EmbedChoice::Local, false));
        let r = none.resolve_with(&env_of(&[]), Some(&cfg)).unwrap();
        assert_eq!((r.choice, r.explicit), (EmbedChoice::Ollama, true));
        let http = r.http.unwrap();
        assert_eq!(http.model, "all-minilm");
        assert_eq!(http.base_url, crate::llm::config::OLLAMA_BASE_URL);
        let env = env_of(&[(EMBED_ENV, "lexical")]);
        assert_eq!(
            none.resolve_with(&env, Some(&cfg)).unwrap().choice,
            EmbedChoice::Lexical
        );
        let flag = EmbedSettings {
            choice: Some(EmbedChoice::OpenAi),
            model: Some("m".into()),
            ..Default::default()
        };
        let r = flag
            .resolve_with(
                &env_of(&[(EMBED_ENV, "lexical"), ("OPENAI_API_KEY", "sk-x")]),
                Some(&cfg),
            )
            .unwrap();
        assert_eq!(r.choice, EmbedChoice::OpenAi);
        let http = r.http.unwrap();
        assert_eq!(http.model, "m");
        assert_eq!(http.api_key.unwrap().expose(), "sk-x");
        assert!(
            none.resolve_with(&env_of(&[(EMBED_ENV, "bert")]), None)
                .is_err()
        );
        assert!(
            "nope"
                .parse::<EmbedChoice>()
                .unwrap_err()
                .contains("expected local")
        );
    }

    #[test]
    fn default_local_falls_back_to_lexical_once_with_a_notice() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("nothing-here");
        let env = env_of(&[(crate::embed::MODEL_DIR_ENV, missing.to_str().unwrap())]);
        let r = EmbedSettings::default().resolve_with(&env, None).unwrap();
        assert_eq!(r.model_dir.as_deref(), Some(missing.as_path()));
        let (e, notices) = build_embedder(&r).unwrap();
        assert_eq!(e.model_id(), "lexical:v1:512");
        assert_eq!(notices.len(), 1, "{notices:?}");
        assert!(
            notices[0].contains("whereto model install"),
            "{}",
            notices[0]
        );
        // Asked for explicitly, a missing model is an error that says how to install it.
        let explicit = ResolvedEmbed {
            explicit: true,
            ..r
        };
        let err = build_embedder(&explicit).err().unwrap().to_string();
        assert!(err.contains("whereto model install"), "{err}");
    }
}
