//! A person's preferences as an event stream: every answer, weight change and fact is
//! one [`Event`]; the current state ([`ProfileState`]) is derived from them by
//! [`derive()`], which is what history and undo stand on. The profile file format
//! (`profiles/README.md`) is [`mod@file`]. Pure: the store (`whereto::store`) persists the
//! events in SQLite.

mod demo;
mod derive;
mod event;
mod facts;
pub mod file;
pub mod time;
mod user_name;
mod words;

pub use demo::{DemoPlacement, MAX_DEMO_PLACEMENTS};
pub use derive::{
    ProfileState, StoredDemo, WeightsSource, demonstrations, derive, undo_target, undone_ids,
};
pub use event::{Change, ChangeError, Event, EventId, NewEvent, Source};
pub use facts::{Facts, Preferences};
pub use file::{FORMAT as PROFILE_FORMAT, FieldError, ProfileFile, VERSION as PROFILE_VERSION};
pub use user_name::{MAX_USER_NAME, validate_user_name};
pub use words::plain_words;
