//! Writing files the person named (`profile export --out`, the TUI's save, `plan --svg`):
//! the one safe writer. The text goes to a temporary file created with `O_EXCL` under an
//! unpredictable name in the target's own directory, and is then renamed over the
//! target, so a crash never leaves half a file and a planted `PATH.tmp` symlink is never
//! followed. A target that exists and is not a regular file (a device, a FIFO, a
//! directory) or is a symlink is refused before anything is written.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("refusing to write {}: it is {kind}, not a regular file", path.display())]
    NotRegular { path: PathBuf, kind: &'static str },
    #[error("refusing to write {}: it is a symbolic link; name the file it points to instead", path.display())]
    Symlink { path: PathBuf },
    #[error("{} appeared while it was being written; nothing was replaced", path.display())]
    Appeared { path: PathBuf },
    #[error("cannot write {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// Does `path` mean standard output (`-`)?
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Write `bytes` to `path` atomically and safely (see the module documentation). A new
/// file is created readable and writable by its owner only; an existing regular file
/// keeps its permissions.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let io = |source: std::io::Error| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    let existing = match std::fs::symlink_metadata(path) {
        Ok(m) => Some(m),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(io(e)),
    };
    if let Some(m) = &existing {
        if m.file_type().is_symlink() {
            return Err(WriteError::Symlink {
                path: path.to_path_buf(),
            });
        }
        if !m.is_file() {
            return Err(WriteError::NotRegular {
                path: path.to_path_buf(),
                kind: crate::input::kind_of(m.file_type()),
            });
        }
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".whereto-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(io)?;
    tmp.write_all(bytes).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    if let Some(m) = &existing {
        // Best effort: keep the permissions the person gave the file.
        let _ = tmp.as_file().set_permissions(m.permissions());
    }
    let result = match existing {
        // Nothing was there: never replace something that appeared meanwhile.
        None => tmp.persist_noclobber(path),
        Some(_) => tmp.persist(path),
    };
    result.map(drop).map_err(|e| {
        if e.error.kind() == std::io::ErrorKind::AlreadyExists {
            WriteError::Appeared {
                path: path.to_path_buf(),
            }
        } else {
            io(e.error)
        }
    })
}

/// Significant digits of the numbers in whereto's JSON output: enough for any score or
/// coordinate to survive a round trip to 1e-9, few enough that `0.39999999999999997`
/// is written `0.4`.
pub const JSON_DIGITS: usize = 12;

/// `x` rounded to [`JSON_DIGITS`] significant digits (non-finite values unchanged).
pub fn round_sig(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.prec$e}", prec = JSON_DIGITS - 1)
        .parse()
        .unwrap_or(x)
}

/// Round every floating-point number in `v` to [`JSON_DIGITS`] significant digits
/// (integers are left alone).
pub fn round_numbers(v: &mut serde_json::Value) {
    use serde_json::Value;
    match v {
        Value::Number(n) if n.is_f64() => {
            if let Some(r) = n
                .as_f64()
                .map(round_sig)
                .and_then(serde_json::Number::from_f64)
            {
                *n = r;
            }
        }
        Value::Array(items) => items.iter_mut().for_each(round_numbers),
        Value::Object(map) => map.values_mut().for_each(round_numbers),
        _ => {}
    }
}

/// Make serde_json's text safe for a terminal: it escapes ASCII controls but writes C1
/// controls (U+0080–U+009F, e.g. the one-character CSI U+009B), bidirectional
/// overrides and isolates (U+202A–U+202E, U+2066–U+2069) and line/paragraph separators
/// raw; write them as `\uXXXX`. In serde_json's output these characters can only occur
/// inside strings, where the escape stands for the same text, so the JSON stays valid
/// and means the same.
pub fn escape_json_text(json: &str) -> String {
    let mut out = String::with_capacity(json.len());
    for c in json.chars() {
        match c {
            '\u{80}'..='\u{9f}'
            | '\u{202a}'..='\u{202e}'
            | '\u{2066}'..='\u{2069}'
            | '\u{2028}'
            | '\u{2029}' => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

/// whereto's JSON output: pretty, numbers to [`JSON_DIGITS`] significant digits, and
/// terminal-safe ([`escape_json_text`]).
pub fn json_pretty(v: &serde_json::Value) -> String {
    let mut v = v.clone();
    round_numbers(&mut v);
    let text = serde_json::to_string_pretty(&v).unwrap_or_else(|_| "null".into());
    escape_json_text(&text)
}

/// Write `bytes` to `path`, or to standard output when `path` is `-`.
pub fn write_file_or_stdout(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    if is_stdout(path) {
        let stdout = std::io::stdout();
        let mut out = stdout.lock();
        return out
            .write_all(bytes)
            .and_then(|()| out.flush())
            .map_err(|source| WriteError::Io {
                path: path.to_path_buf(),
                source,
            });
    }
    write_file(path, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_replaces_and_refuses() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.json");
        write_file(&p, b"one").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"one");
        write_file(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let e = write_file(dir.path(), b"x").unwrap_err();
        assert!(matches!(e, WriteError::NotRegular { .. }), "{e}");
        // No temporary file is left behind.
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn json_is_rounded_and_terminal_safe() {
        let v = serde_json::json!({"a\u{9b}b": "x\u{202e}y\u{1b}[2J", "n": 0.39999999999999997, "i": 3, "e": 1e-300});
        let s = json_pretty(&v);
        assert!(s.contains("0.4"), "{s}");
        assert!(
            !s.contains('\u{9b}') && !s.contains('\u{202e}') && !s.contains('\u{1b}'),
            "{s}"
        );
        assert!(s.contains("\\u202e") && s.contains("\\u009b"), "{s}");
        let back: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(back["a\u{9b}b"], "x\u{202e}y\u{1b}[2J");
        assert_eq!(back["n"], 0.4);
        assert_eq!(back["i"], 3);
        assert_eq!(round_sig(0.1234567890123456), 0.123456789012);
    }

    #[cfg(unix)]
    #[test]
    fn refuses_symlinks_and_ignores_planted_tmp() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim");
        std::fs::write(&victim, b"keep").unwrap();
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        assert!(matches!(
            write_file(&link, b"x"),
            Err(WriteError::Symlink { .. })
        ));
        let out = dir.path().join("out.json");
        std::os::unix::fs::symlink(&victim, dir.path().join("out.json.tmp")).unwrap();
        write_file(&out, b"new").unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"keep");
        assert_eq!(std::fs::read(&out).unwrap(), b"new");
    }
}
