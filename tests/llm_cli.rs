//! `whereto priors` through the binary: JSON shape, --write, replay miss, fallback exit,
//! and secrets never printed.

mod common;

use assert_cmd::Command;
use common::llm::*;
use predicates::prelude::*;
use serde_json::Value;
use wiremock::matchers::method;
use wiremock::{Mock, ResponseTemplate};

const FIXTURE: &str = "tests/fixtures/kitchen_priors.jsonl";
const SCENE: &str = "tests/fixtures/kitchen_scene.json";

/// The binary with a clean LLM environment (no user config, no keys).
fn whereto(config_home: &std::path::Path) -> Command {
    let mut c = whereto_without_llm_env();
    c.env("XDG_CONFIG_HOME", config_home);
    // A fresh database (and so a fresh LLM cache) per test.
    c.env("WHERETO_DB", config_home.join("whereto.db"));
    c.env("XDG_DATA_HOME", config_home);
    c
}

#[test]
fn priors_json_from_a_replay() {
    let home = tempfile::tempdir().unwrap();
    let out = whereto(home.path())
        .args([
            "priors",
            "--scene",
            SCENE,
            "--llm",
            &format!("replay:{FIXTURE}"),
            "--json",
        ])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["scene"], "kitchen");
    assert_eq!(v["model"], "fixture-model");
    assert_eq!(v["source"], "llm");
    assert_eq!(v["provenance"], "llm:fixture-model");
    let cs = v["commonsense"].as_array().unwrap();
    assert_eq!(cs.len(), 90);
    for e in cs {
        assert!(e["object"].is_string() && e["receptacle"].is_string());
        let s = e["score"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&s));
    }
    let apples = cs
        .iter()
        .find(|e| e["object"] == "apples" && e["receptacle"] == "fridge_interior")
        .unwrap();
    assert_eq!(apples["score"], 0.8);
    assert_eq!(apples["origin"], "llm");
}

#[test]
fn priors_table_shows_curated_beside_derived() {
    let home = tempfile::tempdir().unwrap();
    whereto(home.path())
        .args([
            "priors",
            "--scene",
            SCENE,
            "--llm",
            &format!("replay:{FIXTURE}"),
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "source: llm (fixture-model at replay:",
        ))
        .stdout(predicate::str::contains("curated  derived"))
        .stdout(
            predicate::str::is_match(r"apples\s+fridge_interior\s+0\.50\s+0\.80\s+\+0\.30\s+llm")
                .unwrap(),
        )
        .stdout(predicate::str::contains(
            "90 of 90 pairs from the model; 1 LLM call(s) made",
        ));
}

#[test]
fn priors_write_gives_a_loadable_scene_with_llm_provenance() {
    let home = tempfile::tempdir().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("kitchen_llm.json");
    whereto(home.path())
        .args([
            "priors",
            "--scene",
            SCENE,
            "--llm",
            &format!("replay:{FIXTURE}"),
            "--write",
        ])
        .arg(&file)
        .assert()
        .success()
        .stderr(predicate::str::contains("provenance llm:fixture-model"));
    let scene = whereto::scenes::scene_file(&file).unwrap();
    assert_eq!(scene.provenance["commonsense"], "llm:fixture-model");
    let (i, j) = (
        scene.object_index("apples").unwrap(),
        scene.receptacle_index("fridge_interior").unwrap(),
    );
    assert_eq!(scene.commonsense_score(i, j), 0.8);
}

#[test]
fn a_replay_miss_exits_non_zero_after_showing_the_curated_priors() {
    let home = tempfile::tempdir().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("never.json");
    let assert = whereto(home.path())
        .args([
            "priors",
            "--scene",
            "kitchen",
            "--llm",
            &format!("replay:{FIXTURE}"),
            "--llm-model",
            "other",
            "--json",
            "--write",
        ])
        .arg(&file)
        .assert()
        .failure()
        .stderr(predicate::str::contains(format!(
            "replay {FIXTURE} has no recording for request"
        )))
        .stderr(predicate::str::contains(
            "the priors shown are the curated priors",
        ));
    let v: Value = serde_json::from_slice(&assert.get_output().stdout).unwrap();
    assert_eq!(v["source"], "curated");
    assert!(v["error"].as_str().unwrap().contains("has no recording"));
    assert!(!file.exists(), "nothing is written when the LLM failed");
}

