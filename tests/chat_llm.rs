//! `whereto chat` with a recorded LLM (`--llm replay:`): the transcript in
//! `tests/transcripts/kitchen_llm.txt` replayed from `tests/fixtures/chat_kitchen.jsonl`.
//!
//! The recording was made with `--llm record:` against a local wiremock server that
//! plays a model: it answers the priors request with a complete score table and each
//! utterance with a hand-written intent (one of them deliberately invalid). The
//! freshness test re-records into a temporary file and fails when the committed
//! recording no longer matches the requests whereto sends; regenerate with
//! `WHERETO_REGEN_FIXTURES=1 cargo test --test chat_llm`.

mod common;

use assert_cmd::cargo::cargo_bin_cmd;
use common::{new_user, transcript};
use serde_json::{Value, json};
use std::collections::BTreeSet;
use std::path::Path;
use wiremock::{Mock, MockServer, Request, Respond, ResponseTemplate, matchers::method};

const FIXTURE: &str = "tests/fixtures/chat_kitchen.jsonl";
const MODEL: &str = "fixture-intent-model";

/// The intent the pretend model gives for an utterance.
fn intent_for(user_message: &str) -> Value {
    let table: [(&str, Value); 4] = [
        (
            "grab all the time",
            json!({"intent": "reweight", "changes": [{"construct": "habitual", "direction": "more", "strength": 2}]}),
        ),
        (
            "kettle belongs on the island",
            json!({"intent": "pin", "object": "electric_kettle", "receptacle": "kitchen_island"}),
        ),
        (
            "make tea with it constantly",
            json!({"intent": "usage", "object": "electric kettle", "per_week": 14}),
        ),
        // Invalid on purpose: no such construct. whereto must refuse it and use its rules.
        (
            "group related things together much more",
            json!({"intent": "reweight", "changes": [{"construct": "grouping", "direction": "more"}]}),
        ),
    ];
    for (needle, v) in table {
        if user_message.contains(needle) {
            return v;
        }
    }
    json!({"intent": "why_here", "object": "electric_kettle"})
}

struct PretendModel;

impl Respond for PretendModel {
    fn respond(&self, req: &Request) -> ResponseTemplate {
        let body: Value = serde_json::from_slice(&req.body).unwrap_or(Value::Null);
        let user = body["messages"]
            .as_array()
            .and_then(|m| m.iter().rev().find(|m| m["role"] == "user"))
            .and_then(|m| m["content"].as_str())
            .unwrap_or("")
            .to_string();
        let content = if user.contains("JSON graph") {
            // Priors: every candidate pair of the kitchen, the curated score nudged.
            let scene = whereto::scenes::load_scene("kitchen").expect("kitchen");
            let scores: Vec<Value> = whereto::llm::priors::candidate_pairs(&scene)
                .into_iter()
                .flat_map(|(i, rs)| rs.into_iter().map(move |j| (i, j)))
                .map(|(i, j)| {
                    let s = (scene.commonsense_score(i, j) * 0.9 + 0.05).clamp(0.0, 1.0);
                    json!({"object": scene.objects[i].id, "receptacle": scene.receptacles[j].id, "score": s})
                })
                .collect();
            json!({"scores": scores}).to_string()
        } else if user.contains("previous reply could not be used") {
            // A stubborn model: the repair round gets the same invalid answer.
            json!({"intent": "reweight", "changes": [{"construct": "grouping", "direction": "more"}]}).to_string()
        } else {
            intent_for(&user).to_string()
        };
        ResponseTemplate::new(200).set_body_json(json!({
            "id": "x", "object": "chat.completion", "model": MODEL,
            "choices": [{"index": 0, "message": {"role": "assistant", "content": content}, "finish_reason": "stop"}],
        }))
    }
}

