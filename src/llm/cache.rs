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

/// One cacheable LLM request: what identifies it in the cache, computed once from what is
/// sent. The prompt hash is SHA-256 of `{"task"?, "model", "messages", "schema"}` (the
/// task named only when given, so the commonsense requests keep their old keys).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CachedRequest {
    pub key: String,
    pub base_url: String,
    pub model: String,
    pub prompt_hash: String,
    /// The messages as JSON text, stored beside the reply.
    request: String,
}

impl CachedRequest {
    pub fn new(
        base_url: &str,
        model: &str,
        task: Option<&str>,
        messages: &impl serde::Serialize,
        schema: &serde_json::Value,
    ) -> CachedRequest {
        let mut hashed = serde_json::Map::new();
        if let Some(task) = task {
            hashed.insert("task".into(), task.into());
        }
        hashed.insert("model".into(), model.into());
        hashed.insert(
            "messages".into(),
            serde_json::to_value(messages).unwrap_or_default(),
        );
        hashed.insert("schema".into(), schema.clone());
        let prompt_hash = hex_sha256(serde_json::Value::Object(hashed).to_string().as_bytes());
        CachedRequest {
            key: cache_key(base_url, model, &prompt_hash),
            base_url: base_url.to_string(),
            model: model.to_string(),
            prompt_hash,
            request: serde_json::to_string(messages).unwrap_or_default(),
        }
    }

    /// The cached reply, parsed as JSON (`Err`: the stored text is not JSON), if any.
    pub fn cached(&self, cache: &dyn PriorCache) -> Option<Result<serde_json::Value, String>> {
        cache
            .get(&self.key)
            .map(|text| serde_json::from_str(&text).map_err(|e| e.to_string()))
    }

    /// Keep a validated reply.
    pub fn store(&self, cache: &dyn PriorCache, reply: &serde_json::Value) {
        cache.put(
            &self.key,
            &self.base_url,
            &self.model,
            &self.prompt_hash,
            &self.request,
            &reply.to_string(),
        );
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_request_keeps_the_keys_caches_already_hold_and_round_trips() {
        let messages = json!([{"role": "user", "content": "hi"}]);
        let schema = json!({"type": "object"});
        // The prompt hashes the commonsense and rules requests have always had.
        let plain = CachedRequest::new("http://x/v1", "m", None, &messages, &schema);
        let old = json!({"model": "m", "messages": messages, "schema": schema});
        assert_eq!(plain.prompt_hash, hex_sha256(old.to_string().as_bytes()));
        assert_eq!(plain.key, cache_key("http://x/v1", "m", &plain.prompt_hash));
        let rules = CachedRequest::new("http://x/v1", "m", Some("t"), &messages, &schema);
        let old = json!({"task": "t", "model": "m", "messages": messages, "schema": schema});
        assert_eq!(rules.prompt_hash, hex_sha256(old.to_string().as_bytes()));
        assert_ne!(rules.key, plain.key);

        let cache = MemoryCache::default();
        assert!(plain.cached(&cache).is_none());
        plain.store(&cache, &json!({"ok": true}));
        assert_eq!(plain.cached(&cache), Some(Ok(json!({"ok": true}))));
        assert!(rules.cached(&cache).is_none());
        cache.put(&rules.key, "u", "m", "h", "r", "not json");
        assert!(matches!(rules.cached(&cache), Some(Err(_))));
    }
}
