//! Demonstrations through the binary and the library (issue 11, "Using a
//! demonstration"): `whereto demo add/list/show/delete`, undo, profile files, `plan
//! --demo`, and the stored ones in every session of the person. Everything runs in
//! temporary directories.

mod common;

use common::{new_user, placement, whereto};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use whereto::session::{Session, Whose};
use whereto::store::Store;

/// Run and return (success, stdout, stderr).
fn run(db: &Path, args: &[&str]) -> (bool, String, String) {
    let out = whereto(db).args(args).output().expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn ok(db: &Path, args: &[&str]) -> String {
    let (success, out, err) = run(db, args);
    assert!(success, "{args:?} failed: {err}");
    out
}

fn fails(db: &Path, args: &[&str]) -> String {
    let (success, out, err) = run(db, args);
    assert!(!success, "{args:?} succeeded: {out}");
    err
}

fn write(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, v.to_string()).unwrap();
    p
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A kitchen demonstration by names and ids, partial.
fn mine() -> Value {
    json!({"scene": "kitchen", "placements": [
        {"object": "Apples", "receptacle": "fridge interior"},
        {"object": "cutlery", "receptacle": "drawers", "position": [1.0, 2.0, 0.9]}
    ]})
}

/// `whereto demo add --user USER --scene SCENE FILE`, which must succeed: its stdout.
fn demo_add(db: &Path, user: &str, scene: &str, file: &str) -> String {
    ok(db, &["demo", "add", "--user", user, "--scene", scene, file])
}

fn list_json(db: &Path, user: &str) -> Vec<Value> {
    serde_json::from_str(&ok(db, &["demo", "list", "--user", user, "--json"])).unwrap()
}

#[test]
fn add_list_show_delete_undo_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let file = write(dir.path(), "mine.json", &mine());
    let out = demo_add(&db, "ann", "kitchen", s(&file));
    assert!(
        out.contains("stored demonstration #13 of kitchen for ann: 2 placements from mine.json"),
        "{out}"
    );

    let list = list_json(&db, "ann");
    assert_eq!(list.len(), 1);
    assert_eq!(list[0]["id"], 13);
    assert_eq!(list[0]["scene"], "kitchen");
    assert_eq!(list[0]["placements"], 2);
    assert_eq!(list[0]["words"], "mine.json");
    assert!(list[0]["at"].as_str().is_some_and(|a| a.ends_with('Z')));
    let text = ok(
        &db,
        &["demo", "list", "--user", "ann", "--scene", "kitchen"],
    );
    assert!(
        text.starts_with("#13") && text.contains("2 placements"),
        "{text}"
    );
    assert!(
        ok(
            &db,
            &["demo", "list", "--user", "ann", "--scene", "living_room"]
        )
        .contains("no demonstrations of living_room")
    );

    let shown: Value = serde_json::from_str(&ok(
        &db,
        &["demo", "show", "--user", "ann", "#13", "--json"],
    ))
    .unwrap();
    assert_eq!(shown["status"], "in force");
    assert_eq!(
        shown["demonstration"],
        json!({"scene": "kitchen", "placements": [
            {"object": "apples", "receptacle": "fridge_interior"},
            {"object": "cutlery", "receptacle": "drawers", "position": [1.0, 2.0, 0.9]}]})
    );
    // The shown demonstration is a file `demo add` reads.
    let again = write(dir.path(), "again.json", &shown["demonstration"]);
    demo_add(&db, "ann", "kitchen", s(&again));
    let text = ok(&db, &["demo", "show", "--user", "ann", "13"]);
    assert!(
        text.contains("apples → fridge_interior")
            && text.contains("cutlery → drawers  at (1, 2, 0.9)"),
        "{text}"
    );

    let out = ok(&db, &["demo", "delete", "--user", "ann", "13"]);
    assert!(
        out.contains("deleted demonstration #13 of kitchen"),
        "{out}"
    );
    assert_eq!(list_json(&db, "ann").len(), 1);
    assert!(ok(&db, &["demo", "show", "--user", "ann", "13"]).contains("deleted (event #15)"));
    let err = fails(&db, &["demo", "delete", "--user", "ann", "13"]);
    assert!(
        err.contains("demonstration #13 of user 'ann' is deleted (event #15)"),
        "{err}"
    );
    assert!(
        fails(&db, &["demo", "delete", "--user", "ann", "99"])
            .contains("no demonstration #99; theirs are: #14")
    );
    assert!(
        run(&db, &["demo", "show", "--user", "ann", "twelve"])
            .2
            .contains("expected a demonstration id")
    );

    // Undo the delete, then the second add: back to the first alone.
    assert!(ok(&db, &["profile", "undo", "ann"]).contains("deleted demonstration #13"));
    let ids: Vec<i64> = list_json(&db, "ann")
        .iter()
        .filter_map(|d| d["id"].as_i64())
        .collect();
    assert_eq!(ids, [13, 14]);
    assert!(ok(&db, &["profile", "undo", "ann"]).contains("added a demonstration of kitchen"));
    let ids: Vec<i64> = list_json(&db, "ann")
        .iter()
        .filter_map(|d| d["id"].as_i64())
        .collect();
    assert_eq!(ids, [13]);
    let history = ok(&db, &["profile", "history", "ann"]);
    assert!(
        history.contains(
            "[kitchen]  added a demonstration of kitchen (2 placements)  — \"mine.json\""
        ),
        "{history}"
    );
}

