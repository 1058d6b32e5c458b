//! Opening a database safely: a file that is not ours, or is from a newer whereto, is
//! refused before anything writes to it.

use super::error::{Result, StoreError};
use super::migrations::{APPLICATION_ID, MIGRATIONS, SCHEMA_VERSION};
use rusqlite::{Connection, OpenFlags, TransactionBehavior};
use std::io::Read;
use std::path::Path;
use std::time::Duration;

/// How long a write waits for another whereto process to finish its own.
pub const BUSY_TIMEOUT: Duration = Duration::from_secs(5);

const SQLITE_MAGIC: &[u8; 16] = b"SQLite format 3\0";

/// Open (creating if needed) and migrate the database at `path`.
pub(super) fn open_connection(path: &Path) -> Result<Connection> {
    inspect_existing(path)?;
    create_parent(path)?;
    let mut conn = Connection::open(path)?;
    conn.busy_timeout(BUSY_TIMEOUT)?;
    // Another process may have created the file since the read-only look; look again
    // (reads only) before the first write.
    check_schema(&conn, path)?;
    conn.pragma_update_and_check(None, "journal_mode", "WAL", |r| r.get::<_, String>(0))?;
    conn.pragma_update(None, "foreign_keys", true)?;
    conn.pragma_update(None, "synchronous", "NORMAL")?;
    conn.set_transaction_behavior(TransactionBehavior::Immediate);
    migrate(&mut conn, path)?;
    Ok(conn)
}

/// An in-memory database with the full schema (tests, dry runs).
pub(super) fn open_memory() -> Result<Connection> {
    let mut conn = Connection::open_in_memory()?;
    conn.pragma_update(None, "foreign_keys", true)?;
    conn.set_transaction_behavior(TransactionBehavior::Immediate);
    MIGRATIONS.to_latest(&mut conn)?;
    Ok(conn)
}

fn create_parent(path: &Path) -> Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            std::fs::create_dir_all(dir).map_err(|source| StoreError::Io {
                path: path.to_path_buf(),
                source,
            })
        }
        _ => Ok(()),
    }
}

fn not_whereto(path: &Path, reason: impl Into<String>) -> StoreError {
    StoreError::NotWhereto {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

/// Refuse an existing file that is not a whereto database of a version we know,
/// without writing to it: first its header bytes, then a read-only SQLite look.
/// A missing or empty file is a new database.
fn inspect_existing(path: &Path) -> Result<()> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(source) => {
            return Err(StoreError::Io {
                path: path.to_path_buf(),
                source,
            });
        }
    };
    if meta.is_dir() {
        return Err(not_whereto(path, "it is a directory"));
    }
    if meta.len() == 0 {
        return Ok(());
    }
    check_header(path)?;
    let ro = Connection::open_with_flags(
        path,
        OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )
    .map_err(|e| not_whereto(path, format!("SQLite cannot open it: {e}")))?;
    ro.busy_timeout(BUSY_TIMEOUT)?;
    check_schema(&ro, path)
}

/// The 100-byte SQLite header: magic string, and `application_id` (bytes 68..72).
fn check_header(path: &Path) -> Result<()> {
    let mut header = [0u8; 100];
    let mut f = std::fs::File::open(path).map_err(|source| StoreError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let n = read_up_to(&mut f, &mut header).map_err(|source| StoreError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if n < header.len() || &header[..16] != SQLITE_MAGIC {
        return Err(not_whereto(path, "not an SQLite database"));
    }
    let app_id = i32::from_be_bytes([header[68], header[69], header[70], header[71]]);
    if app_id != 0 && app_id != APPLICATION_ID {
        return Err(not_whereto(
            path,
            format!("an SQLite database of another program, application_id {app_id:#x}"),
        ));
    }
    Ok(())
}

fn read_up_to(f: &mut std::fs::File, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match f.read(&mut buf[n..])? {
            0 => break,
            k => n += k,
        }
    }
    Ok(n)
}

/// Accept our own database (schema version ≤ ours) or an empty one; refuse others.
fn check_schema(conn: &Connection, path: &Path) -> Result<()> {
    // One statement, so one snapshot: another process may be migrating right now.
    let (app_id, version, objects): (i64, i64, i64) = conn
        .query_row(
            "SELECT (SELECT application_id FROM pragma_application_id()),
                    (SELECT user_version FROM pragma_user_version()),
                    (SELECT count(*) FROM sqlite_master)",
            [],
            |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)),
        )
        .map_err(|e| not_whereto(path, e.to_string()))?;
    if app_id == i64::from(APPLICATION_ID) {
        if version > SCHEMA_VERSION {
            return Err(StoreError::TooNew {
                path: path.to_path_buf(),
                found: version,
                supported: SCHEMA_VERSION,
            });
        }
        return Ok(());
    }
    if app_id == 0 && version == 0 && objects == 0 {
        return Ok(());
    }
    Err(not_whereto(
        path,
        format!(
            "an SQLite database of another program: {objects} schema objects, application_id {app_id:#x}, user_version {version}"
        ),
    ))
}

/// Run pending migrations. Two processes may race to create a new database: both see
/// version 0, one wins, the other's migration fails on the existing tables — then the
/// version is current and that is fine.
fn migrate(conn: &mut Connection, path: &Path) -> Result<()> {
    const ATTEMPTS: usize = 5;
    for attempt in 1..=ATTEMPTS {
        match MIGRATIONS.to_latest(conn) {
            Ok(()) => return Ok(()),
            Err(e) => {
                let version: i64 = conn.pragma_query_value(None, "user_version", |r| r.get(0))?;
                if version > SCHEMA_VERSION {
                    return Err(StoreError::TooNew {
                        path: path.to_path_buf(),
                        found: version,
                        supported: SCHEMA_VERSION,
                    });
                }
                if version == SCHEMA_VERSION {
                    return Ok(());
                }
                if attempt == ATTEMPTS {
                    return Err(e.into());
                }
                std::thread::sleep(Duration::from_millis(50 * attempt as u64));
            }
        }
    }
    Ok(())
}
