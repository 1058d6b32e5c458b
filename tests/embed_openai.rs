//! The OpenAI-compatible embeddings backend against local wiremock servers: request
//! shape and auth, ordering by index, retries, and every fault the reply can have.

use serde_json::{Value, json};
use std::time::{Duration, Instant};
use whereto::embed::{EmbedError, Embedder, OpenAiEmbedder};
use whereto::llm::config::Backoff;
use whereto::llm::{LlmConfig, Problem, Secret};
use wiremock::matchers::{body_json, header, method, path};
use wiremock::{Mock, MockServer, ResponseTemplate};

fn server() -> (tokio::runtime::Runtime, MockServer) {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let server = rt.block_on(MockServer::start());
    (rt, server)
}

fn config(server: &MockServer) -> LlmConfig {
    let mut c = LlmConfig::new(&format!("{}/v1", server.uri()), "embed-test");
    c.read_timeout = Duration::from_secs(5);
    c.connect_timeout = Duration::from_secs(2);
    c.max_retries = 2;
    c.backoff = Backoff {
        base: Duration::from_millis(10),
        factor: 2.0,
        cap: Duration::from_millis(50),
        retry_after_cap: Duration::from_secs(1),
    };
    c
}

fn reply(vectors: &[(usize, Value)]) -> Value {
    json!({
        "object": "list",
        "model": "embed-test",
        "data": vectors.iter().map(|(i, v)| json!({"object": "embedding", "index": i, "embedding": v})).collect::<Vec<_>>(),
    })
}

fn problem(e: EmbedError) -> Problem {
    match e {
        EmbedError::Server { problem, .. } => problem,
        other => panic!("not a server error: {other}"),
    }
}

#[test]
fn request_shape_bearer_key_and_order_by_index() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .and(path("/v1/embeddings"))
            .and(header("authorization", "Bearer sk-embed-1"))
            .and(body_json(
                json!({"model": "embed-test", "input": ["apple", "sofa"]}),
            ))
            .respond_with(
                ResponseTemplate::new(200)
                    .set_body_json(reply(&[(1, json!([0.0, 3.0])), (0, json!([3.0, 4.0]))])),
            )
            .expect(1)
            .mount(&server),
    );
    let mut c = config(&server);
    c.api_key = Some(Secret::new("sk-embed-1"));
    let e = OpenAiEmbedder::new(c).unwrap();
    assert!(
        !format!("{e:?}").contains("sk-embed-1"),
        "Debug redacts the key"
    );
    let v = e.embed(&["apple", "sofa"]).unwrap();
    assert_eq!(
        v,
        vec![vec![0.6, 0.8], vec![0.0, 1.0]],
        "reordered and normalised"
    );
    assert_eq!(e.dimension(), Some(2));
    assert_eq!(
        e.model_id(),
        format!("openai:{}/v1:embed-test", server.uri())
    );
}

#[test]
fn unauthorized_is_not_retried_and_names_the_key() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .and(path("/v1/embeddings"))
            .respond_with(
                ResponseTemplate::new(401)
                    .set_body_json(json!({"error": {"message": "Incorrect API key provided"}})),
            )
            .expect(1)
            .mount(&server),
    );
    let e = OpenAiEmbedder::new(config(&server)).unwrap();
    let err = e.embed(&["apple"]).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("HTTP 401"), "{msg}");
    assert!(msg.contains("OPENAI_API_KEY"), "{msg}");
    assert!(msg.contains("Incorrect API key"), "{msg}");
    assert!(matches!(
        problem(err),
        Problem::Status {
            status: 401,
            attempts: 1,
            ..
        }
    ));
}

#[test]
fn server_error_then_success_is_retried() {
    let (rt, server) = server();
    rt.block_on(async {
        Mock::given(method("POST"))
            .and(path("/v1/embeddings"))
            .respond_with(ResponseTemplate::new(500).set_body_string("boom"))
            .up_to_n_times(1)
            .with_priority(1)
            .mount(&server)
            .await;
        Mock::given(method("POST"))
            .and(path("/v1/embeddings"))
            .respond_with(
                ResponseTemplate::new(200).set_body_json(reply(&[(0, json!([1.0, 0.0]))])),
            )
            .with_priority(2)
            .mount(&server)
            .await;
    });
    let e = OpenAiEmbedder::new(config(&server)).unwrap();
    assert_eq!(e.embed(&["apple"]).unwrap(), vec![vec![1.0, 0.0]]);
    assert_eq!(rt.block_on(server.received_requests()).unwrap().len(), 2);
}

#[test]
fn persistent_server_errors_give_up_after_the_retries() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(503))
            .expect(3)
            .mount(&server),
    );
    let e = OpenAiEmbedder::new(config(&server)).unwrap();
    let err = e.embed(&["apple"]).unwrap_err();
    assert!(matches!(
        problem(err),
        Problem::Status {
            status: 503,
            attempts: 3,
            ..
        }
    ));
}

