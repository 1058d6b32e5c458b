//! `whereto explain` through the binary: "why not there?" answered even when the object
//! cannot go there, names (not ids) in what people read.

mod common;

use common::whereto;
use serde_json::Value;

fn run(db: &std::path::Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = whereto(db).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn cannot_go_there_is_an_answer() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let args = [
        "explain", "--scene", "kitchen", "--object", "kettle", "--versus", "drawers",
    ];
    let (code, out, err) = run(&db, &args);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.starts_with("The electric kettle cannot go in the drawers: it is too tall"),
        "{out}"
    );
    assert!(!err.contains("error"), "{err}");
    let mut json = args.to_vec();
    json.push("--json");
    let (code, out, _) = run(&db, &json);
    assert_eq!(code, Some(0));
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["feasible"], false);
    assert_eq!(v["object"], "electric_kettle");
    assert_eq!(v["versus"], "drawers");
    // A possible alternative is feasible.
    let (code, out, _) = run(
        &db,
        &[
            "explain", "--scene", "kitchen", "--object", "kettle", "--versus", "island", "--json",
        ],
    );
    assert_eq!(code, Some(0));
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["feasible"], true);
}

#[test]
fn people_read_names_not_ids() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let (code, out, err) = run(
        &db,
        &["explain", "--scene", "kitchen", "--object", "kettle"],
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.contains("weighted difference against the kitchen island"),
        "{out}"
    );
    for id in [
        "kitchen_island",
        "electric_kettle",
        "bowl_on_kitchen_island",
    ] {
        assert!(!out.contains(id), "{id} in {out}");
    }
    // Ids stay in --json.
    let (_, out, _) = run(
        &db,
        &[
            "explain", "--scene", "kitchen", "--object", "kettle", "--json",
        ],
    );
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["runner_up"]["receptacle"], "kitchen_island");
}

#[test]
fn explain_json_numbers_carry_no_float_noise() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let (_, out, _) = run(
        &db,
        &[
            "explain", "--scene", "kitchen", "--object", "apples", "--json",
        ],
    );
    assert!(
        !out.contains("99999999") && !out.contains("00000000"),
        "{out}"
    );
}
