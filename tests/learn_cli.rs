//! What whereto learned from a person's demonstrations, through the real binary and a
//! temporary SQLite file (issue 11, "Weights from a demonstration"): `weights_source` in
//! `plan --json` and the `Weights:` line of the plan, `whereto learn`, "use what you
//! learned" in chat (and undo of it, and undo of a demonstration), and the stored
//! demonstrations in `profile show`. Everything runs in temporary directories.

mod common;

use common::{new_user, run as whereto};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use whereto::chat::{ChatDriver, ChatOutput};
use whereto::session::{Session, Whose};
use whereto::store::Store;

fn ok(db: &Path, args: &[&str]) -> String {
    let (success, out, err) = whereto(db, args, "");
    assert!(success, "{args:?} failed: {err}");
    out
}

fn fails(db: &Path, args: &[&str]) -> String {
    let (success, out, err) = whereto(db, args, "");
    assert!(!success, "{args:?} succeeded: {out}");
    err
}

fn json_of(db: &Path, args: &[&str]) -> Value {
    serde_json::from_str(&ok(db, args)).expect("JSON output")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temp path")
}

/// Five kitchen objects put somewhere, each with a choice of receptacle.
fn demo_file(dir: &Path) -> PathBuf {
    let p = dir.join("mine.json");
    let v = json!({"scene": "kitchen", "placements": [
        {"object": "apples", "receptacle": "fridge interior"},
        {"object": "bananas", "receptacle": "bowl_on_kitchen_island"},
        {"object": "cutlery", "receptacle": "drawers"},
        {"object": "electric kettle", "receptacle": "countertop"},
        {"object": "tea towel", "receptacle": "oven handle bar"}]});
    std::fs::write(&p, v.to_string()).expect("write the demonstration");
    p
}

fn add_demo(db: &Path, user: &str, file: &Path) {
    ok(
        db,
        &["demo", "add", "--user", user, "--scene", "kitchen", s(file)],
    );
}

/// `plan --demo FILE` with nobody's weights infers the weights and the confidence that
/// `learn`'s JSON `v` reports for the same placements.
fn assert_plan_demo_infers(db: &Path, demo: &Path, v: &Value) {
    let p = json_of(
        db,
        &[
            "plan",
            "--scene",
            "kitchen",
            "--iterations",
            "50",
            "--json",
            "--demo",
            s(demo),
        ],
    );
    assert!(close(
        weights(&p["weights"]),
        weights(&v["learned_weights"])
    ));
    assert_eq!(p["weights_confidence"], v["confidence"]);
}

fn weights(v: &Value) -> [f64; 4] {
    ["spatial", "habitual", "semantic", "commonsense"]
        .map(|k| v[k].as_f64().unwrap_or_else(|| panic!("weight {k} in {v}")))
}

fn close(a: [f64; 4], b: [f64; 4]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
}

#[test]
fn plan_json_says_where_the_weights_came_from() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let demo = demo_file(dir.path());
    let plan = |extra: &[&str]| -> Value {
        let mut args = vec!["plan", "--scene", "kitchen", "--iterations", "50", "--json"];
        args.extend_from_slice(extra);
        json_of(&db, &args)
    };
    // No weights, a demonstration: the weights are inferred from it, with a confidence.
    let p = plan(&["--demo", s(&demo)]);
    assert_eq!(p["weights_source"], "demonstration", "{p}");
    let c = p["weights_confidence"].as_f64().expect("a confidence");
    assert!((0.0..=1.0).contains(&c), "{c}");
    let w = weights(&p["weights"]);
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{w:?}");
    assert!(!close(w, [0.25; 4]), "not the balanced default: {w:?}");
    assert_eq!(p["demonstration"]["objects"], 5);
    // Every other key is still there.
    for key in [
        "scene",
        "user",
        "weights",
        "placements",
        "scores",
        "reward",
        "trajectory",
        "planner",
        "priors",
        "constraints",
        "notices",
    ] {
        assert!(p.get(key).is_some(), "{key} missing");
    }
    // Given weights win over the demonstration, and have no confidence.
    let p = plan(&["--profile", "balanced", "--demo", s(&demo)]);
    assert_eq!(p["weights_source"], "given");
    assert!(p.get("weights_confidence").is_none(), "{p}");
    assert!(close(weights(&p["weights"]), [0.25; 4]));
    assert_eq!(plan(&["--weights", "1,1,1,1"])["weights_source"], "given");
    assert_eq!(plan(&[])["weights_source"], "default");
    // A person's weights win too, stored demonstration or not.
    assert_eq!(plan(&["--user", "ann"])["weights_source"], "user");
    add_demo(&db, "ann", &demo);
    let p = plan(&["--user", "ann"]);
    assert_eq!(p["weights_source"], "user");
    assert!(p.get("weights_confidence").is_none());
}

