//! The SQLite store: people, their event streams, the LLM cache and saved plans.
//!
//! One file, by default `$XDG_DATA_HOME/whereto/whereto.db` ([`Store::default_path`]),
//! in WAL mode with a busy timeout so several whereto processes can share it. Every
//! answer, weight change and fact is an appended [`Event`]; a profile's current
//! weights, answers and facts are derived from them ([`derive`]), which is what history
//! and undo stand on. Schema: [`migrations`].

mod clock;
mod embed_cache;
mod error;
pub mod migrations;
mod open;

pub use clock::now_rfc3339;
pub use error::{Result, StoreError};
pub use open::BUSY_TIMEOUT;
use whereto_core::profile::file as profile_file;
pub use whereto_core::profile::{
    Change, ChangeError, Event, EventId, FieldError, MAX_USER_NAME, NewEvent, PROFILE_FORMAT,
    PROFILE_VERSION, ProfileFile, ProfileState, Source, WeightsSource, derive, undo_target,
    undone_ids, validate_user_name,
};

use crate::constructs::Weights;
use rusqlite::{Connection, OptionalExtension, params};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Row id of a user.
pub type UserId = i64;

/// A cached LLM reply.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CacheEntry {
    pub key: String,
    pub base_url: String,
    pub model: String,
    pub prompt_hash: String,
    pub request: String,
    pub reply: String,
}

/// A saved plan.
#[derive(Debug, Clone, PartialEq)]
pub struct SavedPlan {
    pub id: i64,
    pub user: Option<String>,
    pub scene: String,
    pub weights: Value,
    pub plan: Value,
    pub created_at: String,
}

/// How [`Store::import_profile`] treats names.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ImportOptions {
    /// Import under this name instead of the file's `user`.
    pub rename: Option<String>,
    /// Replace an existing user of that name (its history is deleted) instead of refusing.
    pub replace: bool,
}

/// An open whereto database.
pub struct Store {
    conn: Connection,
    path: PathBuf,
    skipped: Skipped,
}

/// Events that could not be read (a damaged or hand-edited row): skipped, never
/// deleted, and reported once each through [`Store::take_warnings`].
#[derive(Debug, Default)]
struct Skipped {
    events: std::sync::Mutex<std::collections::BTreeMap<EventId, String>>,
    reported: std::sync::Mutex<std::collections::BTreeSet<EventId>>,
}

impl Skipped {
    fn note(&self, user: &str, e: &StoreError) {
        if let StoreError::CorruptEvent { id, message } = e {
            let mut m = self.events.lock().unwrap_or_else(|p| p.into_inner());
            m.entry(*id).or_insert_with(|| {
                tracing::warn!(target: "whereto::store", event = id, "skipped a damaged event");
                format!(
                    "event {id} of user '{}' in the database is damaged ({}); it was skipped and is kept as it is",
                    crate::text::sanitize_snippet(user, 80),
                    crate::text::sanitize_snippet(message, 160)
                )
            });
        }
    }
}

impl std::fmt::Debug for Store {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Store")
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

impl Store {
    /// `$XDG_DATA_HOME/whereto/whereto.db` (the platform data directory elsewhere).
    pub fn default_path() -> Result<PathBuf> {
        dirs::data_dir()
            .map(|d| d.join("whereto").join("whereto.db"))
            .ok_or(StoreError::NoDataDir)
    }

    /// Open or create the database at `path` and migrate it. An existing file that is
    /// not a whereto database, or comes from a newer whereto, is refused and left
    /// byte-for-byte untouched.
    pub fn open(path: &Path) -> Result<Store> {
        let conn = open::open_connection(path)?;
        Ok(Store {
            conn,
            path: path.to_path_buf(),
            skipped: Skipped::default(),
        })
    }

