//! The [`Store`] itself: opening the database, people, recording and undoing events,
//! the derived state, the LLM cache and saved plans. Rows are read and written by
//! [`super::events`]; profile files are [`super::profile_io`], demonstrations
//! [`super::demos`] and the embedding cache [`super::embed_cache`].

use super::clock::now_rfc3339;
use super::error::{Result, StoreError};
use super::events::{
    Skipped, UserId, check_demo_event, ensure_user_in, event_by_id, events_of, insert_event,
    require_user_in, undo_target_in, user_id, users_of,
};
use super::open;
use crate::constructs::Weights;
use crate::profile::{Change, Event, EventId, NewEvent, ProfileState, Source, derive};
use rusqlite::{Connection, OptionalExtension, params};
use serde_json::Value;
use std::path::{Path, PathBuf};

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

/// An open whereto database.
pub struct Store {
    pub(super) conn: Connection,
    path: PathBuf,
    pub(super) skipped: Skipped,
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
            check_demo_event(&tx, uid, user, &self.skipped, &e)?;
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
}