#[test]
fn the_key_is_never_printed() {
    let home = tempfile::tempdir().unwrap();
    let (rt, server) = server();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(401).set_body_string(
                "{\"error\":{\"message\":\"Incorrect API key provided: sk-sec***cret\"}}",
            ))
            .expect(1)
            .mount(&server),
    );
    let secret = "sk-secret-0123456789";
    let a = whereto(home.path())
        .env("OPENAI_API_KEY", secret)
        .env("WHERETO_LLM_MODEL", "cli-401")
        .args([
            "priors",
            "--scene",
            "kitchen",
            "--llm",
            "openai",
            "--llm-base-url",
            &format!("{}/v1", server.uri()),
        ])
        .assert()
        .failure()
        .stderr(predicate::str::contains("HTTP 401 Unauthorized"))
        .stderr(predicate::str::contains("check OPENAI_API_KEY"));
    let o = a.get_output();
    let all = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!all.contains(secret), "{all}");
    // The request did carry it, as a bearer token.
    let reqs = rt.block_on(server.received_requests()).unwrap();
    assert_eq!(
        reqs[0]
            .headers
            .get("authorization")
            .unwrap()
            .to_str()
            .unwrap(),
        format!("Bearer {secret}")
    );
    // Help never shows env values.
    whereto(home.path())
        .env("OPENAI_API_KEY", secret)
        .env("WHERETO_LLM_MODEL", "model-from-env-xyz")
        .args(["priors", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains(secret).not())
        .stdout(predicate::str::contains("model-from-env-xyz").not());
}

#[test]
fn a_config_file_key_that_others_can_read_is_warned_about() {
    let home = tempfile::tempdir().unwrap();
    let cfg_dir = home.path().join("whereto");
    std::fs::create_dir_all(&cfg_dir).unwrap();
    let cfg = cfg_dir.join("config.toml");
    std::fs::write(&cfg, "api_key = \"sk-from-file-777\"\n").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&cfg, std::fs::Permissions::from_mode(0o644)).unwrap();
    }
    let a = whereto(home.path())
        .args([
            "priors",
            "--scene",
            SCENE,
            "--llm",
            &format!("replay:{FIXTURE}"),
        ])
        .assert()
        .success();
    let err = String::from_utf8_lossy(&a.get_output().stderr).to_string();
    #[cfg(unix)]
    assert!(err.contains("readable by other users"), "{err}");
    assert!(!err.contains("sk-from-file-777"), "{err}");
}

#[test]
fn off_by_default_shows_the_curated_priors() {
    let home = tempfile::tempdir().unwrap();
    whereto(home.path())
        .args(["priors", "--scene", "kitchen", "--json"])
        .assert()
        .success()
        .stdout(predicate::str::contains("\"source\": \"curated\""))
        .stderr(predicate::str::contains("the LLM is off"));
}

#[test]
fn a_bad_llm_value_is_a_usage_error() {
    let home = tempfile::tempdir().unwrap();
    whereto(home.path())
        .args(["priors", "--scene", "kitchen", "--llm", "gpt5"])
        .assert()
        .failure()
        .stderr(predicate::str::contains(
            "expected openai, ollama, replay:FILE, record:FILE or off",
        ));
}

#[test]
fn a_failed_llm_is_reported_once_before_the_marked_fallback() {
    let home = tempfile::tempdir().unwrap();
    let out = whereto(home.path())
        .args([
            "priors",
            "--scene",
            "kitchen",
            "--llm",
            "openai",
            "--llm-base-url",
            "http://127.0.0.1:9/v1",
            "--llm-retries",
            "0",
            "--llm-connect-timeout",
            "2",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(err.matches("could not connect").count(), 1, "{err}");
    assert_eq!(err.matches("error:").count(), 1, "{err}");
    assert!(
        err.contains("fallback: the priors shown are the curated priors"),
        "{err}"
    );
    assert!(stdout.contains("FALLBACK, the LLM failed"), "{stdout}");
}
