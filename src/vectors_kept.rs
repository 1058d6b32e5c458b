//! Vectors that outlive the process: the store's `embed_cache` table, for loading a
//! names-only room ([`crate::scenes::load_scene`]: `scene show`, `plan --scene FILE`,
//! chat, the TUI). With the local model a whole home of a thousand names costs seconds
//! of encoding on every command; kept, the second command reads them back.
//!
//! The binary names its database once ([`keep_in`]); nothing is kept until it has, so
//! library callers and tests keep nothing. The database is used only when it already
//! exists and opens cleanly for writing: a command that only reads creates no database,
//! a damaged one is left untouched, and any failure of the cache is a miss, never an
//! error ([`crate::embed::EmbedCache`]).

use crate::embed::{CachedEmbedder, EmbedError, Embedder};
use crate::store::Store;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

static DATABASE: OnceLock<PathBuf> = OnceLock::new();

/// Keep vectors in the database at `db` (the binary calls this once, at start-up).
pub fn keep_in(db: &Path) {
    let _ = DATABASE.set(db.to_path_buf());
}

/// The store vectors are kept in, opened for this call and closed after it (so that the
/// process leaves no journal behind): `None` when no database was named, or it does not
/// exist, or it cannot be opened for writing.
fn store() -> Option<Store> {
    let db = DATABASE.get()?;
    if !std::fs::symlink_metadata(db).is_ok_and(|m| m.is_file()) {
        return None;
    }
    Store::open(db).ok()
}

/// `texts` embedded by `embedder`, read from and written to the kept vectors where there
/// are any (not for the lexical fallback, which computes faster than it could read).
pub fn embed(embedder: &dyn Embedder, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
    if crate::embed::vector_kind(embedder) == crate::dialogue::VectorKind::Lexical {
        return embedder.embed(texts);
    }
    match store() {
        Some(store) => CachedEmbedder::new(embedder, &store).embed(texts),
        None => embedder.embed(texts),
    }
}
