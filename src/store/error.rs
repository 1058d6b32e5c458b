//! Errors of the store.

use crate::constructs::WeightsError;
use crate::questionnaire::QuestionnaireError;
use std::path::PathBuf;

/// Everything that can go wrong in [`super::Store`].
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("cannot use database {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{} is not a whereto database ({reason}); it was left untouched", path.display())]
    NotWhereto { path: PathBuf, reason: String },
    #[error(
        "{} was written by a newer whereto (schema version {found}; this whereto knows up to {supported}); \
         refusing to touch it: upgrade whereto or use another --db",
        path.display()
    )]
    TooNew {
        path: PathBuf,
        found: i64,
        supported: i64,
    },
    #[error("no data directory on this platform; pass --db PATH or set WHERETO_DB")]
    NoDataDir,
    #[error("database error: {0}")]
    Sqlite(#[from] rusqlite::Error),
    #[error("database migration failed: {0}")]
    Migration(#[from] rusqlite_migration::Error),
    #[error("{}", unknown_user_message(name, known))]
    UnknownUser { name: String, known: Vec<String> },
    #[error("invalid user name '{name}': {reason}")]
    InvalidUserName { name: String, reason: &'static str },
    #[error(
        "user '{0}' already exists; pass --replace to overwrite it with the file's profile, or --as NAME to import under another name"
    )]
    UserExists(String),
    #[error("profile file: {field}: {message}; nothing was imported")]
    Import { field: String, message: String },
    #[error(
        "user '{user}' has no weights yet ({answered} of 12 questionnaire items answered); \
         finish `whereto questionnaire --user {user}` or use `whereto profile set-weights {user} S,H,Se,C`"
    )]
    NoWeights { user: String, answered: usize },
    #[error("nothing to undo for user '{0}'")]
    NothingToUndo(String),
    #[error("invalid scene id '{0}': must not be empty")]
    InvalidScope(String),
    #[error("corrupt event {id} in the database: {message}")]
    CorruptEvent { id: i64, message: String },
    #[error(transparent)]
    Weights(#[from] WeightsError),
    #[error(transparent)]
    Questionnaire(#[from] QuestionnaireError),
}

fn unknown_user_message(name: &str, known: &[String]) -> String {
    if known.is_empty() {
        format!(
            "unknown user '{name}': no users yet; create one with whereto questionnaire --user NAME"
        )
    } else {
        format!("unknown user '{name}'; known users: {}", known.join(", "))
    }
}

/// Result with a [`StoreError`].
pub type Result<T, E = StoreError> = std::result::Result<T, E>;
