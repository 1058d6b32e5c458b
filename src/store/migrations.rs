//! Schema migrations. Each migration runs in a transaction and bumps `user_version`;
//! never edit a released migration, append a new one.

use rusqlite_migration::{M, Migrations};

/// `PRAGMA application_id` of a whereto database: ASCII `WHRT`.
pub const APPLICATION_ID: i32 = 0x5748_5254;

/// Schema version 1: users, their event stream, the LLM cache and saved plans.
const V1: &str = r#"
PRAGMA application_id = 1464357460;

CREATE TABLE users (
    id          INTEGER PRIMARY KEY,
    name        TEXT NOT NULL UNIQUE,
    created_at  TEXT NOT NULL
);

-- Every answer, weight change and fact about a person. Current state is derived from
-- this stream (see store::derive); rows are never updated, only appended (or deleted
-- with their user).
CREATE TABLE events (
    id       INTEGER PRIMARY KEY AUTOINCREMENT,
    user_id  INTEGER NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    at       TEXT NOT NULL,                 -- RFC 3339 UTC
    kind     TEXT NOT NULL,                 -- answer, weights_set, pin, undo, ...
    scope    TEXT,                          -- scene id; NULL = all rooms
    source   TEXT NOT NULL CHECK (source IN ('questionnaire','conversation','manual','import','system')),
    words    TEXT,                          -- the person's own words, if any
    payload  TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(payload)),
    undoes   INTEGER REFERENCES events(id) ON DELETE CASCADE
);
CREATE INDEX events_by_user ON events(user_id, id);
CREATE INDEX events_by_kind ON events(user_id, kind, scope);

-- Replies of the language model, keyed by a hash of everything that shaped them.
CREATE TABLE llm_cache (
    key          TEXT PRIMARY KEY,
    base_url     TEXT NOT NULL,
    model        TEXT NOT NULL,
    prompt_hash  TEXT NOT NULL,
    request      TEXT NOT NULL,
    reply        TEXT NOT NULL,
    created_at   TEXT NOT NULL
);

-- Plans as computed, with the weights they were computed with.
CREATE TABLE plans (
    id          INTEGER PRIMARY KEY,
    user_id     INTEGER REFERENCES users(id) ON DELETE CASCADE,
    scene       TEXT NOT NULL,
    weights     TEXT NOT NULL CHECK (json_valid(weights)),
    plan        TEXT NOT NULL CHECK (json_valid(plan)),
    created_at  TEXT NOT NULL
);
CREATE INDEX plans_by_user ON plans(user_id, scene, id);
"#;

/// Schema version 2: sentence embeddings cached by (model id, text), as little-endian
/// f32 BLOBs of `dim` values (see store::embed_cache).
const V2: &str = r#"
CREATE TABLE embed_cache (
    model       TEXT NOT NULL,
    text        TEXT NOT NULL,
    dim         INTEGER NOT NULL,
    vector      BLOB NOT NULL,
    created_at  TEXT NOT NULL,
    PRIMARY KEY (model, text)
);
"#;

const MIGRATION_LIST: &[M<'static>] = &[M::up(V1), M::up(V2)];

/// All migrations, oldest first.
pub const MIGRATIONS: Migrations<'static> = Migrations::from_slice(MIGRATION_LIST);

/// The schema version this build writes (`PRAGMA user_version` after migrating).
pub const SCHEMA_VERSION: i64 = MIGRATION_LIST.len() as i64;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn migrations_are_valid_and_set_the_application_id() {
        assert!(MIGRATIONS.validate().is_ok());
        assert_eq!(APPLICATION_ID, 1_464_357_460);
        let mut c = rusqlite::Connection::open_in_memory().unwrap();
        MIGRATIONS.to_latest(&mut c).unwrap();
        let app: i32 = c
            .pragma_query_value(None, "application_id", |r| r.get(0))
            .unwrap();
        let ver: i64 = c
            .pragma_query_value(None, "user_version", |r| r.get(0))
            .unwrap();
        assert_eq!((app, ver), (APPLICATION_ID, SCHEMA_VERSION));
    }
}
