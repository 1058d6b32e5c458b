//! Whose commonsense an explanation cites, through the real binary with the lexical
//! embeddings: in a names-only room, a score read from the names' similarity alone is
//! "going by the names", and only a score that people's votes (Housekeep) back is "what
//! most people would expect". Everything runs in a temporary directory.

mod common;

use common::json_lexical as lexical;

use serde_json::{Value, json};
use std::collections::BTreeMap;

#[test]
fn an_explanation_says_whether_people_or_the_names_gave_the_commonsense() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let scene = dir.path().join("den.json");
    // Housekeep has votes for the mug and the book on a shelf, a basket and a counter;
    // none for toy cars and trains.
    let room = json!({"id": "den", "receptacles": ["shelf", "toy basket", "counter"],
        "objects": ["teddy bear", "mug", "book", "toy car", "toy train", "yo-yo"]});
    std::fs::write(&scene, room.to_string()).unwrap();
    let path = scene.to_str().unwrap();

    let shown = lexical(&db, &["scene", "show", path, "--json"]);
    let source: BTreeMap<(String, String), String> = shown["commonsense"]
        .as_array()
        .expect("commonsense")
        .iter()
        .map(|c| {
            let s = |k: &str| c[k].as_str().expect("a string").to_string();
            ((s("object"), s("receptacle")), s("source"))
        })
        .collect();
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
