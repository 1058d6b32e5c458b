//! `whereto demo next` through the binary (issue 11: learning from what the person
//! shows): which objects to show next, why, and that what was shown is not asked again.
//! With the lexical embeddings, so that the figures do not depend on the model
//! installed; everything runs in temporary directories.

mod common;

use common::{json_lexical, new_user, run_lexical, stdout_lexical};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

fn write(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, v.to_string()).expect("writes in the temporary directory");
    p
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temporary path")
}

/// A wardrobe of names, and a demonstration of two of its objects.
fn wardrobe(dir: &Path) -> (PathBuf, PathBuf) {
    let room = write(
        dir,
        "wardrobe.json",
        &json!({"id": "wardrobe", "receptacles": ["drawer", "hanging rail", "shoe rack"],
                "objects": ["t-shirt", "polo shirt", "jeans", "chinos", "blazer", "overcoat",
                            "trainers", "boots"]}),
    );
    let demo = write(
        dir,
        "two.json",
        &json!({"scene": "wardrobe", "placements": [
            {"object": "t-shirt", "receptacle": "drawer"},
            {"object": "blazer", "receptacle": "hanging rail"}]}),
    );
    (room, demo)
}

fn next(v: &Value) -> &Vec<Value> {
    v["next"].as_array().expect("next is a list")
}

/// `whereto demo next --scene ROOM EXTRA…` with the lexical embeddings: its stdout.
fn ask_text(db: &Path, room: &Path, extra: &[&str]) -> String {
    let mut args = vec!["demo", "next", "--scene", s(room)];
    args.extend_from_slice(extra);
    stdout_lexical(db, &args)
}

/// [`ask_text`] with `--json`, read.
fn ask(db: &Path, room: &Path, extra: &[&str]) -> Value {
    let mut args = vec!["demo", "next", "--scene", s(room)];
    args.extend_from_slice(extra);
    args.push("--json");
    json_lexical(db, &args)
}

#[test]
fn it_lists_what_it_is_least_sure_of_and_never_what_was_shown() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let db = dir.path().join("w.db");
    let (room, demo) = wardrobe(dir.path());
    let names = [
        "t-shirt",
        "polo shirt",
        "jeans",
        "chinos",
        "blazer",
        "overcoat",
        "trainers",
        "boots",
    ];

    let fresh = ask(&db, &room, &[]);
    assert_eq!(fresh["objects"], 8);
    assert_eq!(fresh["objects_shown"], 0);
    let asked = next(&fresh);
    assert_eq!(asked.len(), 5, "five by default: {fresh}");
    let mut last = f64::INFINITY;
    for q in asked {
        assert!(
            names.contains(&q["object"]["name"].as_str().expect("a name")),
            "{q}"
        );
        assert_ne!(q["best"]["id"], q["runner_up"]["id"], "{q}");
        let level = q["as_likely"].as_array().expect("as_likely is a list");
        assert_eq!(
            level.first(),
            Some(&q["best"]),
            "the best is as likely as itself: {q}"
        );
        let (margin, reach, value) = (
            q["margin"].as_f64().expect("margin"),
            q["reach"].as_f64().expect("reach"),
            q["value"].as_f64().expect("value"),
        );
        assert!(
            (0.0..=1.0).contains(&margin) && (0.0..=1.0).contains(&reach),
            "{q}"
        );
        assert!((value - (1.0 - margin) * reach).abs() < 1e-9, "{q}");
        assert!(value <= last, "most worth showing first: {fresh}");
        last = value;
    }

    // What a demonstration file showed is not asked again, and counts as shown.
    let after = ask(&db, &room, &["--demo", s(&demo), "-n", "8"]);
    assert_eq!(after["objects_shown"], 2);
    let asked: Vec<&str> = next(&after)
        .iter()
        .map(|q| q["object"]["id"].as_str().expect("an id"))
        .collect();
    assert_eq!(asked.len(), 6, "{after}");
    assert!(
        !asked.contains(&"t_shirt") && !asked.contains(&"blazer"),
        "{asked:?}"
    );

    // The words say what to do with it.
    let text = ask_text(&db, &room, &["-n", "2"]);
    assert!(text.contains("(0 of 8 objects shown)"), "{text}");
    assert_eq!(
        text.lines().filter(|l| l.starts_with("  ")).count(),
        2,
        "{text}"
    );
    assert!(
        text.contains(" or ") && text.contains("then ask again"),
        "{text}"
    );
    // Nothing was stored, and no database was made: it reads only.
    assert!(
        !db.exists(),
        "demo next without --user created the database"
    );
}

#[test]
fn a_persons_stored_demonstrations_count_and_a_room_fully_shown_asks_nothing() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let db = dir.path().join("w.db");
    let (room, demo) = wardrobe(dir.path());
    new_user(&db, "ann");
    stdout_lexical(
        &db,
        &[
            "demo",
            "add",
            "--user",
            "ann",
            "--scene",
            s(&room),
            s(&demo),
        ],
    );
    let v = ask(&db, &room, &["--user", "ann"]);
    assert_eq!(v["objects_shown"], 2, "{v}");
    assert_eq!(v["user"], "ann");
    // A file on top of the stored one is learned from as if both were files: the margins
    // are those of the priors with everything shown.
    let more = write(
        dir.path(),
        "more.json",
        &json!({"placements": [{"object": "polo shirt", "receptacle": "drawer"}]}),
    );
    let stored_and_file = ask(&db, &room, &["--user", "ann", "--demo", s(&more)]);
    let files = ask(&db, &room, &["--demo", s(&demo), "--demo", s(&more)]);
    assert_eq!(stored_and_file["objects_shown"], 3);
    assert_eq!(stored_and_file["next"], files["next"]);

    let all = write(
        dir.path(),
        "all.json",
        &json!({"placements": [
            {"object": "t-shirt", "receptacle": "drawer"},
            {"object": "polo shirt", "receptacle": "drawer"},
            {"object": "jeans", "receptacle": "drawer"},
            {"object": "chinos", "receptacle": "drawer"},
            {"object": "overcoat", "receptacle": "hanging rail"},
            {"object": "trainers", "receptacle": "shoe rack"},
            {"object": "boots", "receptacle": "shoe rack"}]}),
    );
    let text = ask_text(&db, &room, &["--user", "ann", "--demo", s(&all)]);
    assert!(text.contains("Nothing left to show"), "{text}");
    let v = ask(&db, &room, &["--user", "ann", "--demo", s(&all)]);
    assert_eq!(v["objects_shown"], 8);
    assert!(next(&v).is_empty(), "{v}");
}

#[test]
fn bad_arguments_are_clear_errors() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let db = dir.path().join("w.db");
    let (room, _) = wardrobe(dir.path());
    let (ok, _, err) = run_lexical(
        &db,
        &["demo", "next", "--scene", s(&room), "--user", "ghost"],
        "",
    );
    assert!(!ok && err.contains("unknown user 'ghost'"), "{err}");
    assert!(!db.exists(), "a read-only command created the database");
    let out = common::whereto(&db)
        .env("WHERETO_EMBED", "lexical")
        .args(["demo", "next", "--scene", s(&room), "-n", "0"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2), "a usage error");
    let bad = write(
        dir.path(),
        "bad.json",
        &json!({"placements": [{"object": "kilt", "receptacle": "drawer"}]}),
    );
    let (ok, _, err) = run_lexical(
        &db,
        &["demo", "next", "--scene", s(&room), "--demo", s(&bad)],
        "",
    );
    assert!(!ok && err.contains("kilt"), "{err}");
}
