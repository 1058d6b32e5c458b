//! Words: normalisation of an utterance into lower-case tokens, and the small helpers
//! that look for phrases in them.

/// Lower-case words; contractions expanded ("don't" → "do not"); commas and semicolons
/// kept as "," tokens (clause breaks); numbers keep their sign, decimal point and `%`.
pub fn normalize(text: &str) -> Vec<String> {
    let mut s = crate::text::sanitize(text)
        .to_lowercase()
        .replace(['’', '‘', '`'], "'");
    for (a, b) in [
        ("can't", "can not"),
        ("cannot", "can not"),
        ("won't", "will not"),
        ("n't", " not"),
        ("'m", " am"),
        ("'re", " are"),
        ("'d", " would"),
        ("'ll", " will"),
        ("'ve", " have"),
        ("what's", "what is"),
        ("where's", "where is"),
        ("it's", "it is"),
        ("that's", "that is"),
    ] {
        s = s.replace(a, b);
    }
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len());
    for (k, &c) in chars.iter().enumerate() {
        let next_digit = chars.get(k + 1).is_some_and(|n| n.is_ascii_digit());
        let keep = c.is_alphanumeric() || c == '%' || ((c == '.' || c == '-') && next_digit);
        if keep {
            out.push(c);
        } else if c == ',' || c == ';' {
            out.push_str(" , ");
        } else {
            out.push(' ');
        }
    }
    out.split_whitespace().map(str::to_string).collect()
}

pub(super) fn find(w: &[&str], pat: &[&str]) -> Option<usize> {
    if pat.is_empty() || pat.len() > w.len() {
        return None;
    }
    (0..=w.len() - pat.len()).find(|&i| w[i..i + pat.len()] == *pat)
}

pub(super) fn has(w: &[&str], pat: &[&str]) -> bool {
    find(w, pat).is_some()
}

pub(super) fn starts(w: &[&str], pat: &[&str]) -> bool {
    w.len() >= pat.len() && w[..pat.len()] == *pat
}

pub(super) fn join(w: &[&str]) -> String {
    w.join(" ")
}

pub(super) const POLITE_LEADS: &[&[&str]] = &[
    &["please"],
    &["ok"],
    &["okay"],
    &["so"],
    &["well"],
    &["hey"],
    &["now"],
    &["also"],
    &["and"],
    &["can", "you"],
    &["could", "you"],
    &["would", "you"],
    &["i", "want", "you", "to"],
    &["i", "would", "like", "you", "to"],
    &["make", "sure", "you"],
    &["make", "sure", "to"],
    &["from", "now", "on"],
    &["you", "should"],
    &["always"],
];

pub(super) fn strip_politeness<'a, 'b>(mut w: &'b [&'a str]) -> &'b [&'a str] {
    loop {
        let before = w.len();
        for lead in POLITE_LEADS {
            if starts(w, lead) && w.len() > lead.len() {
                w = &w[lead.len()..];
            }
        }
        while let Some(last) = w.last() {
            if matches!(*last, "please" | "thanks" | "now" | "," | "ok") && w.len() > 1 {
                w = &w[..w.len() - 1];
            } else {
                break;
            }
        }
        if w.len() == before {
            return w;
        }
    }
}
