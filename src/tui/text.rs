//! Text for the screen: untrusted text made safe to draw ([`sanitize_text`],
//! [`sanitize_line`]), word-wrapping ([`wrap`]) and cutting to a width ([`truncate`]).
//! Widths are counted in characters.

/// Remove control characters and terminal escape sequences from text that came from a
/// scene file, the store or a language model, before it is drawn (see
/// [`crate::text::sanitize`]). Tabs become spaces; newlines are kept when `keep_newlines`.
pub fn sanitize_text(s: &str, keep_newlines: bool) -> String {
    if keep_newlines {
        crate::text::sanitize(s).replace('\t', " ")
    } else {
        crate::text::sanitize_line(s)
    }
}

/// [`sanitize_text`] for one line (newlines become spaces).
pub fn sanitize_line(s: &str) -> String {
    crate::text::sanitize_line(s)
}

/// Word-wrap `text` to `width` columns (long words are cut); every `\n` starts a line.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(1);
    let mut out = Vec::new();
    for para in text.split('\n') {
        let mut line = String::new();
        let mut len = 0;
        for word in para.split_whitespace() {
            let mut word: String = word.to_string();
            let mut wl = word.chars().count();
            while wl > width {
                if len > 0 {
                    out.push(std::mem::take(&mut line));
                    len = 0;
                }
                let head: String = word.chars().take(width).collect();
                out.push(head);
                word = word.chars().skip(width).collect();
                wl = word.chars().count();
            }
            if wl == 0 {
                continue;
            }
            if len > 0 && len + 1 + wl > width {
                out.push(std::mem::take(&mut line));
                len = 0;
            }
            if len > 0 {
                line.push(' ');
                len += 1;
            }
            line.push_str(&word);
            len += wl;
        }
        out.push(line);
    }
    out
}

/// Cut `s` to `width` characters, ending in "…" when cut.
pub fn truncate(s: &str, width: usize) -> String {
    if s.chars().count() <= width {
        return s.to_string();
    }
    if width == 0 {
        return String::new();
    }
    let mut t: String = s.chars().take(width - 1).collect();
    t.push('…');
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_and_truncate() {
        assert_eq!(wrap("aa bb cc", 5), vec!["aa bb", "cc"]);
        assert_eq!(wrap("abcdefg", 3), vec!["abc", "def", "g"]);
        assert_eq!(truncate("kitchen", 4), "kit…");
        assert_eq!(truncate("kit", 4), "kit");
    }

    #[test]
    fn sanitize_removes_escape_sequences() {
        assert_eq!(sanitize_text("a\u{1b}[31mred\u{1b}[0m", false), "ared");
        assert_eq!(sanitize_text("x\u{1b}]0;title\u{7}y", false), "xy");
        assert_eq!(sanitize_text("x\u{1b}]8;;http://e\u{1b}\\y", false), "xy");
        // ESC c is dropped; U+009B is the one-character CSI, so it swallows its final byte.
        assert_eq!(sanitize_text("a\u{1b}cb\u{9b}c", false), "ab");
        assert_eq!(sanitize_text("a\tb\nc\u{7}\u{202e}d", true), "a b\ncd");
        assert_eq!(sanitize_line("a\nb"), "a b");
    }
}
