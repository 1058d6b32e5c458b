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

/// Open (creating if needed) and migrate the database at `path`. A damaged database
/// (`PRAGMA quick_check`), a read-only one and one in a directory whereto cannot write
/// are refused before anything is written, naming the cause.
pub(super) fn open_connection(path: &Path) -> Result<Connection> {
    let exists = inspect_existing(path, true)?;
    create_parent(path)?;
    check_writable(path, exists)?;
    let mut conn = Connection::open_with_flags(
        path,
        OpenFlags::SQLITE_OPEN_READ_WRITE
            | OpenFlags::SQLITE_OPEN_CREATE
            | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )
    .map_err(|e| cannot_open(path, e))?;
    conn.busy_timeout(BUSY_TIMEOUT)?;
    // Another process may have created the file since the read-only look; look again
    // (reads only) before the first write.
    check_schema(&conn, path)?;
    set_wal(&conn)?;
    conn.pragma_update(None, "foreign_keys", true)?;
    conn.pragma_update(None, "synchronous", "NORMAL")?;
    conn.set_transaction_behavior(TransactionBehavior::Immediate);
    migrate(&mut conn, path)?;
    Ok(conn)
}

/// Put the database in WAL mode. Switching a new database's journal mode needs an
/// exclusive lock, and SQLite answers `SQLITE_BUSY` at once, without waiting on the busy
/// handler, while another process is opening it too (measured: 2 of 30 rounds of nine
/// processes creating one database failed before this waited). So wait here, as the busy
/// timeout would: retry with a growing pause until [`BUSY_TIMEOUT`]. Once one process has
/// switched, the pragma only reads the mode and needs no lock.
fn set_wal(conn: &Connection) -> Result<()> {
    let start = std::time::Instant::now();
    let mut pause = Duration::from_millis(5);
    loop {
        match conn.pragma_update_and_check(None, "journal_mode", "WAL", |r| r.get::<_, String>(0)) {
            Err(e)
                if e.sqlite_error_code() == Some(rusqlite::ErrorCode::DatabaseBusy)
                    && start.elapsed() + pause < BUSY_TIMEOUT =>
            {
                std::thread::sleep(pause);
                pause = (pause * 2).min(Duration::from_millis(200));
            }
            other => return other.map(|_| ()).map_err(Into::into),
        }
    }
}

/// Open the database at `path` for reading only: nothing is created, migrated or
/// written, so `profile list`, `profile show` and `plan` work on a read-only file or
/// directory. `None` when there is no database yet (or an empty file): nobody is stored.
pub(super) fn open_read_only(path: &Path) -> Result<Option<Connection>> {
    if !inspect_existing(path, false)? {
        return Ok(None);
    }
    let flags = OpenFlags::SQLITE_OPEN_READ_ONLY
        | OpenFlags::SQLITE_OPEN_NO_MUTEX
        | OpenFlags::SQLITE_OPEN_URI;
    let conn = Connection::open_with_flags(path, flags).map_err(|e| cannot_open(path, e))?;
    conn.busy_timeout(BUSY_TIMEOUT)?;
    let readable = conn.query_row("SELECT count(*) FROM sqlite_master", [], |r| {
        r.get::<_, i64>(0)
    });
    let conn = match readable {
        Ok(_) => conn,
        // A WAL database whose directory is read-only and has no -shm file cannot be
        // read the normal way; nothing can be writing to it then, so read it as
        // immutable.
        Err(_) => {
            drop(conn);
            let uri = format!("file:{}?immutable=1", uri_path(path));
            let c = Connection::open_with_flags(uri, flags).map_err(|e| cannot_open(path, e))?;
            c.query_row("SELECT count(*) FROM sqlite_master", [], |r| {
                r.get::<_, i64>(0)
            })
            .map_err(|e| cannot_open(path, e))?;
            c
        }
    };
    check_schema(&conn, path)?;
    let version: i64 = conn.pragma_query_value(None, "user_version", |r| r.get(0))?;
    if version == 0 {
        return Ok(None);
    }
    Ok(Some(conn))
}

/// `path` for an SQLite URI (`%`, `?` and `#` percent-encoded).
fn uri_path(path: &Path) -> String {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut out = String::new();
    for c in abs.to_string_lossy().chars() {
        match c {
            '%' => out.push_str("%25"),
            '?' => out.push_str("%3f"),
            '#' => out.push_str("%23"),
            c => out.push(c),
        }
    }
    out
}

