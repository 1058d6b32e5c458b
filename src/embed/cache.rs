//! Caching embeddings by (model id, text): [`CachedEmbedder`] wraps any backend so a
//! replan computes nothing it has computed before. The SQLite store implements
//! [`EmbedCache`] (table `embed_cache`, see `store::embed_cache`); [`MemoryEmbedCache`]
//! is the in-process one.

use super::embedder::Embedder;
use super::error::EmbedError;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};

/// Where vectors are kept. Implementations treat their own failures as misses (a cache
/// can cost a recomputation, never an error) and must not return a vector of the wrong
/// length.
pub trait EmbedCache {
    /// The stored vectors of `texts` under `model`, `None` for each miss, in order.
    fn get_many(&self, model: &str, texts: &[&str]) -> Vec<Option<Vec<f32>>>;
    /// Store (or replace) vectors.
    fn put_many(&self, model: &str, entries: &[(&str, &[f32])]);
}

impl<C: EmbedCache + ?Sized> EmbedCache for &C {
    fn get_many(&self, model: &str, texts: &[&str]) -> Vec<Option<Vec<f32>>> {
        (**self).get_many(model, texts)
    }
    fn put_many(&self, model: &str, entries: &[(&str, &[f32])]) {
        (**self).put_many(model, entries)
    }
}

/// An in-memory [`EmbedCache`], holding at most `limit` vectors when it has one (past it
/// new vectors are not kept: a miss costs a recomputation, never memory without end).
#[derive(Debug, Default)]
pub struct MemoryEmbedCache {
    entries: Mutex<HashMap<(String, String), Vec<f32>>>,
    limit: Option<usize>,
}

impl MemoryEmbedCache {
    pub fn new() -> Self {
        Self::default()
    }

    /// A cache that keeps at most `limit` vectors.
    pub fn bounded(limit: usize) -> Self {
        MemoryEmbedCache {
            entries: Mutex::default(),
            limit: Some(limit),
        }
    }
    pub fn len(&self) -> usize {
        self.entries.lock().unwrap_or_else(|p| p.into_inner()).len()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl EmbedCache for MemoryEmbedCache {
    fn get_many(&self, model: &str, texts: &[&str]) -> Vec<Option<Vec<f32>>> {
        let m = self.entries.lock().unwrap_or_else(|p| p.into_inner());
        texts
            .iter()
            .map(|t| m.get(&(model.to_string(), t.to_string())).cloned())
            .collect()
    }
    fn put_many(&self, model: &str, entries: &[(&str, &[f32])]) {
        let mut m = self.entries.lock().unwrap_or_else(|p| p.into_inner());
        for (t, v) in entries {
            if self.limit.is_some_and(|l| m.len() >= l) {
                break;
            }
            m.insert((model.to_string(), t.to_string()), v.to_vec());
        }
    }
}

/// The process's own cache of the local model's vectors: a command that derives a
/// names-only room and then learns from a demonstration of it embeds the same names
/// twice, and a chat or the TUI replans many times. Keyed by the model's id, which the
/// model's files determine, so a reinstalled model is never answered with old vectors.
/// At most [`PROCESS_MEMO_LIMIT`] vectors (a whole home of a thousand names needs about
/// 1,100; a long chat adds one a line).
pub fn process_memo() -> &'static MemoryEmbedCache {
    static MEMO: OnceLock<MemoryEmbedCache> = OnceLock::new();
    MEMO.get_or_init(|| MemoryEmbedCache::bounded(PROCESS_MEMO_LIMIT))
}

/// The most vectors [`process_memo`] keeps: about 31 MB of 384-dimensional ones.
pub const PROCESS_MEMO_LIMIT: usize = 20_000;

/// How many texts were answered from the cache and how many computed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CacheStats {
    pub hits: usize,
    pub computed: usize,
}

/// A backend with a cache in front: each distinct text of a call that is not cached is
/// computed once, in one batch, and stored.
pub struct CachedEmbedder<E, C> {
    inner: E,
    cache: C,
    hits: AtomicUsize,
    computed: AtomicUsize,
}

impl<E: Embedder, C: EmbedCache> CachedEmbedder<E, C> {
    pub fn new(inner: E, cache: C) -> Self {
        CachedEmbedder {
            inner,
            cache,
            hits: AtomicUsize::new(0),
            computed: AtomicUsize::new(0),
        }
    }