    /// Open the database at `path` for reading only (see [`Store::open`] for writing):
    /// nothing is created, migrated or written, so it works on a read-only file or in a
    /// read-only directory. Without a database at `path` the store is empty (and still
    /// nothing is created). Writes through it fail.
    pub fn open_read_only(path: &Path) -> Result<Store> {
        let conn = match open::open_read_only(path)? {
            Some(conn) => conn,
            None => open::open_memory()?,
        };
        Ok(Store {
            conn,
            path: path.to_path_buf(),
            skipped: Skipped::default(),
        })
    }

    /// A fresh in-memory database (tests).
    pub fn open_in_memory() -> Result<Store> {
        Ok(Store {
            conn: open::open_memory()?,
            path: PathBuf::from(":memory:"),
            skipped: Skipped::default(),
        })
    }

    /// Where the database lives.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Warnings not yet reported: one per damaged event met since the store was opened
    /// (each names the event id; such events are skipped by history, state, export and
    /// undo, and stay in the database untouched).
    pub fn take_warnings(&self) -> Vec<String> {
        let events = self
            .skipped
            .events
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        let mut reported = self
            .skipped
            .reported
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        events
            .iter()
            .filter(|(id, _)| reported.insert(**id))
            .map(|(_, w)| w.clone())
            .collect()
    }

    /// All user names, sorted.
    pub fn users(&self) -> Result<Vec<String>> {
        users_of(&self.conn)
    }

    /// The user's id, creating the user if needed (the name is validated).
    pub fn ensure_user(&self, name: &str) -> Result<UserId> {
        let tx = self.conn.unchecked_transaction()?;
        let id = ensure_user_in(&tx, name)?;
        tx.commit()?;
        Ok(id)
    }

    /// The user's id, or [`StoreError::UnknownUser`] listing the known users.
    pub fn require_user(&self, name: &str) -> Result<UserId> {
        require_user_in(&self.conn, name)
    }

    /// Whether the user exists.
    pub fn has_user(&self, name: &str) -> Result<bool> {
        Ok(user_id(&self.conn, name)?.is_some())
    }

    /// Append one event for an existing user. For [`Change::Undo`] the target is chosen
    /// in the same transaction; with nothing to undo this fails with
    /// [`StoreError::NothingToUndo`] ([`Store::undo_last`] returns `None` instead).
    pub fn record(&self, user: &str, event: NewEvent) -> Result<EventId> {
        let mut ids = self.record_all(user, vec![event])?;
        ids.pop().ok_or(StoreError::CorruptEvent {
            id: 0,
            message: "nothing recorded".into(),
        })
    }

    /// Append several events for an existing user in one transaction (all or nothing).
    pub fn record_all(&self, user: &str, events: Vec<NewEvent>) -> Result<Vec<EventId>> {
        let tx = self.conn.unchecked_transaction()?;
        let uid = require_user_in(&tx, user)?;
        let mut ids = Vec::with_capacity(events.len());
        for e in events {
            let undoes = match e.change {
                Change::Undo => match undo_target_in(&tx, uid, user, &self.skipped)? {
                    Some(t) => Some(t),
                    None => return Err(StoreError::NothingToUndo(user.to_string())),
                },
                _ => None,
            };
            ids.push(insert_event(&tx, uid, &now_rfc3339(), &e, undoes)?);
        }
        tx.commit()?;
        Ok(ids)
    }

    /// Revert the user's latest not-yet-undone change (of any kind, answers included).
    /// Returns the event that was undone, or `None` when there is nothing to undo.
    pub fn undo_last(
        &self,
        user: &str,
        scope: Option<&str>,
        source: Source,
        words: Option<&str>,
    ) -> Result<Option<Event>> {
        let tx = self.conn.unchecked_transaction()?;
        let uid = require_user_in(&tx, user)?;
        let Some(target) = undo_target_in(&tx, uid, user, &self.skipped)? else {
            return Ok(None);
        };
        let undo = NewEvent::new(Change::Undo, source)
            .scoped(scope)
            .with_words(words);
        insert_event(&tx, uid, &now_rfc3339(), &undo, Some(target))?;
        let undone = event_by_id(&tx, target)?;
        tx.commit()?;
        Ok(Some(undone))
    }

