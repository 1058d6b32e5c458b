//! Logging through `tracing`: to a log file, never to stdout (the TUI owns the screen).
//!
//! The file is `$WHERETO_LOG` when set; else `whereto.log` next to the database when
//! `--db`/`WHERETO_DB` names one; else `$XDG_STATE_HOME/whereto/whereto.log` (the cache
//! directory where there is no state directory). The level is `RUST_LOG` when set (e.g.
//! `RUST_LOG=whereto=debug`), else from `-v` (warn; `-v` info, `-vv` debug, `-vvv`
//! trace). The TUI always logs to the file; other commands log only with `-v` or
//! `RUST_LOG`, and then also to stderr. Untrusted text is sanitised before it is logged.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use tracing_subscriber::layer::SubscriberExt;
use tracing_subscriber::util::SubscriberInitExt;
use tracing_subscriber::{EnvFilter, Layer};

/// Where the log goes when the database is `db` (`explicit_db`: it was named by `--db` or
/// `WHERETO_DB`, rather than being the default).
pub fn log_path(db: &Path, explicit_db: bool) -> PathBuf {
    if let Some(p) = std::env::var_os("WHERETO_LOG").filter(|p| !p.is_empty()) {
        return PathBuf::from(p);
    }
    if !explicit_db && let Some(dir) = dirs::state_dir().or_else(dirs::cache_dir) {
        return dir.join("whereto").join("whereto.log");
    }
    db.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .join("whereto.log")
}

/// The default level for `-v` counted `verbosity` times.
pub fn level(verbosity: u8) -> &'static str {
    match verbosity {
        0 => "warn",
        1 => "info",
        2 => "debug",
        _ => "trace",
    }
}

/// Install the global subscriber: the file at `path` (created, appended), plus stderr
/// when `mirror_to_stderr`. Does nothing when one is installed already. An unwritable
/// file is an error for the caller to report; nothing is installed then.
pub fn init(path: &Path, verbosity: u8, mirror_to_stderr: bool) -> std::io::Result<()> {
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let meta = std::fs::symlink_metadata(path);
    if let Ok(m) = &meta
        && !m.is_file()
    {
        return Err(std::io::Error::other(format!(
            "{} is not a regular file",
            path.display()
        )));
    }
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)?;
    let filter =
        || EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(level(verbosity)));
    let file_layer = tracing_subscriber::fmt::layer()
        .with_ansi(false)
        .with_writer(Mutex::new(file))
        .with_filter(filter());
    let stderr_layer = mirror_to_stderr.then(|| {
        tracing_subscriber::fmt::layer()
            .with_ansi(false)
            .with_writer(std::io::stderr)
            .with_filter(filter())
    });
    // Fails only when a subscriber is installed already: fine.
    let _ = tracing_subscriber::registry()
        .with(file_layer)
        .with(stderr_layer)
        .try_init();
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn levels() {
        assert_eq!(super::level(0), "warn");
        assert_eq!(super::level(2), "debug");
        assert_eq!(super::level(9), "trace");
    }
}
