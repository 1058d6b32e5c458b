//! Rooms given as a list of names, through the real binary (issue 11, "Any home from a
//! plain list"): `whereto scene new` from typed lines and from flags, validated as any
//! scene file and written safely; and `scene show --json` of a names-only scene, with
//! the id, name and provenance of every derived value. Everything runs in temporary
//! directories.

mod common;

use common::run as whereto;
use serde_json::{Value, json};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temp path")
}

/// (success, stdout, stderr) of `whereto --db DB ARGS` with `stdin`.
fn run(dir: &Path, args: &[&str], stdin: &str) -> (bool, String, String) {
    whereto(&dir.join("w.db"), args, stdin)
}

const TYPED: &str = "Laundry corner\nbasket, drawer\ntop shelf (1.8 m)\n\nyellow shirt, dark purple shirt\nsocks (7 a week)\n\n";

fn laundry() -> Value {
    json!({
        "id": "laundry_corner",
        "name": "Laundry corner",
        "receptacles": ["basket", "drawer", {"name": "top shelf", "height_m": 1.8}],
        "objects": ["yellow shirt", "dark purple shirt", {"name": "socks", "usage_per_week": 7}],
    })
}

#[test]
fn scene_new_from_typed_lines_writes_a_names_only_scene_to_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let (ok, out, err) = run(dir.path(), &["scene", "new"], TYPED);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON on stdout");
    assert_eq!(v, laundry());
    // Piped input gets no prompts; stdout is the file alone.
    assert!(!err.contains("Room name"), "{err}");
    // A typed line may end the input early: the lists end there.
    let (ok, out, err) = run(
        dir.path(),
        &["scene", "new", "--objects", "mug"],
        "Shelf\nshelf",
    );
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["receptacles"], json!(["shelf"]));
    assert_eq!(v["objects"], json!(["mug"]));
    assert_eq!(v["id"], "shelf");
}

#[test]
fn scene_new_from_flags_writes_a_file_that_plans() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("laundry.json");
    let (ok, out, err) = run(
        dir.path(),
        &[
            "scene",
            "new",
            "--name",
            "Laundry corner",
            "--receptacles",
            "basket, drawer, top shelf (1.8 m)",
            "--objects",
            "yellow shirt, dark purple shirt, socks (7 a week)",
            "--out",
            s(&file),
        ],
        "",
    );
    assert!(ok, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains(&format!(
            "wrote the scene laundry_corner (3 receptacles, 3 objects) to {}",
            file.display()
        )),
        "{err}"
    );
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(written, laundry());
    // It loads and plans like any scene file.
    let (ok, out, err) = run(
        dir.path(),
        &[
            "plan",
            "--scene",
            s(&file),
            "--profile",
            "balanced",
            "--iterations",
            "50",
            "--json",
        ],
        "",
    );
    assert!(ok, "{err}");
    let plan: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(plan["scene"], "laundry_corner");
    assert_eq!(plan["placements"].as_array().map(Vec::len), Some(3));
    // --id chooses the id.
    let (ok, out, _) = run(
        dir.path(),
        &[
            "scene",
            "new",
            "--name",
            "Laundry corner",
            "--id",
            "laundry",
            "--receptacles",
            "basket",
            "--objects",
            "sock",
        ],
        "",
    );
    assert!(ok);
    assert_eq!(
        serde_json::from_str::<Value>(&out).unwrap()["id"],
        "laundry"
    );
}

