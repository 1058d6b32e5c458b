//! Issue 10, the first ten minutes: shell completions, a manual page, documented exit
//! codes, and logs that go to a file (never stdout).

mod common;

use common::whereto;

#[test]
fn completions_and_man_page() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    for shell in ["bash", "zsh", "fish"] {
        let out = whereto(&db).args(["completions", shell]).output().unwrap();
        assert!(out.status.success(), "{shell}");
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            text.contains("questionnaire") && text.contains("whereto"),
            "{shell}"
        );
    }
    let out = whereto(&db).arg("man").output().unwrap();
    assert!(out.status.success());
    let roff = String::from_utf8_lossy(&out.stdout);
    assert!(roff.contains(".TH whereto 1"), "{roff}");
    assert!(!db.exists(), "neither touches the database");
}

#[test]
fn exit_codes_are_documented_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let help = whereto(&db).arg("--help").output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(
        help.contains("Exit status: 0 success") && help.contains("2 usage error"),
        "{help}"
    );
    assert_eq!(
        whereto(&db)
            .arg("--no-such-flag")
            .output()
            .unwrap()
            .status
            .code(),
        Some(2)
    );
    assert_eq!(
        whereto(&db)
            .args(["plan", "--scene", "attic"])
            .output()
            .unwrap()
            .status
            .code(),
        Some(1)
    );
}

#[test]
fn verbose_logs_go_to_the_log_file_and_stderr_not_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let log = dir.path().join("test.log");
    let out = whereto(&db)
        .env("WHERETO_LOG", &log)
        .args(["-vv", "profile", "set-weights", "ana", "1,1,1,1"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        !stdout.contains("DEBUG") && !stdout.contains("logging started"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.contains("logging started"), "{text}");
    // Without -v or RUST_LOG, no log file is written.
    let quiet = dir.path().join("quiet.log");
    let out = whereto(&db)
        .env("WHERETO_LOG", &quiet)
        .env_remove("RUST_LOG")
        .args(["profile", "list"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(!quiet.exists());
}

#[test]
fn scene_show_escapes_c1_and_bidi_characters() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let scene = dir.path().join("s.json");
    let json = r#"{"id": "s", "name": "room\u009b31m\u202eevil", "description": "d\u202ex\u009b2J",
        "objects": [{"id": "mug", "name": "mug\u202e", "size": [0.1,0.1,0.1], "usage": 1, "spatial_prior": [0,0,0.9], "spatial_anchor": "a\u202eb"}],
        "receptacles": [{"id": "shelf", "surfaces": [{"center": [0,0,0.9], "extent": [0.6,0.3]}]}],
        "commonsense": [{"object": "mug", "receptacle": "shelf", "score": 0.5}]}"#;
    std::fs::write(&scene, json).unwrap();
    for json in [true, false] {
        let mut args = vec!["scene", "show", scene.to_str().unwrap()];
        if json {
            args.push("--json");
        }
        let out = whereto(&db).args(&args).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(
            !text.contains('\u{9b}') && !text.contains('\u{202e}'),
            "{text:?}"
        );
        if json {
            let v: serde_json::Value = serde_json::from_str(&text).unwrap();
            assert!(v.to_string().contains("evil"), "{v}");
            assert!(text.contains("\\u202e"), "{text}");
        }
    }
}
