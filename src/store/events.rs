//! Rows of the `events` and `users` tables: reading (a damaged row is skipped and
//! noted, never trusted), writing (only what reads back), and the checks a new event
//! must pass against the history it joins.

use super::clock::now_rfc3339;
use super::error::{Result, StoreError};
use crate::profile::{
    Change, Event, EventId, NewEvent, Source, demonstrations, undo_target, validate_user_name,
};
use rusqlite::{Connection, OptionalExtension, params};
use serde_json::Value;

/// Row id of a user.
pub type UserId = i64;

/// Events that could not be read (a damaged or hand-edited row): skipped, never
/// deleted, and reported once each through [`Store::take_warnings`].
#[derive(Debug, Default)]
pub(super) struct Skipped {
    pub(super) events: std::sync::Mutex<std::collections::BTreeMap<EventId, String>>,
    pub(super) reported: std::sync::Mutex<std::collections::BTreeSet<EventId>>,
}

impl Skipped {
    pub(super) fn note(&self, user: &str, e: &StoreError) {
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

pub(super) fn users_of(conn: &Connection) -> Result<Vec<String>> {
    let mut st = conn.prepare("SELECT name FROM users ORDER BY name")?;
    let names = st
        .query_map([], |r| r.get(0))?
        .collect::<rusqlite::Result<Vec<String>>>()?;
    Ok(names)
}

pub(super) fn user_id(conn: &Connection, name: &str) -> Result<Option<UserId>> {
    Ok(conn
        .query_row("SELECT id FROM users WHERE name = ?1", [name], |r| r.get(0))
        .optional()?)
}

pub(super) fn require_user_in(conn: &Connection, name: &str) -> Result<UserId> {
    match user_id(conn, name)? {
        Some(id) => Ok(id),
        None => Err(StoreError::UnknownUser {
            name: name.to_string(),
            known: users_of(conn)?,
        }),
    }
}

pub(super) fn ensure_user_in(conn: &Connection, name: &str) -> Result<UserId> {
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

pub(super) fn insert_event(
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
pub(super) fn events_of(
    conn: &Connection,
    uid: UserId,
    user: &str,
    skipped: &Skipped,
) -> Result<Vec<Event>> {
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

pub(super) fn event_by_id(conn: &Connection, id: EventId) -> Result<Event> {
    let row = conn.query_row(
        &format!("SELECT {EVENT_COLUMNS} FROM events WHERE id = ?1"),
        [id],
        read_row,
    )?;
    event_from_row(row)
}

/// What a new event must agree with in the history it joins: a `demo_add` is scoped to
/// its own scene, and a `demo_delete` names a demonstration of the user that is in
/// force (and is scoped to its scene).
pub(super) fn check_demo_event(
    conn: &Connection,
    uid: UserId,
    user: &str,
    skipped: &Skipped,
    e: &NewEvent,
) -> Result<()> {
    let invalid = |field: &str, message: String| StoreError::InvalidEvent {
        kind: e.change.kind(),
        field: field.to_string(),
        message,
    };
    match &e.change {
        Change::DemoAdd { scene, .. } if e.scope.as_deref() != Some(scene.as_str()) => {
            Err(invalid(
                "scope",
                format!("a demonstration of {scene} is scoped to {scene}"),
            ))
        }
        Change::DemoDelete { of } => {
            let events = events_of(conn, uid, user, skipped)?;
            let Some(demo) = demonstrations(&events, None)
                .into_iter()
                .find(|d| d.id == *of)
            else {
                return Err(demo_not_in_force(user, *of, &events));
            };
            if e.scope.as_deref() != Some(demo.scene.as_str()) {
                return Err(invalid(
                    "scope",
                    format!(
                        "the deletion of a demonstration of {} is scoped to it",
                        demo.scene
                    ),
                ));
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Why `id` is not one of the user's demonstrations in force.
pub(super) fn demo_not_in_force(user: &str, id: EventId, events: &[Event]) -> StoreError {
    let undone = crate::profile::undone_ids(events);
    let added = events
        .iter()
        .any(|e| e.id == id && matches!(e.change, Change::DemoAdd { .. }));
    if !added {
        return StoreError::UnknownDemo {
            user: user.to_string(),
            id,
            known: demonstrations(events, None).iter().map(|d| d.id).collect(),
        };
    }
    let why = if undone.contains(&id) {
        "undone".to_string()
    } else {
        match events.iter().find(|e| {
            !undone.contains(&e.id) && matches!(e.change, Change::DemoDelete { of } if of == id)
        }) {
            Some(d) => format!("deleted (event #{})", d.id),
            None => "not in force".to_string(),
        }
    };
    StoreError::DemoNotInForce {
        user: user.to_string(),
        id,
        why,
    }
}

pub(super) fn undo_target_in(
    conn: &Connection,
    uid: UserId,
    user: &str,
    skipped: &Skipped,
) -> Result<Option<EventId>> {
    Ok(undo_target(&events_of(conn, uid, user, skipped)?))
}
