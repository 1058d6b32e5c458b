//! The SQLite store: people, their event streams, the LLM cache and saved plans.
//!
//! One file, by default `$XDG_DATA_HOME/whereto/whereto.db` ([`Store::default_path`]),
//! in WAL mode with a busy timeout so several whereto processes can share it. Every
//! answer, weight change, fact and demonstration is an appended [`Event`]; a profile's
//! current weights, answers, facts and demonstrations are derived from them
//! ([`derive()`]), which is what history and undo stand on. Schema: [`migrations`].
//!
//! Files: `db` (the [`Store`]), `events` (rows and the checks a new event passes),
//! `profile_io` (profile files), `demos` (demonstrations), `embed_cache`, `open`
//! (opening, checks, migration) and [`migrations`] (the schema). This file holds only
//! declarations and re-exports.

mod clock;
mod db;
mod demos;
mod embed_cache;
mod error;
mod events;
pub mod migrations;
mod open;
mod profile_io;

pub use clock::now_rfc3339;
pub use db::{CacheEntry, SavedPlan, Store};
pub use demos::{DemoEntry, DemoStatus};
pub use error::{Result, StoreError};
pub use events::UserId;
pub use open::BUSY_TIMEOUT;
pub use profile_io::ImportOptions;
pub use whereto_core::profile::{
    Change, ChangeError, DemoPlacement, Event, EventId, FieldError, MAX_USER_NAME, NewEvent,
    PROFILE_FORMAT, PROFILE_VERSION, ProfileFile, ProfileState, Source, StoredDemo, WeightsSource,
    demonstrations, derive, undo_target, undone_ids, validate_user_name,
};

#[cfg(test)]
mod tests;
