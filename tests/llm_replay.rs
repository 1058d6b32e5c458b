//! Recording and replay: the JSONL format, hits, loud misses, recorded refusals, and the
//! committed fixture `tests/fixtures/kitchen_priors.jsonl` (see tests/fixtures/README.md).

mod common;

use common::llm::*;
use serde_json::{Value, json};
use std::path::Path;
use whereto::llm::{
    ChatBackend, LlmError, MemoryCache, PriorSource, PriorsOptions, RecordingBackend,
    ReplayBackend, derive_priors,
};
use whereto::scene::Scene;
use wiremock::matchers::{body_partial_json, method};
use wiremock::{Mock, ResponseTemplate};

const FIXTURE: &str = "tests/fixtures/kitchen_priors.jsonl";
const FIXTURE_MODEL: &str = "fixture-model";

fn fixture_scene() -> Scene {
    whereto::scenes::scene_file(Path::new("tests/fixtures/kitchen_scene.json")).unwrap()
}

fn handwritten_reply() -> String {
    let v: Value = serde_json::from_str(
        &std::fs::read_to_string("tests/fixtures/kitchen_reply.json").unwrap(),
    )
    .unwrap();
    v.to_string()
}

/// Record the fixture scene's priors request against a wiremock server that serves the
/// hand-written reply.
fn record_fixture(path: &Path) {
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .and(body_partial_json(json!({"model": FIXTURE_MODEL})))
            .respond_with(ResponseTemplate::new(200).set_body_json(json!({
                "model": FIXTURE_MODEL,
                "choices": [{"index": 0, "message": {"role": "assistant", "content": handwritten_reply()}, "finish_reason": "stop"}]
            })))
            .expect(1)
            .mount(&server),
    );
    let rec = RecordingBackend::new(backend(&server, FIXTURE_MODEL), path).unwrap();
    let out = derive_priors(
        &fixture_scene(),
        Some(&rec),
        &MemoryCache::new(),
        &PriorsOptions::default(),
    );
    assert_eq!(out.error, None);
}

fn without_base_url(text: &str) -> Vec<Value> {
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut v: Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("base_url");
            v
        })
        .collect()
}

#[test]
fn the_kitchen_fixture_matches_a_fresh_recording() {
    let dir = tempfile::tempdir().unwrap();
    let fresh = dir.path().join("fresh.jsonl");
    record_fixture(&fresh);
    let fresh_text = std::fs::read_to_string(&fresh).unwrap();
    if std::env::var_os("WHERETO_REGEN_FIXTURES").is_some() {
        // Normalise the wiremock port away so the committed file is stable.
        let lines: Vec<String> = fresh_text
            .lines()
            .map(|l| {
                let mut v: Value = serde_json::from_str(l).unwrap();
                v["base_url"] = json!("http://127.0.0.1:0/v1");
                v.to_string()
            })
            .collect();
        std::fs::write(FIXTURE, lines.join("\n") + "\n").unwrap();
        return;
    }
    let committed = std::fs::read_to_string(FIXTURE).unwrap_or_default();
    assert!(
        without_base_url(&committed) == without_base_url(&fresh_text),
        "{FIXTURE} is stale (the prompt, schema or fixture scene changed): regenerate it with\n  WHERETO_REGEN_FIXTURES=1 cargo test --test llm_replay the_kitchen_fixture"
    );
}

#[test]
fn replay_answers_from_the_fixture() {
    let replay = ReplayBackend::open(Path::new(FIXTURE), None).unwrap();
    assert_eq!(
        replay.model(),
        FIXTURE_MODEL,
        "the model comes from the recording"
    );
    assert_eq!(replay.base_url(), format!("replay:{FIXTURE}"));
    let scene = fixture_scene();
    let out = derive_priors(
        &scene,
        Some(&replay),
        &MemoryCache::new(),
        &PriorsOptions::default(),
    );
    assert_eq!(out.error, None);
    assert_eq!(out.source, PriorSource::Llm);
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    let (i, j) = (
        scene.object_index("apples").unwrap(),
        scene.receptacle_index("fridge_interior").unwrap(),
    );
    assert_eq!(out.score(i, j, scene.n_receptacles()), 0.8);
    let (i, j) = (
        scene.object_index("surface_cleaner_bottle").unwrap(),
        scene.receptacle_index("lower_cabinet").unwrap(),
    );
    assert_eq!(out.score(i, j, scene.n_receptacles()), 1.0);
}

