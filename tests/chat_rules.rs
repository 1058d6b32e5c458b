//! Rules about several objects said in the chat ("keep all the fruit in the bowl", "the
//! sneakers and the boots on the shoe rack", "all the clothes in the closet"), through
//! the binary and the real SQLite file: one stated demonstration with the person's
//! words, learned from at once (what was not named follows by likeness), cited as said,
//! listed by `demo list`, used by `plan --user`, and taken back whole by undo.
//! Everything runs in temporary directories.

mod common;

use common::{json_lexical, new_user, placement, run_lexical, stdout_lexical};
use serde_json::Value;
use std::path::Path;

/// `ARGS --json` with the lexical embeddings, which must succeed, as JSON.
fn plan_json(db: &Path, args: &[&str]) -> Value {
    let args: Vec<&str> = args.iter().copied().chain(["--json"]).collect();
    json_lexical(db, &args)
}

fn demos(db: &Path, user: &str) -> Vec<Value> {
    let list = json_lexical(db, &["demo", "list", "--user", user, "--json"]);
    list.as_array()
        .cloned()
        .expect("demo list --json is a list")
}

#[test]
fn a_group_rule_is_one_stated_demonstration_learned_cited_and_undone_whole() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let (success, out, err) = run_lexical(
        &db,
        &["chat", "--user", "ann", "--scene", "kitchen"],
        "keep all the food except the potatoes on the rack\nwhy is the spice jar on the rack?\nquit\n",
    );
    assert!(success, "{err}");
    assert!(
        out.contains("Noted: the apples, the bananas, the cracker box and the spice jar go on the black metal rack."),
        "{out}"
    );
    assert!(
        out.contains("where you said it goes"),
        "cited as said: {out}"
    );
    assert!(!out.contains("where you put it"), "{out}");

    // Stored once, scoped to the kitchen, with the person's words.
    let list = demos(&db, "ann");
    assert_eq!(list.len(), 1, "{list:?}");
    assert_eq!(list[0]["scene"], "kitchen");
    assert_eq!(list[0]["placements"], 4);
    assert_eq!(
        list[0]["words"],
        "keep all the food except the potatoes on the rack"
    );

    // Every later plan of the person learns from it.
    let p = plan_json(&db, &["plan", "--user", "ann", "--scene", "kitchen"]);
    for id in ["apples", "bananas", "cracker_box", "spice_jar"] {
        assert_eq!(
            placement(&p, id)["receptacle"],
            "black_metal_rack",
            "{id}: {p}"
        );
    }
    assert_eq!(p["demonstration"]["objects"], 4, "{p}");

    // Undo in a later chat takes the whole rule back, and the plan learns again.
    let (success, out, err) = run_lexical(
        &db,
        &["chat", "--user", "ann", "--scene", "kitchen"],
        "undo\nquit\n",
    );
    assert!(success, "{err}");
    assert!(
        out.contains("Undid: the demonstration of the room (4 objects: \"keep all the food except the potatoes on the rack\")."),
        "{out}"
    );
    assert!(demos(&db, "ann").is_empty());
    let p = plan_json(&db, &["plan", "--user", "ann", "--scene", "kitchen"]);
    assert!(p["demonstration"].is_null(), "{p}");
}

#[test]
fn what_is_not_named_learns_from_the_rule_in_a_room_of_names() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let room = dir.path().join("laundry.json");
    std::fs::write(
        &room,
        r#"{"id": "laundry", "name": "Laundry corner",
            "receptacles": ["basket", "drawer", "closet", "shoe rack"],
            "objects": ["yellow shirt", "white shirt", "dark shirt", "blue shirt", "running shoes", "tennis shoes", "boots"]}"#,
    )
    .unwrap();
    let room = room.to_str().unwrap();
    let (success, out, err) = run_lexical(
        &db,
        &["chat", "--scene", room, "--profile", "habitual-dominant"],
        "the yellow shirt and the white shirt go in the closet\nkeep the running shoes and the tennis shoes on the shoe rack\nwhy is the dark shirt there?\nwhy are the boots there?\nquit\n",
    );
    assert!(success, "{err}");
    assert!(
        out.contains("Noted: the yellow shirt and the white shirt go in the closet."),
        "{out}"
    );
    // A guest's chat keeps its rules in memory, and learns from them all the same.
    assert!(out.contains("Dark shirt → closet"), "{out}");
    assert!(
        out.contains("like the yellow shirt, which you said goes there")
            || out.contains("like the white shirt, which you said goes there")
            || out.contains("where you said the yellow shirt goes")
            || out.contains("where you said the white shirt goes"),
        "{out}"
    );
    assert!(out.contains("Boots → shoe rack"), "{out}");
}