#[test]
fn bad_files_are_clear_errors_and_store_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let add = |file: &str| {
        fails(
            &db,
            &["demo", "add", "--user", "ann", "--scene", "kitchen", file],
        )
    };

    let f = write(
        dir.path(),
        "typo.json",
        &json!({"placements": [{"object": "aples", "receptacle": "fridge_interior"}]}),
    );
    let e = add(s(&f));
    assert!(
        e.contains(
            "typo.json: placements[0].object: no object 'aples' in kitchen; the nearest are: apples"
        ),
        "{e}"
    );
    let f = write(
        dir.path(),
        "shelf.json",
        &json!({"placements": [{"object": "apples", "receptacle": "top shelf"}]}),
    );
    assert!(add(s(&f)).contains("shelf.json: placements[0].receptacle: no receptacle 'top shelf' in kitchen; the nearest are:"));
    let f = write(
        dir.path(),
        "room.json",
        &json!({"scene": "living_room", "placements": [{"object": "apples", "receptacle": "drawers"}]}),
    );
    let e = add(s(&f));
    assert!(
        e.contains(
            "room.json: scene: this demonstration is of the scene 'living_room', not 'kitchen'"
        ),
        "{e}"
    );
    let f = dir.path().join("text.json");
    std::fs::write(&f, "apples go in the fridge").unwrap();
    assert!(add(s(&f)).contains("text.json: (file): not JSON"));
    let f = write(dir.path(), "empty.json", &json!({"placements": []}));
    assert!(add(s(&f)).contains("empty.json: placements: empty"));
    let f = write(
        dir.path(),
        "twice.json",
        &json!({"placements": [
        {"object": "apples", "receptacle": "drawers"}, {"object": "apples", "receptacle": "countertop"}]}),
    );
    assert!(add(s(&f)).contains("twice.json: placements[1].object"));
    let f = write(
        dir.path(),
        "far.json",
        &json!({"placements": [{"object": "apples", "receptacle": "drawers", "position": [1e9, 0, 0]}]}),
    );
    assert!(add(s(&f)).contains("far.json: placements[0].position"));
    let e = add("/dev/zero");
    assert!(
        e.contains("cannot read the demonstration file /dev/zero: not a regular file"),
        "{e}"
    );
    assert!(
        add(s(&dir.path().join("missing.json"))).contains("cannot read the demonstration file")
    );
    assert!(
        fails(
            &db,
            &["demo", "add", "--user", "ann", "--scene", "attic", s(&f)]
        )
        .contains("attic")
    );
    assert!(list_json(&db, "ann").is_empty(), "nothing stored");
    // The same checks for plan --demo, naming the file.
    let f = write(
        dir.path(),
        "typo2.json",
        &json!({"placements": [{"object": "kettel", "receptacle": "countertop"}]}),
    );
    let e = fails(
        &db,
        &[
            "plan",
            "--scene",
            "kitchen",
            "--profile",
            "balanced",
            "--demo",
            s(&f),
        ],
    );
    let said = "typo2.json: placements[0].object: no object 'kettel' in kitchen; the nearest are:";
    assert!(e.contains(said) && e.contains("electric kettle"), "{e}");
}

#[test]
fn plan_uses_the_stored_demonstrations_then_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let stored = write(dir.path(), "mine.json", &mine());
    demo_add(&db, "ann", "kitchen", s(&stored));
    let one = write(
        dir.path(),
        "one.json",
        &json!({"placements": [
        {"object": "apples", "receptacle": "bowl_on_kitchen_island"},
        {"object": "electric kettle", "receptacle": "countertop"}]}),
    );
    let two = write(
        dir.path(),
        "two.json",
        &json!({"placements": [{"object": "tea towel", "receptacle": "oven handle bar"}]}),
    );
    let plan = |extra: &[&str]| -> Value {
        let mut args = vec!["plan", "--scene", "kitchen", "--iterations", "50", "--json"];
        args.extend_from_slice(extra);
        serde_json::from_str(&ok(&db, &args)).unwrap()
    };
    let p = plan(&["--user", "ann", "--demo", s(&one), "--demo", s(&two)]);
    assert_eq!(
        p["demonstration"],
        json!({"objects": 4, "source": format!("stored #13 (mine.json) + {} + {}", s(&one), s(&two))})
    );
    assert_eq!(plan(&["--user", "ann"])["demonstration"]["objects"], 2);
    assert_eq!(
        plan(&["--profile", "balanced", "--demo", s(&two)])["demonstration"]["objects"],
        1
    );
    assert_eq!(
        plan(&["--profile", "balanced"])["demonstration"],
        Value::Null
    );
    // Another room has none of them.
    let p: Value = serde_json::from_str(&ok(
        &db,
        &[
            "plan",
            "--scene",
            "living_room",
            "--user",
            "ann",
            "--iterations",
            "50",
            "--json",
        ],
    ))
    .unwrap();
    assert_eq!(p["demonstration"], Value::Null);
}