#[test]
fn scene_new_writes_safely() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("room.json");
    let args = |out: &str, force: bool| -> Vec<String> {
        let mut a: Vec<String> = [
            "scene",
            "new",
            "--name",
            "Room",
            "--receptacles",
            "box",
            "--objects",
            "ball",
            "--out",
            out,
        ]
        .map(str::to_string)
        .to_vec();
        if force {
            a.push("--force".into());
        }
        a
    };
    let go = |a: Vec<String>| {
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        run(dir.path(), &refs, "")
    };
    std::fs::write(&file, "keep me").unwrap();
    let (ok, _, err) = go(args(s(&file), false));
    assert!(!ok);
    assert!(
        err.contains(&format!(
            "{} exists; nothing was written (--force replaces it)",
            file.display()
        )),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    let (ok, _, err) = go(args(s(&file), true));
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(v["objects"], json!(["ball"]));
    // Not a regular file: refused, with --force too.
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let (ok, _, err) = go(args(s(&sub), true));
    assert!(!ok);
    assert!(
        err.contains("it is a directory, not a regular file"),
        "{err}"
    );
    #[cfg(unix)]
    {
        let victim = dir.path().join("victim.txt");
        std::fs::write(&victim, "keep").unwrap();
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        let (ok, _, err) = go(args(s(&link), true));
        assert!(!ok);
        assert!(err.contains("is a symbolic link"), "{err}");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep");
    }
    // No temporary file is left behind.
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".whereto-"))
        .collect();
    names.sort();
    assert!(names.is_empty(), "{names:?}");
}

#[test]
fn scene_new_is_as_strict_as_a_scene_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.json");
    let fails = |args: &[&str], stdin: &str| -> String {
        let mut all = vec!["scene", "new"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--out", s(&file)]);
        let (ok, out, err) = run(dir.path(), &all, stdin);
        assert!(!ok, "{args:?} succeeded: {out}");
        assert!(!file.exists(), "{args:?} wrote something");
        err
    };
    let e = fails(
        &[
            "--name",
            "x",
            "--receptacles",
            "box (5 m)",
            "--objects",
            "a",
        ],
        "",
    );
    assert!(
        e.contains("nothing was written: the new scene: receptacles[0].height_m: expected a value in [0, 3], got 5"),
        "{e}"
    );
    let e = fails(&[], "Attic\nbox\n\n\n");
    assert!(
        e.contains("no objects were typed: type the room's name, then its receptacles and a blank line, then its objects"),
        "{e}"
    );
    // Three lines without the blank one: the objects' line is read as receptacles, and
    // the error says how the lists end.
    let e = fails(&[], "Hall\ncoat hook, shoe rack\numbrella, keys\n");
    assert!(e.contains("no objects were typed"), "{e}");
    assert!(e.contains("or give --objects"), "{e}");
    let e = fails(&["--objects", "a"], "Attic\n\n");
    assert!(
        e.contains("no receptacles were typed") && e.contains("or give --receptacles"),
        "{e}"
    );
    let e = fails(
        &["--name", "x", "--objects", "a", "--receptacles", " , "],
        "",
    );
    assert!(
        e.contains("the new scene: receptacles: expected at least one receptacle"),
        "{e}"
    );
    let e = fails(&[], "");
    assert!(
        e.contains("no room name given: type one, or use --name"),
        "{e}"
    );
    let e = fails(&["--name", " ", "--receptacles", "a", "--objects", "b"], "");
    assert!(e.contains("--name: expected the room's name"), "{e}");
    let e = fails(&[], "Attic\nbox\n\nsocks (7)\n\n");
    assert!(
        e.contains("line 4: 'socks (7)': expected how often it is used, e.g. 'socks (7 a week)'"),
        "{e}"
    );
    let e = fails(
        &[
            "--name",
            "x",
            "--receptacles",
            "shelf (high 2)",
            "--objects",
            "a",
        ],
        "",
    );
    assert!(
        e.contains("--receptacles: 'shelf (high 2)': expected a height in metres"),
        "{e}"
    );
    let e = fails(
        &[
            "--name",
            "x",
            "--receptacles",
            "a",
            "--objects",
            "b (800 a week)",
        ],
        "",
    );
    assert!(e.contains("objects[0].usage_per_week"), "{e}");
    // What is allowed but perhaps not meant is said.
    let (ok, out, err) = run(
        dir.path(),
        &[
            "scene",
            "new",
            "--name",
            "kitchen",
            "--receptacles",
            "box, Box",
            "--objects",
            "mug (blue)",
        ],
        "",
    );
    assert!(ok, "{err}");
    assert!(
        err.contains("note: the receptacle 'Box' is listed twice: their ids are box and box_2"),
        "{err}"
    );
    assert!(
        err.contains("note: the id 'kitchen' is also a reference scene's"),
        "{err}"
    );
    // A parenthesis without a number is part of the name.
    assert_eq!(
        serde_json::from_str::<Value>(&out).unwrap()["objects"],
        json!(["mug (blue)"])
    );
}

