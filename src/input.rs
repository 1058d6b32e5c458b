//! Reading untrusted input files (scenes, profiles, ground truths, recordings, config):
//! regular files only, through a bounded reader, so `/dev/zero`, a FIFO or a symlink to
//! a device is refused at once and a file that grows while it is read cannot exceed the
//! cap, whatever `stat` said.

use std::fmt;
use std::io::Read;
use std::path::Path;
use whereto_core::constructs::Weights;
use whereto_core::profiles::{self, ProfileError};

/// Why a file could not be read.
#[derive(Debug)]
pub enum ReadError {
    /// Opening or reading failed (missing, permissions, …).
    Io(std::io::Error),
    /// The path names something other than a regular file.
    NotRegular(&'static str),
    /// More than the cap.
    TooLarge { limit: u64, size: Option<u64> },
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::Io(e) => write!(f, "{e}"),
            ReadError::NotRegular(kind) => write!(f, "not a regular file (it is {kind})"),
            ReadError::TooLarge {
                limit,
                size: Some(n),
            } => write!(f, "file is {n} bytes; the limit is {limit}"),
            ReadError::TooLarge { limit, size: None } => {
                write!(f, "file is larger than the limit of {limit} bytes")
            }
        }
    }
}

impl std::error::Error for ReadError {}

pub(crate) fn kind_of(ft: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO";
        }
        if ft.is_char_device() {
            return "a character device";
        }
        if ft.is_block_device() {
            return "a block device";
        }
        if ft.is_socket() {
            return "a socket";
        }
    }
    if ft.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}

/// Read at most `limit` bytes of the regular file at `path` (symlinks are followed, but
/// only to a regular file). A FIFO is never opened for blocking reads, and the cap holds
/// even for a file that grows while it is read.
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let meta = std::fs::metadata(path).map_err(ReadError::Io)?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular(kind_of(meta.file_type())));
    }
    if meta.len() > limit {
        return Err(ReadError::TooLarge {
            limit,
            size: Some(meta.len()),
        });
    }
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // Never block in open(2) on a FIFO swapped in after the check above.
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(ReadError::Io)?;
    // Check what was actually opened, not what the path named a moment ago.
    let meta = file.metadata().map_err(ReadError::Io)?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular(kind_of(meta.file_type())));
    }
    let mut bytes = Vec::with_capacity(meta.len().min(limit) as usize);
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit, size: None });
    }
    Ok(bytes)
}

/// Read a text file (UTF-8, an optional byte-order mark removed) of at most `limit` bytes.
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    let bytes = read_bounded(path, limit)?;
    let bytes = bytes
        .strip_prefix(b"\xEF\xBB\xBF")
        .map(<[u8]>::to_vec)
        .unwrap_or(bytes);
    String::from_utf8(bytes).map_err(|e| {
        ReadError::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text ({})", e.utf8_error()),
        ))
    })
}

/// Longest line read from a person (chat, questionnaire); the rest of a longer line is
/// read and dropped.
pub const MAX_LINE_BYTES: usize = 64 * 1024;

/// One line typed or piped by a person: `None` at end of input. Invalid UTF-8 is decoded
/// lossily (so it reads as something not understood, and the session goes on), the line
/// ending is removed, and a line longer than `max` bytes is cut there (the rest of it
/// is consumed, never held in memory).
pub fn read_line_lossy(
    input: &mut dyn std::io::BufRead,
    max: usize,
) -> std::io::Result<Option<String>> {
    let mut buf = Vec::new();
    let mut seen_any = false;
    loop {
        let chunk = match input.fill_buf() {
            Ok(c) => c,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if chunk.is_empty() {
            break;
        }
        seen_any = true;
        let (part, done) = match chunk.iter().position(|&b| b == b'\n') {
            Some(k) => (&chunk[..=k], true),
            None => (chunk, false),
        };
        let room = max.saturating_sub(buf.len());
        buf.extend_from_slice(&part[..part.len().min(room)]);
        let n = part.len();
        input.consume(n);
        if done {
            break;
        }
    }
    if !seen_any {
        return Ok(None);
    }
    while buf.last().is_some_and(|&b| b == b'\n' || b == b'\r') {
        buf.pop();
    }
    Ok(Some(String::from_utf8_lossy(&buf).into_owned()))
}

/// Largest profile file read.
pub const MAX_PROFILE_BYTES: u64 = 4 * 1024 * 1024;

/// The user and weights of a built-in profile by name, or of a profile file by path.
pub fn load_profile_weights(name_or_path: &str) -> Result<(String, Weights), ProfileError> {
    if let Some(found) = profiles::builtin_weights(name_or_path) {
        return found;
    }
    let path = Path::new(name_or_path);
    if std::fs::symlink_metadata(path).is_err() {
        return Err(ProfileError::NotFound(name_or_path.to_string()));
    }
    let text = read_text(path, MAX_PROFILE_BYTES).map_err(|e| ProfileError::Io {
        path: name_or_path.into(),
        error: e.to_string(),
    })?;
    profiles::weights_from_str(&text, name_or_path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_lossy_and_bounded() {
        let mut input: &[u8] = b"ok\r\n\xff\xfeyes\nabcdefgh\nlast";
        let mut next = || read_line_lossy(&mut input, 4).unwrap();
        assert_eq!(next().as_deref(), Some("ok"));
        assert_eq!(next().as_deref(), Some("\u{fffd}\u{fffd}ye"));
        assert_eq!(next().as_deref(), Some("abcd"));
        assert_eq!(next().as_deref(), Some("last"));
        assert_eq!(next(), None);
    }
}
