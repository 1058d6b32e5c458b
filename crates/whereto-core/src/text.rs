//! Terminal-safe text: strip escape sequences and control characters from untrusted
//! strings (scene files, LLM replies, server error bodies, the store) before they can
//! reach a terminal. The one sanitiser the CLI, the conversation and the TUI share.

/// Remove ANSI/VT escape sequences (CSI, OSC, DCS/PM/APC strings, two-byte escapes),
/// C0 controls other than `\n` and `\t`, DEL, C1 controls (U+0080–U+009F, including the
/// single-character CSI U+009B) and bidirectional overrides (U+202A–U+202E,
/// U+2066–U+2069) that can make text display differently from what it is.
pub fn sanitize(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut it = s.chars().peekable();
    while let Some(c) = it.next() {
        match c {
            '\u{1b}' => match it.next() {
                // CSI: parameters and intermediates, then one final byte 0x40..=0x7e.
                Some('[') => {
                    for c in it.by_ref() {
                        if ('\u{40}'..='\u{7e}').contains(&c) {
                            break;
                        }
                    }
                }
                // OSC, DCS, SOS, PM, APC: a string ended by BEL or ST (ESC \).
                Some(']' | 'P' | 'X' | '^' | '_') => skip_string(&mut it),
                // Any other escape: ESC + one character (already consumed).
                _ => {}
            },
            '\u{9b}' => {
                for c in it.by_ref() {
                    if ('\u{40}'..='\u{7e}').contains(&c) {
                        break;
                    }
                }
            }
            '\u{9d}' | '\u{90}' | '\u{98}' | '\u{9e}' | '\u{9f}' => skip_string(&mut it),
            '\n' | '\t' => out.push(c),
            c if c.is_control() => {}
            '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' => {}
            c => out.push(c),
        }
    }
    out
}

fn skip_string(it: &mut std::iter::Peekable<std::str::Chars<'_>>) {
    while let Some(c) = it.next() {
        match c {
            '\u{7}' | '\u{9c}' => break,
            '\u{1b}' => {
                if it.peek() == Some(&'\\') {
                    it.next();
                }
                break;
            }
            _ => {}
        }
    }
}

/// [`sanitize`], newlines folded to spaces, and cut to at most `max` characters (with
/// `…` when cut): for quoting untrusted text inside a one-line message.
pub fn sanitize_snippet(s: &str, max: usize) -> String {
    let clean: String = sanitize(s)
        .chars()
        .map(|c| if c == '\n' || c == '\t' { ' ' } else { c })
        .collect();
    let clean = clean.trim();
    if clean.chars().count() > max {
        let mut cut: String = clean.chars().take(max).collect();
        cut.push('…');
        cut
    } else {
        clean.to_string()
    }
}

/// [`sanitize`] for one line of a screen: newlines and tabs become spaces.
pub fn sanitize_line(s: &str) -> String {
    sanitize(s)
        .chars()
        .map(|c| if c == '\n' || c == '\t' { ' ' } else { c })
        .collect()
}

/// JSON text made safe for a fenced data block of a prompt: every backtick, `<` and
/// `>` written as a `\u` escape, so no string can close the fence or look like markup.
/// (In serde_json output these characters only occur inside strings, where the escape
/// is valid JSON for the same text.)
pub fn fence_safe_json(json: &str) -> String {
    json.replace('`', "\\u0060")
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
}

/// Longest id (of an object, a receptacle or a scene), in bytes.
pub const MAX_ID: usize = 64;

/// Is `id` a valid id of a scene, object or receptacle: 1–64 characters from
/// `[A-Za-z0-9_.-]` (the rule scene files follow)? Ids are what the store and profile
/// files refer to, so nothing else — no control character, no bidirectional override —
/// gets in through them.
pub fn is_valid_id(id: &str) -> bool {
    !id.is_empty()
        && id.len() <= MAX_ID
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

/// Why `id` is not a valid id, quoting it safely (cut to 80 characters).
pub fn id_problem(id: &str) -> String {
    format!(
        "expected an id of 1-{MAX_ID} characters from [A-Za-z0-9_.-], got \"{}\"",
        sanitize_snippet(&id.escape_debug().to_string(), 80)
    )
}

/// A number for a message, never longer than about a dozen characters: plain decimal
/// (at most 6 decimals, trailing zeros dropped) for ordinary magnitudes, scientific
/// notation (4 significant digits) for huge or tiny ones — `1e308` prints as `1e308`,
/// not as 309 digits. Non-finite values print as `NaN`, `inf`, `-inf`.
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if a == 0.0 || (1e-4..1e9).contains(&a) {
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        return if s == "-0" { "0".into() } else { s.to_string() };
    }
    let s = format!("{x:.3e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => {
            let mantissa = if mantissa.contains('.') {
                mantissa.trim_end_matches('0').trim_end_matches('.')
            } else {
                mantissa
            };
            format!("{mantissa}e{exp}")
        }
        None => s,
    }
}

/// The words of a name, lower-cased ("Light-Blue shirt" → light, blue, shirt).
pub fn words(name: &str) -> Vec<String> {
    name.to_lowercase()
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_string)
        .collect()
}

/// The head noun of a name ("dark purple shirt" → "shirt", "bag of potatoes" → "bag").
pub fn head_noun(name: &str) -> String {
    let words = words(name);
    let cut = words
        .iter()
        .position(|w| matches!(w.as_str(), "of" | "for" | "with" | "on" | "in"))
        .unwrap_or(words.len());
    words[..cut].last().cloned().unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_csi_osc_and_controls() {
        assert_eq!(sanitize("a\u{1b}[31mred\u{1b}[0m b"), "ared b");
        assert_eq!(sanitize("\u{1b}[2J\u{1b}[Hclear"), "clear");
        assert_eq!(sanitize("x\u{1b}]0;title\u{7}y"), "xy");
        assert_eq!(
            sanitize("x\u{1b}]8;;http://e\u{1b}\\link\u{1b}]8;;\u{1b}\\y"),
            "xlinky"
        );
        assert_eq!(sanitize("bell\u{7}\u{8}\r\0!"), "bell!");
        assert_eq!(sanitize("c1\u{9b}31mred"), "c1red");
        assert_eq!(sanitize("bidi\u{202e}txt"), "biditxt");
        assert_eq!(
            sanitize("keep\nlines\tand tabs, ünïcödé"),
            "keep\nlines\tand tabs, ünïcödé"
        );
        assert_eq!(sanitize("\u{1b}"), "");
        assert_eq!(sanitize("\u{1b}[31"), "");
        assert_eq!(sanitize("\u{1b}cz"), "z");
    }

    #[test]
    fn numbers_print_short() {
        assert_eq!(number(1e308), "1e308");
        assert_eq!(number(-1.5e300), "-1.5e300");
        assert_eq!(number(0.25), "0.25");
        assert_eq!(number(0.1 + 0.2), "0.3");
        assert_eq!(number(-5.0), "-5");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(1.234_567e-7), "1.235e-7");
        assert_eq!(number(f64::NAN), "NaN");
        assert!(number(f64::MAX).len() < 16);
    }

    #[test]
    fn snippet_folds_and_cuts() {
        assert_eq!(sanitize_snippet(" a\nb\u{1b}[1m c ", 10), "a b c");
        assert_eq!(sanitize_snippet("abcdefghij", 4), "abcd…");
    }
}