#[test]
fn a_stored_demonstration_that_no_longer_fits_is_a_notice() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    demo_add(
        &db,
        "ann",
        "kitchen",
        s(&write(dir.path(), "mine.json", &mine())),
    );
    ok(
        &db,
        &[
            "demo",
            "add",
            "--user",
            "ann",
            "--scene",
            "kitchen",
            s(&write(
                dir.path(),
                "towel.json",
                &json!({"placements": [{"object": "tea_towel", "receptacle": "oven_handle_bar"}]}),
            )),
        ],
    );
    // The same kitchen with the cutlery renamed away.
    let text = whereto::scene::REFERENCE_SCENES[0]
        .1
        .replace("\"cutlery\"", "\"forks\"");
    let scene = dir.path().join("kitchen2.json");
    std::fs::write(&scene, text).unwrap();
    let (success, out, err) = run(
        &db,
        &[
            "plan",
            "--scene",
            s(&scene),
            "--user",
            "ann",
            "--iterations",
            "50",
            "--json",
        ],
    );
    assert!(success, "{err}");
    let p: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        p["demonstration"],
        json!({"objects": 1, "source": "stored #14 (towel.json)"})
    );
    let notices: Vec<&str> = p["notices"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(
        notices.iter().any(|n| n
            .contains("a stored demonstration no longer fits kitchen and was left out")
            && n.contains("stored #13 (mine.json): placements[1].object: no object 'cutlery'")),
        "{notices:?}"
    );
    assert!(
        err.contains("note: a stored demonstration no longer fits kitchen"),
        "{err}"
    );
    // demo list still shows both (it does not read the room).
    assert_eq!(list_json(&db, "ann").len(), 2);
    assert_eq!(
        ok(
            &db,
            &[
                "demo",
                "list",
                "--user",
                "ann",
                "--scene",
                s(&scene),
                "--json"
            ]
        )
        .matches("\"id\"")
        .count(),
        2
    );
}

#[test]
fn profile_files_carry_demonstrations() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let f = write(dir.path(), "mine.json", &mine());
    demo_add(&db, "ann", "kitchen", s(&f));
    demo_add(&db, "ann", "kitchen", s(&f));
    ok(&db, &["demo", "delete", "--user", "ann", "13"]);
    let file = dir.path().join("ann.json");
    ok(&db, &["profile", "export", "ann", "--out", s(&file)]);
    let exported: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let kinds: Vec<&str> = exported["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|e| e["kind"].as_str())
        .collect();
    assert_eq!(kinds.iter().filter(|k| **k == "demo_add").count(), 2);
    assert!(kinds.contains(&"demo_delete"));

    // Into another database, where ids start afresh, and into this one under a new name.
    let other = dir.path().join("other.db");
    new_user(&other, "zed");
    ok(&other, &["profile", "import", s(&file), "--as", "ann"]);
    ok(&db, &["profile", "import", s(&file), "--as", "ann2"]);
    for (d, user) in [(&other, "ann"), (&db, "ann2")] {
        let list = list_json(d, user);
        assert_eq!(list.len(), 1, "{user}: the deleted one stays deleted");
        assert_eq!(list[0]["placements"], 2);
        assert_eq!(list[0]["words"], "mine.json");
        // And undo still walks back through them.
        ok(
            d,
            &["demo", "delete", "--user", user, &list[0]["id"].to_string()],
        );
        assert!(list_json(d, user).is_empty());
        ok(d, &["profile", "undo", user]);
        assert_eq!(list_json(d, user).len(), 1);
    }
    // A file whose deletion names no demonstration is refused, naming the field.
    let mut bad = exported.clone();
    let events = bad["events"].as_array_mut().unwrap();
    let k = events
        .iter()
        .position(|e| e["kind"] == "demo_delete")
        .unwrap();
    events[k]["payload"]["of"] = json!(1);
    let badf = write(dir.path(), "bad.json", &bad);
    let e = fails(&db, &["profile", "import", s(&badf), "--as", "ann3"]);
    assert!(
        e.contains(&format!(
            "events[{k}].payload.of: no earlier demo_add event has id 1"
        )),
        "{e}"
    );
}

#[test]
fn reading_commands_create_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("none.db");
    let e = fails(&db, &["demo", "list", "--user", "ann"]);
    assert!(e.contains("unknown user 'ann'"), "{e}");
    assert!(!db.exists(), "a read-only command created the database");
}

#[test]
fn every_session_of_the_person_has_their_demonstrations() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    new_user(&db, "ann");
    let f = write(dir.path(), "mine.json", &mine());
    demo_add(&db, "ann", "kitchen", s(&f));
    let towel = write(
        dir.path(),
        "towel.json",
        &json!({"placements": [{"object": "apples", "receptacle": "countertop"}]}),
    );
    demo_add(&db, "ann", "kitchen", s(&towel));
    let store = Store::open_read_only(&db).unwrap();
    let session = Session::open("kitchen", Whose::User("ann".into()), Some(&store)).unwrap();
    assert_eq!(session.demonstrations.len(), 2);
    assert_eq!(session.demonstrations[0].source, "stored #13 (mine.json)");
    assert_eq!(session.demonstrations[1].source, "stored #14 (towel.json)");
    // Later wins per object: the apples on the countertop.
    let merged = whereto::learn::Demonstration::merge(&session.demonstrations);
    let k = session.scene();
    let apples = k.objects.iter().position(|o| o.id == "apples").unwrap();
    let counter = k
        .receptacles
        .iter()
        .position(|r| r.id == "countertop")
        .unwrap();
    assert_eq!(merged.receptacle_of(k.n_objects())[apples], Some(counter));
    let other = Session::open("living_room", Whose::User("ann".into()), Some(&store)).unwrap();
    assert!(other.demonstrations.is_empty());
    let nobody = Session::open("kitchen", Whose::Default, None).unwrap();
    assert!(nobody.demonstrations.is_empty());
}