/// Map an SQLite open failure to its cause: permissions, or something else.
fn cannot_open(path: &Path, e: rusqlite::Error) -> StoreError {
    let dir = parent_dir(path);
    if !dir_writable(dir) {
        return StoreError::DirNotWritable {
            path: path.to_path_buf(),
            dir: dir.to_path_buf(),
        };
    }
    StoreError::CannotOpen {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

#[cfg(unix)]
fn access(path: &Path, mode: libc::c_int) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let Ok(c) = std::ffi::CString::new(path.as_os_str().as_bytes()) else {
        return false;
    };
    // SAFETY: `c` is a valid NUL-terminated path for the duration of the call.
    unsafe { libc::access(c.as_ptr(), mode) == 0 }
}

#[cfg(unix)]
fn dir_writable(dir: &Path) -> bool {
    access(dir, libc::W_OK | libc::X_OK)
}

#[cfg(not(unix))]
fn dir_writable(_dir: &Path) -> bool {
    true
}

/// Before writing: the file (when it exists) and its directory (SQLite creates the
/// `-wal` and `-shm` files there) must be writable.
fn check_writable(path: &Path, exists: bool) -> Result<()> {
    #[cfg(unix)]
    if exists && !access(path, libc::W_OK) {
        return Err(StoreError::ReadOnly {
            path: path.to_path_buf(),
        });
    }
    let dir = parent_dir(path);
    if !dir_writable(dir) {
        return Err(StoreError::DirNotWritable {
            path: path.to_path_buf(),
            dir: dir.to_path_buf(),
        });
    }
    let _ = exists;
    Ok(())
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
/// without writing to it: first its header bytes, then a read-only SQLite look (with
/// `PRAGMA quick_check` when the database is about to be written). A missing or empty
/// file is a new database: returns whether there is a database to open.
fn inspect_existing(path: &Path, for_writing: bool) -> Result<bool> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(source) => {
            return Err(StoreError::Io {
                path: path.to_path_buf(),
                source,
            });
        }
    };
    if !meta.is_file() {
        return Err(not_whereto(
            path,
            format!(
                "it is {}, not a database file",
                crate::input::kind_of(meta.file_type())
            ),
        ));
    }
    if meta.len() == 0 {
        return Ok(false);
    }
    #[cfg(unix)]
    if !access(path, libc::R_OK) {
        return Err(StoreError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::from(std::io::ErrorKind::PermissionDenied),
        });
    }
    check_header(path)?;
    let ro = Connection::open_with_flags(
        path,
        OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )
    .map_err(|e| cannot_open(path, e))?;
    ro.busy_timeout(BUSY_TIMEOUT)?;
    if !for_writing {
        return Ok(true);
    }
    check_schema(&ro, path)?;
    quick_check(&ro, path)?;
    Ok(true)
}

/// `PRAGMA quick_check`: refuse to write into a damaged database.
fn quick_check(conn: &Connection, path: &Path) -> Result<()> {
    let damaged = |detail: String| StoreError::Damaged {
        path: path.to_path_buf(),
        detail: whereto_core::text::sanitize_snippet(&detail, 200),
    };
    let mut st = conn
        .prepare("PRAGMA quick_check(5)")
        .map_err(|e| damaged(e.to_string()))?;
    let rows: Vec<String> = st
        .query_map([], |r| r.get(0))
        .and_then(|rows| rows.collect())
        .map_err(|e| damaged(e.to_string()))?;
    if rows.len() == 1 && rows[0] == "ok" {
        return Ok(());
    }
    Err(damaged(rows.join("; ")))
}

/// The 100-byte SQLite header: magic string, and `application_id` (bytes 68..72).
fn check_header(path: &Path) -> Result<()> {
    let mut header = [0u8; 100];
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // Never block in open(2) on a FIFO swapped in after the regular-file check.
        options.custom_flags(libc::O_NONBLOCK);
    }
    let mut f = options.open(path).map_err(|source| StoreError::Io {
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
        .map_err(|e| match e.sqlite_error_code() {
            Some(rusqlite::ErrorCode::DatabaseCorrupt) => StoreError::Damaged {
                path: path.to_path_buf(),
                detail: e.to_string(),
            },
            Some(rusqlite::ErrorCode::CannotOpen | rusqlite::ErrorCode::PermissionDenied) => {
                cannot_open(path, e)
            }
            _ => not_whereto(path, e.to_string()),
        })?;
    if app_id == i64::from(APPLICATION_ID) {
        if version < 0 {
            return Err(StoreError::BadSchema {
                path: path.to_path_buf(),
                found: version,
            });
        }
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
