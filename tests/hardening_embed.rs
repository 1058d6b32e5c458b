//! Issue 10 (hardening), the embedding side: the `/v1/embeddings` client must stand up to
//! the same servers as the chat client (`tests/hardening_llm.rs`): a slow drip cannot hold
//! it, and secrets in the base URL or echoed in an error body never reach a message, a
//! log or the embedding cache's model id (which is stored in the database).

mod common;

use common::llm::{config, drip_server, echoing_server};
use std::time::{Duration, Instant};
use whereto::embed::{EmbedError, Embedder, OpenAiEmbedder};
use whereto::llm::{LlmConfig, Problem, Secret};

/// Run `e.embed(texts)` on a thread and wait at most `limit` for it: a client that hangs
/// fails the test instead of holding the suite.
fn embed_within(e: OpenAiEmbedder, texts: &'static [&'static str], limit: Duration) -> EmbedError {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(e.embed(texts));
    });
    match rx.recv_timeout(limit) {
        Ok(Ok(v)) => panic!("a reply was accepted: {v:?}"),
        Ok(Err(err)) => err,
        Err(_) => panic!("the embedder was still reading after {limit:?}"),
    }
}

#[test]
fn a_slow_drip_server_cannot_hold_the_embedder() {
    let mut c = LlmConfig::new(&drip_server(Duration::from_millis(200)), "drip-embed");
    c.read_timeout = Duration::from_secs(1);
    c.connect_timeout = Duration::from_secs(1);
    c.max_retries = 0;
    let started = Instant::now();
    let err = embed_within(
        OpenAiEmbedder::new(c).unwrap(),
        &["apple"],
        Duration::from_secs(30),
    );
    let took = started.elapsed();
    assert!(err.to_string().contains("no reply within 1 s"), "{err}");
    assert!(
        matches!(
            &err,
            EmbedError::Server {
                problem: Problem::Timeout { attempts: 2, .. },
                ..
            }
        ),
        "{err:?}"
    );
    // Two attempts (one retry after a timeout) of at most connect + read = 2 s each.
    assert!(took < Duration::from_secs(10), "took {took:?}");
}

#[test]
fn secrets_in_the_url_and_error_bodies_never_reach_a_message_or_the_cache_id() {
    let key = "sk-embed-very-secret-456";
    let (_rt, server, url) = echoing_server(key);
    let mut c = config(&server, "redact-embed");
    c.base_url = url;
    c.api_key = Some(Secret::new(key));
    let e = OpenAiEmbedder::new(c).unwrap();
    let id = e.model_id().to_string();
    let shown = format!("{e:?}");
    let err = e.embed(&["apple"]).unwrap_err();
    let all = format!("{err}\n{err:?}\n{id}\n{shown}");
    for secret in [key, "pa55word", "qs-secret-777"] {
        assert!(!all.contains(secret), "{secret} leaked: {all}");
    }
    assert!(err.to_string().contains("[redacted]"), "{err}");
    assert!(
        matches!(
            &err,
            EmbedError::Server {
                problem: Problem::Status {
                    status: 401,
                    attempts: 1,
                    ..
                },
                ..
            }
        ),
        "{err:?}"
    );
}
