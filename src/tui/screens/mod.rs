//! One module per screen; each draws into the body area between title and help bar.

pub mod plan;
pub mod profile;
pub mod questionnaire;
pub mod room;
pub mod scenes;
pub mod user;
