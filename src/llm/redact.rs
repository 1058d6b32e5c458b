//! Secrets out of everything whereto prints, logs or stores: the user:password of a base
//! URL, secret-looking query parameters (`?api_key=…`, `token`, `sig`, …) and the API
//! key itself wherever a server echoes it back in an error body.

/// What replaces a secret.
pub const REDACTED: &str = "[redacted]";

/// Does a query parameter of this name carry a secret?
fn secret_param(name: &str) -> bool {
    let n = name.to_ascii_lowercase();
    [
        "key",
        "token",
        "secret",
        "pass",
        "auth",
        "sig",
        "credential",
        "session",
        "code",
    ]
    .iter()
    .any(|k| n.contains(k))
}

/// `url` without its user name and password, and with the values of secret-looking query
/// parameters replaced by `[redacted]`. Text that is not a URL is returned as it is
/// (there is nothing URL-shaped to redact in it).
pub fn url(url: &str) -> String {
    let Ok(mut u) = reqwest::Url::parse(url) else {
        return url.to_string();
    };
    let mut changed = false;
    if !u.username().is_empty() || u.password().is_some() {
        let _ = u.set_password(None);
        let _ = u.set_username(REDACTED);
        changed = true;
    }
    if u.query().is_some() {
        let pairs: Vec<(String, String)> = u
            .query_pairs()
            .map(|(k, v)| {
                let v = if secret_param(&k) {
                    changed = true;
                    REDACTED.to_string()
                } else {
                    v.into_owned()
                };
                (k.into_owned(), v)
            })
            .collect();
        if changed {
            u.query_pairs_mut().clear().extend_pairs(pairs);
        }
    }
    if !changed {
        return url.to_string();
    }
    // Keep the form the person wrote (no trailing slash added by the parser).
    let mut s = u.to_string();
    if !url.ends_with('/') && s.ends_with('/') && u.query().is_none() {
        s.pop();
    }
    s.replace("%5Bredacted%5D", REDACTED)
}

/// The secrets of one server: its base URL (shown redacted) and the strings that must
/// never appear (API key, URL password, secret query values).
#[derive(Clone, Default, PartialEq, Eq)]
pub struct Redactor {
    raw_url: String,
    shown_url: String,
    secrets: Vec<String>,
}

impl std::fmt::Debug for Redactor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Redactor")
            .field("url", &self.shown_url)
            .finish_non_exhaustive()
    }
}

impl Redactor {
    /// For a server at `base_url` with an optional API key.
    pub fn new(base_url: &str, api_key: Option<&str>) -> Redactor {
        let mut secrets = Vec::new();
        if let Ok(u) = reqwest::Url::parse(base_url) {
            if let Some(p) = u.password() {
                secrets.push(p.to_string());
                if let Ok(d) = percent_decode(p) {
                    secrets.push(d);
                }
            }
            if !u.username().is_empty() {
                secrets.push(format!("{}:", u.username()));
            }
            for (k, v) in u.query_pairs() {
                if secret_param(&k) {
                    secrets.push(v.into_owned());
                }
            }
        }
        secrets.extend(api_key.map(str::to_string));
        // Very short strings would redact ordinary words; a key is never that short.
        secrets.retain(|s| s.trim().chars().count() >= 4);
        secrets.sort_by_key(|s| std::cmp::Reverse(s.len()));
        secrets.dedup();
        Redactor {
            raw_url: base_url.to_string(),
            shown_url: url(base_url),
            secrets,
        }
    }

    /// The base URL as it may be shown, logged and stored.
    pub fn shown_url(&self) -> &str {
        &self.shown_url
    }

    /// `text` with the raw base URL shown redacted and every secret replaced.
    pub fn text(&self, text: &str) -> String {
        let mut out = if self.raw_url.is_empty() {
            text.to_string()
        } else {
            text.replace(&self.raw_url, &self.shown_url)
        };
        for s in &self.secrets {
            if out.contains(s.as_str()) {
                out = out.replace(s.as_str(), REDACTED);
            }
        }
        out
    }
}

fn percent_decode(s: &str) -> Result<String, ()> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).map_err(|_| ())?;
            out.push(u8::from_str_radix(hex, 16).map_err(|_| ())?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn urls_lose_userinfo_and_secret_query_values() {
        assert_eq!(
            url("http://ann:s3cret@127.0.0.1:8089/v1"),
            "http://[redacted]@127.0.0.1:8089/v1"
        );
        assert_eq!(
            url("https://x.example/v1?api_key=sk-123&api-version=2024"),
            "https://x.example/v1?api_key=[redacted]&api-version=2024"
        );
        assert_eq!(
            url("https://api.openai.com/v1"),
            "https://api.openai.com/v1"
        );
        assert_eq!(url("not a url"), "not a url");
    }

    #[test]
    fn text_loses_every_secret() {
        let r = Redactor::new(
            "http://ann:p%40ss-word@h.example/v1?token=tok-999",
            Some("sk-abcdef"),
        );
        let t = r.text(
            "error for http://ann:p%40ss-word@h.example/v1?token=tok-999: key sk-abcdef, pass p@ss-word, tok-999",
        );
        for s in ["sk-abcdef", "p%40ss-word", "p@ss-word", "tok-999", "ann:"] {
            assert!(!t.contains(s), "{s} in {t}");
        }
        assert!(t.contains("[redacted]"), "{t}");
        assert_eq!(Redactor::new("http://h/v1", Some("abc")).text("abc"), "abc");
    }
}
