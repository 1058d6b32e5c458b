//! The real HttpBackend against wiremock: request shape, auth, retries, timeouts,
//! malformed replies, and use from inside a runtime.

mod common;

use common::llm::*;
use serde_json::json;
use std::time::{Duration, Instant};
use whereto::llm::{ChatBackend, ChatMessage, ChatRequest, HttpBackend, LlmError, Problem, Secret};
use wiremock::matchers::{body_partial_json, header, method, path};
use wiremock::{Mock, ResponseTemplate};

fn request(model: &str) -> ChatRequest {
    ChatRequest {
        model: model.into(),
        messages: vec![ChatMessage::system("sys"), ChatMessage::user("hello")],
        response_format: Some(json!({"type": "json_object"})),
    }
}

#[test]
fn request_shape_and_bearer_only_with_a_key() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .and(path("/v1/chat/completions"))
            .and(header("content-type", "application/json"))
            .and(body_partial_json(
                json!({"model": "shape-model", "response_format": {"type": "json_object"}}),
            ))
            .respond_with(ResponseTemplate::new(200).set_body_json(completion("{\"ok\": true}")))
            .expect(2)
            .mount(&server),
    );
    // Without a key: no Authorization header at all.
    let b = backend(&server, "shape-model");
    let reply = b.chat(&request("shape-model")).unwrap();
    assert_eq!(reply.content, "{\"ok\": true}");
    assert_eq!(reply.model.as_deref(), Some("test-model"));
    // With a key: a bearer token.
    let mut c = config(&server, "shape-model");
    c.api_key = Some(Secret::new("sk-test-123"));
    let keyed = HttpBackend::new(c).unwrap();
    assert!(
        !format!("{keyed:?}").contains("sk-test-123"),
        "Debug redacts the key"
    );
    keyed.chat(&request("shape-model")).unwrap();

    let reqs = rt.block_on(server.received_requests()).unwrap();
    assert_eq!(reqs.len(), 2);
    assert!(
        reqs[0].headers.get("authorization").is_none(),
        "no key → no Authorization header"
    );
    assert_eq!(
        reqs[1]
            .headers
            .get("authorization")
            .and_then(|v| v.to_str().ok()),
        Some("Bearer sk-test-123")
    );
    let body: serde_json::Value = serde_json::from_slice(&reqs[0].body).unwrap();
    assert_eq!(
        body["messages"][0],
        json!({"role": "system", "content": "sys"})
    );
    assert_eq!(
        body["messages"][1],
        json!({"role": "user", "content": "hello"})
    );
}

#[test]
fn retries_429_honouring_retry_after() {
    let (rt, server) = server();
    rt.block_on(async {
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(429).insert_header("retry-after", "1"))
            .up_to_n_times(1)
            .expect(1)
            .mount(&server)
            .await;
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(200).set_body_json(completion("done")))
            .expect(1)
            .mount(&server)
            .await;
    });
    let b = backend(&server, "m429");
    let t = Instant::now();
    let reply = b.chat(&request("m429")).unwrap();
    assert_eq!(reply.content, "done");
    let waited = t.elapsed();
    assert!(
        waited >= Duration::from_millis(950),
        "Retry-After: 1 was honoured ({waited:?})"
    );
    assert!(waited < Duration::from_secs(4), "{waited:?}");
}

#[test]
fn retries_5xx_then_succeeds() {
    let (rt, server) = server();
    rt.block_on(async {
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(502).set_body_string("bad gateway"))
            .up_to_n_times(2)
            .expect(2)
            .mount(&server)
            .await;
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(200).set_body_json(completion("third time")))
            .expect(1)
            .mount(&server)
            .await;
    });
    assert_eq!(
        backend(&server, "m5xx")
            .chat(&request("m5xx"))
            .unwrap()
            .content,
        "third time"
    );
}

#[test]
fn persistent_500_gives_one_clear_message() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(500)
                    .set_body_json(json!({"error": {"message": "model crashed\u{1b}[2J"}})),
            )
            .expect(4) // 1 + max_retries (3)
            .mount(&server),
    );
    let err = backend(&server, "m500").chat(&request("m500")).unwrap_err();
    let msg = err.to_string();
    let base = format!("{}/v1", server.uri());
    assert!(
        msg.starts_with(&format!(
            "LLM server {base} (model m500): HTTP 500 Internal Server Error after 4 attempts"
        )),
        "{msg}"
    );
    assert!(msg.contains("model crashed"), "{msg}");
    assert!(!msg.contains('\u{1b}'), "server text is sanitised: {msg:?}");
}