    /// The user's events, oldest first.
    pub fn history(&self, user: &str) -> Result<Vec<Event>> {
        let uid = self.require_user(user)?;
        events_of(&self.conn, uid, user, &self.skipped)
    }

    /// The user's current weights, answers and facts for `scene` (`None` = all rooms).
    pub fn state(&self, user: &str, scene: Option<&str>) -> Result<ProfileState> {
        Ok(derive(&self.history(user)?, scene))
    }

    /// The weights to plan with for `user` in `scene`: the state's weights, or
    /// [`StoreError::NoWeights`] (saying how to get some) when there are none yet.
    pub fn weights_for(&self, user: &str, scene: Option<&str>) -> Result<Weights> {
        let st = self.state(user, scene)?;
        st.weights.ok_or_else(|| StoreError::NoWeights {
            user: user.to_string(),
            answered: st.answers().0.answered(),
        })
    }

    /// Delete a user and everything recorded about them.
    pub fn delete_user(&self, user: &str) -> Result<()> {
        let tx = self.conn.unchecked_transaction()?;
        let uid = require_user_in(&tx, user)?;
        tx.execute("DELETE FROM users WHERE id = ?1", [uid])?;
        tx.commit()?;
        Ok(())
    }

    /// A cached LLM reply.
    pub fn cache_get(&self, key: &str) -> Result<Option<String>> {
        Ok(self
            .conn
            .query_row("SELECT reply FROM llm_cache WHERE key = ?1", [key], |r| {
                r.get(0)
            })
            .optional()?)
    }

    /// Store (or replace) a cached LLM reply.
    pub fn cache_put(&self, e: &CacheEntry) -> Result<()> {
        self.conn.execute(
            "INSERT OR REPLACE INTO llm_cache (key, base_url, model, prompt_hash, request, reply, created_at)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
            params![e.key, e.base_url, e.model, e.prompt_hash, e.request, e.reply, now_rfc3339()],
        )?;
        Ok(())
    }

    /// Save a plan (for `user`, or anonymous) and return its id.
    pub fn save_plan(
        &self,
        user: Option<&str>,
        scene: &str,
        weights: &Weights,
        plan: &Value,
    ) -> Result<i64> {
        let tx = self.conn.unchecked_transaction()?;
        let uid = user.map(|u| require_user_in(&tx, u)).transpose()?;
        tx.execute(
            "INSERT INTO plans (user_id, scene, weights, plan, created_at) VALUES (?1, ?2, ?3, ?4, ?5)",
            params![uid, scene, weights.to_json().to_string(), plan.to_string(), now_rfc3339()],
        )?;
        let id = tx.last_insert_rowid();
        tx.commit()?;
        Ok(id)
    }

    /// Saved plans, newest first, optionally only a user's and/or a scene's.
    pub fn plans(&self, user: Option<&str>, scene: Option<&str>) -> Result<Vec<SavedPlan>> {
        let uid = user.map(|u| self.require_user(u)).transpose()?;
        let mut st = self.conn.prepare(
            "SELECT p.id, u.name, p.scene, p.weights, p.plan, p.created_at FROM plans p LEFT JOIN users u ON u.id = p.user_id
             WHERE (?1 IS NULL OR p.user_id = ?1) AND (?2 IS NULL OR p.scene = ?2) ORDER BY p.id DESC",
        )?;
        let rows = st.query_map(params![uid, scene], |r| {
            Ok((
                r.get(0)?,
                r.get(1)?,
                r.get(2)?,
                r.get::<_, String>(3)?,
                r.get::<_, String>(4)?,
                r.get(5)?,
            ))
        })?;
        let mut out = Vec::new();
        for row in rows {
            let (id, user, scene, w, p, created_at) = row?;
            let json = |s: &str| {
                serde_json::from_str(s).map_err(|e| StoreError::CorruptEvent {
                    id,
                    message: format!("plan: {e}"),
                })
            };
            out.push(SavedPlan {
                id,
                user,
                scene,
                weights: json(&w)?,
                plan: json(&p)?,
                created_at,
            });
        }
        Ok(out)
    }

