//! Configuration of the LLM shell: the `--llm` choice and the server settings, resolved
//! with precedence flag > environment > config file > defaults.
//!
//! The config file is TOML at `dirs::config_dir()/whereto/config.toml` (on Linux
//! `$XDG_CONFIG_HOME/whereto/config.toml`, usually `~/.config/whereto/config.toml`), or
//! the file named by `--llm-config` / `WHERETO_CONFIG`. Keys (all optional; other keys are
//! ignored so the file can carry settings of other parts of whereto):
//!
//! ```toml
//! llm = "openai"            # openai | ollama | replay:FILE | record:FILE | off
//! base_url = "https://api.openai.com/v1"
//! model = "gpt-4o-mini"
//! api_key = "sk-..."        # keep the file private: chmod 600
//! timeout_secs = 60         # read timeout
//! connect_timeout_secs = 10
//! max_retries = 3
//! max_tokens = 4096         # 0 = never send max_tokens
//! ```
//!
//! The API key comes only from `OPENAI_API_KEY` or the config file — never from a flag —
//! and is held in a [`Secret`] that prints as `[redacted]`. (The clap arguments live in
//! the binary, `src/cli/llm_args.rs`; they convert into [`LlmOptions`].)

use super::error::LlmError;
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::Duration;

pub const OPENAI_BASE_URL: &str = "https://api.openai.com/v1";
pub const OLLAMA_BASE_URL: &str = "http://127.0.0.1:11434/v1";
pub const DEFAULT_OPENAI_MODEL: &str = "gpt-4o-mini";
pub const DEFAULT_OLLAMA_MODEL: &str = "llama3.2";

/// Where LLM answers come from.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum LlmChoice {
    /// No LLM: curated priors only, no network (the default).
    #[default]
    Off,
    /// An OpenAI-compatible server (`OPENAI_BASE_URL`, default the OpenAI API).
    OpenAi,
    /// A local Ollama server at `http://127.0.0.1:11434/v1`, no key.
    Ollama,
    /// Answer from a JSONL recording; a request not in it is an error.
    Replay(PathBuf),
    /// Call the configured server and append every request/reply to a JSONL file.
    Record(PathBuf),
}

impl FromStr for LlmChoice {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        let file = |rest: &str, what: &str| {
            if rest.is_empty() {
                Err(format!(
                    "`{what}:` needs a file, e.g. `{what}:tests/fixtures/kitchen_priors.jsonl`"
                ))
            } else {
                Ok(PathBuf::from(rest))
            }
        };
        match s {
            "off" | "none" => Ok(LlmChoice::Off),
            "openai" => Ok(LlmChoice::OpenAi),
            "ollama" => Ok(LlmChoice::Ollama),
            _ => {
                if let Some(rest) = s.strip_prefix("replay:") {
                    file(rest, "replay").map(LlmChoice::Replay)
                } else if let Some(rest) = s.strip_prefix("record:") {
                    file(rest, "record").map(LlmChoice::Record)
                } else {
                    Err(format!(
                        "unknown LLM backend {s:?}: expected openai, ollama, replay:FILE, record:FILE or off"
                    ))
                }
            }
        }
    }
}

impl fmt::Display for LlmChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LlmChoice::Off => write!(f, "off"),
            LlmChoice::OpenAi => write!(f, "openai"),
            LlmChoice::Ollama => write!(f, "ollama"),
            LlmChoice::Replay(p) => write!(f, "replay:{}", p.display()),
            LlmChoice::Record(p) => write!(f, "record:{}", p.display()),
        }
    }
}

/// A secret string (the API key). `Debug` and `Display` print `[redacted]`; there is no
/// `Serialize`, so it cannot end up in a file or the database by accident.
#[derive(Clone, PartialEq, Eq)]
pub struct Secret(String);

impl Secret {
    pub fn new(value: impl Into<String>) -> Self {
        Secret(value.into())
    }
    /// The secret itself — only for the Authorization header.
    pub fn expose(&self) -> &str {
        &self.0
    }
}

impl fmt::Debug for Secret {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("[redacted]")
    }
}

impl fmt::Display for Secret {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("[redacted]")
    }
}

/// Retry pacing. Delay before retry k (k = 0, 1, …) is `base · factor^k`, capped at
/// `cap`; a `Retry-After` header (seconds) replaces it, capped at `retry_after_cap`.
#[derive(Debug, Clone, PartialEq)]
pub struct Backoff {
    pub base: Duration,
    pub factor: f64,
    pub cap: Duration,
    pub retry_after_cap: Duration,
}

