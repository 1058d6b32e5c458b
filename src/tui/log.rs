//! A tiny append-only file logger: the TUI never writes log lines to the screen.
//! [`init`] once with a file (next to the database); [`line`] appends a timestamped line
//! (a no-op before `init` or if the file cannot be written).

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

static LOG: OnceLock<Mutex<File>> = OnceLock::new();

/// The log file used for a database file: `whereto.log` next to it.
pub fn path_for_db(db: &Path) -> PathBuf {
    db.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .join("whereto.log")
}

/// Open (create, append) the log file. Later calls are ignored.
pub fn init(path: &Path) -> std::io::Result<()> {
    if LOG.get().is_some() {
        return Ok(());
    }
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let f = OpenOptions::new().create(true).append(true).open(path)?;
    let _ = LOG.set(Mutex::new(f));
    Ok(())
}

/// Append one line (control characters removed).
pub fn line(msg: &str) {
    if let Some(m) = LOG.get()
        && let Ok(mut f) = m.lock()
    {
        let _ = writeln!(
            f,
            "{} tui: {}",
            crate::store::now_rfc3339(),
            super::sanitize_line(msg)
        );
    }
}