#[test]
fn the_human_plan_has_a_weights_line() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let demo = demo_file(dir.path());
    let line = |extra: &[&str]| -> String {
        let mut args = vec!["plan", "--scene", "kitchen", "--iterations", "50"];
        args.extend_from_slice(extra);
        let out = ok(&db, &args);
        out.lines()
            .find(|l| l.starts_with("Weights: "))
            .unwrap_or_else(|| panic!("no Weights: line in {out}"))
            .to_string()
    };
    let l = line(&["--demo", s(&demo)]);
    assert!(
        l.starts_with("Weights: inferred from your demonstration (confidence 0.")
            || l.starts_with("Weights: inferred from your demonstration (confidence 1.00)"),
        "{l}"
    );
    assert_eq!(
        line(&["--profile", "balanced"]),
        "Weights: given (profile balanced)"
    );
    assert_eq!(
        line(&["--weights", "1,1,1,1"]),
        "Weights: given (--weights)"
    );
    assert_eq!(
        line(&[]),
        "Weights: balanced (0.25 each), because none were given"
    );
    assert_eq!(
        line(&["--user", "ann"]),
        "Weights: ann's, from questionnaire (all rooms)"
    );
    // The line comes right after the heading, which is unchanged.
    let out = ok(
        &db,
        &[
            "plan",
            "--scene",
            "kitchen",
            "--iterations",
            "50",
            "--profile",
            "balanced",
        ],
    );
    let mut lines = out.lines();
    assert_eq!(
        lines.next(),
        Some(
            "kitchen — weights S 0.250  H 0.250  Se 0.250  C 0.250 (profile balanced); commonsense priors: curated"
        )
    );
    assert_eq!(lines.next(), Some("Weights: given (profile balanced)"));
}