impl Default for Backoff {
    fn default() -> Self {
        Backoff {
            base: Duration::from_millis(500),
            factor: 2.0,
            cap: Duration::from_secs(20),
            retry_after_cap: Duration::from_secs(20),
        }
    }
}

impl Backoff {
    pub fn delay(&self, retry: u32, retry_after: Option<Duration>) -> Duration {
        if let Some(ra) = retry_after {
            return ra.min(self.retry_after_cap);
        }
        let secs = self.base.as_secs_f64() * self.factor.powi(retry.min(30) as i32);
        Duration::from_secs_f64(secs.min(self.cap.as_secs_f64()))
    }
}

/// Settings of one OpenAI-compatible server. `Debug` shows the base URL redacted.
#[derive(Clone, PartialEq)]
pub struct LlmConfig {
    /// Base URL without a trailing slash, e.g. `https://api.openai.com/v1`.
    pub base_url: String,
    pub model: String,
    /// Whether the model was given (flag, env or file) rather than defaulted; a replay
    /// without a given model uses the model of its recording.
    pub model_given: bool,
    pub api_key: Option<Secret>,
    pub connect_timeout: Duration,
    pub read_timeout: Duration,
    /// Retries after the first attempt for 429 and 5xx.
    pub max_retries: u32,
    pub backoff: Backoff,
    /// `max_tokens` sent with every request. Default 4096 for a server on this machine
    /// (a small local model may otherwise ramble until its context is full) and unset for
    /// remote servers (some OpenAI models refuse the parameter).
    pub max_tokens: Option<u32>,
}

impl fmt::Debug for LlmConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LlmConfig")
            .field("base_url", &super::redact::url(&self.base_url))
            .field("model", &self.model)
            .field("model_given", &self.model_given)
            .field("api_key", &self.api_key)
            .field("connect_timeout", &self.connect_timeout)
            .field("read_timeout", &self.read_timeout)
            .field("max_retries", &self.max_retries)
            .field("backoff", &self.backoff)
            .field("max_tokens", &self.max_tokens)
            .finish()
    }
}

impl LlmConfig {
    /// A config for `base_url` and `model` with the default timeouts and retries (and no
    /// key).
    pub fn new(base_url: &str, model: &str) -> Self {
        let base_url = base_url.trim_end_matches('/').to_string();
        let local = is_local(&base_url);
        LlmConfig {
            model: model.to_string(),
            model_given: true,
            api_key: None,
            connect_timeout: Duration::from_secs(10),
            read_timeout: Duration::from_secs(if local { 300 } else { 60 }),
            max_retries: 3,
            backoff: Backoff::default(),
            max_tokens: local.then_some(4096),
            base_url,
        }
    }
}

/// Is the URL's host on this machine (where a model may take a while to load)?
pub fn is_local(url: &str) -> bool {
    match reqwest::Url::parse(url)
        .ok()
        .and_then(|u| u.host_str().map(str::to_string))
    {
        Some(h) => {
            h == "localhost"
                || h.starts_with("127.")
                || h == "[::1]"
                || h == "::1"
                || h.ends_with(".localhost")
        }
        None => false,
    }
}

/// What the person chose for the LLM (the `--llm` flags, already parsed by the shell:
/// `whereto`'s command line converts its clap arguments into this). `None` = not given.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LlmOptions {
    /// openai | ollama | replay:FILE | record:FILE | off.
    pub llm: Option<LlmChoice>,
    pub base_url: Option<String>,
    pub model: Option<String>,
    /// Read timeout in seconds (at least 1).
    pub timeout_secs: Option<u64>,
    /// Connect timeout in seconds (at least 1).
    pub connect_timeout_secs: Option<u64>,
    pub max_retries: Option<u32>,
    /// 0 = never send `max_tokens`.
    pub max_tokens: Option<u32>,
    /// The config file; `None` = the default one.
    pub config: Option<PathBuf>,
}

#[derive(Debug, Default, Deserialize)]
struct ConfigFile {
    llm: Option<String>,
    base_url: Option<String>,
    model: Option<String>,
    api_key: Option<String>,
    timeout_secs: Option<u64>,
    connect_timeout_secs: Option<u64>,
    max_retries: Option<u32>,
    max_tokens: Option<u32>,
}

