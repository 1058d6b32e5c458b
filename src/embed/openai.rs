//! Embeddings from an OpenAI-compatible server: `POST {base}/embeddings` with
//! `{"model", "input": [...]}`, reply `data[].embedding` ordered by `index` (OpenAI,
//! Ollama `nomic-embed-text`, llama.cpp `--embedding` all serve it). Configuration
//! ([`LlmConfig`]) and the whole exchange are the chat client's (`llm::transport`): the
//! key is sent with `bearer_auth` and never printed; each attempt has an overall
//! deadline, so a server that drips bytes cannot hold the client; the body is read in
//! chunks up to 256 MiB; HTTP 429 and 5xx are retried with exponential
//! backoff honouring `Retry-After`, 401/403 and `insufficient_quota` are not, a timeout
//! once; and the server's name in messages and in the cache's model id, like any text it
//! sends back, has its secrets redacted. The reply is untrusted: count, dimension and
//! finiteness are checked, and every vector is normalised here.

use super::embedder::Embedder;
use super::error::EmbedError;
use super::http::Runner;
use super::vector::l2_normalize;
use crate::llm::redact::Redactor;
use crate::llm::transport::Exchange;
use crate::llm::{LlmConfig, Problem};
use crate::text::sanitize_snippet;
use serde_json::{Value, json};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Texts per request.
const BATCH: usize = 128;
/// Longest vector accepted from a server.
const MAX_DIMENSION: usize = 1 << 16;
/// Largest reply body read: `BATCH` vectors of `MAX_DIMENSION` numbers, as JSON.
const MAX_REPLY_BYTES: usize = 256 << 20;

/// Default embedding models.
pub const DEFAULT_OPENAI_MODEL: &str = "text-embedding-3-small";
pub const DEFAULT_OLLAMA_MODEL: &str = "nomic-embed-text";

/// The OpenAI-compatible embeddings client. `config.model` is the embedding model.
pub struct OpenAiEmbedder {
    config: LlmConfig,
    redactor: Redactor,
    id: String,
    client: reqwest::Client,
    runner: Runner,
    /// The dimension of the first reply (0 = none yet); later replies must agree.
    dimension: AtomicUsize,
}

impl std::fmt::Debug for OpenAiEmbedder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OpenAiEmbedder")
            .field("config", &self.config)
            .finish_non_exhaustive()
    }
}

impl OpenAiEmbedder {
    pub fn new(config: LlmConfig) -> Result<Self, EmbedError> {
        let redactor = Redactor::new(
            &config.base_url,
            config.api_key.as_ref().map(|k| k.expose()),
        );
        let err = |detail: String| EmbedError::Server {
            server: redactor.shown_url().to_string(),
            model: config.model.clone(),
            problem: Problem::Transport { detail },
        };
        let client = crate::http::client_builder()
            .connect_timeout(config.connect_timeout)
            .read_timeout(config.read_timeout)
            .build()
            .map_err(|e| err(redactor.text(&format!("cannot build the HTTP client: {e}"))))?;
        let runner = Runner::new("whereto-embed")
            .map_err(|e| err(format!("cannot start the async runtime: {e}")))?;
        Ok(OpenAiEmbedder {
            // The cache's key for these vectors, stored in the database: never a secret.
            id: format!("openai:{}:{}", redactor.shown_url(), config.model),
            config,
            redactor,
            client,
            runner,
            dimension: AtomicUsize::new(0),
        })
    }

    pub fn config(&self) -> &LlmConfig {
        &self.config
    }

    fn error(&self, problem: Problem) -> EmbedError {
        EmbedError::Server {
            server: self.redactor.shown_url().to_string(),
            model: self.config.model.clone(),
            problem,
        }
    }

    fn embed_batch(&self, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
        let body = json!({"model": self.config.model, "input": texts});
        let exchange = Exchange {
            client: self.client.clone(),
            config: self.config.clone(),
            redactor: self.redactor.clone(),
            url: format!("{}/embeddings", self.config.base_url),
            max_bytes: MAX_REPLY_BYTES,
            what: "embeddings",
        };
        let fut = exchange.post(body, |_| true);
        let text = match self.runner.run(fut) {
            Some(r) => r.map_err(|p| self.error(p))?,
            None => {
                return Err(self.error(Problem::Transport {
                    detail: "the request task ended unexpectedly".into(),
                }));
            }
        };
        let vectors = parse_embeddings(&text, texts.len()).map_err(|p| self.error(p))?;
        let d = vectors.first().map_or(0, Vec::len);
        match self
            .dimension
            .compare_exchange(0, d, Ordering::SeqCst, Ordering::SeqCst)
        {
            Ok(_) => {}
            Err(prev) if prev == d => {}
            Err(prev) => {
                return Err(self.error(Problem::BadReply {
                    detail: format!(
                        "vectors of dimension {d}, but earlier replies had {prev} (did the model change?)"
                    ),
                }));
            }
        }
        Ok(vectors)
    }
}