#[test]
fn learn_shows_the_learned_weights_beside_the_questionnaires() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let demo = demo_file(dir.path());
    add_demo(&db, "ann", &demo);
    let v = json_of(
        &db,
        &["learn", "--user", "ann", "--scene", "kitchen", "--json"],
    );
    assert_eq!(v["user"], "ann");
    assert_eq!(v["scene"], "kitchen");
    assert_eq!(v["objects_demonstrated"], 5);
    assert_eq!(v["objects"], 10);
    assert_eq!(v["demonstrations"], "stored #13 (mine.json)");
    assert_eq!(v["choices"], 5);
    let learned = weights(&v["learned_weights"]);
    assert!((learned.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    let c = v["confidence"].as_f64().expect("confidence");
    assert!((0.0..=1.0).contains(&c));
    // The questionnaire's and the stored weights are the person's (P24's answers).
    let shown = json_of(&db, &["profile", "show", "ann", "--json"]);
    assert!(close(
        weights(&v["questionnaire_weights"]),
        weights(&shown["weights"])
    ));
    assert!(close(
        weights(&v["stored_weights"]),
        weights(&shown["weights"])
    ));
    assert_eq!(v["stored_weights_source"], "questionnaire (all rooms)");
    let provenance: Vec<&str> = v["provenance"]
        .as_array()
        .expect("provenance lines")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(
        provenance
            .iter()
            .any(|p| p.starts_with("v*: where 5 shown"))
            && provenance.iter().any(|p| p.starts_with("sigma: "))
            && provenance.iter().any(|p| p.starts_with("alpha: ")),
        "{provenance:?}"
    );
    // The same weights `plan --demo` infers from the same placements with nobody's
    // weights given.
    assert_plan_demo_infers(&db, &demo, &v);

    let text = ok(&db, &["learn", "--user", "ann", "--scene", "kitchen"]);
    assert!(
        text.starts_with(
            "What whereto learned from ann's demonstrations of kitchen: stored #13 (mine.json)\nobjects demonstrated: 5 of 10\n"
        ),
        "{text}"
    );
    assert!(text.contains("learned  questionnaire   stored"), "{text}");
    for c in [
        "spatial practicality",
        "habitual convenience",
        "semantic coherence",
        "commonsense appropriateness",
    ] {
        assert!(text.contains(&format!("  {c}")), "{c}: {text}");
    }
    assert!(text.contains(&format!("confidence {c:.2} (from 5 demonstrated choice(s)")));
    assert!(text.contains("what the demonstrations taught the priors:\n  v*: "));
    assert!(
        text.contains("say \"use what you learned\" in `whereto chat --user ann --scene kitchen`")
    );
}

#[test]
fn learn_errors_name_what_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let e = fails(&db, &["learn", "--user", "ann", "--scene", "kitchen"]);
    assert!(
        e.contains(
            "no demonstrations for ann in kitchen; add one with `whereto demo add --user ann --scene kitchen FILE`"
        ),
        "{e}"
    );
    let e = fails(&db, &["learn", "--user", "bob", "--scene", "kitchen"]);
    assert!(e.contains("unknown user 'bob'"), "{e}");
    let e = fails(&db, &["learn", "--user", "ann", "--scene", "attic"]);
    assert!(e.contains("no scene named 'attic'"), "{e}");
    // A demonstration of another room is not one of this room.
    add_demo(&db, "ann", &demo_file(dir.path()));
    let e = fails(&db, &["learn", "--user", "ann", "--scene", "living_room"]);
    assert!(
        e.contains("no demonstrations for ann in living_room"),
        "{e}"
    );
    // Deleted, it no longer counts.
    ok(&db, &["demo", "delete", "--user", "ann", "13"]);
    let e = fails(&db, &["learn", "--user", "ann", "--scene", "kitchen"]);
    assert!(e.contains("no demonstrations for ann in kitchen"), "{e}");
    // Reading creates nothing.
    let none = dir.path().join("none.db");
    assert!(fails(&none, &["learn", "--user", "ann", "--scene", "kitchen"]).contains("ann"));
    assert!(!none.exists(), "a read-only command created the database");
}

fn chat(db: &Path, lines: &str) -> String {
    let (success, out, err) = whereto(
        db,
        &[
            "chat",
            "--user",
            "ann",
            "--scene",
            "kitchen",
            "--iterations",
            "50",
        ],
        lines,
    );
    assert!(success, "{err}");
    out
}

