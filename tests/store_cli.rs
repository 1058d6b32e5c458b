//! The store through the binary: concurrency, refusing foreign files, profiles.

mod common;

use assert_cmd::cargo::cargo_bin_cmd;
use common::{P24_ANSWERS, whereto};
use predicates::prelude::*;
use serde_json::{Value, json};
use std::path::Path;
use std::process::{Command, Stdio};

fn stdout_of(c: &mut assert_cmd::Command) -> String {
    String::from_utf8(c.assert().success().get_output().stdout.clone()).unwrap()
}

fn json_of(c: &mut assert_cmd::Command) -> Value {
    serde_json::from_str(&stdout_of(c)).expect("JSON output")
}

fn users(db: &Path) -> Vec<String> {
    stdout_of(whereto(db).args(["profile", "list"]))
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|u| u != "no")
        .collect()
}

#[test]
fn two_processes_write_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("shared.db");
    let bin = assert_cmd::cargo::cargo_bin!("whereto");
    let spawn = |args: &[&str]| {
        Command::new(bin)
            .env_remove("WHERETO_DB")
            .arg("--db")
            .arg(&db)
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    // Several rounds on a fresh database: creation and migration race too.
    let mut children = Vec::new();
    for k in 0..4 {
        let user = format!("u{k}");
        children.push(spawn(&[
            "questionnaire",
            "--user",
            &user,
            "--answers",
            P24_ANSWERS,
        ]));
        children.push(spawn(&[
            "profile",
            "set-weights",
            &format!("w{k}"),
            "1,2,3,4",
        ]));
    }
    children.push(spawn(&["profile", "set-weights", "u0", "1,1,1,1"]));
    for c in children {
        let out = c.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "a concurrent whereto failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert_eq!(users(&db), ["u0", "u1", "u2", "u3", "w0", "w1", "w2", "w3"]);
    let h: Vec<Value> = serde_json::from_str(&stdout_of(
        whereto(&db).args(["profile", "history", "u0", "--json"]),
    ))
    .unwrap();
    assert_eq!(
        h.len(),
        13,
        "u0's 12 answers and its set-weights, whichever came first"
    );
}

#[test]
fn export_import_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.db"), dir.path().join("b.db"));
    whereto(&a)
        .args(["questionnaire", "--user", "p24", "--answers", P24_ANSWERS])
        .assert()
        .success();
    whereto(&a)
        .args([
            "questionnaire",
            "--user",
            "p24",
            "--scene",
            "kitchen",
            "--answers",
            "3,3,3,3,3,3,3,3,3,3,3,4",
        ])
        .assert()
        .success();
    whereto(&a)
        .args(["profile", "set-weights", "p24", "1,1,1,1"])
        .assert()
        .success();
    whereto(&a)
        .args(["profile", "set-weights", "p24", "0,1,0,0"])
        .assert()
        .success();
    whereto(&a)
        .args(["profile", "undo", "p24"])
        .assert()
        .success()
        .stdout(predicate::str::contains("undid"));
    let file = dir.path().join("p24.json");
    whereto(&a)
        .args(["profile", "export", "p24", "--out"])
        .arg(&file)
        .assert()
        .success();
    whereto(&b)
        .args(["profile", "import"])
        .arg(&file)
        .assert()
        .success()
        .stdout(predicate::str::contains("imported profile 'p24'"));

    for scene in [None, Some("kitchen")] {
        let show = |db: &Path| {
            let mut c = whereto(db);
            c.args(["profile", "show", "p24", "--json"]);
            if let Some(s) = scene {
                c.args(["--scene", s]);
            }
            let mut v = json_of(&mut c);
            // The source names an event id, which differs between the databases.
            v["weights_source"] = Value::Null;
            v
        };
        assert_eq!(show(&a), show(&b), "scene {scene:?}");
    }
    let history = |db: &Path| -> Vec<Value> {
        let v = json_of(whereto(db).args(["profile", "history", "p24", "--json"]));
        v.as_array()
            .unwrap()
            .iter()
            .map(|e| {
                json!([
                    e["at"],
                    e["kind"],
                    e["scope"],
                    e["source"],
                    e["words"],
                    e["payload"],
                    e["undoes"].is_null()
                ])
            })
            .collect()
    };
    let (ha, mut hb) = (history(&a), history(&b));
    let marker = hb.pop().unwrap();
    assert_eq!(marker[1], "imported");
    assert_eq!(ha, hb);
    assert_eq!(ha.len(), 12 + 12 + 2 + 1);
    // Importing again refuses to merge; --replace and --as are explicit.
    whereto(&b)
        .args(["profile", "import"])
        .arg(&file)
        .assert()
        .failure()
        .stderr(predicate::str::contains("user 'p24' already exists"));
    whereto(&b)
        .args(["profile", "import", "--replace"])
        .arg(&file)
        .assert()
        .success();
    whereto(&b)
        .args(["profile", "import", "--as", "copy"])
        .arg(&file)
        .assert()
        .success();
    assert_eq!(users(&b), ["copy", "p24"]);
    // Export to stdout is the same document.
    let exported = json_of(whereto(&a).args(["profile", "export", "p24"]));
    assert_eq!(exported["format"], "whereto-profile");
    assert_eq!(exported["version"], 1);
    assert_eq!(exported["answers"]["kitchen"]["commonsense_3"], 4);
}