impl Embedder for OpenAiEmbedder {
    fn embed(&self, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
        let mut out = Vec::with_capacity(texts.len());
        for chunk in texts.chunks(BATCH) {
            out.extend(self.embed_batch(chunk)?);
        }
        Ok(out)
    }

    fn model_id(&self) -> &str {
        &self.id
    }

    fn dimension(&self) -> Option<usize> {
        match self.dimension.load(Ordering::SeqCst) {
            0 => None,
            d => Some(d),
        }
    }
}

/// Parse and check an embeddings reply for `n` inputs: exactly `n` items whose
/// `index` values are 0..n (in any order; missing indices mean reply order), each a
/// non-empty array of finite numbers of one common length, not all zero. Returns
/// normalised vectors in input order.
pub(crate) fn parse_embeddings(body: &str, n: usize) -> Result<Vec<Vec<f32>>, Problem> {
    let bad = |detail: String| Problem::BadReply { detail };
    let v: Value = serde_json::from_str(body).map_err(|e| {
        bad(format!(
            "the body is not valid JSON ({e}); it may have been cut off: {}",
            sanitize_snippet(body, 120)
        ))
    })?;
    let data = v
        .get("data")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("no data array in the reply".into()))?;
    if data.len() != n {
        return Err(bad(format!("{} embeddings for {n} inputs", data.len())));
    }
    let mut slots: Vec<Option<Vec<f32>>> = vec![None; n];
    let mut dim = None;
    for (pos, item) in data.iter().enumerate() {
        let index = match item.get("index") {
            None | Some(Value::Null) => pos,
            Some(i) => i
                .as_u64()
                .map(|i| i as usize)
                .filter(|&i| i < n)
                .ok_or_else(|| {
                    bad(format!(
                        "item {pos} has an invalid index {}",
                        sanitize_snippet(&i.to_string(), 40)
                    ))
                })?,
        };
        let arr = item
            .get("embedding")
            .and_then(Value::as_array)
            .ok_or_else(|| {
                bad(format!(
                    "item {index} has no embedding array (base64 replies are not supported)"
                ))
            })?;
        if arr.is_empty() || arr.len() > MAX_DIMENSION {
            return Err(bad(format!("item {index} has {} numbers", arr.len())));
        }
        if *dim.get_or_insert(arr.len()) != arr.len() {
            return Err(bad(format!(
                "item {index} has dimension {}, others {}",
                arr.len(),
                dim.unwrap_or(0)
            )));
        }
        let mut vec = Vec::with_capacity(arr.len());
        for x in arr {
            match x.as_f64() {
                Some(f) if f.is_finite() && (f as f32).is_finite() => vec.push(f as f32),
                _ => {
                    return Err(bad(format!(
                        "item {index} holds a value that is not a finite number"
                    )));
                }
            }
        }
        if vec.iter().all(|&x| x == 0.0) {
            return Err(bad(format!("item {index} is the zero vector")));
        }
        l2_normalize(&mut vec);
        if slots[index].replace(vec).is_some() {
            return Err(bad(format!("index {index} appears twice")));
        }
    }
    slots
        .into_iter()
        .enumerate()
        .map(|(i, s)| s.ok_or_else(|| bad(format!("no embedding for input {i}"))))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replies_are_checked_and_reordered() {
        let ok = r#"{"data":[{"index":1,"embedding":[0,2]},{"index":0,"embedding":[3,4]}]}"#;
        let v = parse_embeddings(ok, 2).unwrap();
        assert_eq!(v[0], vec![0.6, 0.8]);
        assert_eq!(v[1], vec![0.0, 1.0]);
        for (body, n, why) in [
            (r#"{"data":[{"embedding":[1]}]}"#, 2, "embeddings for 2"),
            (
                r#"{"data":[{"embedding":[1,2]},{"embedding":[1]}]}"#,
                2,
                "dimension",
            ),
            (r#"{"data":[{"embedding":[1,"NaN"]}]}"#, 1, "finite"),
            (r#"{"data":[{"embedding":[1e39]}]}"#, 1, "finite"),
            (r#"{"data":[{"embedding":[0,0]}]}"#, 1, "zero vector"),
            (
                r#"{"data":[{"index":0,"embedding":[1]},{"index":0,"embedding":[1]}]}"#,
                2,
                "twice",
            ),
            (
                r#"{"data":[{"index":5,"embedding":[1]}]}"#,
                1,
                "invalid index",
            ),
            (r#"{"data":[{"embedding":"AAAA"}]}"#, 1, "base64"),
            (r#"{"object":"list"}"#, 1, "no data"),
            (r#"{"data":["#, 1, "not valid JSON"),
        ] {
            let e = parse_embeddings(body, n).unwrap_err().to_string();
            assert!(e.contains(why), "{body}: {e}");
        }
    }
}