    /// Totals since construction.
    pub fn stats(&self) -> CacheStats {
        CacheStats {
            hits: self.hits.load(Ordering::Relaxed),
            computed: self.computed.load(Ordering::Relaxed),
        }
    }

    pub fn inner(&self) -> &E {
        &self.inner
    }
}

impl<E: Embedder, C: EmbedCache> Embedder for CachedEmbedder<E, C> {
    fn embed(&self, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
        let model = self.inner.model_id();
        let dim = self.inner.dimension();
        let mut out: Vec<Option<Vec<f32>>> = self.cache.get_many(model, texts);
        // A cached vector of another length than the backend's is stale: recompute it.
        for slot in out.iter_mut() {
            if let (Some(v), Some(d)) = (slot.as_ref(), dim)
                && v.len() != d
            {
                *slot = None;
            }
        }
        let mut missing: Vec<&str> = Vec::new();
        for (t, slot) in texts.iter().zip(&out) {
            if slot.is_none() && !missing.contains(t) {
                missing.push(t);
            }
        }
        self.hits.fetch_add(
            out.iter().filter(|s| s.is_some()).count(),
            Ordering::Relaxed,
        );
        if !missing.is_empty() {
            let fresh = self.inner.embed(&missing)?;
            if fresh.len() != missing.len() {
                return Err(EmbedError::Config(format!(
                    "backend {model} returned {} vectors for {} texts",
                    fresh.len(),
                    missing.len()
                )));
            }
            self.computed.fetch_add(missing.len(), Ordering::Relaxed);
            let entries: Vec<(&str, &[f32])> = missing
                .iter()
                .copied()
                .zip(fresh.iter().map(Vec::as_slice))
                .collect();
            self.cache.put_many(model, &entries);
            let by_text: HashMap<&str, &Vec<f32>> =
                missing.iter().copied().zip(fresh.iter()).collect();
            for (t, slot) in texts.iter().zip(out.iter_mut()) {
                if slot.is_none() {
                    *slot = by_text.get(t).map(|v| (*v).clone());
                }
            }
        }
        out.into_iter()
            .map(|v| v.ok_or_else(|| EmbedError::Config("a vector went missing".into())))
            .collect()
    }

    fn model_id(&self) -> &str {
        self.inner.model_id()
    }

    fn dimension(&self) -> Option<usize> {
        self.inner.dimension()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embed::LexicalEmbedder;

    #[test]
    fn a_bounded_cache_keeps_no_more_than_its_limit_and_still_answers() {
        let cache = MemoryEmbedCache::bounded(2);
        let e = CachedEmbedder::new(LexicalEmbedder, &cache);
        let first = e.embed(&["kettle", "mug", "tea towel"]).unwrap();
        assert_eq!(cache.len(), 2);
        // The one not kept is computed again, to the same vector.
        let again = e.embed(&["kettle", "mug", "tea towel"]).unwrap();
        assert_eq!(first, again);
        assert_eq!(
            e.stats(),
            CacheStats {
                hits: 2,
                computed: 4
            }
        );
        assert_eq!(cache.len(), 2);
    }

    #[test]
    fn second_call_computes_nothing() {
        let cache = MemoryEmbedCache::new();
        let e = CachedEmbedder::new(LexicalEmbedder, &cache);
        let a = e.embed(&["kettle", "mug", "kettle"]).unwrap();
        assert_eq!(
            e.stats(),
            CacheStats {
                hits: 0,
                computed: 2
            }
        );
        let b = e.embed(&["mug", "kettle"]).unwrap();
        assert_eq!(
            e.stats(),
            CacheStats {
                hits: 2,
                computed: 2
            }
        );
        assert_eq!(a[0], b[1]);
        assert_eq!(a[0], a[2]);
        assert_eq!(cache.len(), 2);
    }

    #[test]
    fn wrong_length_entries_are_recomputed() {
        let cache = MemoryEmbedCache::new();
        cache.put_many(LexicalEmbedder.model_id(), &[("kettle", &[1.0, 2.0][..])]);
        let e = CachedEmbedder::new(LexicalEmbedder, &cache);
        let v = e.embed(&["kettle"]).unwrap();
        assert_eq!(v[0].len(), crate::embed::lexical::DIMENSIONS);
        assert_eq!(e.stats().computed, 1);
    }
}