/// A names-only closet whose receptacles' names say nothing of the rule, and a
/// demonstration of two light and two dark examples: (the scene file, the demonstration).
fn closet_by_shade(dir: &Path) -> (PathBuf, PathBuf) {
    let scene = write(
        dir,
        "closet.json",
        &json!({"id": "closet", "receptacles": ["drawer", "closet"], "objects": [
            "yellow shirt", "white socks", "dark purple shirt", "black shirt",
            "cream sweater", "light blue blouse", "navy jeans", "charcoal hoodie"]}),
    );
    let demo = write(
        dir,
        "shown.json",
        &json!({"scene": "closet", "placements": [
            {"object": "yellow shirt", "receptacle": "drawer"},
            {"object": "white socks", "receptacle": "drawer"},
            {"object": "dark purple shirt", "receptacle": "closet"},
            {"object": "black shirt", "receptacle": "closet"}]}),
    );
    (scene, demo)
}

/// `chat --demo FILE`: a chat that starts from the plan learned from a demonstration
/// file, with the demonstration's weights when none are given, and stores nothing.
#[test]
fn a_chat_starts_from_what_a_demonstration_file_taught() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let (scene, demo) = closet_by_shade(dir.path());
    let out = whereto(&db)
        .env("WHERETO_EMBED", "lexical")
        .args(["chat", "--scene", s(&scene), "--demo", s(&demo)])
        .write_stdin("why are the navy jeans there?\nquit\n")
        .output()
        .expect("runs");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{stderr}");
    assert!(
        stdout.contains("weights from your demonstration (4 choices)"),
        "{stdout}"
    );
    assert!(stdout.contains("  navy jeans → closet"), "{stdout}");
    assert!(
        stdout.contains("Navy jeans → closet, mainly for commonsense appropriateness: like the dark purple shirt, which you put there: you sort by how light or dark things are"),
        "{stdout}"
    );
    assert!(!db.exists(), "a chat nobody is named in stores nothing");
    // Without a person, weights or a demonstration, it asks who is talking.
    let err = fails(&db, &["chat", "--scene", s(&scene)]);
    assert!(err.contains("--weights / --profile / --demo FILE"), "{err}");
    // A bad file is a clear error naming it.
    let bad = write(
        dir.path(),
        "bad.json",
        &json!({"placements": [{"object": "sock puppet", "receptacle": "drawer"}]}),
    );
    let err = fails(&db, &["chat", "--scene", s(&scene), "--demo", s(&bad)]);
    assert!(
        err.contains("bad.json") && err.contains("sock puppet"),
        "{err}"
    );
}

/// TidyBot's light/dark rule through the binary: a names-only closet whose receptacles'
/// names say nothing of the rule, two light and two dark examples, and the unshown
/// clothes follow their shade, with explanations that say so. Lexical embeddings, so
/// the figure does not depend on the model installed.
#[test]
fn a_rule_by_shade_generalises_and_is_cited() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let (scene, demo) = closet_by_shade(dir.path());
    let lexical = |args: &[&str]| common::json_lexical(&db, args);
    let plan = |extra: &[&str]| -> Value {
        let mut args = vec!["plan", "--scene", s(&scene), "--json"];
        args.extend_from_slice(extra);
        lexical(&args)
    };
    let p = plan(&["--demo", s(&demo)]);
    let rule = &p["demonstration"]["colour_rule"];
    assert_eq!(rule["by"], "lightness", "{rule}");
    assert_eq!(rule["coloured_examples"], 4, "{rule}");
    assert!(
        rule["posterior"].as_f64().is_some_and(|x| x > 0.5),
        "{rule}"
    );
    let placed = |p: &Value, object: &str| -> (String, String) {
        let x = placement(p, object);
        (
            x["receptacle"].as_str().unwrap().to_string(),
            x["explanation"].as_str().unwrap().to_string(),
        )
    };
    for (object, light) in [
        ("cream_sweater", true),
        ("light_blue_blouse", true),
        ("navy_jeans", false),
        ("charcoal_hoodie", false),
    ] {
        let (r, why) = placed(&p, object);
        assert_eq!(
            r,
            if light { "drawer" } else { "closet" },
            "{object}: {why}"
        );
        assert!(
            why.contains("you sort by how light or dark things are"),
            "{object}: {why}"
        );
    }
    // `explain --demo` explains the same plan, in the same words.
    let why = lexical(&[
        "explain",
        "--scene",
        s(&scene),
        "--demo",
        s(&demo),
        "--object",
        "navy jeans",
        "--json",
    ]);
    assert_eq!(
        why["explanation"].as_str(),
        Some(placed(&p, "navy_jeans").1.as_str()),
        "{why}"
    );
    // Without the examples, nothing says so.
    let none = plan(&[]);
    let (_, why) = placed(&none, "navy_jeans");
    assert!(!why.contains("light or dark"), "{why}");
    // Stored for a person, the hints name the scene file, and `learn` shows the rule.
    new_user(&db, "ann");
    let added = demo_add(&db, "ann", s(&scene), s(&demo));
    let hint = format!("`whereto plan --user ann --scene {}`", s(&scene));
    assert!(added.contains(&hint), "{added}");
    let as_json: Value = serde_json::from_str(&ok(
        &db,
        &["learn", "--user", "ann", "--scene", s(&scene), "--json"],
    ))
    .unwrap();
    assert_eq!(as_json["colour_rule"]["by"], "lightness", "{as_json}");
    let learned = ok(&db, &["learn", "--user", "ann", "--scene", s(&scene)]);
    assert!(
        learned.contains("sorting by how light or dark things are: posterior"),
        "{learned}"
    );
    assert!(
        learned.contains(&format!("`whereto chat --user ann --scene {}`", s(&scene))),
        "{learned}"
    );
}

