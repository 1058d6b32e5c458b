//! Demonstrations through the store: how a person arranges a room, kept per person and
//! scene as `demo_add` events (payload: the demonstration by ids, scoped to the scene;
//! the event id is the demonstration's id) and taken back by `demo_delete {of}`. Both
//! are ordinary changes, so `profile undo` reverts them like any other, and profile
//! files carry them.

use super::clock::now_rfc3339;
use super::db::Store;
use super::error::{Result, StoreError};
use super::events::{demo_not_in_force, events_of, insert_event, require_user_in};
use crate::learn::Demonstration;
use crate::profile::{Change, EventId, NewEvent, Source, StoredDemo, demonstrations, undone_ids};
use crate::scene::Scene;

/// Whether a stored demonstration counts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DemoStatus {
    InForce,
    /// Deleted by this `demo_delete` event.
    Deleted {
        by: EventId,
    },
    /// Its `demo_add` was undone.
    Undone,
}

impl DemoStatus {
    /// `in force`, `deleted (event #N)`, `undone`.
    pub fn describe(&self) -> String {
        match self {
            DemoStatus::InForce => "in force".into(),
            DemoStatus::Deleted { by } => format!("deleted (event #{by})"),
            DemoStatus::Undone => "undone".into(),
        }
    }
}

/// A stored demonstration, whether or not it still counts.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoEntry {
    pub demo: StoredDemo,
    pub status: DemoStatus,
}

impl Store {
    /// Store `demo` (read against `scene`) as a demonstration of that scene for an
    /// existing user; returns its id. `words` are the person's (the file's name).
    pub fn add_demo(
        &self,
        user: &str,
        scene: &Scene,
        demo: &Demonstration,
        source: Source,
        words: Option<&str>,
    ) -> Result<EventId> {
        let payload = demo.to_json(scene);
        let change =
            Change::from_parts("demo_add", &payload).map_err(|e| StoreError::InvalidEvent {
                kind: "demo_add",
                field: e.field,
                message: e.message,
            })?;
        let event = NewEvent::new(change, source)
            .scoped(Some(&scene.id))
            .with_words(words);
        self.record(user, event)
    }

    /// The user's demonstrations in force, oldest first: of `scene`, or of every scene.
    pub fn demos(&self, user: &str, scene: Option<&str>) -> Result<Vec<StoredDemo>> {
        Ok(demonstrations(&self.history(user)?, scene))
    }

    /// The user's demonstration `id` (the id of its `demo_add` event), also when it was
    /// deleted or undone.
    pub fn demo(&self, user: &str, id: EventId) -> Result<DemoEntry> {
        let events = self.history(user)?;
        if let Some(demo) = demonstrations(&events, None)
            .into_iter()
            .find(|d| d.id == id)
        {
            return Ok(DemoEntry {
                demo,
                status: DemoStatus::InForce,
            });
        }
        let Some(added) = events
            .iter()
            .find(|e| e.id == id && matches!(e.change, Change::DemoAdd { .. }))
        else {
            return Err(demo_not_in_force(user, id, &events));
        };
        let undone = undone_ids(&events);
        let status = if undone.contains(&id) {
            DemoStatus::Undone
        } else {
            events
                .iter()
                .find(|e| {
                    !undone.contains(&e.id)
                        && matches!(e.change, Change::DemoDelete { of } if of == id)
                })
                .map_or(DemoStatus::Undone, |d| DemoStatus::Deleted { by: d.id })
        };
        // Read its content as if it were in force: the same event without the rest.
        let alone = demonstrations(std::slice::from_ref(added), None);
        let demo = alone
            .into_iter()
            .next()
            .ok_or_else(|| demo_not_in_force(user, id, &events))?;
        Ok(DemoEntry { demo, status })
    }

    /// Delete the user's demonstration `id` (it must be in force): records a
    /// `demo_delete` scoped to its scene and returns what was deleted.
    pub fn delete_demo(&self, user: &str, id: EventId, source: Source) -> Result<StoredDemo> {
        let tx = self.conn.unchecked_transaction()?;
        let uid = require_user_in(&tx, user)?;
        let events = events_of(&tx, uid, user, &self.skipped)?;
        let Some(demo) = demonstrations(&events, None)
            .into_iter()
            .find(|d| d.id == id)
        else {
            return Err(demo_not_in_force(user, id, &events));
        };
        let event = NewEvent::new(Change::DemoDelete { of: id }, source).scoped(Some(&demo.scene));
        insert_event(&tx, uid, &now_rfc3339(), &event, None)?;
        tx.commit()?;
        Ok(demo)
    }
}