#[test]
fn wrong_count_nan_and_inconsistent_dimensions_are_refused() {
    let (rt, server) = server();
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "count",
            reply(&[(0, json!([1.0, 2.0]))]),
            "1 embeddings for 2 inputs",
        ),
        (
            "nan",
            // JSON has no NaN; servers that emit one send a string or null.
            reply(&[(0, json!([1.0, "NaN"])), (1, json!([1.0, 2.0]))]),
            "not a finite number",
        ),
        (
            "null",
            reply(&[(0, json!([1.0, null])), (1, json!([1.0, 2.0]))]),
            "not a finite number",
        ),
        (
            "dims",
            reply(&[(0, json!([1.0, 2.0])), (1, json!([1.0]))]),
            "dimension",
        ),
        ("shape", json!({"error": "none"}), "no data array"),
    ];
    for (name, body, why) in cases {
        rt.block_on(async {
            server.reset().await;
            Mock::given(method("POST"))
                .respond_with(ResponseTemplate::new(200).set_body_json(body))
                .mount(&server)
                .await;
        });
        let e = OpenAiEmbedder::new(config(&server)).unwrap();
        let err = e.embed(&["apple", "sofa"]).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains(why), "{name}: {msg}");
        assert!(matches!(problem(err), Problem::BadReply { .. }), "{name}");
    }
    // A raw NaN token (not JSON at all) is a parse error, also refused.
    rt.block_on(async {
        server.reset().await;
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(200)
                    .set_body_string(r#"{"data":[{"index":0,"embedding":[NaN, 1.0]}]}"#),
            )
            .mount(&server)
            .await;
    });
    let e = OpenAiEmbedder::new(config(&server)).unwrap();
    assert!(
        e.embed(&["apple"])
            .unwrap_err()
            .to_string()
            .contains("not valid JSON")
    );
}

#[test]
fn a_later_reply_of_another_dimension_is_refused() {
    let (rt, server) = server();
    rt.block_on(async {
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(200).set_body_json(reply(&[(0, json!([1.0, 2.0]))])),
            )
            .up_to_n_times(1)
            .with_priority(1)
            .mount(&server)
            .await;
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(200).set_body_json(reply(&[(0, json!([1.0, 2.0, 3.0]))])),
            )
            .with_priority(2)
            .mount(&server)
            .await;
    });
    let e = OpenAiEmbedder::new(config(&server)).unwrap();
    e.embed(&["apple"]).unwrap();
    let msg = e.embed(&["sofa"]).unwrap_err().to_string();
    assert!(msg.contains("earlier replies had 2"), "{msg}");
}

#[test]
fn a_timeout_is_retried_once_then_reported() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(200)
                    .set_body_json(reply(&[(0, json!([1.0]))]))
                    .set_delay(Duration::from_secs(3)),
            )
            .mount(&server),
    );
    let mut c = config(&server);
    c.read_timeout = Duration::from_millis(300);
    let e = OpenAiEmbedder::new(c).unwrap();
    let start = Instant::now();
    let err = e.embed(&["apple"]).unwrap_err();
    assert!(start.elapsed() < Duration::from_secs(3), "gave up in time");
    assert!(matches!(problem(err), Problem::Timeout { attempts: 2, .. }));
    assert_eq!(rt.block_on(server.received_requests()).unwrap().len(), 2);
}

#[test]
fn works_from_inside_a_runtime() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(200).set_body_json(reply(&[(0, json!([2.0]))])))
            .mount(&server),
    );
    let e = OpenAiEmbedder::new(config(&server)).unwrap();
    let inner = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let v = inner.block_on(async { e.embed(&["apple"]) }).unwrap();
    assert_eq!(v, vec![vec![1.0]]);
}

#[test]
fn cli_similarity_through_a_server_with_the_key_from_the_environment() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .and(path("/v1/embeddings"))
            .and(header("authorization", "Bearer sk-cli-embed"))
            .and(body_json(
                json!({"model": "cli-embed", "input": ["apple", "banana", "sofa"]}),
            ))
            .respond_with(ResponseTemplate::new(200).set_body_json(reply(&[
                (0, json!([1.0, 0.0])),
                (1, json!([1.0, 1.0])),
                (2, json!([0.0, 1.0])),
            ])))
            .expect(1)
            .mount(&server),
    );
    let home = tempfile::tempdir().unwrap();
    let run = || {
        assert_cmd::cargo::cargo_bin_cmd!("whereto")
            .env("XDG_DATA_HOME", home.path().join("data"))
            .env("XDG_CONFIG_HOME", home.path().join("config"))
            .env("WHERETO_DB", home.path().join("whereto.db"))
            .env("OPENAI_API_KEY", "sk-cli-embed")
            .env_remove("OPENAI_BASE_URL")
            .env_remove("WHERETO_CONFIG")
            .env_remove("WHERETO_EMBED_MODEL")
            .env("WHERETO_EMBED", "openai")
            .args(["model", "similarity", "apple", "banana", "sofa", "--json"])
            .args(["--embed-model", "cli-embed", "--embed-base-url"])
            .arg(format!("{}/v1", server.uri()))
            .output()
            .unwrap()
    };
    let out = run();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(!stderr.contains("sk-cli-embed"));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = v["similarities"].as_array().unwrap();
    assert!((s[0]["cosine"].as_f64().unwrap() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-6);
    assert!(s[1]["cosine"].as_f64().unwrap().abs() < 1e-6);
    // The second run is answered from the database: the server is asked once (expect(1)).
    let again: Value = serde_json::from_slice(&run().stdout).unwrap();
    assert_eq!(again["computed"], 0);
    assert_eq!(again["similarities"], v["similarities"]);
}