/// A person who has only shown whereto a room (`demo add` creates them, with no
/// questionnaire) gets the weights their demonstration implies: the plan `demo add`
/// suggests works as printed, `chat` and `explain` plan with them, and without any
/// demonstration the error says how to give weights. In a chat, undoing the stored
/// demonstration keeps what the `--demo` file showed.
#[test]
fn a_person_who_only_demonstrated_plans_with_the_weights_it_implies() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let (scene, shown) = closet_by_shade(dir.path());
    let lexical = |args: &[&str]| common::json_lexical(&db, args);
    let run_lexical = |args: &[&str], stdin: &str| common::run_lexical(&db, args, stdin);
    let added = demo_add(&db, "ana", s(&scene), s(&shown));
    // The hint, as printed: `whereto plan --user ana --scene …` plans with it.
    let hint = added
        .split('`')
        .find(|c| c.starts_with("whereto plan"))
        .unwrap_or_else(|| panic!("a plan hint in {added}"));
    let mut args: Vec<&str> = hint.split_whitespace().skip(1).collect();
    args.push("--json");
    let p = lexical(&args);
    assert_eq!(p["weights_source"], "demonstration", "{p}");
    assert_eq!(p["demonstration"]["objects"], 4, "{p}");
    let navy = placement(&p, "navy_jeans");
    assert_eq!(navy["receptacle"], "closet", "{p}");
    // The profile says where the plans' weights come from.
    let shown_profile = ok(&db, &["profile", "show", "ana"]);
    assert!(
        shown_profile.contains("use the weights its demonstrations imply"),
        "{shown_profile}"
    );
    let listed = ok(&db, &["profile", "list"]);
    assert!(listed.contains("no weights yet (demonstrated)"), "{listed}");
    let (success, learned, err) =
        run_lexical(&["learn", "--user", "ana", "--scene", s(&scene)], "");
    assert!(success, "{err}");
    assert!(learned.contains("(stored: none yet)"), "{learned}");
    assert!(!learned.contains("(stored: from"), "{learned}");
    let (success, out, err) = run_lexical(
        &[
            "explain",
            "--user",
            "ana",
            "--scene",
            s(&scene),
            "--object",
            "navy jeans",
        ],
        "",
    );
    assert!(success && out.contains("Navy jeans → closet"), "{out}{err}");
    // A chat with a file on top: undoing the stored demonstration keeps the file's.
    let jeans = write(
        dir.path(),
        "jeans.json",
        &json!({"scene": "closet", "placements": [
            {"object": "navy jeans", "receptacle": "drawer"}]}),
    );
    let (success, out, err) = run_lexical(
        &[
            "chat",
            "--user",
            "ana",
            "--scene",
            s(&scene),
            "--demo",
            s(&jeans),
        ],
        "undo\nwhy are the navy jeans there?\nquit\n",
    );
    assert!(success, "{err}");
    assert_eq!(
        out.matches("weights from your demonstration").count(),
        1,
        "one notice of the inferred weights: {out}"
    );
    assert!(
        out.contains("Undid: the demonstration of the room ("),
        "{out}"
    );
    assert!(
        out.contains("Navy jeans → drawer, mainly for spatial practicality: this is their natural spot, by the spot where you put them"),
        "the file's placement outlives the undo: {out}"
    );
    // Undoing the only demonstration in a chat: the weights it implied go with it, and
    // the person is told they have none.
    demo_add(&db, "ana", s(&scene), s(&shown));
    let (success, out, err) = run_lexical(
        &["chat", "--user", "ana", "--scene", s(&scene)],
        "undo\nquit\n",
    );
    assert!(success, "{err}");
    let undone = out.split("Undid:").nth(1).expect("undid");
    assert!(
        undone.contains("Weights: spatial") && undone.contains("commonsense 0.26 → 0.25"),
        "back to balanced: {out}"
    );
    assert!(
        undone.contains("has no weights yet")
            && undone.contains("meanwhile the plan uses balanced weights"),
        "{out}"
    );
    // Nothing to learn from: the error says how to give weights, a demonstration too.
    let (success, _, err) = run_lexical(&["plan", "--user", "ana", "--scene", s(&scene)], "");
    assert!(
        !success,
        "with the demonstration undone there are no weights"
    );
    assert!(
        err.contains("has no weights yet") && err.contains("whereto demo add"),
        "{err}"
    );
}