#[test]
fn minimal_profile_file_imports() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let file = dir.path().join("spatial-dominant.json");
    let doc = json!({"format": "whereto-profile", "version": 1, "user": "spatial-dominant",
        "description": "Table 3, P23",
        "weights": {"spatial": 0.37, "habitual": 0.29, "semantic": 0.17, "commonsense": 0.17}});
    std::fs::write(&file, doc.to_string()).unwrap();
    whereto(&db)
        .args(["profile", "import"])
        .arg(&file)
        .assert()
        .success();
    let st = json_of(whereto(&db).args(["profile", "show", "spatial-dominant", "--json"]));
    assert!((st["weights"]["spatial"].as_f64().unwrap() - 0.37).abs() < 1e-9);
    assert_eq!(
        st["weights_source"].as_str().unwrap().split(' ').next(),
        Some("import")
    );
    assert_eq!(st["complete"], false);
}

#[test]
fn malformed_import_names_the_field_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    whereto(&db)
        .args(["profile", "set-weights", "keep", "1,1,1,1"])
        .assert()
        .success();
    let good_event = json!({"id": 1, "at": "2025-01-01T00:00:00Z", "kind": "answer", "scope": null, "source": "questionnaire",
        "words": null, "payload": {"item": "spatial_1", "value": 4}});
    let base = json!({"format": "whereto-profile", "version": 1, "user": "newbie",
        "weights": {"spatial": 1, "habitual": 1, "semantic": 1, "commonsense": 1}});
    let with = |k: &str, v: Value| {
        let mut d = base.clone();
        d[k] = v;
        d
    };
    let mut bad_event = good_event.clone();
    bad_event["payload"]["value"] = json!(7);
    let cases = vec![
        (
            json!({"format": "something-else", "version": 1, "user": "x"}),
            "format",
        ),
        (with("version", json!(2)), "version"),
        (
            with(
                "weights",
                json!({"spatial": -1, "habitual": 1, "semantic": 1, "commonsense": 1}),
            ),
            "weights.spatial",
        ),
        (
            with(
                "weights",
                json!({"spatial": 0, "habitual": 0, "semantic": 0, "commonsense": 0}),
            ),
            "weights: all weights are zero",
        ),
        (
            with("answers", json!({"general": {"habitual_4": 3}})),
            "answers.general.habitual_4",
        ),
        (
            with("answers", json!({"general": {"habitual_1": "3"}})),
            "answers.general.habitual_1",
        ),
        (
            with("events", json!([good_event, bad_event])),
            "events[1].payload.value",
        ),
        (with("user", json!("")), "user"),
        (with("colour", json!("blue")), "colour: unknown field"),
    ];
    for (k, (doc, field)) in cases.into_iter().enumerate() {
        let file = dir.path().join(format!("bad{k}.json"));
        std::fs::write(&file, doc.to_string()).unwrap();
        whereto(&db)
            .args(["profile", "import"])
            .arg(&file)
            .assert()
            .failure()
            .stderr(
                predicate::str::contains(format!("profile file: {field}"))
                    .and(predicate::str::contains("nothing was imported")),
            );
    }
    let not_json = dir.path().join("garbage.json");
    std::fs::write(&not_json, "{\"format\": ").unwrap();
    whereto(&db)
        .args(["profile", "import"])
        .arg(&not_json)
        .assert()
        .failure()
        .stderr(predicate::str::contains("not valid JSON"));
    assert_eq!(users(&db), ["keep"]);
}