fn chat(db: &Path, llm: &str, extra: &[&str]) -> (bool, String, String) {
    let out = cargo_bin_cmd!("whereto")
        .env_remove("OPENAI_API_KEY")
        .env_remove("OPENAI_BASE_URL")
        .env_remove("WHERETO_LLM")
        .env_remove("WHERETO_LLM_MODEL")
        .env("XDG_CONFIG_HOME", db.parent().expect("dir"))
        .arg("--db")
        .arg(db)
        .args(["chat", "--user", "ann", "--scene", "kitchen", "--llm", llm])
        .args(extra)
        .write_stdin(transcript("kitchen_llm.txt"))
        .output()
        .expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Record the transcript against the pretend model into `file`.
fn record(file: &Path) {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("runtime");
    let server = rt.block_on(MockServer::start());
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(PretendModel)
            .mount(&server),
    );
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let url = format!("{}/v1", server.uri());
    let (ok, out, err) = chat(
        &db,
        &format!("record:{}", file.display()),
        &["--llm-base-url", &url, "--llm-model", MODEL],
    );
    assert!(ok, "recording failed: {err}\n{out}");
}

fn hashes(file: &Path) -> BTreeSet<String> {
    std::fs::read_to_string(file)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter_map(|v| v["hash"].as_str().map(str::to_string))
        .collect()
}

#[test]
fn the_recording_matches_what_whereto_asks_now() {
    let dir = tempfile::tempdir().unwrap();
    let fresh = dir.path().join("fresh.jsonl");
    record(&fresh);
    if std::env::var_os("WHERETO_REGEN_FIXTURES").is_some() {
        std::fs::copy(&fresh, FIXTURE).expect("write fixture");
    }
    assert_eq!(
        hashes(&fresh),
        hashes(Path::new(FIXTURE)),
        "{FIXTURE} is stale (prompt, schema or scene changed): WHERETO_REGEN_FIXTURES=1 cargo test --test chat_llm"
    );
}

#[test]
fn a_recorded_llm_drives_the_conversation() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let (ok, out, err) = chat(&db, &format!("replay:{FIXTURE}"), &[]);
    assert!(ok, "{err}\n{out}");
    // Priors came from the (recorded) model: no fallback notice.
    assert!(!out.contains("Note: the LLM could not be used"), "{out}");
    // "things I grab all the time ... easy reach": habitual, strongly.
    assert!(out.contains("habitual 0.39 → "), "{out}");
    // "the kettle belongs on the island": a pin the model proposed, so it is confirmed first.
    assert!(
        out.contains("Always keep the electric kettle on the kitchen island? (y/n)"),
        "{out}"
    );
    assert!(
        out.contains("Pinned: the electric kettle stays on the kitchen island"),
        "{out}"
    );
    assert!(out.contains("14 a week"), "{out}");
    // The invalid model reply is refused and the rules take over — and say so.
    assert!(
        out.contains("could not be used") && out.contains("Using the built-in rules instead"),
        "{out}"
    );
    assert!(out.contains("semantic 0."), "{out}");
    assert!(out.contains("you asked for it to be here"), "{out}");
    // Stored with the person's words.
    let hist = cargo_bin_cmd!("whereto")
        .arg("--db")
        .arg(&db)
        .args(["profile", "history", "ann"])
        .output()
        .unwrap();
    let hist = String::from_utf8_lossy(&hist.stdout);
    assert!(hist.contains("the kettle belongs on the island"), "{hist}");
    // The LLM priors were cached: a second chat replays no priors request (a miss would fail loudly).
    let (ok, _, err) = chat(&db, &format!("replay:{FIXTURE}"), &[]);
    assert!(ok, "{err}");
}

#[test]
fn when_the_llm_fails_the_chat_says_so_and_plans_on_curated_priors() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    // A recording made for another scene: the priors request misses, loudly.
    let out = cargo_bin_cmd!("whereto")
        .env("XDG_CONFIG_HOME", dir.path())
        .arg("--db")
        .arg(&db)
        .args([
            "chat",
            "--user",
            "ann",
            "--scene",
            "kitchen",
            "--llm",
            "replay:tests/fixtures/kitchen_priors.jsonl",
        ])
        .write_stdin("quit\n")
        .output()
        .expect("runs");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Note: the LLM could not be used") && text.contains("has no recording"),
        "{text}"
    );
    assert!(
        text.contains("planning with the scene's curated priors") && text.contains("Plan (R"),
        "{text}"
    );
}
