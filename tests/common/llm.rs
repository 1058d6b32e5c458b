//! Shared helpers of the `tests/llm_*.rs` suites (wiremock servers, replies, scenes).

use serde_json::{Value, json};
use std::io::{Read, Write};
use std::net::TcpListener;
use std::time::Duration;
use whereto::llm::config::Backoff;
use whereto::llm::{HttpBackend, LlmConfig};
use whereto::scene::Scene;
use wiremock::MockServer;

/// The environment that points whereto at an LLM (keys, server, model, timeout, config
/// file): a test removes it so that it sees only what it sets itself.
pub const LLM_ENV: [&str; 6] = [
    "OPENAI_API_KEY",
    "OPENAI_BASE_URL",
    "WHERETO_LLM",
    "WHERETO_LLM_MODEL",
    "WHERETO_LLM_TIMEOUT",
    "WHERETO_CONFIG",
];

/// The binary without [`LLM_ENV`].
pub fn whereto_without_llm_env() -> assert_cmd::Command {
    let mut c = assert_cmd::cargo::cargo_bin_cmd!("whereto");
    for k in LLM_ENV {
        c.env_remove(k);
    }
    c
}

/// A runtime for wiremock (its servers run on their own thread; the runtime only drives
/// setup), and a started server.
pub fn server() -> (tokio::runtime::Runtime, MockServer) {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let server = rt.block_on(MockServer::start());
    (rt, server)
}

/// A fast config for a wiremock server: tiny backoff, short timeouts. `model` should be
/// unique per test: the working response format is remembered per (URL, model) for the
/// process, and wiremock reuses ports.
pub fn config(server: &MockServer, model: &str) -> LlmConfig {
    let mut c = LlmConfig::new(&format!("{}/v1", server.uri()), model);
    c.read_timeout = Duration::from_secs(5);
    c.connect_timeout = Duration::from_secs(2);
    c.backoff = Backoff {
        base: Duration::from_millis(10),
        factor: 2.0,
        cap: Duration::from_millis(50),
        retry_after_cap: Duration::from_secs(2),
    };
    c
}

pub fn backend(server: &MockServer, model: &str) -> HttpBackend {
    HttpBackend::new(config(server, model)).unwrap()
}

/// An OpenAI chat-completion body whose message content is `content`.
pub fn completion(content: &str) -> Value {
    json!({
        "id": "chatcmpl-test",
        "object": "chat.completion",
        "model": "test-model",
        "choices": [{"index": 0, "message": {"role": "assistant", "content": content}, "finish_reason": "stop"}],
        "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2}
    })
}

pub fn kitchen() -> Scene {
    whereto::scenes::load_scene("kitchen").unwrap()
}

/// All candidate pairs of a scene as (object id, receptacle id).
pub fn candidate_ids(scene: &Scene) -> Vec<(String, String)> {
    whereto::llm::priors::candidate_pairs(scene)
        .into_iter()
        .flat_map(|(i, rs)| rs.into_iter().map(move |j| (i, j)).collect::<Vec<_>>())
        .map(|(i, j)| (scene.objects[i].id.clone(), scene.receptacles[j].id.clone()))
        .collect()
}

/// A complete, valid reply: a deterministic score in [0,1] for every candidate pair.
pub fn full_reply(scene: &Scene) -> Value {
    let scores: Vec<Value> = candidate_ids(scene)
        .into_iter()
        .enumerate()
        .map(|(k, (o, r))| json!({"object": o, "receptacle": r, "score": ((k * 37) % 101) as f64 / 100.0}))
        .collect();
    json!({"scores": scores})
}

/// The JSON bodies of the requests a server received.
pub fn bodies(rt: &tokio::runtime::Runtime, server: &MockServer) -> Vec<Value> {
    rt.block_on(server.received_requests())
        .unwrap_or_default()
        .iter()
        .map(|r| serde_json::from_slice(&r.body).unwrap_or(Value::Null))
        .collect()
}

/// A server that answers every request with headers at once and then one body byte per
/// `every`, forever (until the client goes away).
pub fn drip_server(every: Duration) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    std::thread::spawn(move || {
        for stream in listener.incoming() {
            let Ok(mut s) = stream else { continue };
            std::thread::spawn(move || {
                let mut buf = [0u8; 65536];
                let _ = s.set_read_timeout(Some(Duration::from_millis(300)));
                let _ = s.read(&mut buf);
                let head = "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: 100000\r\n\r\n";
                if s.write_all(head.as_bytes()).is_err() {
                    return;
                }
                loop {
                    std::thread::sleep(every);
                    if s.write_all(b" ").and_then(|()| s.flush()).is_err() {
                        return;
                    }
                }
            });
        }
    });
    format!("http://{addr}/v1")
}

/// A server that answers every request with HTTP 401 and an error body that echoes the
/// key, a URL password and a secret query value, as a careless server might; and a base
/// URL for it that carries that password (user `ann`) and query value (`api_key`).
pub fn echoing_server(key: &str) -> (tokio::runtime::Runtime, MockServer, String) {
    let (rt, server) = server();
    let body = format!(
        r#"{{"error": {{"message": "invalid key {key} for user ann:pa55word at {}/v1?api_key=qs-secret-777"}}}}"#,
        server.uri()
    );
    rt.block_on(
        wiremock::Mock::given(wiremock::matchers::method("POST"))
            .respond_with(wiremock::ResponseTemplate::new(401).set_body_string(body))
            .mount(&server),
    );
    let url = server.uri().replace("http://", "http://ann:pa55word@") + "/v1?api_key=qs-secret-777";
    (rt, server, url)
}