#[test]
fn chat_adopts_the_learned_weights_as_a_change_that_undo_takes_back() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let before = weights(&json_of(&db, &["profile", "show", "ann", "--json"])["weights"]);
    // Nothing shown yet: an honest answer, and nothing changes.
    let out = chat(&db, "use what you learned\n");
    assert!(
        out.contains("There is nothing learned to use yet: you have not shown me how you arrange the kitchen yet.")
            && out.contains("whereto demo add --user NAME --scene kitchen FILE")
            && out.contains("Nothing changed."),
        "{out}"
    );
    assert!(close(
        weights(&json_of(&db, &["profile", "show", "ann", "--json"])["weights"]),
        before
    ));

    add_demo(&db, "ann", &demo_file(dir.path()));
    let learned = weights(
        &json_of(
            &db,
            &["learn", "--user", "ann", "--scene", "kitchen", "--json"],
        )["learned_weights"],
    );
    let out = chat(&db, "adopt the learned weights\n");
    assert!(
        out.contains("Using the weights I learned from how you arranged 5 objects of the kitchen (confidence "),
        "{out}"
    );
    assert!(out.contains("Weights: spatial 0.34 → "), "{out}");
    // Stored for the person, so the next process plans with them.
    let shown = json_of(&db, &["profile", "show", "ann", "--json"]);
    assert!(close(weights(&shown["weights"]), learned), "{shown}");
    assert!(
        shown["weights_source"]
            .as_str()
            .is_some_and(|w| w.starts_with("conversation")),
        "{shown}"
    );
    let history = ok(&db, &["profile", "history", "ann"]);
    assert!(
        history.contains("— \"adopt the learned weights\""),
        "{history}"
    );
    // Said again: nothing to change.
    let out = chat(&db, "use what you learned\n");
    assert!(
        out.contains("You already use the weights I learned"),
        "{out}"
    );
    // Undo takes the weights back (and leaves the demonstration).
    let out = chat(&db, "undo\n");
    assert!(out.contains("Undid: the weight change"), "{out}");
    assert!(close(
        weights(&json_of(&db, &["profile", "show", "ann", "--json"])["weights"]),
        before
    ));
    assert_eq!(
        json_of(&db, &["demo", "list", "--user", "ann", "--json"])
            .as_array()
            .map(Vec::len),
        Some(1)
    );
}

#[test]
fn chat_undo_of_a_demonstration_forgets_what_it_taught() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    add_demo(&db, "ann", &demo_file(dir.path()));
    // In one process: undo the demonstration, then ask for what was learned.
    let out = chat(&db, "undo\nuse what you learned\n");
    assert!(out.contains("Undid: the demonstration"), "{out}");
    assert!(
        out.contains("There is nothing learned to use yet"),
        "the chat still used the undone demonstration: {out}"
    );

    // Through the driver: the demonstrations, what was learned and the room's priors
    // are those of a person who showed nothing.
    add_demo(&db, "ann", &demo_file(dir.path()));
    let store = Store::open(&db).unwrap();
    let session = Session::open("kitchen", Whose::User("ann".into()), Some(&store)).unwrap();
    assert_eq!(session.demonstrations.len(), 1);
    assert!(session.learned.is_some());
    assert!(session.inferred_weights().is_some());
    let population = whereto::scenes::load_scene("kitchen").unwrap();
    let priors = |s: &Session| -> Vec<Option<[f64; 3]>> {
        s.priors_scene()
            .objects
            .iter()
            .map(|o| o.spatial_prior.map(|p| [p.x, p.y, p.z]))
            .collect()
    };
    let learned_priors = priors(&session);
    let mut driver = ChatDriver::new(session, Some(store), None).unwrap();
    driver.start();
    let out = driver.handle_line("undo");
    let text: String = out
        .iter()
        .filter_map(|o| match o {
            ChatOutput::Text(t) => Some(t.as_str()),
            _ => None,
        })
        .collect();
    assert!(text.contains("Undid: the demonstration"), "{text}");
    let s = driver.session();
    assert!(s.demonstrations.is_empty());
    assert!(s.learned.is_none());
    assert!(s.inferred_weights().is_none());
    let expected: Vec<Option<[f64; 3]>> = population
        .objects
        .iter()
        .map(|o| o.spatial_prior.map(|p| [p.x, p.y, p.z]))
        .collect();
    assert_ne!(
        learned_priors, expected,
        "the demonstration taught something"
    );
    assert_eq!(priors(s), expected, "the room's own priors again");
    // And undoing the undo is not possible, but adding it again is: a new chat learns.
    add_demo(&db, "ann", &demo_file(dir.path()));
    let out = chat(&db, "use what you learned\n");
    assert!(out.contains("Using the weights I learned"), "{out}");
}

