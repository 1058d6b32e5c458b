//! A person's preferences as an event stream: every answer, weight change and fact is
//! one [`Event`]; the current state ([`ProfileState`]) is derived from them by
//! [`derive`], which is what history and undo stand on. The profile file format
//! (`profiles/README.md`) is [`file`]. Pure: the store (`whereto::store`) persists the
//! events in SQLite.

mod demo;
mod derive;
mod event;
mod facts;
pub mod file;
pub mod time;
mod words;

pub use demo::{DemoPlacement, MAX_DEMO_PLACEMENTS};
pub use derive::{
    ProfileState, StoredDemo, WeightsSource, demonstrations, derive, undo_target, undone_ids,
};
pub use event::{Change, ChangeError, Event, EventId, NewEvent, Source};
pub use facts::{Facts, Preferences};
pub use file::{FORMAT as PROFILE_FORMAT, FieldError, ProfileFile, VERSION as PROFILE_VERSION};
pub use words::plain_words;

/// Longest user name, in characters.
pub const MAX_USER_NAME: usize = 64;

/// Check a user name: 1–64 characters, no control characters, no blank at either end.
/// Returns the name.
pub fn validate_user_name(name: &str) -> Result<String, &'static str> {
    let n = name.chars().count();
    if n == 0 {
        return Err("must not be empty");
    }
    if n > MAX_USER_NAME {
        return Err("must be at most 64 characters");
    }
    if name.chars().any(char::is_control) {
        return Err("must not contain control characters");
    }
    if name.trim() != name {
        return Err("must not start or end with a blank");
    }
    Ok(name.to_string())
}