/// Run a command on `path` and check it fails with `message` and leaves the file as it was.
fn refused_untouched(path: &Path, message: &str) {
    let before = std::fs::read(path).unwrap();
    for args in [
        &["profile", "list"][..],
        &[
            "questionnaire",
            "--user",
            "x",
            "--answers",
            "3,3,3,3,3,3,3,3,3,3,3,3",
        ],
    ] {
        whereto(path)
            .args(args)
            .assert()
            .failure()
            .stderr(predicate::str::contains(message));
        assert_eq!(
            std::fs::read(path).unwrap(),
            before,
            "{} was modified",
            path.display()
        );
    }
}

#[test]
fn random_bytes_are_refused_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("random.db");
    let bytes: Vec<u8> = (0..8192u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    std::fs::write(&path, &bytes).unwrap();
    refused_untouched(&path, "is not a whereto database");
    let short = dir.path().join("short.db");
    std::fs::write(&short, b"SQLite format 3\0").unwrap();
    refused_untouched(&short, "is not a whereto database");
}

#[test]
fn foreign_sqlite_is_refused_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("other.db");
    let c = rusqlite::Connection::open(&path).unwrap();
    c.execute_batch("CREATE TABLE recipes (name TEXT); INSERT INTO recipes VALUES ('soup');")
        .unwrap();
    drop(c);
    refused_untouched(&path, "another program");
    let tagged = dir.path().join("tagged.db");
    let c = rusqlite::Connection::open(&tagged).unwrap();
    c.execute_batch("PRAGMA application_id = 42; CREATE TABLE t (x);")
        .unwrap();
    drop(c);
    refused_untouched(&tagged, "application_id 0x2a");
}

#[test]
fn newer_schema_is_refused_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("future.db");
    whereto(&path)
        .args(["profile", "set-weights", "ana", "1,1,1,1"])
        .assert()
        .success();
    let c = rusqlite::Connection::open(&path).unwrap();
    c.pragma_update(None, "user_version", 1000).unwrap();
    drop(c);
    refused_untouched(&path, "newer whereto (schema version 1000");
}

#[test]
fn unknown_user_lists_known_users() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    whereto(&db)
        .args(["profile", "show", "zed"])
        .assert()
        .failure()
        .stderr(predicate::str::contains(
            "no users yet; create one with whereto questionnaire --user NAME",
        ));
    whereto(&db)
        .args(["profile", "set-weights", "bob", "1,1,1,1"])
        .assert()
        .success();
    whereto(&db)
        .args(["profile", "set-weights", "alice", "1,1,1,1"])
        .assert()
        .success();
    for cmd in [
        &["profile", "show", "zed"][..],
        &["profile", "history", "zed"],
        &["profile", "export", "zed"],
        &["profile", "delete", "zed"],
    ] {
        whereto(&db)
            .args(cmd)
            .assert()
            .failure()
            .stderr(predicate::str::contains(
                "unknown user 'zed'; known users: alice, bob",
            ));
    }
}