#[test]
fn profile_show_lists_the_stored_demonstrations() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let before = ok(&db, &["profile", "show", "ann"]);
    assert!(!before.contains("demonstration"), "{before}");
    let shown = json_of(&db, &["profile", "show", "ann", "--json"]);
    assert_eq!(shown["demonstrations"], json!([]));

    add_demo(&db, "ann", &demo_file(dir.path()));
    let text = ok(&db, &["profile", "show", "ann"]);
    let line = text
        .lines()
        .find(|l| l.starts_with("demonstration #13 of kitchen, "))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(
        line.ends_with(
            ": 5 objects (apples, bananas, cutlery, electric_kettle, tea_towel) — \"mine.json\""
        ),
        "{line}"
    );
    // What was there before is unchanged, the demonstrations come after it.
    assert!(text.starts_with(&before), "{text}");
    let shown = json_of(&db, &["profile", "show", "ann", "--json"]);
    let d = &shown["demonstrations"][0];
    assert_eq!(d["id"], 13);
    assert_eq!(d["scene"], "kitchen");
    assert_eq!(
        d["objects"],
        json!([
            "apples",
            "bananas",
            "cutlery",
            "electric_kettle",
            "tea_towel"
        ])
    );
    assert_eq!(d["words"], "mine.json");
    assert!(d["at"].as_str().is_some_and(|a| a.ends_with('Z')));
    // Per scene: only that room's.
    let living = json_of(
        &db,
        &["profile", "show", "ann", "--scene", "living_room", "--json"],
    );
    assert_eq!(living["demonstrations"], json!([]));
    let kitchen = json_of(
        &db,
        &["profile", "show", "ann", "--scene", "kitchen", "--json"],
    );
    assert_eq!(kitchen["demonstrations"][0]["id"], 13);
    // Deleted, it is gone from the list.
    ok(&db, &["demo", "delete", "--user", "ann", "13"]);
    assert!(!ok(&db, &["profile", "show", "ann"]).contains("demonstration #13"));
}

/// `learn --demo FILE`: what a file alone teaches, with nobody's store opened, the same
/// weights `plan --demo` infers; and with `--user`, the file on top of the stored ones.
#[test]
fn learn_from_a_demonstration_file_alone_or_on_top_of_the_stored_ones() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let demo = demo_file(dir.path());
    let v = json_of(
        &db,
        &["learn", "--scene", "kitchen", "--demo", s(&demo), "--json"],
    );
    assert!(!db.exists(), "learning from a file alone stores nothing");
    assert_eq!(v["user"], Value::Null);
    assert_eq!(v["objects_demonstrated"], 5);
    assert!(
        v["demonstrations"]
            .as_str()
            .is_some_and(|d| d.ends_with("mine.json"))
    );
    assert_eq!(v["questionnaire_weights"], Value::Null);
    assert_eq!(v["stored_weights"], Value::Null);
    assert_eq!(v["stored_weights_source"], Value::Null);
    assert_plan_demo_infers(&db, &demo, &v);
    let text = ok(&db, &["learn", "--scene", "kitchen", "--demo", s(&demo)]);
    assert!(
        text.starts_with("What whereto learned from the demonstration of kitchen: "),
        "{text}"
    );
    assert!(!text.contains("(stored: from"), "{text}");
    assert!(
        text.contains(&format!(
            "`whereto plan --scene kitchen --demo {}`",
            s(&demo)
        )),
        "{text}"
    );
    // Neither a person nor a file: say what is missing.
    let e = fails(&db, &["learn", "--scene", "kitchen"]);
    assert!(
        e.contains("--user NAME") && e.contains("--demo FILE"),
        "{e}"
    );
    // With a person: their stored demonstration, then the file.
    new_user(&db, "ann");
    add_demo(&db, "ann", &demo);
    let both = json_of(
        &db,
        &[
            "learn",
            "--user",
            "ann",
            "--scene",
            "kitchen",
            "--demo",
            s(&demo),
            "--json",
        ],
    );
    let sources = both["demonstrations"].as_str().expect("sources");
    assert!(sources.starts_with("stored #13 (mine.json)"), "{sources}");
    assert!(sources.matches("mine.json").count() == 2, "{sources}");
    assert_eq!(both["user"], "ann");
}