    /// The user's profile file (format `whereto-profile` version 1, with full history).
    /// A damaged event is left out (with a warning, see [`Store::take_warnings`]), and so
    /// is an undo of it, so the file always imports.
    pub fn export_profile(&self, user: &str) -> Result<Value> {
        let mut events = self.history(user)?;
        let ids: std::collections::BTreeSet<EventId> = events.iter().map(|e| e.id).collect();
        events.retain(|e| e.undoes.is_none_or(|t| ids.contains(&t)));
        Ok(profile_file::export(user, &events, &now_rfc3339()))
    }

    /// Import a profile file, all or nothing; returns the user name it was imported as.
    /// With `events`, the history is replayed (times and sources kept) and an `imported`
    /// marker recorded; else `answers` become answer events and `weights` a
    /// `weights_set`, all with source `import`. An existing user is refused unless
    /// `opts.replace`.
    pub fn import_profile(&self, file: &Value, opts: &ImportOptions) -> Result<String> {
        let parsed = profile_file::parse(file).map_err(|e| StoreError::Import {
            field: e.field,
            message: e.message,
        })?;
        let name = match &opts.rename {
            Some(n) => validate_user_name(n).map_err(|reason| StoreError::InvalidUserName {
                name: n.clone(),
                reason,
            })?,
            None => parsed.user.clone(),
        };
        let tx = self.conn.unchecked_transaction()?;
        if let Some(uid) = user_id(&tx, &name)? {
            if !opts.replace {
                return Err(StoreError::UserExists(name));
            }
            tx.execute("DELETE FROM users WHERE id = ?1", [uid])?;
        }
        let uid = ensure_user_in(&tx, &name)?;
        let written = write_import(&tx, uid, &parsed)?;
        let marker = NewEvent::new(
            Change::Imported {
                description: parsed.description.clone(),
                events: written,
            },
            Source::Import,
        );
        insert_event(&tx, uid, &now_rfc3339(), &marker, None)?;
        tx.commit()?;
        Ok(name)
    }
}

/// Write a parsed profile's events; returns how many.
fn write_import(conn: &Connection, uid: UserId, p: &ProfileFile) -> Result<usize> {
    if let Some(events) = &p.events {
        let mut ids = std::collections::BTreeMap::new();
        for e in events {
            let undoes = e.undoes.and_then(|t| ids.get(&t).copied());
            let new = NewEvent {
                change: e.change.clone(),
                scope: e.scope.clone(),
                source: e.source,
                words: e.words.clone(),
            };
            ids.insert(e.id, insert_event(conn, uid, &e.at, &new, undoes)?);
        }
        return Ok(events.len());
    }
    let now = now_rfc3339();
    let mut n = 0;
    for (scope, answers) in &p.answers {
        for (item, value) in answers.iter() {
            let e = NewEvent::new(Change::Answer { item, value }, Source::Import)
                .scoped(scope.as_deref());
            insert_event(conn, uid, &now, &e, None)?;
            n += 1;
        }
    }
    if let Some(w) = p.weights {
        insert_event(
            conn,
            uid,
            &now,
            &NewEvent::new(Change::WeightsSet { weights: w }, Source::Import),
            None,
        )?;
        n += 1;
    }
    Ok(n)
}

fn users_of(conn: &Connection) -> Result<Vec<String>> {
    let mut st = conn.prepare("SELECT name FROM users ORDER BY name")?;
    let names = st
        .query_map([], |r| r.get(0))?
        .collect::<rusqlite::Result<Vec<String>>>()?;
    Ok(names)
}

fn user_id(conn: &Connection, name: &str) -> Result<Option<UserId>> {
    Ok(conn
        .query_row("SELECT id FROM users WHERE name = ?1", [name], |r| r.get(0))
        .optional()?)
}

fn require_user_in(conn: &Connection, name: &str) -> Result<UserId> {
    match user_id(conn, name)? {
        Some(id) => Ok(id),
        None => Err(StoreError::UnknownUser {
            name: name.to_string(),
            known: users_of(conn)?,
        }),
    }
}

fn ensure_user_in(conn: &Connection, name: &str) -> Result<UserId> {
    let name = validate_user_name(name).map_err(|reason| StoreError::InvalidUserName {
        name: name.to_string(),
        reason,
    })?;
    conn.execute(
        "INSERT OR IGNORE INTO users (name, created_at) VALUES (?1, ?2)",
        params![name, now_rfc3339()],
    )?;
    require_user_in(conn, &name)
}

fn insert_event(
    conn: &Connection,
    uid: UserId,
    at: &str,
    e: &NewEvent,
    undoes: Option<EventId>,
) -> Result<EventId> {
    if let Some(s) = &e.scope
        && !crate::text::is_valid_id(s)
    {
        return Err(StoreError::InvalidScope(s.clone()));
    }
    // Write only what reads back: the same validation as reading a stored row.
    let payload = e.change.payload();
    Change::from_parts(e.change.kind(), &payload).map_err(|err| StoreError::InvalidEvent {
        kind: e.change.kind(),
        field: err.field,
        message: err.message,
    })?;
    conn.execute(
        "INSERT INTO events (user_id, at, kind, scope, source, words, payload, undoes) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
        params![uid, at, e.change.kind(), e.scope, e.source.as_str(), e.words, payload.to_string(), undoes],
    )?;
    Ok(conn.last_insert_rowid())
}

const EVENT_COLUMNS: &str = "id, at, kind, scope, source, words, payload, undoes";

type EventRow = (
    EventId,
    String,
    String,
    Option<String>,
    String,
    Option<String>,
    String,
    Option<EventId>,
);

fn read_row(r: &rusqlite::Row<'_>) -> rusqlite::Result<EventRow> {
    Ok((
        r.get(0)?,
        r.get(1)?,
        r.get(2)?,
        r.get(3)?,
        r.get(4)?,
        r.get(5)?,
        r.get(6)?,
        r.get(7)?,
    ))
}

fn event_from_row(row: EventRow) -> Result<Event> {
    let (id, at, kind, scope, source, words, payload, undoes) = row;
    let corrupt = |message: String| StoreError::CorruptEvent { id, message };
    let payload: Value =
        serde_json::from_str(&payload).map_err(|e| corrupt(format!("payload: {e}")))?;
    let change = Change::from_parts(&kind, &payload)
        .map_err(|e| corrupt(format!("{kind} {}: {}", e.field, e.message)))?;
    let source =
        Source::parse(&source).ok_or_else(|| corrupt(format!("unknown source '{source}'")))?;
    Ok(Event {
        id,
        at,
        scope,
        source,
        words,
        change,
        undoes,
    })
}

/// The user's readable events, oldest first; a damaged row is skipped and noted.
fn events_of(conn: &Connection, uid: UserId, user: &str, skipped: &Skipped) -> Result<Vec<Event>> {
    let mut st = conn.prepare(&format!(
        "SELECT {EVENT_COLUMNS} FROM events WHERE user_id = ?1 ORDER BY id"
    ))?;
    let rows = st
        .query_map([uid], read_row)?
        .collect::<rusqlite::Result<Vec<_>>>()?;
    let mut events = Vec::with_capacity(rows.len());
    for row in rows {
        match event_from_row(row) {
            Ok(e) => events.push(e),
            Err(e) => skipped.note(user, &e),
        }
    }
    Ok(events)
}

fn event_by_id(conn: &Connection, id: EventId) -> Result<Event> {
    let row = conn.query_row(
        &format!("SELECT {EVENT_COLUMNS} FROM events WHERE id = ?1"),
        [id],
        read_row,
    )?;
    event_from_row(row)
}

fn undo_target_in(
    conn: &Connection,
    uid: UserId,
    user: &str,
    skipped: &Skipped,
) -> Result<Option<EventId>> {
    Ok(undo_target(&events_of(conn, uid, user, skipped)?))
}

#[cfg(test)]
mod tests;