/// The outcome of resolving [`LlmOptions`]: the choice, the server settings and any
/// warnings for the person (e.g. a config file holding a key that others can read).
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedLlm {
    pub choice: LlmChoice,
    pub config: LlmConfig,
    pub warnings: Vec<String>,
}

/// The default config file path (`dirs::config_dir()/whereto/config.toml`).
pub fn default_config_path() -> Option<PathBuf> {
    dirs::config_dir().map(|d| d.join("whereto").join("config.toml"))
}

impl LlmOptions {
    /// Resolve against the process environment and the default config file.
    pub fn resolve(&self) -> Result<ResolvedLlm, LlmError> {
        self.resolve_with(&|k| std::env::var(k).ok(), default_config_path().as_deref())
    }

    /// Resolve with an explicit environment lookup and default config path (for tests).
    /// Flags (and their clap `env` fallbacks) win over `OPENAI_*` variables, which win
    /// over the config file, which wins over the defaults.
    pub fn resolve_with(
        &self,
        env: &dyn Fn(&str) -> Option<String>,
        default_config: Option<&Path>,
    ) -> Result<ResolvedLlm, LlmError> {
        let env = |k: &str| env(k).filter(|v| !v.trim().is_empty());
        let mut warnings = Vec::new();
        let (file, file_path) = match (&self.config, default_config) {
            (Some(p), _) => (read_config(p, true)?, Some(p.clone())),
            (None, Some(p)) => (read_config(p, false)?, Some(p.to_path_buf())),
            (None, None) => (ConfigFile::default(), None),
        };
        let file_name = file_path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_default();

        let choice = match (&self.llm, &file.llm) {
            (Some(c), _) => c.clone(),
            (None, Some(s)) => s
                .parse()
                .map_err(|e| LlmError::Config(format!("{file_name}: llm: {e}")))?,
            (None, None) => LlmChoice::Off,
        };
        let ollama = choice == LlmChoice::Ollama;

        let base_url = if ollama {
            self.base_url
                .clone()
                .unwrap_or_else(|| OLLAMA_BASE_URL.to_string())
        } else {
            self.base_url
                .clone()
                .or_else(|| env("OPENAI_BASE_URL"))
                .or_else(|| file.base_url.clone())
                .unwrap_or_else(|| OPENAI_BASE_URL.to_string())
        };
        let base_url = base_url.trim().trim_end_matches('/').to_string();
        match reqwest::Url::parse(&base_url) {
            Ok(u) if u.scheme() == "http" || u.scheme() == "https" => {}
            _ => {
                return Err(LlmError::Config(format!(
                    "base URL {:?} is not an http(s) URL",
                    crate::text::sanitize_snippet(&super::redact::url(&base_url), 120)
                )));
            }
        }

        let given_model = self.model.clone().or_else(|| file.model.clone());
        let model_given = given_model.is_some();
        let model = given_model.unwrap_or_else(|| {
            if ollama {
                DEFAULT_OLLAMA_MODEL
            } else {
                DEFAULT_OPENAI_MODEL
            }
            .to_string()
        });

        let api_key = if ollama {
            None
        } else if let Some(k) = env("OPENAI_API_KEY") {
            Some(Secret::new(k.trim()))
        } else if let Some(k) = file.api_key.as_deref().filter(|k| !k.trim().is_empty()) {
            if let Some(p) = &file_path
                && readable_by_others(p)
            {
                warnings.push(format!(
                    "{} holds an API key and is readable by other users; run `chmod 600 {}`",
                    p.display(),
                    p.display()
                ));
            }
            Some(Secret::new(k.trim()))
        } else {
            None
        };

        let mut config = LlmConfig::new(&base_url, &model);
        config.model_given = model_given;
        config.api_key = api_key;
        if let Some(s) = self.timeout_secs.or(file.timeout_secs) {
            config.read_timeout = Duration::from_secs(positive_secs(
                s,
                "the read timeout (--llm-timeout, WHERETO_LLM_TIMEOUT, timeout_secs)",
            )?);
        }
        if let Some(s) = self.connect_timeout_secs.or(file.connect_timeout_secs) {
            config.connect_timeout = Duration::from_secs(positive_secs(
                s,
                "the connect timeout (--llm-connect-timeout, connect_timeout_secs)",
            )?);
        }
        if let Some(n) = self.max_retries.or(file.max_retries) {
            config.max_retries = n.min(10);
        }
        if let Some(n) = self.max_tokens.or(file.max_tokens) {
            config.max_tokens = (n > 0).then_some(n);
        }
        Ok(ResolvedLlm {
            choice,
            config,
            warnings,
        })
    }
}

