//! The plan screen: the room as a picture ([`picture`]: the floor plan, or a side
//! elevation with the comfortable reach band), the placements, the explanation of the
//! selected object ("Why …": the sentence first, then the numbers against its runner-up)
//! and the conversation. It owns the plan on show, the selection, the chat and its
//! input, and counts the commands it has sent to the worker.
//!
//! Keys go to one of three places ([`Focus`]): the list (↑↓ select, `v` floor plan ↔
//! side view, PgUp/PgDn scroll the explanation, `s`/`e` save, `u` undo, `r` replan), the
//! chat line (type; Enter sends; ↑↓ still select; PgUp/PgDn scroll the chat) or the
//! save-as line.

mod boxes;
mod draw;
pub mod picture;
mod state;

pub use picture::PictureView;
pub use state::{ChatLine, Focus, MAX_INPUT, MAX_PATH, PlanScreen, Who};

use crate::tui::screens::component::{Action, Component, Context, KeyHelp};
use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::Rect;

impl Component for PlanScreen {
    fn on_key(&mut self, key: KeyEvent, _cx: &Context) -> Action {
        self.key(key)
    }

    fn draw(&self, f: &mut Frame, area: Rect, cx: &Context) {
        draw::draw(self, f, area, cx);
    }

    fn help(&self) -> Vec<KeyHelp> {
        self.keys()
    }

    fn title(&self) -> &'static str {
        "plan"
    }

    fn status(&self) -> Option<&str> {
        self.status.as_deref()
    }
}
