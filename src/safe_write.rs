//! Writing a file a person named (`plan --svg FILE`, the TUI's save) without trusting the
//! path: a target that exists and is not a regular file (a directory, a symbolic link, a
//! device, a pipe) is refused; otherwise the bytes go to a fresh temporary file in the
//! target's directory (created with `O_EXCL` under an unpredictable name, so nothing
//! planted there is opened) and that file is renamed over the target. A rename replaces
//! a directory entry and never follows a link, so a symlink planted after the check is
//! replaced, not written through; and a crash never leaves half a file.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("{} exists and is not a regular file (a directory, link, device or pipe): not writing there", .0.display())]
    NotRegular(PathBuf),
    #[error("writing {}: {source}", .path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// Write `bytes` to `path` as described in the module documentation (a regular file
/// already there is replaced).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let io = |source: std::io::Error| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    match std::fs::symlink_metadata(path) {
        Ok(meta) if !meta.file_type().is_file() => {
            return Err(WriteError::NotRegular(path.to_path_buf()));
        }
        Ok(_) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(io(e)),
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut tmp = tempfile::Builder::new()
        .prefix(".whereto-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(io)?;
    tmp.write_all(bytes).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_new_and_replaces_regular_files() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("plan.svg");
        write_file(&p, b"one").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"one");
        write_file(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        // No temporary file is left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn refuses_directories_and_symlinks() {
        let dir = tempfile::tempdir().unwrap();
        let sub = dir.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        assert!(matches!(
            write_file(&sub, b"x"),
            Err(WriteError::NotRegular(_))
        ));
        #[cfg(unix)]
        {
            let victim = dir.path().join("victim");
            std::fs::write(&victim, b"keep").unwrap();
            let link = dir.path().join("link.svg");
            std::os::unix::fs::symlink(&victim, &link).unwrap();
            assert!(matches!(
                write_file(&link, b"x"),
                Err(WriteError::NotRegular(_))
            ));
            assert_eq!(std::fs::read(&victim).unwrap(), b"keep");
            // A dangling link is refused too.
            let dangling = dir.path().join("dangling.svg");
            std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
            assert!(write_file(&dangling, b"x").is_err());
            assert!(!dir.path().join("nowhere").exists());
        }
    }
}
