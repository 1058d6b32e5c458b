//! A names-only home of any size, through the real binary: a receptacle's `capacity`
//! (how many things it holds) is exact and the plan keeps to it; a home too large for a
//! cell for every object in every receptacle (1,000 things in 40 receptacles) shares a
//! room's 5,000 cells and plans; capacities that cannot work are refused, naming the
//! field. Everything runs in temporary directories, with the lexical embeddings.

mod common;

use common::{json_lexical, run_lexical};
use serde_json::{Value, json};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temp path")
}

fn write(dir: &Path, name: &str, v: &Value) -> String {
    let path = dir.join(name);
    std::fs::write(&path, v.to_string()).expect("write the room");
    s(&path).to_string()
}

/// Cells per receptacle id, from `scene show --json`.
fn cells(shown: &Value) -> Vec<(String, u64)> {
    shown["receptacles"]
        .as_array()
        .expect("receptacles")
        .iter()
        .map(|r| {
            let n = r["surfaces"]
                .as_array()
                .expect("surfaces")
                .iter()
                .map(|f| {
                    let g = f["slots"].as_array().expect("a grid");
                    g[0].as_u64().expect("nx") * g[1].as_u64().expect("ny")
                })
                .sum();
            (r["id"].as_str().expect("id").to_string(), n)
        })
        .collect()
}

#[test]
fn a_capacity_is_exact_and_the_plan_keeps_to_it() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let room = json!({
        "name": "Hall",
        "receptacles": [{"name": "key bowl", "capacity": 2}, "shoe rack", {"name": "coat hooks", "capacity": 3, "height_m": 1.6}],
        "objects": ["house keys", "car keys", "bike keys", "trainers", "boots", "raincoat"],
    });
    let file = write(dir.path(), "hall.json", &room);
    let shown = json_lexical(&db, &["scene", "show", &file, "--json"]);
    let c = cells(&shown);
    // 6 objects: the shoe rack, with no capacity, gets a 3 × 3 square, a cell for every
    // object.
    assert_eq!(
        c,
        vec![
            ("key_bowl".to_string(), 2),
            ("shoe_rack".to_string(), 9),
            ("coat_hooks".to_string(), 3)
        ]
    );
    let why = shown["receptacles"][0]["provenance"]["surface"].to_string();
    assert!(why.contains("capacity 2 given"), "{why}");
    let geometry = shown["provenance"]["geometry"].to_string();
    assert!(
        geometry.contains("capacities given for 2 receptacles"),
        "{geometry}"
    );
    // All three keys shown in the key bowl: a demonstration is evidence, not a pin, and
    // the bowl holds two, so the plan puts two there and the third elsewhere.
    let demo = json!({"scene": "hall", "placements": [
        {"object": "house keys", "receptacle": "key bowl"},
        {"object": "car keys", "receptacle": "key bowl"},
        {"object": "bike keys", "receptacle": "key bowl"},
    ]});
    let demo_file = write(dir.path(), "demo.json", &demo);
    let plan = json_lexical(
        &db,
        &[
            "plan",
            "--scene",
            &file,
            "--demo",
            &demo_file,
            "--weights",
            "0.25,0.25,0.25,0.25",
            "--json",
        ],
    );
    let in_bowl = plan["placements"]
        .as_array()
        .expect("placements")
        .iter()
        .filter(|p| p["receptacle"] == "key_bowl")
        .count();
    assert_eq!(in_bowl, 2, "{plan}");
    assert_eq!(plan["placements"].as_array().map(Vec::len), Some(6));
}

#[test]
fn a_whole_home_of_names_shares_the_cells_and_plans() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let colours = [
        "red", "blue", "green", "black", "white", "grey", "pink", "brown", "yellow", "orange",
        "purple", "navy", "beige", "gold", "silver", "teal", "cream", "olive", "maroon", "tan",
        "ivory", "coral", "lilac", "amber", "mint",
    ];
    let things = [
        "mug", "plate", "towel", "shirt", "sock", "book", "pen", "cup", "bowl", "lamp", "box",
        "bag", "hat", "scarf", "glove", "spoon", "fork", "knife", "jar", "tin", "bottle", "brush",
        "comb", "candle", "vase", "pillow", "blanket", "basket", "folder", "ruler", "stapler",
        "notebook", "torch", "cable", "charger", "toy", "puzzle", "ball", "kite", "drum",
    ];
    let objects: Vec<String> = colours
        .iter()
        .flat_map(|c| things.iter().map(move |t| format!("{c} {t}")))
        .collect();
    assert_eq!(objects.len(), 1000);
    let receptacles: Vec<String> = (1..=40).map(|k| format!("cupboard {k}")).collect();
    let room = json!({"name": "Whole home", "receptacles": receptacles, "objects": objects});
    let file = write(dir.path(), "home.json", &room);
    let shown = json_lexical(&db, &["scene", "show", &file, "--json"]);
    let c = cells(&shown);
    assert_eq!(c.len(), 40);
    // 40 × a cell for every object would be 40,000 cells; each gets 5,000 / 40.
    assert!(c.iter().all(|(_, n)| *n == 125), "{c:?}");
    let geometry = shown["provenance"]["geometry"].to_string();
    assert!(
        geometry.contains("as many cells as each holds"),
        "{geometry}"
    );
    let plan = json_lexical(
        &db,
        &[
            "plan",
            "--scene",
            &file,
            "--weights",
            "0.25,0.25,0.25,0.25",
            "--planner",
            "greedy",
            "--json",
        ],
    );
    let placements = plan["placements"].as_array().expect("placements");
    assert_eq!(placements.len(), 1000);
    let mut per: std::collections::BTreeMap<&str, usize> = Default::default();
    for p in placements {
        *per.entry(p["receptacle"].as_str().expect("a receptacle"))
            .or_default() += 1;
        assert!(
            p["explanation"].as_str().is_some_and(|e| !e.is_empty()),
            "{p}"
        );
    }
    assert!(per.values().all(|&k| k <= 125), "{per:?}");
}

#[test]
fn capacities_that_cannot_work_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let fails = |room: Value| -> String {
        let file = write(dir.path(), "bad.json", &room);
        let (ok, out, err) = run_lexical(&db, &["scene", "show", &file], "");
        assert!(!ok, "{room} was accepted: {out}");
        err
    };
    let e = fails(
        json!({"id": "a", "receptacles": [{"name": "box", "capacity": 0}], "objects": ["x"]}),
    );
    assert!(
        e.contains("receptacles[0].capacity: expected how many things it holds, a whole number in [1, 5000], got 0"),
        "{e}"
    );
    let e = fails(
        json!({"id": "a", "receptacles": [{"name": "box", "capacity": 2.5}], "objects": ["x"]}),
    );
    assert!(e.contains("receptacles[0].capacity"), "{e}");
    let e = fails(
        json!({"id": "a", "receptacles": [{"name": "box", "capacity": "three"}], "objects": ["x"]}),
    );
    assert!(e.contains("receptacles[0].capacity"), "{e}");
    let e = fails(
        json!({"id": "a", "receptacles": [{"name": "box", "capacity": 1}, {"name": "bin", "capacity": 1}], "objects": ["x", "y", "z"]}),
    );
    assert!(
        e.contains(
            "receptacles: the receptacles hold 2 things in all, fewer than the room's 3 objects"
        ),
        "{e}"
    );
}