/// Receptacles named for a shade ("whites basket", "darks basket") count as examples of
/// it: the laundry's one dark example, alone in the darks basket, can then be predicted,
/// the rule by shade is surer than with the same room's plain names, and the navy hoodie
/// joins the black jeans. Lexical embeddings, so the figures do not depend on the model.
#[test]
fn receptacles_named_for_a_shade_count_as_examples() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let room = |name: &str, receptacles: [&str; 3]| {
        let scene = write(
            dir.path(),
            &format!("{name}.json"),
            &json!({"id": name, "receptacles": receptacles, "objects": [
                "white t-shirt", "black jeans", "silk scarf", "white socks", "navy hoodie",
                "white pillowcase", "black leggings", "silk blouse"]}),
        );
        let shown = write(
            dir.path(),
            &format!("{name}_shown.json"),
            &json!({"scene": name, "placements": [
                {"object": "white t-shirt", "receptacle": receptacles[0]},
                {"object": "black jeans", "receptacle": receptacles[1]},
                {"object": "silk scarf", "receptacle": receptacles[2]},
                {"object": "white socks", "receptacle": receptacles[0]}]}),
        );
        common::json_lexical(
            &db,
            &["plan", "--scene", s(&scene), "--demo", s(&shown), "--json"],
        )
    };
    let named = room(
        "laundry",
        ["whites basket", "darks basket", "delicates bag"],
    );
    let plain = room("plain", ["basket", "hamper", "bag"]);
    let rule = |p: &Value| p["demonstration"]["colour_rule"].clone();
    assert_eq!(rule(&named)["named_receptacles"], 2, "{named}");
    assert_eq!(rule(&plain)["named_receptacles"], 0, "{plain}");
    assert_eq!(rule(&named)["coloured_examples"], 3, "{named}");
    let posterior = |p: &Value| rule(p)["posterior"].as_f64().expect("a posterior");
    assert!(posterior(&named) > posterior(&plain), "{named}\n{plain}");
    let hoodie = placement(&named, "navy_hoodie");
    assert_eq!(hoodie["receptacle"], "darks_basket", "{hoodie}");
    let why = hoodie["explanation"].as_str().unwrap_or_default();
    assert!(why.contains("the black jeans"), "{why}");
}

#[test]
fn a_room_of_names_takes_its_id_from_its_name_or_file_and_a_demonstration_may_name_it() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let lists = json!({
        "receptacles": ["basket", "drawer"],
        "objects": ["yellow shirt", "black shirt", "white socks"]
    });
    // No id: from the name, else from the file's name; scene show says which.
    let mut named = lists.clone();
    named["name"] = json!("Laundry Corner");
    let named = write(dir.path(), "room.json", &named);
    let unnamed = write(dir.path(), "Wash day.json", &lists);
    for (file, id, from) in [
        (&named, "laundry_corner", "derived from the name"),
        (&unnamed, "wash_day", "derived from the file name"),
    ] {
        let shown: Value =
            serde_json::from_str(&ok(&db, &["scene", "show", s(file), "--json"])).unwrap();
        assert_eq!(shown["id"], id, "{shown}");
        assert_eq!(shown["provenance"]["scene_id"], from, "{shown}");
    }
    // A demonstration names the room by its id or its name, in any case.
    for scene in ["laundry_corner", "Laundry corner", "LAUNDRY CORNER"] {
        let demo = write(
            dir.path(),
            "shown.json",
            &json!({"scene": scene, "placements": [{"object": "Yellow Shirt", "receptacle": "drawer"}]}),
        );
        let plan: Value = serde_json::from_str(&ok(
            &db,
            &["plan", "--scene", s(&named), "--demo", s(&demo), "--json"],
        ))
        .unwrap();
        assert_eq!(plan["demonstration"]["objects"], 1, "{scene}: {plan}");
    }
    let other = write(
        dir.path(),
        "other.json",
        &json!({"scene": "laundry", "placements": [{"object": "yellow shirt", "receptacle": "drawer"}]}),
    );
    let e = fails(&db, &["plan", "--scene", s(&named), "--demo", s(&other)]);
    assert!(
        e.contains("other.json: scene: this demonstration is of the scene 'laundry', not 'laundry_corner' (\"Laundry Corner\")"),
        "{e}"
    );
    // A room with neither id nor name nor a usable file name is an error naming the field.
    let nameless = write(dir.path(), "___.json", &lists);
    let e = fails(&db, &["scene", "show", s(&nameless)]);
    assert!(
        e.contains("___.json: id: expected the scene's id or name (a string)"),
        "{e}"
    );
    let bad = write(
        dir.path(),
        "bad.json",
        &json!({"id": 7, "receptacles": ["basket"], "objects": ["sock"]}),
    );
    let e = fails(&db, &["scene", "show", s(&bad)]);
    assert!(
        e.contains("bad.json: id: expected the scene's id (a non-empty string)"),
        "{e}"
    );
}