#[test]
fn a_kind_wordnet_knows_names_a_group_in_a_room_of_names() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let room = dir.path().join("hall.json");
    std::fs::write(
        &room,
        r#"{"id": "hall", "name": "Hall",
            "receptacles": ["closet", "shoe rack", "drawer"],
            "objects": ["white shirt", "jeans", "socks", "sneakers", "boots", "hammer"]}"#,
    )
    .unwrap();
    let (success, out, err) = run_lexical(
        &db,
        &[
            "chat",
            "--scene",
            room.to_str().unwrap(),
            "--profile",
            "habitual-dominant",
        ],
        "keep all the clothes except the socks in the closet\nall the footwear on the shoe rack\nquit\n",
    );
    assert!(success, "{err}");
    // No tags, no shared words: WordNet's hierarchy says what is clothing and footwear.
    assert!(
        out.contains("Noted: the white shirt and the jeans go in the closet."),
        "{out}"
    );
    assert!(
        out.contains("Noted: the socks, the sneakers and the boots go on the shoe rack."),
        "{out}"
    );
    assert!(!out.contains("the hammer go"), "{out}");
}

#[test]
fn a_ban_of_a_group_is_one_event_that_survives_a_profile_file_and_undoes_whole() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "cy");
    let (success, out, err) = run_lexical(
        &db,
        &["chat", "--user", "cy", "--scene", "kitchen"],
        "never put any food in the upper cupboards\nthe spice jar may go in the upper cupboards\nquit\n",
    );
    assert!(success, "{err}");
    assert!(
        out.contains("Banned: the apples, the bag of potatoes, the bananas, the cracker box and the spice jar never go in the upper cupboards."),
        "{out}"
    );
    let p = plan_json(&db, &["plan", "--user", "cy", "--scene", "kitchen"]);
    for id in ["apples", "bag_of_potatoes", "bananas", "cracker_box"] {
        assert_ne!(
            placement(&p, id)["receptacle"],
            "upper_cupboards",
            "{id}: {p}"
        );
    }
    // A profile file carries the one event, and another store reads it back.
    let file = dir.path().join("cy.json");
    let path = file.to_str().expect("a UTF-8 temporary path");
    stdout_lexical(&db, &["profile", "export", "cy", "--out", path]);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let bans: Vec<&Value> = doc["events"]
        .as_array()
        .expect("events")
        .iter()
        .filter(|e| e["kind"] == "ban_all")
        .collect();
    assert_eq!(bans.len(), 1, "{doc}");
    assert_eq!(
        bans[0]["payload"]["objects"].as_array().map(Vec::len),
        Some(5)
    );
    let other = dir.path().join("other.db");
    stdout_lexical(&other, &["profile", "import", path]);
    let q = plan_json(&other, &["plan", "--user", "cy", "--scene", "kitchen"]);
    assert_eq!(
        p["placements"], q["placements"],
        "the same plan from the imported file"
    );
    // Two undos: the unban, then the whole ban.
    let (success, out, err) = run_lexical(
        &db,
        &["chat", "--user", "cy", "--scene", "kitchen"],
        "undo\nundo\nquit\n",
    );
    assert!(success, "{err}");
    assert!(
        out.contains("Undid: the ban of the apples, the bag of potatoes, the bananas, the cracker box and the spice jar from the upper cupboards."),
        "{out}"
    );
    let history = stdout_lexical(&db, &["profile", "history", "cy"]);
    assert!(
        history.contains(
            "banned apples, bag_of_potatoes, bananas, cracker_box, spice_jar from upper_cupboards"
        ),
        "{history}"
    );
}

#[test]
fn a_group_rule_that_cannot_be_planned_stores_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "bo");
    let (success, out, err) = run_lexical(
        &db,
        &["chat", "--user", "bo", "--scene", "kitchen"],
        "keep all the food on the oven handle bar\nquit\n",
    );
    assert!(success, "{err}");
    assert!(out.contains("Nothing changed"), "{out}");
    assert!(demos(&db, "bo").is_empty());
}
