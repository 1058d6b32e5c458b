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
    #[error(
        "{} is read-only (file permissions), and this command changes it; \
         the commands that only read (profile list/show/history/export, plan, explain) work on it",
        path.display()
    )]
    ReadOnly { path: PathBuf },
    #[error(
        "cannot use database {}: the directory {} is not writable (permissions); \
         SQLite needs to create the database and its -wal/-shm files there",
        path.display(),
        dir.display()
    )]
    DirNotWritable { path: PathBuf, dir: PathBuf },
    #[error("cannot open database {}: {reason}", path.display())]
    CannotOpen { path: PathBuf, reason: String },
    #[error(
        "{} is damaged ({detail}); refusing to write to it, and it was left untouched. \
         Restore a backup, or recover it with `sqlite3 {} .recover`",
        path.display(),
        path.display()
    )]
    Damaged { path: PathBuf, detail: String },
    #[error(
        "{} has an invalid schema version {found} (a whereto database has 1 or more); \
         it may be damaged or edited by hand, and it was left untouched",
        path.display()
    )]
    BadSchema { path: PathBuf, found: i64 },
    #[error("no data directory on this platform; pass --db PATH or set WHERETO_DB")]
    NoDataDir,
    #[error("database error: {0}")]
    Sqlite(#[from] rusqlite::Error),
    #[error("database migration failed: {0}")]
    Migration(#[from] rusqlite_migration::Error),
    #[error("{}", unknown_user_message(name, known))]
    UnknownUser { name: String, known: Vec<String> },
    #[error("invalid user name '{}': {reason}", snippet(name))]
    InvalidUserName { name: String, reason: &'static str },
    #[error(
        "user '{}' already exists; pass --replace to overwrite it with the file's profile, or --as NAME to import under another name",
        snippet(.0)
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
    #[error("invalid scene id: {}", whereto_core::text::id_problem(.0))]
    InvalidScope(String),
    #[error("refusing to record a {kind} event: {field}: {message}")]
    InvalidEvent {
        kind: &'static str,
        field: String,
        message: String,
    },
    #[error("{}", unknown_demo_message(user, *id, known))]
    UnknownDemo {
        user: String,
        id: i64,
        /// The ids of the user's demonstrations in force.
        known: Vec<i64>,
    },
    #[error(
        "demonstration #{id} of user '{}' is {why}; `whereto demo list --user {}` shows those in force",
        snippet(user),
        snippet(user)
    )]
    DemoNotInForce { user: String, id: i64, why: String },
    #[error("corrupt event {id} in the database: {message}")]
    CorruptEvent { id: i64, message: String },
    #[error(transparent)]
    Weights(#[from] WeightsError),
    #[error(transparent)]
    Questionnaire(#[from] QuestionnaireError),
}

/// Untrusted text (a name, an id) quoted in a message: sanitised and cut to 80 characters.
fn snippet(s: &str) -> String {
    whereto_core::text::sanitize_snippet(s, 80)
}

fn unknown_user_message(name: &str, known: &[String]) -> String {
    let name = snippet(name);
    if known.is_empty() {
        format!(
            "unknown user '{name}': no users yet; create one with whereto questionnaire --user NAME"
        )
    } else {
        let known: Vec<String> = known.iter().map(|k| snippet(k)).collect();
        format!("unknown user '{name}'; known users: {}", known.join(", "))
    }
}

fn unknown_demo_message(user: &str, id: i64, known: &[i64]) -> String {
    let user = snippet(user);
    if known.is_empty() {
        format!(
            "user '{user}' has no demonstration #{id}; they have none yet (add one with whereto demo add --user {user} --scene SCENE FILE)"
        )
    } else {
        let known: Vec<String> = known.iter().map(|k| format!("#{k}")).collect();
        format!(
            "user '{user}' has no demonstration #{id}; theirs are: {}",
            known.join(", ")
        )
    }
}

/// Result with a [`StoreError`].
pub type Result<T, E = StoreError> = std::result::Result<T, E>;