/// `whereto eval` with demonstrations: the objects a demonstration showed are scored apart
/// from the rest, and `--show F --splits K` shows a seeded part of the ground truth and
/// scores the plan on the others, each split planned exactly as `--demo` would plan it.
#[test]
fn eval_scores_what_the_demonstration_did_not_show() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    // A whole arrangement, as a demonstration file by names (the "cold keeper").
    let arrangement = [
        ("apples", "fridge interior"),
        ("bananas", "fridge interior"),
        ("bag of potatoes", "fridge interior"),
        ("cracker box", "upper cupboards"),
        ("spice jar", "upper cupboards"),
        ("cutlery", "drawers"),
        ("electric kettle", "countertop"),
        ("reusable shopping bags", "lower cabinet"),
        ("surface cleaner bottle", "lower cabinet"),
        ("tea towel", "oven handle bar"),
    ];
    let placements = |pairs: &[(&str, &str)]| -> Value {
        json!({"scene": "kitchen", "placements": pairs.iter()
            .map(|(o, r)| json!({"object": o, "receptacle": r})).collect::<Vec<_>>()})
    };
    let truth = write(dir.path(), "truth.json", &placements(&arrangement));
    let half = write(dir.path(), "half.json", &placements(&arrangement[..5]));
    let eval = |extra: &[&str]| -> Value {
        let mut args = vec!["eval", "--scene", "kitchen", "--truth", s(&truth), "--json"];
        args.extend_from_slice(extra);
        common::json_lexical(&db, &args)
    };
    let v = eval(&["--demo", s(&half)]);
    assert_eq!(v["objects"], 10, "{v}");
    assert_eq!(v["demonstrated"], 5, "{v}");
    let per = v["per_object"].as_array().unwrap();
    let hidden: Vec<&Value> = per.iter().filter(|p| p["demonstrated"] == false).collect();
    assert_eq!(hidden.len(), 5);
    let right = hidden.iter().filter(|p| p["match"] == true).count();
    assert_eq!(v["not_demonstrated"]["objects"], 5, "{v}");
    assert!(
        (v["not_demonstrated"]["accuracy"].as_f64().unwrap() - right as f64 / 5.0).abs() < 1e-12
    );
    // Without a demonstration there is nothing held out to report.
    assert_eq!(eval(&[])["not_demonstrated"], Value::Null);
    // The same truth as a map of ids and names scores the same.
    let map: serde_json::Map<String, Value> = arrangement
        .iter()
        .map(|(o, r)| (o.to_string(), json!(r.replace(' ', "_"))))
        .collect();
    let as_map = write(dir.path(), "map.json", &Value::Object(map));
    let m = common::json_lexical(
        &db,
        &[
            "eval",
            "--scene",
            "kitchen",
            "--truth",
            s(&as_map),
            "--demo",
            s(&half),
            "--json",
        ],
    );
    assert_eq!(m["per_object"], v["per_object"]);

    // Seeded splits: deterministic, each a part shown and the rest scored.
    let splits = eval(&["--show", "0.5", "--splits", "3", "--split-seed", "11"]);
    assert_eq!(
        splits,
        eval(&["--show", "0.5", "--splits", "3", "--split-seed", "11"])
    );
    let rows = splits["splits"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    let mut right = 0;
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row["seed"], 11 + k as u64);
        assert_eq!(row["shown"].as_array().unwrap().len(), 5, "{row}");
        assert_eq!(row["held_out"], 5, "{row}");
        assert_eq!(row["weights_source"], "demonstration", "{row}");
        right += row["right"].as_u64().unwrap();
    }
    assert_eq!(splits["right"], right);
    assert_eq!(splits["held_out"], 15);
    assert_ne!(
        rows[0]["shown"], rows[1]["shown"],
        "another seed, another split"
    );
    // A split plans as `--demo` with its shown part would.
    let shown: Vec<(&str, &str)> = rows[0]["shown"]
        .as_array()
        .unwrap()
        .iter()
        .map(|id| {
            let id = id.as_str().unwrap();
            *arrangement
                .iter()
                .find(|(o, _)| o.replace(' ', "_") == id)
                .expect("a shown object of the arrangement")
        })
        .collect();
    let part = write(dir.path(), "part.json", &placements(&shown));
    let with_file = eval(&["--demo", s(&part)]);
    let held: Vec<&Value> = with_file["per_object"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["demonstrated"] == false)
        .collect();
    let as_split: Vec<&Value> = rows[0]["per_object"].as_array().unwrap().iter().collect();
    assert_eq!(held.len(), as_split.len());
    for (a, b) in held.iter().zip(&as_split) {
        assert_eq!(
            (&a["object"], &a["plan"]),
            (&b["object"], &b["plan"]),
            "{a} {b}"
        );
    }

    // Usage errors and bad truths are clear.
    for bad in [
        vec!["--show", "1"],
        vec!["--show", "0"],
        vec!["--show", "half"],
        vec!["--splits", "3"],
        vec!["--show", "0.5", "--splits", "0"],
    ] {
        let mut args = vec!["eval", "--scene", "kitchen", "--truth", s(&truth)];
        args.extend_from_slice(&bad);
        let out = whereto(&db).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
    }
    let twice = write(
        dir.path(),
        "twice.json",
        &json!({"apples": "drawers", "Apples": "countertop"}),
    );
    let e = fails(&db, &["eval", "--scene", "kitchen", "--truth", s(&twice)]);
    assert!(
        e.contains(
            "twice.json: apples is named twice ('apples' and 'Apples'); give each object once"
        ),
        "{e}"
    );
    let one = write(dir.path(), "one.json", &json!({"apples": "drawers"}));
    let e = fails(
        &db,
        &[
            "eval",
            "--scene",
            "kitchen",
            "--truth",
            s(&one),
            "--show",
            "0.5",
        ],
    );
    assert!(
        e.contains("one.json: --show needs a ground truth of two objects or more"),
        "{e}"
    );
    let typo = write(dir.path(), "typo.json", &json!({"aples": "drawers"}));
    let e = fails(&db, &["eval", "--scene", "kitchen", "--truth", s(&typo)]);
    assert!(
        e.contains("typo.json: no object 'aples' in kitchen; the nearest are: apples"),
        "{e}"
    );
}