#[test]
fn scene_show_of_a_names_only_scene_gives_every_value_its_provenance() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("laundry.json");
    let mut v = laundry();
    // One id given, and a name twice.
    v["objects"] = json!([
        "yellow shirt",
        {"name": "dark purple shirt", "id": "purple"},
        {"name": "socks", "usage_per_week": 7},
        "socks"
    ]);
    std::fs::write(&file, v.to_string()).unwrap();
    let (ok, out, err) = run(dir.path(), &["scene", "show", s(&file), "--json"], "");
    assert!(ok, "{err}");
    let shown: Value = serde_json::from_str(&out).unwrap();
    let objects = shown["objects"].as_array().unwrap();
    let ids: Vec<&str> = objects.iter().filter_map(|o| o["id"].as_str()).collect();
    assert_eq!(ids, ["yellow_shirt", "purple", "socks", "socks_2"]);
    let names: Vec<&str> = objects.iter().filter_map(|o| o["name"].as_str()).collect();
    assert_eq!(
        names,
        ["yellow shirt", "dark purple shirt", "socks", "socks"]
    );
    for o in objects {
        let p = &o["provenance"];
        for key in ["id", "name", "usage", "size", "spatial_prior", "tags"] {
            assert!(p[key].is_string(), "{key} of {o}");
        }
    }
    let by = |id: &str| {
        objects
            .iter()
            .find(|o| o["id"] == id)
            .map(|o| o["provenance"].clone())
            .unwrap()
    };
    assert_eq!(by("yellow_shirt")["id"], "derived from the name");
    assert_eq!(by("purple")["id"], "given");
    assert_eq!(by("socks_2")["id"], "derived from the name, made unique");
    assert_eq!(by("socks")["usage"], "given (usage_per_week)");
    assert_eq!(by("yellow_shirt")["usage"], "default: 1 a week");
    assert_eq!(
        by("yellow_shirt")["spatial_prior"],
        "none: f1 is neutral until a demonstration gives one"
    );
    let receptacles = shown["receptacles"].as_array().unwrap();
    let ids: Vec<&str> = receptacles
        .iter()
        .filter_map(|r| r["id"].as_str())
        .collect();
    assert_eq!(ids, ["basket", "drawer", "top_shelf"]);
    for r in receptacles {
        assert!(r["name"].is_string(), "{r}");
        for key in ["id", "name", "accessibility", "access", "surface", "height"] {
            assert!(r["provenance"][key].is_string(), "{key} of {r}");
        }
    }
    assert_eq!(
        receptacles[2]["provenance"]["accessibility"],
        "derived: from height_m 1.8 with the default reach model"
    );
    assert_eq!(
        receptacles[0]["provenance"]["accessibility"],
        "neutral (0.5): no height_m given"
    );
    // Every commonsense pair says where its score came from.
    let cs = shown["commonsense"].as_array().unwrap();
    assert_eq!(cs.len(), 4 * 3);
    assert!(
        cs.iter()
            .all(|c| c["source"].as_str().is_some_and(|s| !s.is_empty())),
        "{cs:?}"
    );
    // Affinities keep their reasons; the scene-wide provenance stays, without the
    // per-value table (shown beside each value instead).
    assert!(
        shown["affinities"]
            .as_array()
            .unwrap()
            .iter()
            .all(|a| a["reason"].is_string())
    );
    let provenance = shown["provenance"].as_object().unwrap();
    for key in [
        "format",
        "geometry",
        "ids",
        "accessibility",
        "usage",
        "spatial_prior",
        "affinities",
        "commonsense",
        "vectors",
    ] {
        assert!(provenance.contains_key(key), "{key}");
    }
    assert!(!provenance.contains_key("values"));
    // A metric scene has none of it.
    let (ok, out, _) = run(dir.path(), &["scene", "show", "kitchen", "--json"], "");
    assert!(ok);
    let k: Value = serde_json::from_str(&out).unwrap();
    assert!(k["objects"][0].get("provenance").is_none());
    assert!(k["commonsense"][0].get("source").is_none());

    // A person's usage replaces the derived one, and says so.
    let db = dir.path().join("w.db");
    common::new_user(&db, "ann");
    let (ok, _, err) = whereto(
        &db,
        &[
            "chat",
            "--user",
            "ann",
            "--scene",
            s(&file),
            "--iterations",
            "20",
        ],
        "I use the yellow shirt every day\n",
    );
    assert!(ok, "{err}");
    let (ok, out, err) = whereto(
        &db,
        &["scene", "show", s(&file), "--user", "ann", "--json"],
        "",
    );
    assert!(ok, "{err}");
    let shown: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(shown["objects"][0]["usage"], 7.0);
    assert_eq!(
        shown["objects"][0]["provenance"]["usage"],
        "the person's (ann)"
    );
    assert_eq!(
        shown["objects"][1]["provenance"]["usage"],
        "default: 1 a week"
    );
}