#[test]
fn no_retry_on_401_and_the_key_is_never_shown() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(401)
                    .set_body_json(json!({"error": {"message": "Incorrect API key provided"}})),
            )
            .expect(1)
            .mount(&server),
    );
    let mut c = config(&server, "m401");
    c.api_key = Some(Secret::new("sk-live-abcdef"));
    let err = HttpBackend::new(c)
        .unwrap()
        .chat(&request("m401"))
        .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("HTTP 401 Unauthorized"), "{msg}");
    assert!(msg.contains("check OPENAI_API_KEY"), "{msg}");
    assert!(!msg.contains("sk-live-abcdef") && !format!("{err:?}").contains("sk-live-abcdef"));
}

#[test]
fn no_retry_on_403() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(403))
            .expect(1)
            .mount(&server),
    );
    let msg = backend(&server, "m403")
        .chat(&request("m403"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("HTTP 403 Forbidden"), "{msg}");
}

#[test]
fn no_retry_on_insufficient_quota() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(429).set_body_json(json!({
                "error": {"message": "You exceeded your current quota", "type": "insufficient_quota", "code": "insufficient_quota"}
            })))
            .expect(1)
            .mount(&server),
    );
    let err = backend(&server, "mquota")
        .chat(&request("mquota"))
        .unwrap_err();
    assert!(
        matches!(err.problem(), Some(Problem::Quota { .. })),
        "{err:?}"
    );
    assert!(err.to_string().contains("insufficient_quota"), "{err}");
}

#[test]
fn read_timeout_is_retried_once_then_reported() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(200)
                    .set_body_json(completion("late"))
                    .set_delay(Duration::from_secs(3)),
            )
            .expect(2)
            .mount(&server),
    );
    let mut c = config(&server, "mtimeout");
    c.read_timeout = Duration::from_millis(400);
    let t = Instant::now();
    let err = HttpBackend::new(c)
        .unwrap()
        .chat(&request("mtimeout"))
        .unwrap_err();
    assert!(
        matches!(err.problem(), Some(Problem::Timeout { attempts: 2, .. })),
        "{err:?}"
    );
    assert!(err.to_string().contains("no reply within"), "{err}");
    assert!(t.elapsed() < Duration::from_secs(3), "{:?}", t.elapsed());
}

#[test]
fn truncated_body_is_a_clear_error() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(200).set_body_raw(
                r#"{"choices":[{"message":{"role":"assistant","content":"{\"scores\": [{"#,
                "application/json",
            ))
            .expect(1)
            .mount(&server),
    );
    let err = backend(&server, "mtrunc")
        .chat(&request("mtrunc"))
        .unwrap_err();
    assert!(
        matches!(err.problem(), Some(Problem::BadReply { .. })),
        "{err:?}"
    );
    assert!(err.to_string().contains("cut off"), "{err}");
}

#[test]
fn empty_choices_is_a_clear_error() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(200).set_body_json(json!({"choices": []})))
            .mount(&server),
    );
    let err = backend(&server, "mempty")
        .chat(&request("mempty"))
        .unwrap_err();
    assert!(err.to_string().contains("no choices"), "{err}");
}

#[test]
fn connection_refused_names_the_server() {
    // A port nothing listens on: bind, read the port, close.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let c = whereto::llm::LlmConfig::new(&format!("http://127.0.0.1:{port}/v1"), "nobody");
    let err = HttpBackend::new(c)
        .unwrap()
        .chat(&request("nobody"))
        .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.starts_with(&format!(
            "LLM server http://127.0.0.1:{port}/v1 (model nobody): could not connect"
        )),
        "{msg}"
    );
    assert!(matches!(err, LlmError::Server { .. }));
}

#[tokio::test(flavor = "current_thread")]
async fn usable_inside_a_running_runtime_and_from_threads() {
    let server = wiremock::MockServer::start().await;
    Mock::given(method("POST"))
        .respond_with(ResponseTemplate::new(200).set_body_json(completion("hi")))
        .expect(3)
        .mount(&server)
        .await;
    let b = std::sync::Arc::new(backend(&server, "mrt"));
    // Blocking call straight from async code: must not panic (no nested block_on).
    assert_eq!(b.chat(&request("mrt")).unwrap().content, "hi");
    // And from spawn_blocking / a plain thread (the TUI's background thread).
    let b2 = b.clone();
    let r = tokio::task::spawn_blocking(move || b2.chat(&request("mrt")))
        .await
        .unwrap();
    assert_eq!(r.unwrap().content, "hi");
    let b3 = b.clone();
    std::thread::spawn(move || b3.chat(&request("mrt")).unwrap())
        .join()
        .unwrap();
    drop(b); // dropping the backend inside a runtime must not panic either
}
