//! A real OpenAI-compatible server (set up by `.ci/real_llm.sh`: llama-cpp-python serving
//! SmolLM2-135M). Every test is `#[ignore]`d, so a plain `cargo test` reports them as
//! ignored; `.ci/run` runs them with `--ignored` against the server
//! (`WHERETO_REAL_LLM_URL`), and without the variable they fail saying so. The 135M model has no commonsense to speak of, so this checks shape,
//! validity, range and the fallbacks — not the quality of the answers.

use assert_cmd::Command;
use serde_json::{Value, json};
use std::time::Duration;
use whereto::llm::{FormatMode, HttpBackend, LlmConfig, LlmError, Problem, json_request};

fn server() -> Option<(String, String)> {
    let url = std::env::var("WHERETO_REAL_LLM_URL")
        .ok()
        .filter(|u| !u.is_empty());
    // These tests are #[ignore]d (cargo test lists them as ignored); run on purpose
    // with --ignored, they need the server and say so instead of passing silently.
    let Some(url) = url else {
        panic!(
            "WHERETO_REAL_LLM_URL is not set: this test needs a real server (bash .ci/real_llm.sh run cargo test --test llm_real -- --ignored)"
        );
    };
    let model = std::env::var("WHERETO_REAL_LLM_MODEL").unwrap_or_else(|_| "smollm2".into());
    Some((url, model))
}

#[test]
#[ignore = "needs WHERETO_REAL_LLM_URL; .ci/run runs it"]
fn priors_against_a_real_local_model() {
    let Some((url, model)) = server() else { return };
    let home = tempfile::tempdir().unwrap();
    let out = Command::cargo_bin("whereto")
        .unwrap()
        .env_remove("OPENAI_API_KEY")
        .env_remove("WHERETO_CONFIG")
        .env("XDG_CONFIG_HOME", home.path())
        .env("WHERETO_DB", home.path().join("whereto.db"))
        .args([
            "priors",
            "--scene",
            "kitchen",
            "--llm",
            "openai",
            "--llm-base-url",
            &url,
            "--llm-model",
            &model,
        ])
        .args([
            "--llm-timeout",
            "900",
            "--llm-retries",
            "1",
            "--llm-max-tokens",
            "768",
            "--json",
        ])
        .timeout(Duration::from_secs(1500))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    eprintln!("--- whereto priors stderr ---\n{stderr}");
    let v: Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("priors printed no JSON ({e}); stderr:\n{stderr}"));
    let scene = whereto::scenes::load_scene("kitchen").unwrap();
    let cs = v["commonsense"].as_array().expect("a commonsense array");
    assert_eq!(cs.len(), scene.n_objects() * scene.n_receptacles());
    for e in cs {
        assert!(scene.object_index(e["object"].as_str().unwrap()).is_some());
        assert!(
            scene
                .receptacle_index(e["receptacle"].as_str().unwrap())
                .is_some()
        );
        let s = e["score"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&s), "{e}");
    }
    let from_llm: Vec<&Value> = cs.iter().filter(|e| e["origin"] == "llm").collect();
    eprintln!(
        "--- real model: source {} mode {} calls {} pairs from the model {} of {} ---",
        v["source"],
        v["mode"],
        v["llm_calls"],
        from_llm.len(),
        cs.len()
    );
    for e in from_llm.iter().take(12) {
        eprintln!("  {} → {}: {}", e["object"], e["receptacle"], e["score"]);
    }
    match v["source"].as_str() {
        Some("llm") => {
            assert!(out.status.success(), "{stderr}");
            // llama-cpp-python refuses json_schema with HTTP 500: the fallback must show.
            assert_ne!(v["mode"], "json_schema", "{v}");
            assert!(
                stderr.contains("refused response_format json_schema"),
                "{stderr}"
            );
            assert!(!from_llm.is_empty());
        }
        Some("curated") => {
            // The model's answer could not be used: planning would go on with the curated
            // priors, and the person is told why, naming the server.
            assert!(!out.status.success());
            let e = v["error"].as_str().expect("an error when falling back");
            assert!(e.contains(&url), "{e}");
            // llama-cpp-python refused json_schema; the answer came in json_object mode.
            assert!(e.contains("(json_object)"), "{e}");
            assert!(
                stderr.contains("the priors shown are the curated priors"),
                "{stderr}"
            );
        }
        other => panic!("unexpected source {other:?}: {v}"),
    }
}

#[test]
#[ignore = "needs WHERETO_REAL_LLM_URL; .ci/run runs it"]
fn an_intent_parse_against_a_real_local_model() {
    let Some((url, model)) = server() else { return };
    let mut cfg = LlmConfig::new(&url, &model);
    cfg.read_timeout = Duration::from_secs(600);
    cfg.max_retries = 1;
    let backend = HttpBackend::new(cfg).unwrap();
    let schema = json!({
        "type": "object",
        "properties": {
            "action": {"type": "string", "enum": ["move", "reweight", "explain", "other"]},
            "object": {"type": "string"},
            "receptacle": {"type": "string"}
        },
        "required": ["action", "object", "receptacle"],
        "additionalProperties": false
    });
    let validate = |v: &Value| -> Result<Value, String> {
        let action = v
            .get("action")
            .and_then(Value::as_str)
            .ok_or("\"action\" must be a string")?;
        if !["move", "reweight", "explain", "other"].contains(&action) {
            return Err(format!(
                "\"action\" must be one of move, reweight, explain, other (got {action:?})"
            ));
        }
        for k in ["object", "receptacle"] {
            v.get(k)
                .and_then(Value::as_str)
                .ok_or(format!("\"{k}\" must be a string"))?;
        }
        Ok(v.clone())
    };
    let result = json_request(
        &backend,
        "You turn a person's request about where things go in a kitchen into JSON: action, object, receptacle.",
        "Please put the apples in the fridge.",
        "intent",
        &schema,
        validate,
    );
    // Whatever the model said, the server refused json_schema and accepted json_object.
    assert_eq!(
        whereto::llm::json::remembered_mode(&url, &model),
        Some(FormatMode::JsonObject),
        "{result:?}"
    );
    match result {
        Ok((v, warnings, meta)) => {
            eprintln!(
                "--- intent: {v} (mode {}, attempts {}, warnings {warnings:?}) ---",
                meta.mode_used, meta.attempts
            );
            assert_ne!(
                meta.mode_used,
                FormatMode::JsonSchema,
                "llama-cpp-python refuses json_schema"
            );
            assert!(
                warnings
                    .iter()
                    .any(|w| w.contains("refused response_format json_schema")),
                "{warnings:?}"
            );
        }
        Err(e) => {
            eprintln!("--- intent failed cleanly: {e} ---");
            assert!(e.to_string().contains(&url), "{e}");
            assert!(
                matches!(
                    &e,
                    LlmError::Server {
                        problem: Problem::Invalid { .. },
                        ..
                    }
                ),
                "only an unusable answer is acceptable here, not a transport failure: {e:?}"
            );
        }
    }
}