#[test]
fn a_replay_miss_fails_loudly_naming_the_request() {
    let replay = ReplayBackend::open(Path::new(FIXTURE), None).unwrap();
    let scene = fixture_scene();
    // A different current arrangement is a different request.
    let opts = PriorsOptions {
        refresh: false,
        arrangement: Some(vec![0; scene.n_objects()]),
    };
    let out = derive_priors(&scene, Some(&replay), &MemoryCache::new(), &opts);
    assert_eq!(
        out.source,
        PriorSource::Curated,
        "planning goes on with the curated priors"
    );
    let e = out.error.unwrap();
    assert!(
        e.starts_with(&format!("replay {FIXTURE} has no recording for request ")),
        "{e}"
    );
    assert!(
        e.contains("(first user message starts: \"The room, as a JSON graph"),
        "{e}"
    );
    let hash = e
        .split("request ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap();
    assert_eq!(hash.len(), 64, "{hash}");

    // A model other than the recorded one misses too.
    let other = ReplayBackend::open(Path::new(FIXTURE), Some("another-model")).unwrap();
    let out = derive_priors(
        &scene,
        Some(&other),
        &MemoryCache::new(),
        &PriorsOptions::default(),
    );
    assert!(out.error.unwrap().contains("has no recording"));
}

#[test]
fn record_then_replay_including_a_refused_response_format() {
    let scene = kitchen();
    let (rt, server) = server();
    rt.block_on(async {
        Mock::given(method("POST"))
            .and(body_partial_json(json!({"response_format": {"type": "json_schema"}})))
            .respond_with(ResponseTemplate::new(500).set_body_json(json!({"error": {"message": "('body', 'response_format', 'type'): Input should be 'text' or 'json_object'"}})))
            .expect(1)
            .mount(&server)
            .await;
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(200).set_body_json(completion(&full_reply(&scene).to_string())))
            .expect(1)
            .mount(&server)
            .await;
    });
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("rec.jsonl");
    let rec = RecordingBackend::new(backend(&server, "record-refusal"), &file).unwrap();
    let live = derive_priors(
        &scene,
        Some(&rec),
        &MemoryCache::new(),
        &PriorsOptions::default(),
    );
    assert_eq!(live.source, PriorSource::Llm);
    let text = std::fs::read_to_string(&file).unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2, "{text}");
    assert_eq!(lines[0]["reply"]["error"]["status"], 500);
    assert_eq!(
        lines[1]["request"]["response_format"]["type"],
        "json_object"
    );
    assert_eq!(lines[1]["hash"].as_str().unwrap().len(), 64);
    assert!(lines[1]["reply"]["content"].is_string());
    assert!(lines[1]["request"]["messages"].is_array());

    // Replay without any server: the same fallback happens and the same priors come out.
    drop(server);
    let replay = ReplayBackend::open(&file, None).unwrap();
    let replayed = derive_priors(
        &scene,
        Some(&replay),
        &MemoryCache::new(),
        &PriorsOptions::default(),
    );
    assert_eq!(replayed.error, None);
    assert_eq!(replayed.scores, live.scores);
    assert_eq!(replayed.mode, Some(whereto::llm::FormatMode::JsonObject));
    assert!(
        replayed
            .warnings
            .iter()
            .any(|w| w.contains("refused response_format json_schema"))
    );
}

#[test]
fn a_broken_recording_is_named_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.jsonl");
    std::fs::write(&file, "\n{\"hash\": \"x\"}\n").unwrap();
    let err = ReplayBackend::open(&file, None).err().unwrap();
    assert!(matches!(err, LlmError::Recording { .. }));
    assert!(
        err.to_string().contains("line 2 is not a recording"),
        "{err}"
    );
    let missing = ReplayBackend::open(&dir.path().join("none.jsonl"), None)
        .err()
        .unwrap();
    assert!(missing.to_string().contains("cannot read it"), "{missing}");
}

/// A real recording: SmolLM2-135M behind llama-cpp-python (`.ci/real_llm.sh`), asked for
/// the fixture scene's priors. The server refused json_schema (HTTP 500), answered in
/// json_object mode with JSON of the wrong shape, and repeated it in the repair round.
#[test]
fn the_recorded_small_real_model_falls_back_to_the_curated_priors() {
    let file = "tests/fixtures/smollm2_kitchen.jsonl";
    let replay = ReplayBackend::open(Path::new(file), None).unwrap();
    assert_eq!(replay.model(), "smollm2");
    let scene = fixture_scene();
    let out = derive_priors(
        &scene,
        Some(&replay),
        &MemoryCache::new(),
        &PriorsOptions::default(),
    );
    let e = out.error.clone().unwrap_or_default();
    assert!(
        !e.contains("has no recording"),
        "{file} is stale; re-record it against the real server (bash .ci/real_llm.sh start, then \
         whereto priors --scene tests/fixtures/kitchen_scene.json --llm record:{file} \
         --llm-base-url http://127.0.0.1:8089/v1 --llm-model smollm2): {e}"
    );
    assert_eq!(out.source, PriorSource::Curated);
    assert!(
        e.contains("(json_object)") && e.contains("after repair"),
        "{e}"
    );
    for &(i, j, s) in &out.scores {
        assert_eq!(s, scene.commonsense_score(i, j));
    }
}
