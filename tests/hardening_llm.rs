//! Issue 10 (hardening), the LLM side: a slow-drip server, a huge reply, secrets in the
//! base URL and in error bodies, zero timeouts, and files that are not regular files.

mod common;

use assert_cmd::Command;
use common::llm::*;
use std::time::{Duration, Instant};
use whereto::llm::{ChatBackend, ChatMessage, ChatRequest, HttpBackend, LlmError, Problem};
use wiremock::matchers::method;
use wiremock::{Mock, ResponseTemplate};

/// The binary with a clean LLM environment and a fresh database under `home`.
fn whereto(home: &std::path::Path) -> Command {
    let mut c = whereto_without_llm_env();
    c.env("XDG_CONFIG_HOME", home);
    c.env("WHERETO_DB", home.join("whereto.db"));
    c.env("XDG_DATA_HOME", home);
    c.env("XDG_STATE_HOME", home);
    c
}

fn request() -> ChatRequest {
    ChatRequest {
        model: "m".into(),
        messages: vec![ChatMessage::user("hi")],
        response_format: None,
    }
}

#[test]
fn a_slow_drip_server_cannot_hold_the_client() {
    let url = drip_server(Duration::from_millis(200));
    let home = tempfile::tempdir().unwrap();
    let started = Instant::now();
    let out = whereto(home.path())
        .args([
            "priors",
            "--scene",
            "kitchen",
            "--llm",
            "openai",
            "--llm-base-url",
            &url,
            "--llm-timeout",
            "2",
            "--llm-connect-timeout",
            "1",
            "--llm-retries",
            "0",
        ])
        .timeout(Duration::from_secs(60))
        .output()
        .unwrap();
    let took = started.elapsed();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no reply within 2 s"), "{err}");
    // Two attempts (one retry after a timeout) of at most connect + read = 3 s each.
    assert!(took < Duration::from_secs(15), "took {took:?}");
}

#[test]
fn a_huge_reply_is_refused_without_reading_it_all() {
    let (rt, server) = server();
    let body = "x".repeat(9 * 1024 * 1024);
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(200).set_body_string(body))
            .mount(&server),
    );
    let b = backend(&server, "huge-reply");
    let e = b.chat(&request()).unwrap_err();
    assert!(
        matches!(e.problem(), Some(Problem::BadReply { detail }) if detail.contains("larger than 8 MiB")),
        "{e}"
    );
}

#[test]
fn secrets_in_the_url_and_error_bodies_are_redacted() {
    let key = "sk-test-very-secret-123";
    let (_rt, server, url) = echoing_server(key);
    let home = tempfile::tempdir().unwrap();
    for json in [false, true] {
        let mut cmd = whereto(home.path());
        cmd.env("OPENAI_API_KEY", key).args([
            "priors",
            "--scene",
            "kitchen",
            "--llm",
            "openai",
            "--llm-base-url",
            &url,
        ]);
        if json {
            cmd.arg("--json");
        }
        let out = cmd.output().unwrap();
        assert_eq!(out.status.code(), Some(1));
        let all = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        for secret in [key, "pa55word", "qs-secret-777"] {
            assert!(!all.contains(secret), "{secret} leaked: {all}");
        }
        assert!(all.contains("[redacted]"), "{all}");
        assert!(all.contains("HTTP 401"), "{all}");
    }
    // The backend's own name for the server (cache keys, recordings) is redacted too.
    let mut c = config(&server, "redacted-url");
    c.base_url = url.clone();
    let b = HttpBackend::new(c).unwrap();
    assert!(!b.base_url().contains("pa55word") && !b.base_url().contains("qs-secret"));
    assert!(!format!("{b:?}").contains("pa55word"));
}

#[test]
fn a_successful_reply_caches_under_the_redacted_url() {
    let (rt, server) = server();
    let scene = kitchen();
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(
                ResponseTemplate::new(200)
                    .set_body_json(completion(&full_reply(&scene).to_string())),
            )
            .mount(&server),
    );
    let url = server.uri().replace("http://", "http://ann:pa55word@") + "/v1";
    let home = tempfile::tempdir().unwrap();
    let out = whereto(home.path())
        .args([
            "priors",
            "--scene",
            "kitchen",
            "--llm",
            "openai",
            "--llm-base-url",
            &url,
            "--llm-model",
            "cache-redact",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let c = rusqlite::Connection::open(home.path().join("whereto.db")).unwrap();
    let rows: Vec<String> = c
        .prepare("SELECT base_url || request || reply FROM llm_cache")
        .unwrap()
        .query_map([], |r| r.get(0))
        .unwrap()
        .map(Result::unwrap)
        .collect();
    assert!(!rows.is_empty());
    for r in rows {
        assert!(!r.contains("pa55word"), "{r}");
    }
}

#[test]
fn a_zero_timeout_is_refused() {
    let home = tempfile::tempdir().unwrap();
    let out = whereto(home.path())
        .args([
            "priors",
            "--scene",
            "kitchen",
            "--llm",
            "ollama",
            "--llm-timeout",
            "0",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("at least 1 second"), "{err}");
}

#[test]
fn replay_and_config_files_must_be_regular_files() {
    let home = tempfile::tempdir().unwrap();
    let fifo = home.path().join("fifo");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path in our own temp dir.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let link = home.path().join("zero");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    for p in ["/dev/zero", fifo.to_str().unwrap(), link.to_str().unwrap()] {
        for args in [
            vec![
                "priors",
                "--scene",
                "kitchen",
                "--llm",
                &format!("replay:{p}"),
            ],
            vec!["priors", "--scene", "kitchen", "--llm-config", p],
        ] {
            let out = whereto(home.path())
                .args(&args)
                .timeout(Duration::from_secs(30))
                .output()
                .unwrap();
            assert_eq!(out.status.code(), Some(1), "{args:?}");
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(err.contains("not a regular file"), "{args:?}: {err}");
        }
    }
    // A recording is never appended to a device or through a symlink.
    let out = whereto(home.path())
        .args([
            "priors",
            "--scene",
            "kitchen",
            "--llm",
            &format!("record:{}", link.display()),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a regular file"));
    let _ = LlmError::Config(String::new());
}