/// Longest timeout accepted, in seconds (a day).
pub const MAX_TIMEOUT_SECS: u64 = 86_400;

/// A timeout of 1 s to a day; 0 is refused (it is not "no timeout").
fn positive_secs(s: u64, what: &str) -> Result<u64, LlmError> {
    match s {
        0 => Err(LlmError::Config(format!(
            "{what} must be at least 1 second; 0 would give up at once (there is no \"no timeout\")"
        ))),
        s if s > MAX_TIMEOUT_SECS => Err(LlmError::Config(format!(
            "{what} must be at most {MAX_TIMEOUT_SECS} seconds, got {s}"
        ))),
        s => Ok(s),
    }
}

/// Largest config file read.
pub const MAX_CONFIG_BYTES: u64 = 1024 * 1024;

fn read_config(path: &Path, required: bool) -> Result<ConfigFile, LlmError> {
    use crate::input::{ReadError, read_text};
    let text = match read_text(path, MAX_CONFIG_BYTES) {
        Ok(t) => t,
        Err(ReadError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound && !required => {
            return Ok(ConfigFile::default());
        }
        Err(e) => {
            return Err(LlmError::Config(format!(
                "cannot read the config file {}: {e}",
                path.display()
            )));
        }
    };
    // The message of a TOML error may quote the offending line, which could hold the key:
    // report only the position.
    toml::from_str(&text).map_err(|e| {
        let at = e
            .span()
            .map(|s| {
                let line = text[..s.start.min(text.len())].matches('\n').count() + 1;
                format!(" (line {line})")
            })
            .unwrap_or_default();
        LlmError::Config(format!("{} is not valid TOML{at}", path.display()))
    })
}

#[cfg(unix)]
fn readable_by_others(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(path)
        .map(|m| m.permissions().mode() & 0o044 != 0)
        .unwrap_or(false)
}

#[cfg(not(unix))]
fn readable_by_others(_path: &Path) -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn env_of(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let m: HashMap<String, String> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k| m.get(k).cloned()
    }

    #[test]
    fn parses_choices() {
        assert_eq!("off".parse::<LlmChoice>(), Ok(LlmChoice::Off));
        assert_eq!("openai".parse::<LlmChoice>(), Ok(LlmChoice::OpenAi));
        assert_eq!("ollama".parse::<LlmChoice>(), Ok(LlmChoice::Ollama));
        assert_eq!(
            "replay:a/b.jsonl".parse::<LlmChoice>(),
            Ok(LlmChoice::Replay("a/b.jsonl".into()))
        );
        assert_eq!(
            "record:x".parse::<LlmChoice>(),
            Ok(LlmChoice::Record("x".into()))
        );
        assert!("replay:".parse::<LlmChoice>().is_err());
        assert!(
            "gpt"
                .parse::<LlmChoice>()
                .unwrap_err()
                .contains("expected openai")
        );
    }

    #[test]
    fn default_is_off_and_keyless() {
        let r = LlmOptions::default()
            .resolve_with(&env_of(&[]), None)
            .unwrap();
        assert_eq!(r.choice, LlmChoice::Off);
        assert_eq!(r.config.base_url, OPENAI_BASE_URL);
        assert!(r.config.api_key.is_none());
        assert!(!r.config.model_given);
    }

    #[test]
    fn precedence_flag_env_file_default() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("config.toml");
        std::fs::write(
            &path,
            "llm = \"openai\"\nbase_url = \"http://file.example/v1\"\nmodel = \"file-model\"\napi_key = \"sk-file\"\ntimeout_secs = 7\nother_section_key = 1\n",
        )
        .unwrap();
        // File only.
        let r = LlmOptions::default()
            .resolve_with(&env_of(&[]), Some(&path))
            .unwrap();
        assert_eq!(r.choice, LlmChoice::OpenAi);
        assert_eq!(r.config.base_url, "http://file.example/v1");
        assert_eq!(r.config.model, "file-model");
        assert_eq!(r.config.api_key.as_ref().unwrap().expose(), "sk-file");
        assert_eq!(r.config.read_timeout, Duration::from_secs(7));
        // Env beats file.
        let env = env_of(&[
            ("OPENAI_BASE_URL", "http://env.example/v1/"),
            ("OPENAI_API_KEY", "sk-env"),
        ]);
        let r = LlmOptions::default()
            .resolve_with(&env, Some(&path))
            .unwrap();
        assert_eq!(r.config.base_url, "http://env.example/v1");
        assert_eq!(r.config.api_key.as_ref().unwrap().expose(), "sk-env");
        // Flags beat env.
        let args = LlmOptions {
            base_url: Some("http://flag.example/v1".into()),
            model: Some("flag-model".into()),
            timeout_secs: Some(3),
            ..Default::default()
        };
        let r = args.resolve_with(&env, Some(&path)).unwrap();
        assert_eq!(r.config.base_url, "http://flag.example/v1");
        assert_eq!(r.config.model, "flag-model");
        assert_eq!(r.config.read_timeout, Duration::from_secs(3));
    }

    #[test]
    fn ollama_has_no_key_and_its_own_url() {
        let args = LlmOptions {
            llm: Some(LlmChoice::Ollama),
            ..Default::default()
        };
        let env = env_of(&[
            ("OPENAI_API_KEY", "sk-env"),
            ("OPENAI_BASE_URL", "https://x.example/v1"),
        ]);
        let r = args.resolve_with(&env, None).unwrap();
        assert_eq!(r.config.base_url, OLLAMA_BASE_URL);
        assert!(r.config.api_key.is_none());
        assert_eq!(r.config.model, DEFAULT_OLLAMA_MODEL);
        assert_eq!(
            r.config.read_timeout,
            Duration::from_secs(300),
            "generous for localhost"
        );
    }

    #[test]
    fn secret_is_redacted() {
        let s = Secret::new("sk-very-secret");
        assert_eq!(format!("{s:?}"), "[redacted]");
        assert_eq!(format!("{s}"), "[redacted]");
        let mut c = LlmConfig::new("http://127.0.0.1:1/v1", "m");
        c.api_key = Some(s);
        assert!(!format!("{c:?}").contains("sk-very-secret"));
    }

    #[cfg(unix)]
    #[test]
    fn warns_when_key_file_is_world_readable() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("config.toml");
        std::fs::write(&path, "api_key = \"sk-file\"\n").unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o644)).unwrap();
        let r = LlmOptions::default()
            .resolve_with(&env_of(&[]), Some(&path))
            .unwrap();
        assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
        assert!(r.warnings[0].contains("chmod 600"));
        assert!(!r.warnings[0].contains("sk-file"));
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
        let r = LlmOptions::default()
            .resolve_with(&env_of(&[]), Some(&path))
            .unwrap();
        assert!(r.warnings.is_empty());
    }

    #[test]
    fn bad_toml_does_not_echo_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("config.toml");
        std::fs::write(&path, "api_key = \"sk-secret\" nonsense\n").unwrap();
        let e = LlmOptions::default()
            .resolve_with(&env_of(&[]), Some(&path))
            .unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("not valid TOML"), "{msg}");
        assert!(!msg.contains("sk-secret"), "{msg}");
    }

    #[test]
    fn zero_timeouts_are_refused() {
        let args = LlmOptions {
            timeout_secs: Some(0),
            ..Default::default()
        };
        let e = args
            .resolve_with(&env_of(&[]), None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least 1 second"), "{e}");
        let args = LlmOptions {
            connect_timeout_secs: Some(0),
            ..Default::default()
        };
        assert!(args.resolve_with(&env_of(&[]), None).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn config_must_be_a_regular_file() {
        for p in ["/dev/zero", "/dev/null"] {
            let args = LlmOptions {
                config: Some(p.into()),
                ..Default::default()
            };
            let e = args
                .resolve_with(&env_of(&[]), None)
                .unwrap_err()
                .to_string();
            assert!(e.contains("not a regular file"), "{p}: {e}");
        }
    }

    #[test]
    fn backoff_grows_and_caps() {
        let b = Backoff::default();
        assert_eq!(b.delay(0, None), Duration::from_millis(500));
        assert_eq!(b.delay(1, None), Duration::from_secs(1));
        assert_eq!(b.delay(2, None), Duration::from_secs(2));
        assert_eq!(b.delay(10, None), Duration::from_secs(20));
        assert_eq!(
            b.delay(0, Some(Duration::from_secs(3))),
            Duration::from_secs(3)
        );
        assert_eq!(
            b.delay(0, Some(Duration::from_secs(999))),
            Duration::from_secs(20)
        );
    }
}
