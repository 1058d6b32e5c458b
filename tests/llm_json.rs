//! The generic structured request: response-format fallback, JSON extraction, local
//! validation and the repair round, against the real HttpBackend and wiremock.

mod common;

use common::llm::*;
use serde_json::{Value, json};
use whereto::llm::{FormatMode, Problem, json_request};
use wiremock::matchers::{body_partial_json, method};
use wiremock::{Mock, Request, ResponseTemplate};

fn schema() -> Value {
    json!({"type": "object", "properties": {"n": {"type": "integer"}}, "required": ["n"], "additionalProperties": false})
}

fn validate(v: &Value) -> Result<i64, String> {
    v.get("n")
        .and_then(Value::as_i64)
        .ok_or_else(|| "\"n\" must be an integer".to_string())
}

fn no_response_format(r: &Request) -> bool {
    serde_json::from_slice::<Value>(&r.body)
        .map(|b| b.get("response_format").is_none())
        .unwrap_or(false)
}

#[test]
fn falls_back_json_schema_then_json_object_then_prompt_only_and_remembers() {
    let (rt, server) = server();
    rt.block_on(async {
        Mock::given(method("POST"))
            .and(body_partial_json(
                json!({"response_format": {"type": "json_schema"}}),
            ))
            .respond_with(ResponseTemplate::new(400).set_body_json(
                json!({"error": {"message": "response_format json_schema is not supported"}}),
            ))
            .expect(1)
            .mount(&server)
            .await;
        Mock::given(method("POST"))
            .and(body_partial_json(
                json!({"response_format": {"type": "json_object"}}),
            ))
            .respond_with(ResponseTemplate::new(422).set_body_string("unknown field json_object"))
            .expect(1)
            .mount(&server)
            .await;
        Mock::given(method("POST"))
            .and(no_response_format)
            .respond_with(ResponseTemplate::new(200).set_body_json(completion("{\"n\": 7}")))
            .expect(2)
            .mount(&server)
            .await;
    });
    let b = backend(&server, "fallback-model");
    let (n, warnings, meta) =
        json_request(&b, "Count.", "How many?", "count", &schema(), validate).unwrap();
    assert_eq!(n, 7);
    assert_eq!(meta.mode_used, FormatMode::PromptOnly);
    assert_eq!(meta.attempts, 3);
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        warnings[0].contains("refused response_format json_schema (HTTP 400"),
        "{warnings:?}"
    );
    assert!(
        warnings[1].contains("falling back to prompt-only"),
        "{warnings:?}"
    );
    // The working mode is remembered: the next request goes straight to prompt-only.
    let (_, warnings, meta) =
        json_request(&b, "Count.", "How many?", "count", &schema(), validate).unwrap();
    assert_eq!((meta.attempts, meta.mode_used), (1, FormatMode::PromptOnly));
    assert!(warnings.is_empty());
    // The schema travels in the prompt, so prompt-only still knows the shape.
    let bodies = bodies(&rt, &server);
    assert!(
        bodies[0]["messages"][0]["content"]
            .as_str()
            .unwrap()
            .contains("\"required\"")
    );
    assert_eq!(bodies[0]["response_format"]["json_schema"]["name"], "count");
    assert_eq!(bodies[0]["response_format"]["json_schema"]["strict"], true);
}

#[test]
fn llama_cpp_style_500_on_json_schema_falls_back_without_retrying() {
    // What llama-cpp-python's server answers to json_schema (seen on the real server).
    let body = json!({"error": {"message": "1 validation error:\n  {'type': 'literal_error', 'loc': ('body', 'response_format', 'type'), 'msg': \"Input should be 'text' or 'json_object'\"}", "type": "internal_server_error"}});
    let (rt, server) = server();
    rt.block_on(async {
        Mock::given(method("POST"))
            .and(body_partial_json(
                json!({"response_format": {"type": "json_schema"}}),
            ))
            .respond_with(ResponseTemplate::new(500).set_body_json(body))
            .expect(1)
            .mount(&server)
            .await;
        Mock::given(method("POST"))
            .and(body_partial_json(
                json!({"response_format": {"type": "json_object"}}),
            ))
            .respond_with(ResponseTemplate::new(200).set_body_json(completion("{\"n\": 1}")))
            .expect(1)
            .mount(&server)
            .await;
    });
    let (_, _, meta) = json_request(
        &backend(&server, "llamacpp-500"),
        "s",
        "u",
        "count",
        &schema(),
        validate,
    )
    .unwrap();
    assert_eq!((meta.mode_used, meta.attempts), (FormatMode::JsonObject, 2));
}

#[test]
fn a_404_is_not_a_format_problem() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(404))
            .expect(1)
            .mount(&server),
    );
    let err = json_request(
        &backend(&server, "m404"),
        "s",
        "u",
        "count",
        &schema(),
        validate,
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .contains("HTTP 404 Not Found — check the base URL"),
        "{err}"
    );
}

#[test]
fn prose_around_the_json_is_ignored_with_a_note() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(200).set_body_json(completion(
                "Sure! Here is the answer:\n```json\n{\"n\": 3}\n```\nAnything else?",
            )))
            .mount(&server),
    );
    let (n, warnings, meta) = json_request(
        &backend(&server, "mprose"),
        "s",
        "u",
        "count",
        &schema(),
        validate,
    )
    .unwrap();
    assert_eq!((n, meta.attempts, meta.repaired), (3, 1, false));
    assert!(
        warnings.iter().any(|w| w.contains("code fence")),
        "{warnings:?}"
    );
}

#[test]
fn one_repair_round_tells_the_model_what_was_wrong() {
    let (rt, server) = server();
    rt.block_on(async {
        // The repair request carries the assistant's previous reply.
        Mock::given(method("POST"))
            .and(|r: &Request| String::from_utf8_lossy(&r.body).contains("\"role\":\"assistant\""))
            .respond_with(ResponseTemplate::new(200).set_body_json(completion("{\"n\": 42}")))
            .expect(1)
            .mount(&server)
            .await;
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(200).set_body_json(completion("{\"n\": \"forty-two\"}")),
            )
            .expect(1)
            .mount(&server)
            .await;
    });
    let (n, warnings, meta) = json_request(
        &backend(&server, "mrepair"),
        "s",
        "u",
        "count",
        &schema(),
        validate,
    )
    .unwrap();
    assert_eq!((n, meta.attempts, meta.repaired), (42, 2, true));
    assert!(
        warnings.iter().any(|w| w.contains("repair round fixed it")),
        "{warnings:?}"
    );
    let bodies = bodies(&rt, &server);
    let msgs = bodies[1]["messages"].as_array().unwrap();
    assert_eq!(msgs.len(), 4);
    assert_eq!(msgs[2]["content"], "{\"n\": \"forty-two\"}");
    let repair = msgs[3]["content"].as_str().unwrap();
    assert!(repair.contains("\"n\" must be an integer"), "{repair}");
}

#[test]
fn truncated_json_content_fails_after_the_repair_round() {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(200).set_body_json(completion("{\"n\": 4, \"more\": [1, 2")),
            )
            .expect(2)
            .mount(&server),
    );
    let err = json_request(
        &backend(&server, "mtrunc-content"),
        "s",
        "u",
        "count",
        &schema(),
        validate,
    )
    .unwrap_err();
    assert!(
        matches!(err.problem(), Some(Problem::Invalid { .. })),
        "{err:?}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("incomplete") && msg.contains("after repair"),
        "{msg}"
    );
}
