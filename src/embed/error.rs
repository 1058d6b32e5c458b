//! Errors of the embedding shell: every failure names the file, tensor or server it is
//! about, and never quotes untrusted text unsanitised.

use std::path::PathBuf;

/// Everything that can go wrong computing, loading or installing embeddings.
#[derive(Debug, thiserror::Error)]
pub enum EmbedError {
    /// The local model is not there (a missing file or directory).
    #[error(
        "no embedding model in {}: {detail}; install it with `whereto model install` (see `whereto model status`)",
        dir.display()
    )]
    NotInstalled { dir: PathBuf, detail: String },
    /// A model file exists but is damaged or is not what whereto expects.
    #[error("model file {}: {detail}", file.display())]
    BadFile { file: PathBuf, detail: String },
    /// One tensor of the weights file is missing or has the wrong shape or dtype.
    #[error("model file {}: tensor {tensor}: {detail}", file.display())]
    Tensor {
        file: PathBuf,
        tensor: String,
        detail: String,
    },
    /// An OpenAI-compatible embeddings server failed or sent an unusable reply.
    #[error("embedding server {server} (model {model}): {problem}")]
    Server {
        server: String,
        model: String,
        problem: crate::llm::Problem,
    },
    /// Installing the model failed; nothing was installed.
    #[error("model install: {0}; nothing was installed")]
    Install(String),
    /// A file operation failed. (`cause` is part of the message, not a `source`, so a
    /// `{:#}` chain does not repeat it.)
    #[error("{}: {cause}", path.display())]
    Io {
        path: PathBuf,
        cause: std::io::Error,
    },
    /// A bad `--embed` choice or config key.
    #[error("embedding configuration: {0}")]
    Config(String),
}

impl EmbedError {
    pub(crate) fn io(path: impl Into<PathBuf>, cause: std::io::Error) -> Self {
        EmbedError::Io {
            path: path.into(),
            cause,
        }
    }

    pub(crate) fn bad_file(file: impl Into<PathBuf>, detail: impl Into<String>) -> Self {
        EmbedError::BadFile {
            file: file.into(),
            detail: detail.into(),
        }
    }
}