#[test]
fn priors_write_of_a_names_only_scene_says_which_pairs_the_llm_scored() {
    use wiremock::matchers::method;
    use wiremock::{Mock, MockServer, ResponseTemplate};
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("laundry.json");
    std::fs::write(&file, laundry().to_string()).unwrap();
    // A pretend model scoring every pair of the room.
    let scene = whereto::scenes::load_scene(s(&file)).unwrap();
    let scores: Vec<Value> = scene
        .objects
        .iter()
        .flat_map(|o| {
            scene
                .receptacles
                .iter()
                .map(move |r| json!({"object": o.id, "receptacle": r.id, "score": 0.7}))
        })
        .collect();
    let content = json!({ "scores": scores }).to_string();
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let server = rt.block_on(MockServer::start());
    rt.block_on(
        Mock::given(method("POST"))
            .respond_with(ResponseTemplate::new(200).set_body_json(json!({
                "id": "x", "object": "chat.completion", "model": "names-model",
                "choices": [{"index": 0, "message": {"role": "assistant", "content": content}, "finish_reason": "stop"}],
            })))
            .mount(&server),
    );
    let out = dir.path().join("laundry_llm.json");
    let url = format!("{}/v1", server.uri());
    let (ok, _, err) = run(
        dir.path(),
        &[
            "priors",
            "--scene",
            s(&file),
            "--llm",
            "ollama",
            "--llm-base-url",
            &url,
            "--llm-model",
            "names-model",
            "--write",
            s(&out),
        ],
        "",
    );
    assert!(ok, "{err}");
    let (ok, shown, err) = run(dir.path(), &["scene", "show", s(&out), "--json"], "");
    assert!(ok, "{err}");
    let shown: Value = serde_json::from_str(&shown).unwrap();
    let cs = shown["commonsense"].as_array().unwrap();
    assert_eq!(cs.len(), 9);
    for c in cs {
        assert_eq!(c["score"], 0.7, "{c}");
        assert_eq!(c["source"], "llm:names-model", "{c}");
    }
    // The rest of the per-value provenance is kept.
    assert_eq!(
        shown["objects"][2]["provenance"]["usage"],
        "given (usage_per_week)"
    );
}

#[test]
fn plan_json_of_a_names_only_scene_gives_each_placement_its_names() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("laundry.json");
    std::fs::write(&scene, laundry().to_string()).unwrap();
    let plan = common::json_lexical(
        &dir.path().join("w.db"),
        &["plan", "--scene", s(&scene), "--json"],
    );
    let placements = plan["placements"].as_array().expect("placements");
    assert_eq!(placements.len(), 3);
    let names = ["basket", "drawer", "top shelf"];
    for p in placements {
        // The ids stay as they were; the names the person wrote come beside them.
        let (id, name) = (
            p["object"].as_str().unwrap(),
            p["object_name"].as_str().unwrap(),
        );
        assert_eq!(id, name.replace(' ', "_"), "{p}");
        let receptacle = p["receptacle_name"].as_str().expect("a receptacle name");
        assert!(names.contains(&receptacle), "{p}");
        assert_eq!(p["receptacle"], receptacle.replace(' ', "_"), "{p}");
    }
    let socks = common::placement(&plan, "socks");
    assert_eq!(socks["object_name"], "socks");
}