/// A kitchen demonstration against what most people expect: the kettle in the low
/// cabinet, the shopping bags on the countertop (and the apples in the fridge).
fn kettle_in_the_low_cabinet(dir: &Path) -> PathBuf {
    write(
        dir,
        "k.json",
        &json!({"scene": "kitchen", "placements": [
            {"object": "electric kettle", "receptacle": "lower cabinet"},
            {"object": "reusable shopping bags", "receptacle": "countertop"},
            {"object": "apples", "receptacle": "fridge interior"}]}),
    )
}

/// What a demonstration implies about usage ("personal usage where the demonstration
/// implies it"): learned for the shown objects, until the person says how often they use
/// one — then their word is kept, and `learn` says so.
#[test]
fn a_demonstration_implies_usage_until_the_person_states_it() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let demo = kettle_in_the_low_cabinet(dir.path());
    demo_add(&db, "ann", "kitchen", s(&demo));
    // A session learns again when the person states a usage (as the conversation does
    // before it replans): the low cabinet's α is then read with the kettle's stated use;
    // the weights in force stay.
    {
        let store = Store::open_read_only(&db).unwrap();
        let mut session =
            Session::open("kitchen", Whose::User("ann".into()), Some(&store)).unwrap();
        let low = session.scene().receptacle_index("lower_cabinet").unwrap();
        let kettle = session.scene().object_index("electric_kettle").unwrap();
        let alpha = session.scene().receptacles[low].accessibility;
        let (weights, used) = (session.weights(), session.scene().objects[kettle].usage);
        assert!(
            !session.relearn_if_usage_changed(Some(&store)),
            "nothing changed"
        );
        let said = whereto::profile::Change::UsageSet {
            object: "electric_kettle".into(),
            usage: 21.0,
        };
        session.situation.apply(&said).unwrap();
        assert!(session.relearn_if_usage_changed(Some(&store)));
        assert!(!session.relearn_if_usage_changed(Some(&store)), "once");
        let scene = session.scene();
        assert!(scene.receptacles[low].accessibility > alpha, "{alpha}");
        assert_eq!(scene.objects[kettle].usage, 21.0);
        assert!(used < 21.0, "the demonstration had implied less: {used}");
        assert!(!scene.usage_learned.contains(&kettle));
        assert_eq!(session.weights(), weights);
    }
    let provenance = |db: &Path| -> Vec<String> {
        let v: Value = serde_json::from_str(&ok(
            db,
            &["learn", "--user", "ann", "--scene", "kitchen", "--json"],
        ))
        .unwrap();
        v["provenance"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p.as_str().unwrap().to_string())
            .collect()
    };
    let before = provenance(&db);
    assert!(
        before
            .iter()
            .any(|p| p.starts_with("usage: of 3 shown object(s), from how easy to reach")),
        "{before:?}"
    );
    let (success, _, err) = common::run_lexical(
        &db,
        &["chat", "--user", "ann", "--scene", "kitchen"],
        "I use the shopping bags twice a week\nquit\n",
    );
    assert!(success, "{err}");
    let after = provenance(&db);
    assert!(
        after
            .iter()
            .any(|p| p.starts_with("usage: of 2 shown object(s)")
                && p.ends_with("kept as stated: reusable shopping bags")),
        "{after:?}"
    );
}

/// What the person showed is planned where they showed it, even against what most
/// people expect (the kettle in the low cabinet), and the explanation says why.
#[test]
fn the_objects_shown_are_planned_where_they_were_shown() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let demo = kettle_in_the_low_cabinet(dir.path());
    let v: Value = serde_json::from_str(&ok(
        &db,
        &[
            "eval",
            "--scene",
            "kitchen",
            "--truth",
            s(&demo),
            "--demo",
            s(&demo),
            "--json",
        ],
    ))
    .unwrap();
    let rows = v["per_object"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for row in rows {
        assert_eq!(row["demonstrated"], true, "{row}");
        assert_eq!(row["match"], true, "{row}");
    }
    let out = ok(
        &db,
        &[
            "explain",
            "--scene",
            "kitchen",
            "--demo",
            s(&demo),
            "--object",
            "electric_kettle",
        ],
    );
    assert!(
        out.contains("Electric kettle → lower cabinet, mainly for commonsense appropriateness: this is where you put it."),
        "{out}"
    );
    assert!(!db.exists(), "nothing stored");
}
