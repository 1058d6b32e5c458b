//! The wording templates of `prompts/explain.md`: parsed once, filled with a tiny
//! `{name}` substitution (no template engine).

use std::collections::BTreeMap;
use std::sync::OnceLock;

/// The embedded template file.
pub const EXPLAIN_TEMPLATES: &str = include_str!("../../../../prompts/explain.md");

/// Parsed templates: `## key` → text.
#[derive(Debug, Clone, Default)]
pub struct Templates {
    map: BTreeMap<String, String>,
}

impl Templates {
    /// Parse a template file: each `## key` heading starts a template; its text is the
    /// following lines up to the next heading, trimmed and joined with single spaces.
    /// Blank lines and `>` comment lines are skipped; text before the first heading is
    /// documentation.
    pub fn parse(text: &str) -> Templates {
        let mut map = BTreeMap::new();
        let mut current: Option<(String, Vec<String>)> = None;
        for line in text.lines() {
            let trimmed = line.trim();
            if let Some(key) = trimmed.strip_prefix("## ") {
                if let Some((k, lines)) = current.take() {
                    map.insert(k, lines.join(" "));
                }
                current = Some((key.trim().to_string(), Vec::new()));
            } else if trimmed.starts_with('#') || trimmed.starts_with('>') || trimmed.is_empty() {
                continue;
            } else if let Some((_, lines)) = current.as_mut() {
                lines.push(trimmed.to_string());
            }
        }
        if let Some((k, lines)) = current {
            map.insert(k, lines.join(" "));
        }
        Templates { map }
    }

    /// The template for `key` (empty if missing; a unit test checks every key used).
    pub fn get(&self, key: &str) -> &str {
        self.map.get(key).map(String::as_str).unwrap_or("")
    }

    /// All keys, for tests.
    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.map.keys().map(String::as_str)
    }

    /// Fill the template `key` with `vars`.
    pub fn fill(&self, key: &str, vars: &[(&str, &str)]) -> String {
        fill(self.get(key), vars)
    }
}

/// The embedded templates, parsed on first use.
pub fn templates() -> &'static Templates {
    static T: OnceLock<Templates> = OnceLock::new();
    T.get_or_init(|| Templates::parse(EXPLAIN_TEMPLATES))
}

/// Replace each `{name}` in `template` with its value from `vars`. Unknown placeholders
/// are left as written (so a test can detect them); `{` without a closing `}` is literal.
pub fn fill(template: &str, vars: &[(&str, &str)]) -> String {
    let mut out = String::with_capacity(template.len() + 32);
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let after = &rest[open + 1..];
        match after.find('}') {
            Some(close) => {
                let name = &after[..close];
                match vars.iter().find(|(k, _)| *k == name) {
                    Some((_, v)) => out.push_str(v),
                    None => {
                        out.push('{');
                        out.push_str(name);
                        out.push('}');
                    }
                }
                rest = &after[close + 1..];
            }
            None => {
                out.push_str(&rest[open..]);
                rest = "";
            }
        }
    }
    out.push_str(rest);
    out
}

/// The `{name}` placeholders used in a template.
pub fn placeholders(template: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        let after = &rest[open + 1..];
        match after.find('}') {
            Some(close) => {
                out.push(&after[..close]);
                rest = &after[close + 1..];
            }
            None => break,
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_sections_and_fills() {
        let t = Templates::parse("intro\n## a\nHello {who},\n  welcome.\n\n> comment\n## b\nx");
        assert_eq!(t.get("a"), "Hello {who}, welcome.");
        assert_eq!(t.get("b"), "x");
        assert_eq!(t.fill("a", &[("who", "Ann")]), "Hello Ann, welcome.");
        assert_eq!(fill("{x} {y} {", &[("x", "1")]), "1 {y} {");
        assert_eq!(placeholders("{a} and {b}"), vec!["a", "b"]);
    }

    #[test]
    fn embedded_templates_have_every_key_used() {
        let t = templates();
        for key in super::super::TEMPLATE_KEYS {
            assert!(!t.get(key).is_empty(), "missing template {key}");
        }
    }
}
