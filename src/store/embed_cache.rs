//! The embedding cache: table `embed_cache(model, text, dim, vector, created_at)`,
//! primary key (model, text), vectors as little-endian f32 BLOBs. A row whose BLOB does
//! not hold `dim` finite numbers is ignored (the vector is recomputed and the row
//! replaced), never trusted.

use super::clock::now_rfc3339;
use super::db::Store;
use super::error::Result;
use crate::embed::EmbedCache;
use rusqlite::{OptionalExtension, params};

/// Longest vector stored or read.
const MAX_DIM: usize = 1 << 16;

fn to_blob(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn from_blob(dim: i64, blob: &[u8]) -> Option<Vec<f32>> {
    let dim = usize::try_from(dim)
        .ok()
        .filter(|&d| d > 0 && d <= MAX_DIM)?;
    if blob.len() != dim * 4 {
        return None;
    }
    let v: Vec<f32> = blob
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    v.iter().all(|x| x.is_finite()).then_some(v)
}

impl Store {
    /// The cached vector of `text` under `model`; `None` for a miss or an unusable row.
    pub fn embed_cache_get(&self, model: &str, text: &str) -> Result<Option<Vec<f32>>> {
        let row: Option<(i64, Vec<u8>)> = self
            .conn
            .query_row(
                "SELECT dim, vector FROM embed_cache WHERE model = ?1 AND text = ?2",
                params![model, text],
                |r| Ok((r.get(0)?, r.get(1)?)),
            )
            .optional()?;
        Ok(row.and_then(|(dim, blob)| from_blob(dim, &blob)))
    }

    /// Store (or replace) vectors under `model`, in one transaction.
    pub fn embed_cache_put(&self, model: &str, entries: &[(&str, &[f32])]) -> Result<()> {
        let tx = self.conn.unchecked_transaction()?;
        {
            let mut stmt = tx.prepare_cached(
                "INSERT OR REPLACE INTO embed_cache (model, text, dim, vector, created_at)
                 VALUES (?1, ?2, ?3, ?4, ?5)",
            )?;
            let now = now_rfc3339();
            for (text, v) in entries {
                if v.is_empty() || v.len() > MAX_DIM {
                    continue;
                }
                stmt.execute(params![model, text, v.len() as i64, to_blob(v), now])?;
            }
        }
        tx.commit()?;
        Ok(())
    }

    /// Number of cached vectors (all models).
    pub fn embed_cache_len(&self) -> Result<u64> {
        Ok(self
            .conn
            .query_row("SELECT COUNT(*) FROM embed_cache", [], |r| {
                r.get::<_, i64>(0)
            })?
            .max(0) as u64)
    }
}

/// The store as the embedding cache. A database error reads as a miss, or leaves the
/// vectors uncached: the cache can cost a recomputation but never stops whereto.
impl EmbedCache for Store {
    fn get_many(&self, model: &str, texts: &[&str]) -> Vec<Option<Vec<f32>>> {
        texts
            .iter()
            .map(|t| self.embed_cache_get(model, t).ok().flatten())
            .collect()
    }

    fn put_many(&self, model: &str, entries: &[(&str, &[f32])]) {
        let _ = self.embed_cache_put(model, entries);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embed::{CachedEmbedder, Embedder, LexicalEmbedder};

    #[test]
    fn round_trip_and_a_replan_computes_nothing() {
        let store = Store::open_in_memory().unwrap();
        store
            .embed_cache_put("m", &[("kettle", &[0.5, -0.25, 1.0][..])])
            .unwrap();
        assert_eq!(
            store.embed_cache_get("m", "kettle").unwrap(),
            Some(vec![0.5, -0.25, 1.0])
        );
        assert_eq!(store.embed_cache_get("other", "kettle").unwrap(), None);

        let e = CachedEmbedder::new(LexicalEmbedder, &store);
        let first = e.embed(&["kettle", "mug"]).unwrap();
        assert_eq!(e.stats().computed, 2);
        let again = CachedEmbedder::new(LexicalEmbedder, &store);
        assert_eq!(
            again.embed(&["mug", "kettle"]).unwrap(),
            vec![first[1].clone(), first[0].clone()]
        );
        assert_eq!(again.stats().computed, 0);
        assert_eq!(store.embed_cache_len().unwrap(), 3);
    }

    #[test]
    fn bad_rows_are_ignored_and_recomputed() {
        let store = Store::open_in_memory().unwrap();
        let model = LexicalEmbedder.model_id();
        let now = now_rfc3339();
        let nan = to_blob(&[f32::NAN; 512]);
        for (text, dim, blob) in [
            ("short", 512i64, vec![0u8; 7]),
            ("wrong-dim", -3, vec![0u8; 12]),
            ("nan", 512, nan),
        ] {
            store
                .conn
                .execute(
                    "INSERT INTO embed_cache (model, text, dim, vector, created_at) VALUES (?1, ?2, ?3, ?4, ?5)",
                    params![model, text, dim, blob, now],
                )
                .unwrap();
            assert_eq!(store.embed_cache_get(model, text).unwrap(), None, "{text}");
        }
        let e = CachedEmbedder::new(LexicalEmbedder, &store);
        let v = e.embed(&["short", "wrong-dim", "nan"]).unwrap();
        assert!(v.iter().all(|v| v.len() == 512));
        assert_eq!(e.stats().computed, 3);
        assert!(
            store.embed_cache_get(model, "short").unwrap().is_some(),
            "replaced"
        );
    }
}
