//! Profile files through the store: [`Store::export_profile`] writes a person's whole
//! history, [`Store::import_profile`] replays one (all or nothing). The format is
//! `whereto_core::profile::file` (documented in `profiles/README.md`).

use super::clock::now_rfc3339;
use super::db::Store;
use super::error::{Result, StoreError};
use super::events::{UserId, ensure_user_in, insert_event, user_id};
use crate::profile::file as profile_file;
use crate::profile::{Change, EventId, NewEvent, ProfileFile, Source, validate_user_name};
use rusqlite::Connection;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};

/// How [`Store::import_profile`] treats names.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ImportOptions {
    /// Import under this name instead of the file's `user`.
    pub rename: Option<String>,
    /// Replace an existing user of that name (its history is deleted) instead of refusing.
    pub replace: bool,
}

impl Store {
    /// The user's profile file (format `whereto-profile` version 1, with full history).
    /// A damaged event is left out (with a warning, see [`Store::take_warnings`]), and so
    /// is what names it (an undo of it, the deletion of a demonstration it added, and so
    /// on), so the file always imports.
    pub fn export_profile(&self, user: &str) -> Result<Value> {
        let mut events = self.history(user)?;
        loop {
            let ids: BTreeSet<EventId> = events.iter().map(|e| e.id).collect();
            let demos: BTreeSet<EventId> = events
                .iter()
                .filter(|e| matches!(e.change, Change::DemoAdd { .. }))
                .map(|e| e.id)
                .collect();
            let before = events.len();
            events.retain(|e| {
                e.undoes.is_none_or(|t| ids.contains(&t))
                    && match e.change {
                        Change::DemoDelete { of } => demos.contains(&of),
                        _ => true,
                    }
            });
            if events.len() == before {
                break;
            }
        }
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
        let mut ids = BTreeMap::new();
        for e in events {
            let undoes = e.undoes.and_then(|t| ids.get(&t).copied());
            // A deletion names its demonstration by the id it gets here, as undos do.
            let change = match e.change {
                Change::DemoDelete { of } => Change::DemoDelete {
                    of: ids.get(&of).copied().ok_or_else(|| StoreError::Import {
                        field: "events".into(),
                        message: format!("a demo_delete names event {of}, which is not earlier"),
                    })?,
                },
                ref other => other.clone(),
            };
            let new = NewEvent {
                change,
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
