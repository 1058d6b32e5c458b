//! Issue 10 (hardening), the store and profile side: huge weights, damaged events,
//! terminal escapes in imported profiles, `profile export --out`, unusual database
//! files, a damaged database, and long ids in messages.

mod common;

use common::{new_user, whereto};
use serde_json::{Value, json};
use std::path::Path;

fn output(db: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = whereto(db).args(args).output().expect("runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn is_root() -> bool {
    // SAFETY: geteuid has no preconditions.
    unsafe { libc::geteuid() == 0 }
}

#[test]
fn huge_weights_normalise_instead_of_turning_into_zeros() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let (code, out, err) = output(
        &db,
        &["profile", "set-weights", "zed", "1e308,1e308,1e308,1e308"],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("S 0.250  H 0.250  Se 0.250  C 0.250"), "{out}");
    for args in [
        vec!["profile", "list"],
        vec!["profile", "show", "zed"],
        vec!["profile", "export", "zed"],
        vec!["profile", "undo", "zed"],
    ] {
        let (code, _, err) = output(&db, &args);
        assert_eq!(code, Some(0), "{args:?}: {err}");
    }
    // plan --weights with two huge weights plans with them, not with zeros.
    let (code, out, err) = output(
        &db,
        &[
            "plan",
            "--scene",
            "kitchen",
            "--weights",
            "1e308,1e308,1,1",
            "--json",
            "--iterations",
            "50",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let w = &v["weights"];
    assert!((w["spatial"].as_f64().unwrap() - 0.5).abs() < 1e-9, "{w}");
    assert!(
        v["reward"].as_f64().unwrap() > 0.1,
        "R is not zero: {}",
        v["reward"]
    );
    // A number that is infinite after parsing is refused, printed short.
    let (code, _, err) = output(&db, &["profile", "set-weights", "zed", "1e309,1,1,1"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("not a number"), "{err}");
    let (code, _, err) = output(&db, &["profile", "set-weights", "zed", "-1e308,1,1,1"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("-1e308") && err.len() < 200, "{err}");
}

#[test]
fn huge_weights_in_an_imported_profile_normalise() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let file = dir.path().join("p.json");
    let w = json!({"spatial": 1e308, "habitual": 1e308, "semantic": 1e308, "commonsense": 1e308});
    std::fs::write(
        &file,
        json!({"format": "whereto-profile", "version": 1, "user": "zed", "weights": w}).to_string(),
    )
    .unwrap();
    let (code, out, err) = output(&db, &["profile", "import", file.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("S 0.250"), "{out}");
    let (code, _, err) = output(&db, &["profile", "show", "zed"]);
    assert_eq!(code, Some(0), "{err}");
}

/// Put a raw event row into the database, as a damaged or hand-edited file would have.
fn insert_raw_event(db: &Path, user: &str, kind: &str, payload: &str) -> i64 {
    let c = rusqlite::Connection::open(db).unwrap();
    let uid: i64 = c
        .query_row("SELECT id FROM users WHERE name = ?1", [user], |r| r.get(0))
        .unwrap();
    c.execute(
        "INSERT INTO events (user_id, at, kind, scope, source, words, payload, undoes) VALUES (?1, '2025-01-01T00:00:00.000Z', ?2, NULL, 'manual', NULL, ?3, NULL)",
        rusqlite::params![uid, kind, payload],
    )
    .unwrap();
    c.last_insert_rowid()
}

#[test]
fn a_damaged_event_is_skipped_with_a_warning_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ana");
    let zeros = r#"{"weights":{"spatial":0,"habitual":0,"semantic":0,"commonsense":0}}"#;
    let bad = insert_raw_event(&db, "ana", "weights_set", zeros);
    let (code, _, err) = output(&db, &["profile", "set-weights", "ana", "1,2,3,4"]);
    assert_eq!(code, Some(0), "{err}");
    let named = format!("event {bad} ");
    for args in [
        vec!["profile", "list"],
        vec!["profile", "show", "ana"],
        vec!["profile", "history", "ana"],
        vec!["profile", "export", "ana"],
        vec![
            "plan",
            "--scene",
            "kitchen",
            "--user",
            "ana",
            "--iterations",
            "50",
        ],
    ] {
        let (code, _, err) = output(&db, &args);
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(
            err.contains(&named) && err.contains("skipped"),
            "{args:?}: {err}"
        );
    }
    // The export imports again (the damaged event is left out).
    let (_, exported, _) = output(&db, &["profile", "export", "ana"]);
    let file = dir.path().join("ana.json");
    std::fs::write(&file, &exported).unwrap();
    let (code, _, err) = output(
        &db,
        &["profile", "import", file.to_str().unwrap(), "--as", "ana2"],
    );
    assert_eq!(code, Some(0), "{err}");
    // Undo goes past it: first the weights just set, then the questionnaire's last answer.
    let (code, out, err) = output(&db, &["profile", "undo", "ana"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("set weights"), "{out}");
    let (code, out, _) = output(&db, &["profile", "undo", "ana"]);
    assert_eq!(code, Some(0));
    assert!(out.contains("answered"), "{out}");
    // The row is still there, untouched.
    let c = rusqlite::Connection::open(&db).unwrap();
    let payload: String = c
        .query_row("SELECT payload FROM events WHERE id = ?1", [bad], |r| {
            r.get(0)
        })
        .unwrap();
    assert_eq!(payload, zeros);
}

#[test]
fn control_characters_are_refused_on_import_and_never_printed() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let file = dir.path().join("p.json");
    let esc = "\u{1b}]0;pwned\u{7}\u{1b}[2J";
    let event = |kind: &str, scope: Value, payload: Value| json!({"at": "2025-01-01T00:00:00Z", "kind": kind, "scope": scope, "source": "manual", "payload": payload});
    let base = |events: Vec<Value>| json!({"format": "whereto-profile", "version": 1, "user": "eve", "events": events});
    let w = json!({"weights": {"spatial": 1, "habitual": 1, "semantic": 1, "commonsense": 1}});
    let cases = [
        (
            base(vec![event(
                "weights_set",
                json!(format!("kitchen{esc}")),
                w.clone(),
            )]),
            "scope",
        ),
        (
            base(vec![event(
                "pin",
                Value::Null,
                json!({"object": format!("mug{esc}"), "receptacle": "shelf"}),
            )]),
            "payload.object",
        ),
        (
            base(vec![event(
                "ban",
                Value::Null,
                json!({"object": "mug", "receptacle": format!("x\u{202e}y")}),
            )]),
            "payload.receptacle",
        ),
    ];
    for (profile, field) in cases {
        std::fs::write(&file, profile.to_string()).unwrap();
        let (code, _, err) = output(&db, &["profile", "import", file.to_str().unwrap()]);
        assert_eq!(code, Some(1), "{profile}");
        assert!(err.contains(field), "{field}: {err}");
        assert!(
            !err.contains('\u{1b}') && !err.contains('\u{202e}'),
            "{err:?}"
        );
    }
    // Words and a description may hold anything, but are never printed raw.
    let mut ok = base(vec![event("weights_set", Value::Null, w)]);
    ok["description"] = json!(format!("desc{esc}"));
    ok["events"][0]["words"] = json!(format!("words{esc}\u{9b}31m\u{202e}"));
    std::fs::write(&file, ok.to_string()).unwrap();
    let (code, _, err) = output(&db, &["profile", "import", file.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    for args in [
        vec!["profile", "history", "eve"],
        vec!["profile", "show", "eve"],
        vec!["profile", "list"],
        vec!["profile", "history", "eve", "--json"],
        vec![
            "plan",
            "--scene",
            "kitchen",
            "--user",
            "eve",
            "--iterations",
            "50",
        ],
    ] {
        let (code, out, err) = output(&db, &args);
        assert_eq!(code, Some(0), "{args:?}: {err}");
        for c in ['\u{1b}', '\u{7}', '\u{9b}', '\u{202e}'] {
            assert!(
                !out.contains(c) && !err.contains(c),
                "{args:?} printed {c:?}: {out:?}"
            );
        }
    }
}

#[test]
fn export_out_is_safe() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ana");
    // A planted PATH.tmp symlink is never followed.
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    let out = dir.path().join("ana.json");
    std::os::unix::fs::symlink(&victim, dir.path().join("ana.json.tmp")).unwrap();
    let (code, _, err) = output(
        &db,
        &["profile", "export", "ana", "--out", out.to_str().unwrap()],
    );
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["user"], "ana");
    // Replacing a regular file works; a symlink, a FIFO or a directory is refused.
    let (code, _, _) = output(
        &db,
        &["profile", "export", "ana", "--out", out.to_str().unwrap()],
    );
    assert_eq!(code, Some(0));
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink(&victim, &link).unwrap();
    let fifo = dir.path().join("fifo");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path in our own temp dir.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    for (target, why) in [
        (&link, "symbolic link"),
        (&fifo, "FIFO"),
        (&dir.path().to_path_buf(), "directory"),
    ] {
        let (code, _, err) = output(
            &db,
            &[
                "profile",
                "export",
                "ana",
                "--out",
                target.to_str().unwrap(),
            ],
        );
        assert_eq!(code, Some(1), "{why}");
        assert!(err.contains(why), "{why}: {err}");
    }
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    // `--out -` is stdout.
    let (code, stdout, _) = output(&db, &["profile", "export", "ana", "--out", "-"]);
    assert_eq!(code, Some(0));
    assert!(stdout.contains("\"whereto-profile\""), "{stdout}");
    assert!(!dir.path().join("-").exists());
}

#[test]
fn import_refuses_what_is_not_a_regular_file() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let fifo = dir.path().join("fifo");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path in our own temp dir.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let link = dir.path().join("zero");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    for p in [Path::new("/dev/zero"), fifo.as_path(), link.as_path()] {
        let (code, _, err) = output(&db, &["profile", "import", p.to_str().unwrap()]);
        assert_eq!(code, Some(1), "{}", p.display());
        assert!(err.contains("not a regular file"), "{}: {err}", p.display());
    }
}

#[test]
fn database_errors_name_the_cause() {
    let dir = tempfile::tempdir().unwrap();
    // A device is not a database file.
    let (code, _, err) = output(Path::new("/dev/null"), &["profile", "list"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("character device"), "{err}");
    let (code, _, err) = output(
        Path::new("/dev/null"),
        &["profile", "set-weights", "a", "1,1,1,1"],
    );
    assert_eq!(code, Some(1));
    assert!(
        err.contains("character device") && !err.contains("migration"),
        "{err}"
    );
    // user_version = -1 in a whereto database: an invalid schema, not a migration error.
    let db = dir.path().join("w.db");
    new_user(&db, "ana");
    rusqlite::Connection::open(&db)
        .unwrap()
        .pragma_update(None, "user_version", -1)
        .unwrap();
    let before = std::fs::read(&db).unwrap();
    let (code, _, err) = output(&db, &["profile", "set-weights", "ana", "1,1,1,1"]);
    assert_eq!(code, Some(1));
    assert!(err.contains("invalid schema version -1"), "{err}");
    assert_eq!(std::fs::read(&db).unwrap(), before);
    // A new database where none can be created names the directory.
    if is_root() {
        eprintln!("SKIPPED (part): permission checks, because the tests run as root");
        return;
    }
    use std::os::unix::fs::PermissionsExt;
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    new_user(&ro.join("w.db"), "ana");
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    let (code, _, err) = output(
        &ro.join("new.db"),
        &["profile", "set-weights", "a", "1,1,1,1"],
    );
    assert_eq!(code, Some(1));
    assert!(err.contains("not writable"), "{err}");
    // Reading works in a read-only directory and on a read-only file.
    let (code, out, err) = output(&ro.join("w.db"), &["profile", "list"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("ana"), "{out}");
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
    std::fs::set_permissions(ro.join("w.db"), std::fs::Permissions::from_mode(0o444)).unwrap();
    let (code, _, err) = output(&ro.join("w.db"), &["profile", "show", "ana"]);
    assert_eq!(code, Some(0), "{err}");
    let (code, _, err) = output(
        &ro.join("w.db"),
        &[
            "plan",
            "--scene",
            "kitchen",
            "--user",
            "ana",
            "--iterations",
            "50",
        ],
    );
    assert_eq!(code, Some(0), "{err}");
    let (code, _, err) = output(
        &ro.join("w.db"),
        &["profile", "set-weights", "ana", "1,1,1,1"],
    );
    assert_eq!(code, Some(1));
    assert!(err.contains("read-only"), "{err}");
}

#[test]
fn read_only_commands_create_no_database() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("none.db");
    let (code, out, err) = output(&db, &["profile", "list"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("no users yet"), "{out}");
    assert!(!db.exists());
}

#[test]
fn a_damaged_database_is_refused_for_writing_and_left_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ana");
    for k in 0..30 {
        let (code, _, err) = output(
            &db,
            &["profile", "set-weights", &format!("user{k}"), "1,2,3,4"],
        );
        assert_eq!(code, Some(0), "{err}");
    }
    assert!(
        !dir.path().join("w.db-wal").exists()
            || std::fs::metadata(dir.path().join("w.db-wal"))
                .unwrap()
                .len()
                == 0
    );
    // Damage one B-tree page (not the header page).
    let mut bytes = std::fs::read(&db).unwrap();
    let page = u16::from_be_bytes([bytes[16], bytes[17]]) as usize;
    let page = if page == 1 { 65536 } else { page };
    assert!(bytes.len() >= 3 * page, "{} bytes", bytes.len());
    for b in &mut bytes[page + 8..2 * page] {
        *b = 0xA5;
    }
    std::fs::write(&db, &bytes).unwrap();
    let (code, _, err) = output(
        &db,
        &[
            "questionnaire",
            "--user",
            "bob",
            "--answers",
            "3,3,3,3,3,3,3,3,3,3,3,3",
        ],
    );
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("damaged") && err.contains("left untouched"),
        "{err}"
    );
    assert_eq!(std::fs::read(&db).unwrap(), bytes, "the file is unchanged");
}

#[test]
fn long_ids_are_cut_in_messages() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ana");
    let long = "x".repeat(100_000);
    for args in [
        vec!["profile", "show", long.as_str()],
        vec!["profile", "set-weights", long.as_str(), "1,1,1,1"],
        vec!["profile", "set-weights", "ana", &format!("1,{long},1,1")],
        vec!["questionnaire", "--user", "ana", "--scene", long.as_str()],
        vec!["explain", "--scene", "kitchen", "--object", long.as_str()],
    ] {
        let (code, _, err) = output(&db, &args);
        assert_ne!(code, Some(0), "{}", &err[..err.len().min(200)]);
        assert!(err.len() < 2000, "{} bytes: {}…", err.len(), &err[..200]);
    }
}
