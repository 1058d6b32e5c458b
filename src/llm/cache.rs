//! The cache of LLM answers, keyed by (base URL, model, prompt hash): the same scene and
//! model never asks twice. The SQLite store implements [`PriorCache`] on its table
//! `llm_cache(key PK, base_url, model, prompt_hash, request, reply, created_at)`;
//! [`MemoryCache`] is the in-process implementation for tests and the provisional CLI.

use super::client::hex_sha256;
use std::collections::HashMap;
use std::sync::Mutex;

/// Where validated LLM replies are kept. (No `Sync` bound: a store holding a
/// `rusqlite::Connection` can implement it directly.)
pub trait PriorCache {
    /// The stored reply (the validated JSON text) for `key`, if any.
    fn get(&self, key: &str) -> Option<String>;
    /// Store (or replace) a reply. `request` is the request messages as JSON text (no
    /// secrets are ever part of it).
    fn put(
        &self,
        key: &str,
        base_url: &str,
        model: &str,
        prompt_hash: &str,
        request: &str,
        reply: &str,
    );
}

/// The cache key for (base URL, model, prompt hash): SHA-256 hex of the three, each on
/// its own line.
pub fn cache_key(base_url: &str, model: &str, prompt_hash: &str) -> String {
    hex_sha256(format!("{base_url}\n{model}\n{prompt_hash}").as_bytes())
}

/// One stored entry of a [`MemoryCache`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CacheEntry {
    pub base_url: String,
    pub model: String,
    pub prompt_hash: String,
    pub request: String,
    pub reply: String,
}

/// An in-memory [`PriorCache`].
#[derive(Debug, Default)]
pub struct MemoryCache {
    entries: Mutex<HashMap<String, CacheEntry>>,
}

impl MemoryCache {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn len(&self) -> usize {
        self.entries.lock().unwrap_or_else(|p| p.into_inner()).len()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    pub fn entry(&self, key: &str) -> Option<CacheEntry> {
        self.entries
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(key)
            .cloned()
    }
}

impl PriorCache for MemoryCache {
    fn get(&self, key: &str) -> Option<String> {
        self.entry(key).map(|e| e.reply)
    }
    fn put(
        &self,
        key: &str,
        base_url: &str,
        model: &str,
        prompt_hash: &str,
        request: &str,
        reply: &str,
    ) {
        self.entries
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .insert(
                key.to_string(),
                CacheEntry {
                    base_url: base_url.into(),
                    model: model.into(),
                    prompt_hash: prompt_hash.into(),
                    request: request.into(),
                    reply: reply.into(),
                },
            );
    }
}

/// A cache that stores nothing (every lookup misses).
#[derive(Debug, Default, Clone, Copy)]
pub struct NoCache;

impl PriorCache for NoCache {
    fn get(&self, _key: &str) -> Option<String> {
        None
    }
    fn put(&self, _: &str, _: &str, _: &str, _: &str, _: &str, _: &str) {}
}

/// The SQLite store is the persistent cache (table `llm_cache`). A store error reads as
/// a miss (`get`) or leaves the entry uncached (`put`): the cache can cost an extra LLM
/// call but never stops planning, and nothing is printed (the TUI owns the screen).
impl PriorCache for crate::store::Store {
    fn get(&self, key: &str) -> Option<String> {
        self.cache_get(key).ok().flatten()
    }

    fn put(
        &self,
        key: &str,
        base_url: &str,
        model: &str,
        prompt_hash: &str,
        request: &str,
        reply: &str,
    ) {
        let entry = crate::store::CacheEntry {
            key: key.into(),
            base_url: base_url.into(),
            model: model.into(),
            prompt_hash: prompt_hash.into(),
            request: request.into(),
            reply: reply.into(),
        };
        let _ = self.cache_put(&entry);
    }
}