#[test]
fn bad_weights_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    whereto(&db)
        .args(["profile", "set-weights", "ana", "1,1,1,1"])
        .assert()
        .success();
    let cases = [
        ("-0.5,1,1,1", "negative"),
        ("NaN,1,1,1", "not a number"),
        ("inf,1,1,1", "not a number"),
        ("0,0,0,0", "all weights are zero"),
        ("1,1,1", "expected 4 weights"),
        ("1,a,1,1", "weight 2 ('a') is not a number"),
    ];
    for (w, message) in cases {
        whereto(&db)
            .args(["profile", "set-weights", "ana", w])
            .assert()
            .failure()
            .stderr(predicate::str::contains(message));
    }
    let h = json_of(whereto(&db).args(["profile", "history", "ana", "--json"]));
    assert_eq!(
        h.as_array().unwrap().len(),
        1,
        "refused weights are not recorded"
    );
    whereto(&db)
        .args(["profile", "set-weights", "nobody", "-1,1,1,1"])
        .assert()
        .failure();
    assert_eq!(users(&db), ["ana"], "a refused set-weights creates no user");
}

#[test]
fn set_weights_history_undo_reset_delete() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    whereto(&db)
        .args(["questionnaire", "--user", "ana", "--answers", P24_ANSWERS])
        .assert()
        .success();
    whereto(&db)
        .args([
            "questionnaire",
            "--user",
            "ben",
            "--answers",
            "3,3,3,3,3,3,3,3,3,3,3,3",
        ])
        .assert()
        .success();
    whereto(&db)
        .args(["profile", "set-weights", "ana", "2,0,0,0"])
        .assert()
        .success();
    let st = json_of(whereto(&db).args(["profile", "show", "ana", "--json"]));
    assert_eq!(
        st["weights"],
        json!({"spatial": 1.0, "habitual": 0.0, "semantic": 0.0, "commonsense": 0.0})
    );
    assert!(st["weights_source"].as_str().unwrap().starts_with("manual"));
    let history = stdout_of(whereto(&db).args(["profile", "history", "ana"]));
    assert!(
        history.contains("manual") && history.contains("set weights S 1.000"),
        "{history}"
    );
    assert!(
        history.contains("questionnaire") && history.contains("answered spatial_1 = 4 (Agree)"),
        "{history}"
    );
    whereto(&db)
        .args(["profile", "reset-weights", "ana"])
        .assert()
        .success();
    let st = json_of(whereto(&db).args(["profile", "show", "ana", "--json"]));
    assert_eq!(st["weights_source"], "questionnaire (all rooms)");
    whereto(&db)
        .args(["profile", "undo", "ana"])
        .assert()
        .success()
        .stdout(predicate::str::contains("reset weights"));
    let st = json_of(whereto(&db).args(["profile", "show", "ana", "--json"]));
    assert_eq!(st["weights"]["spatial"], 1.0);
    whereto(&db)
        .args(["profile", "delete", "ana"])
        .assert()
        .success();
    assert_eq!(users(&db), ["ben"]);
    assert_eq!(
        json_of(whereto(&db).args(["profile", "history", "ben", "--json"]))
            .as_array()
            .unwrap()
            .len(),
        12
    );
}

#[test]
fn database_location_from_env_and_xdg() {
    let dir = tempfile::tempdir().unwrap();
    let env_db = dir.path().join("env.db");
    cargo_bin_cmd!("whereto")
        .env("WHERETO_DB", &env_db)
        .args(["profile", "set-weights", "ana", "1,1,1,1"])
        .assert()
        .success();
    assert!(env_db.exists());
    let xdg = dir.path().join("xdg");
    cargo_bin_cmd!("whereto")
        .env_remove("WHERETO_DB")
        .env("XDG_DATA_HOME", &xdg)
        .args(["profile", "set-weights", "ana", "1,1,1,1"])
        .assert()
        .success();
    assert!(xdg.join("whereto").join("whereto.db").exists());
}
