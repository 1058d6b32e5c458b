//! A names-only room and what a demonstration teaches rest on sentence embeddings; when
//! the local model is not installed whereto falls back to the lexical ones, and `plan`
//! says so once (on stderr and in `--json`'s notices), whether the room's priors or the
//! learning asked for the vectors. Chosen on purpose (`WHERETO_EMBED=lexical`), it is
//! not a fallback and nothing is said; with no embeddings at all the room says what its
//! priors then are. Everything runs in a temporary directory, with
//! the data and config directories pointed into it (no model there).

mod common;

use serde_json::{Value, json};
use std::path::Path;

/// `whereto --db DB` with no model to be found and no embedding settings of the
/// machine's.
fn without_model(dir: &Path) -> assert_cmd::Command {
    let mut cmd = common::whereto(&dir.join("w.db"));
    for var in ["WHERETO_EMBED", "WHERETO_EMBED_MODEL", "WHERETO_CONFIG"] {
        cmd.env_remove(var);
    }
    cmd.env("HOME", dir)
        .env("XDG_DATA_HOME", dir.join("data"))
        .env("XDG_CONFIG_HOME", dir.join("config"));
    cmd
}

fn write(dir: &Path, name: &str, v: &Value) -> String {
    let p = dir.join(name);
    std::fs::write(&p, v.to_string()).expect("write a file in the temp dir");
    p.to_str().expect("a UTF-8 temp path").to_string()
}

/// A names-only pantry of two shelves holding `objects`, written into `dir`.
fn pantry(dir: &Path, objects: &[&str]) -> String {
    write(
        dir,
        "pantry.json",
        &json!({"id": "pantry", "receptacles": ["left shelf", "right shelf"], "objects": objects}),
    )
}

fn fallbacks(notices: &Value) -> usize {
    notices
        .as_array()
        .expect("notices")
        .iter()
        .filter(|n| n.as_str().is_some_and(|n| n.contains("lexical fallback")))
        .count()
}

fn plan_json(mut cmd: assert_cmd::Command, args: &[&str]) -> Value {
    let out = cmd.args(args).arg("--json").output().expect("runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

#[test]
fn planning_on_the_lexical_fallback_says_so_once() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let room = pantry(d, &["rice", "pasta", "crisps", "pretzels"]);
    let demo = write(
        d,
        "demo.json",
        &json!({"scene": "pantry", "placements": [
            {"object": "rice", "receptacle": "left shelf"},
            {"object": "crisps", "receptacle": "right shelf"}]}),
    );
    let kitchen_demo = write(
        d,
        "kitchen_demo.json",
        &json!({"scene": "kitchen", "placements": [
            {"object": "apples", "receptacle": "fridge_interior"}]}),
    );

    // The names-only room's priors, its learning, and both together: one notice.
    for args in [
        vec!["plan", "--scene", &room],
        vec!["plan", "--scene", &room, "--demo", &demo],
        vec!["plan", "--scene", "kitchen", "--demo", &kitchen_demo],
    ] {
        let plan = plan_json(without_model(d), &args);
        assert_eq!(
            fallbacks(&plan["notices"]),
            1,
            "{args:?}: {}",
            plan["notices"]
        );
    }
    let out = without_model(d)
        .args(["plan", "--scene", &room, "--demo", &demo])
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert_eq!(stderr.matches("is not installed").count(), 1, "{stderr}");
    assert!(stderr.contains("whereto model install"), "{stderr}");
    // The room's provenance keeps it too.
    let shown = plan_json(without_model(d), &["scene", "show", &room]);
    assert_eq!(fallbacks(&shown["provenance"]["vectors_notices"]), 1);

    // A reference scene without a demonstration asks for no vectors: nothing to say.
    let plain = plan_json(without_model(d), &["plan", "--scene", "kitchen"]);
    assert_eq!(fallbacks(&plain["notices"]), 0, "{}", plain["notices"]);
    // The lexical backend chosen on purpose is no fallback.
    let mut chosen = without_model(d);
    chosen.env("WHERETO_EMBED", "lexical");
    let plan = plan_json(chosen, &["plan", "--scene", &room, "--demo", &demo]);
    assert_eq!(fallbacks(&plan["notices"]), 0, "{}", plan["notices"]);
}

#[test]
fn a_names_only_room_without_any_embeddings_says_what_its_priors_are() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let room = pantry(d, &["rice", "pasta"]);
    // A port nothing listens on: the embedding server cannot be reached.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free local port")
        .port();
    let mut cmd = without_model(d);
    cmd.env("WHERETO_EMBED", "openai")
        .env("OPENAI_BASE_URL", format!("http://127.0.0.1:{port}/v1"))
        .env_remove("OPENAI_API_KEY");
    let plan = plan_json(cmd, &["plan", "--scene", &room]);
    let said: Vec<&str> = plan["notices"]
        .as_array()
        .expect("notices")
        .iter()
        .filter_map(Value::as_str)
        .filter(|n| n.starts_with("no sentence embeddings"))
        .collect();
    assert_eq!(said.len(), 1, "{}", plan["notices"]);
    assert!(
        said[0].contains(&format!("127.0.0.1:{port}")),
        "{}",
        said[0]
    );
    assert!(said[0].contains("neutral"), "{}", said[0]);
}
