//! Scripted conversations through the real `whereto chat` binary and a real SQLite file:
//! weights, constraints, replans and answers; persistence and undo across processes.

mod common;

use common::{new_user, run as whereto, transcript};
use serde_json::Value;
use std::path::Path;

fn profile(db: &Path, user: &str, scene: &str) -> Value {
    let (ok, out, err) = whereto(
        db,
        &["profile", "show", user, "--scene", scene, "--json"],
        "",
    );
    assert!(ok, "{err}");
    serde_json::from_str(&out).expect("json")
}

#[test]
fn scripted_rule_based_conversation() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let (ok, out, err) = whereto(
        &db,
        &["chat", "--user", "ann", "--scene", "kitchen"],
        &transcript("kitchen_rules.txt"),
    );
    assert!(ok, "{err}");
    assert!(!err.contains("panicked"));
    // Re-weighting: before → after shown, habitual up, and a replan with a diff.
    assert!(
        out.contains("Weights: spatial 0.34 → 0.29, habitual 0.39 → 0.49"),
        "{out}"
    );
    assert!(
        out.contains("objects moved")
            || out.contains("object moved")
            || out.contains("Nothing moved"),
        "{out}"
    );
    // The pin is a hard constraint and the diff names the move.
    assert!(
        out.contains("Pinned: the electric kettle stays on the kitchen island"),
        "{out}"
    );
    assert!(
        out.contains("electric kettle: countertop → kitchen island (you pinned it)"),
        "{out}"
    );
    assert!(
        out.contains("you use the tea towel every day (7 a week"),
        "{out}"
    );
    assert!(out.contains("you asked for it to be here"), "{out}");
    // A pin that cannot be satisfied gets a clear answer and changes nothing.
    assert!(out.contains("Nothing changed"), "{out}");
    assert!(
        out.contains("didn't understand") && out.contains("You could say:"),
        "{out}"
    );
    let p = profile(&db, "ann", "kitchen");
    let w = &p["weights"];
    assert!(
        (w["habitual"].as_f64().unwrap() - 0.495).abs() < 0.01,
        "{p}"
    );
    assert_eq!(
        p["facts"]["pins"]["electric_kettle"], "kitchen_island",
        "{p}"
    );
    assert_eq!(p["facts"]["usage"]["tea_towel"], 7.0, "{p}");
    let bans = p["facts"]["bans"].to_string();
    assert!(
        bans.contains("surface_cleaner_bottle") && bans.contains("upper_cupboards"),
        "{p}"
    );
    assert!(!p["facts"]["pins"].to_string().contains("bag_of_potatoes"));
    // plan --user and scene show --user reflect the conversation.
    let (ok, out, _) = whereto(
        &db,
        &["plan", "--scene", "kitchen", "--user", "ann", "--json"],
        "",
    );
    assert!(ok);
    let plan: Value = serde_json::from_str(&out).unwrap();
    let place = |o: &str| {
        plan["placements"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["object"] == o)
            .unwrap()["receptacle"]
            .clone()
    };
    assert_eq!(place("electric_kettle"), "kitchen_island");
    assert_ne!(place("surface_cleaner_bottle"), "upper_cupboards");
    let (_, out, _) = whereto(
        &db,
        &["scene", "show", "kitchen", "--user", "ann", "--json"],
        "",
    );
    let scene: Value = serde_json::from_str(&out).unwrap();
    let towel = scene["objects"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["id"] == "tea_towel")
        .unwrap()
        .clone();
    assert_eq!(towel["usage"], 7.0);
    // The person's words are in the history.
    let (_, hist, _) = whereto(&db, &["profile", "history", "ann"], "");
    assert!(hist.contains("\"keep the kettle on the island\""), "{hist}");
}

#[test]
fn a_change_persists_and_undo_works_across_processes() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "bo");
    let (ok, _, err) = whereto(
        &db,
        &["chat", "--user", "bo", "--scene", "kitchen"],
        "keep the kettle on the island\nquit\n",
    );
    assert!(ok, "{err}");
    assert_eq!(
        profile(&db, "bo", "kitchen")["facts"]["pins"]["electric_kettle"],
        "kitchen_island"
    );
    // A new process continues where the last stopped…
    let (ok, out, _) = whereto(
        &db,
        &["chat", "--user", "bo", "--scene", "kitchen"],
        "show weights\nundo\nquit\n",
    );
    assert!(ok);
    assert!(
        out.contains("Pinned: the electric kettle stays on the kitchen island"),
        "{out}"
    );
    // …and its undo walks back the change made by the previous one.
    assert!(
        out.contains("Undid: the pin of the electric kettle to the kitchen island"),
        "{out}"
    );
    assert!(
        profile(&db, "bo", "kitchen")["facts"]["pins"]
            .as_object()
            .unwrap()
            .is_empty()
    );
    let (_, out, _) = whereto(
        &db,
        &["chat", "--user", "bo", "--scene", "kitchen"],
        "undo\nundo\nquit\n",
    );
    // The next undo walks back the questionnaire's last answer (any kind of change).
    assert!(out.contains("Undid: the answer"), "{out}");
}

#[test]
fn chat_needs_a_person_and_a_known_user() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let (ok, _, err) = whereto(&db, &["chat", "--scene", "kitchen"], "");
    assert!(!ok && err.contains("--user NAME"), "{err}");
    new_user(&db, "cy");
    let (ok, _, err) = whereto(&db, &["chat", "--user", "dee", "--scene", "kitchen"], "");
    assert!(
        !ok && err.contains("unknown user 'dee'") && err.contains("cy"),
        "{err}"
    );
    // Without a user the chat works but saves nothing.
    let (ok, out, _) = whereto(
        &db,
        &["chat", "--weights", "1,1,1,1", "--scene", "living_room"],
        "ignore commonsense\nquit\n",
    );
    assert!(ok);
    assert!(out.contains("commonsense 0.25 → 0.00"), "{out}");
}
