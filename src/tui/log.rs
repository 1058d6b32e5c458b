//! The TUI's log, through `tracing` ([`crate::logging`]): the TUI never writes log lines
//! to the screen. [`init`] once with a file; [`line()`] logs one line at info level (a
//! no-op until a subscriber is installed).

use std::path::{Path, PathBuf};

/// The log file used with a database file named on the command line: `whereto.log` next
/// to it, or `$WHERETO_LOG` (see [`crate::logging::log_path`]).
pub fn path_for_db(db: &Path) -> PathBuf {
    crate::logging::log_path(db, true)
}

/// Log to `path` (created, appended). Later calls, or a subscriber installed already, are
/// ignored.
pub fn init(path: &Path) -> std::io::Result<()> {
    if tracing::dispatcher::has_been_set() {
        return Ok(());
    }
    crate::logging::init(path, 1, false)
}

/// Log one line (control characters removed).
pub fn line(msg: &str) {
    tracing::info!(target: "whereto::tui", "{}", crate::text::sanitize_line(msg));
}
