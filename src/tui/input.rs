//! One-line text inputs (the person's name, the chat line, the save path) on
//! [`ratatui_textarea::TextArea`]: a cursor that moves and editing in the middle.
//!
//! Keys: characters insert at the cursor; ←/→ move, Home/End (or Ctrl-A/Ctrl-E) jump,
//! Alt-←/→ move by word; Backspace/Delete delete around the cursor, Ctrl-W the word
//! before it, Ctrl-K to the end; Ctrl-U clears the line. Everything else (Enter, Esc,
//! Tab, ↑/↓, PgUp/PgDn) is left to the screen. Only key presses arrive here (the app
//! filters `KeyEventKind::Press`); control characters are never inserted.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::style::{Modifier, Style};
use ratatui_textarea::{CursorMove, TextArea};

/// A one-line input of at most `max` characters.
#[derive(Debug, Clone)]
pub struct LineInput {
    area: TextArea<'static>,
    max: usize,
}

impl LineInput {
    pub fn new(max: usize) -> LineInput {
        let mut area = TextArea::default();
        area.set_cursor_line_style(Style::new());
        let mut input = LineInput { area, max };
        input.set_focused(false);
        input
    }

    /// The text.
    pub fn text(&self) -> &str {
        self.area.lines().first().map_or("", String::as_str)
    }

    pub fn is_empty(&self) -> bool {
        self.text().is_empty()
    }

    /// Replace the text; the cursor goes to its end.
    pub fn set(&mut self, text: &str) {
        let line: String = text
            .chars()
            .filter(|c| !c.is_control())
            .take(self.max)
            .collect();
        let mut area = TextArea::new(vec![line]);
        area.set_cursor_line_style(Style::new());
        area.set_cursor_style(self.area.cursor_style());
        area.move_cursor(CursorMove::End);
        self.area = area;
    }

    pub fn clear(&mut self) {
        self.set("");
    }

    /// The text, leaving the input empty.
    pub fn take(&mut self) -> String {
        let text = self.text().to_string();
        self.clear();
        text
    }

    /// Show the cursor (reverse video) only while the input has the keys.
    pub fn set_focused(&mut self, focused: bool) {
        self.area.set_cursor_style(if focused {
            Style::new().add_modifier(Modifier::REVERSED)
        } else {
            Style::new()
        });
    }

    /// The cursor's column within the text.
    pub fn cursor(&self) -> usize {
        self.area.cursor().1
    }

    /// Handle an editing key; false when it is not one (the screen's key).
    pub fn edit(&mut self, key: &KeyEvent) -> bool {
        let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
        let alt = key.modifiers.contains(KeyModifiers::ALT);
        let a = &mut self.area;
        match key.code {
            KeyCode::Char('a') if ctrl => a.move_cursor(CursorMove::Head),
            KeyCode::Char('e') if ctrl => a.move_cursor(CursorMove::End),
            KeyCode::Char('w') if ctrl => {
                a.delete_word();
            }
            KeyCode::Char('k') if ctrl => {
                a.delete_line_by_end();
            }
            KeyCode::Char('u') if ctrl => self.clear(),
            KeyCode::Char(c) if !ctrl && !alt && !c.is_control() => {
                if self.text().chars().count() < self.max {
                    self.area.insert_char(c);
                }
            }
            KeyCode::Backspace if alt => {
                a.delete_word();
            }
            KeyCode::Backspace => {
                a.delete_char();
            }
            KeyCode::Delete => {
                a.delete_next_char();
            }
            KeyCode::Left if alt || ctrl => a.move_cursor(CursorMove::WordBack),
            KeyCode::Right if alt || ctrl => a.move_cursor(CursorMove::WordForward),
            KeyCode::Left => a.move_cursor(CursorMove::Back),
            KeyCode::Right => a.move_cursor(CursorMove::Forward),
            KeyCode::Home => a.move_cursor(CursorMove::Head),
            KeyCode::End => a.move_cursor(CursorMove::End),
            _ => return false,
        }
        true
    }

    /// The widget to draw (one line: it scrolls sideways to keep the cursor in view).
    pub fn widget(&self) -> &TextArea<'static> {
        &self.area
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(code: KeyCode) -> KeyEvent {
        KeyEvent::new(code, KeyModifiers::NONE)
    }

    #[test]
    fn edits_in_the_middle_and_keeps_to_its_limit() {
        let mut i = LineInput::new(8);
        for c in "helo".chars() {
            assert!(i.edit(&key(KeyCode::Char(c))));
        }
        i.edit(&key(KeyCode::Left));
        i.edit(&key(KeyCode::Char('l')));
        assert_eq!(i.text(), "hello");
        assert_eq!(i.cursor(), 4);
        i.edit(&key(KeyCode::Home));
        i.edit(&key(KeyCode::Delete));
        assert_eq!(i.text(), "ello");
        for c in "123456".chars() {
            i.edit(&key(KeyCode::Char(c)));
        }
        assert_eq!(i.text().chars().count(), 8);
        i.edit(&KeyEvent::new(KeyCode::Char('u'), KeyModifiers::CONTROL));
        assert!(i.is_empty());
        // Not editing keys: the screen's.
        assert!(!i.edit(&key(KeyCode::Enter)));
        assert!(!i.edit(&key(KeyCode::Tab)));
        assert!(!i.edit(&key(KeyCode::Up)));
        i.set("a\u{1b}b");
        assert_eq!(i.take(), "ab");
        assert!(i.is_empty());
    }
}
