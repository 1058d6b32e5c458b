//! Whose commonsense an explanation cites, through the real binary with the lexical
//! embeddings: in a names-only room, a score read from the names' similarity alone is
//! "going by the names", and only a score that people's votes (Housekeep) back is "what
//! most people would expect". Everything runs in a temporary directory.

mod common;

use common::json_lexical as lexical;

use serde_json::{Value, json};
use std::collections::BTreeMap;

/// `scene show --json`'s commonsense, per (object id, receptacle id): what `field`
/// reads of each entry.
fn commonsense<T>(shown: &Value, field: impl Fn(&Value) -> T) -> BTreeMap<(String, String), T> {
    shown["commonsense"]
        .as_array()
        .expect("commonsense")
        .iter()
        .map(|c| {
            let s = |k: &str| c[k].as_str().expect("a string").to_string();
            ((s("object"), s("receptacle")), field(c))
        })
        .collect()
}

/// A names-only room written into `dir` as FILE, and the database beside it.
fn room_in(dir: &std::path::Path, file: &str, room: &Value) -> (std::path::PathBuf, String) {
    let scene = dir.join(file);
    std::fs::write(&scene, room.to_string()).unwrap();
    (dir.join("w.db"), scene.to_str().unwrap().to_string())
}

#[test]
fn an_explanation_says_whether_people_or_the_names_gave_the_commonsense() {
    let dir = tempfile::tempdir().unwrap();
    // Housekeep has votes for the mug and the book on a shelf, a basket and a counter;
    // none for toy cars and trains.
    let room = json!({"id": "den", "receptacles": ["shelf", "toy basket", "counter"],
        "objects": ["teddy bear", "mug", "book", "toy car", "toy train", "yo-yo"]});
    let (db, path) = room_in(dir.path(), "den.json", &room);
    let path = path.as_str();

    let shown = lexical(&db, &["scene", "show", path, "--json"]);
    let source = commonsense(&shown, |c| {
        c["source"].as_str().expect("a source").to_string()
    });
    let plan: Value = lexical(&db, &["plan", "--scene", path, "--json"]);
    let (mut by_names, mut by_people) = (0, 0);
    for p in plan["placements"].as_array().expect("placements") {
        let (o, r) = (
            p["object"].as_str().unwrap(),
            p["receptacle"].as_str().unwrap(),
        );
        let e = p["explanation"].as_str().unwrap();
        let from = &source[&(o.to_string(), r.to_string())];
        if e.contains("going by the names, this is the likeliest place") {
            assert_eq!(from, "name similarity", "{o}: {e}");
            by_names += 1;
        }
        if e.contains("this is where most people would expect") {
            assert!(from.starts_with("housekeep:"), "{o} ({from}): {e}");
            by_people += 1;
        }
    }
    assert!(by_names >= 1 && by_people >= 1, "{plan}");
}

#[test]
fn receptacles_named_by_where_they_are_get_one_commonsense_from_the_names() {
    let dir = tempfile::tempdir().unwrap();
    // "top shelf" and "bottom shelf" say nothing of what each holds; "pen pot" does.
    // Before, the top hat was 0.75 on the top shelf and 0.39 on the bottom one, the
    // bottom bracket 0.05 and 0.95, for the words they share with the shelves.
    let room = json!({"id": "cupboard", "receptacles": ["top shelf", "bottom shelf", "pen pot"],
        "objects": ["thimble", "top hat", "bottom bracket", "gel pen"]});
    let (db, path) = room_in(dir.path(), "cupboard.json", &room);
    let path = path.as_str();
    let shown = lexical(&db, &["scene", "show", path, "--json"]);
    let score = commonsense(&shown, |c| c["score"].as_f64().expect("a score"));
    for o in ["thimble", "top_hat", "bottom_bracket", "gel_pen"] {
        let at = |r: &str| score[&(o.to_string(), r.to_string())];
        assert_eq!(at("top_shelf"), at("bottom_shelf"), "{o}: {score:?}");
    }
    // The provenance says so, for the shelves alone.
    for r in shown["receptacles"].as_array().expect("receptacles") {
        let said = r["provenance"]["named_by_place"].as_str();
        match r["id"].as_str() {
            Some("top_shelf") => assert!(said.is_some_and(|s| s.contains("bottom shelf")), "{r}"),
            Some("pen_pot") => assert!(said.is_none(), "{r}"),
            _ => {}
        }
    }
    // The names still tell the shelves from the pen pot.
    let pen = |r: &str| score[&("gel_pen".to_string(), r.to_string())];
    assert!(pen("pen_pot") > pen("top_shelf"), "{score:?}");
    // And no explanation says the names prefer one shelf to the other.
    let plan = lexical(&db, &["plan", "--scene", path, "--json"]);
    for p in plan["placements"].as_array().expect("placements") {
        let (r, e) = (
            p["receptacle"].as_str().unwrap(),
            p["explanation"].as_str().unwrap(),
        );
        if r.ends_with("_shelf") {
            assert!(!e.contains("going by the names"), "{e}");
        }
    }
}
