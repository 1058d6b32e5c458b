//! Helpers and fixtures shared by the integration tests: the binary with a database, a
//! person with the paper's P24 answers, transcripts, and a small kitchen with the
//! reference ids. `llm` holds the wiremock helpers of the LLM suites.
#![allow(dead_code)]

pub mod llm;

use assert_cmd::cargo::cargo_bin_cmd;
use std::path::Path;
use std::sync::Arc;
use whereto::scene::{Scene, from_json_str};

/// The P24 answers of the paper (item means 4.33, 5, 2.33, 1) in canonical order.
pub const P24_ANSWERS: &str = "4,4,5,5,5,5,2,2,3,1,1,1";
/// The same, as numbers.
pub const P24: [u8; 12] = [4, 4, 5, 5, 5, 5, 2, 2, 3, 1, 1, 1];

/// The object ids of the reference kitchen, in file order.
pub const KITCHEN_OBJECTS: &[&str] = &[
    "apples",
    "bag_of_potatoes",
    "bananas",
    "cracker_box",
    "cutlery",
    "electric_kettle",
    "reusable_shopping_bags",
    "spice_jar",
    "surface_cleaner_bottle",
    "tea_towel",
];

/// The receptacle ids of the reference kitchen, in file order.
pub const KITCHEN_RECEPTACLES: &[&str] = &[
    "fridge_interior",
    "black_metal_rack",
    "kitchen_island",
    "drawers",
    "countertop",
    "upper_cupboards",
    "lower_cabinet",
    "bowl_on_kitchen_island",
    "oven_handle_bar",
];

/// Height z and accessibility of the small kitchen's receptacles (all but the oven
/// handle bar, which has 5 cm of clearance so that nothing fits there).
const KITCHEN_PLACES: &[(f64, f64)] = &[
    (0.9, 0.7),
    (0.5, 0.5),
    (0.9, 1.0),
    (0.7, 0.8),
    (0.9, 0.95),
    (1.7, 0.4),
    (0.3, 0.3),
    (0.95, 0.9),
];

/// A small kitchen with the reference ids, names derived from them, usage 1…10 per
/// week in file order, one affinity (apples–bananas), and commonsense scores that vary
/// by pair. Nothing fits on the oven handle bar.
pub fn small_kitchen() -> Arc<Scene> {
    let objects: Vec<String> = KITCHEN_OBJECTS
        .iter()
        .enumerate()
        .map(|(k, id)| {
            format!(
                r#"{{"id": "{id}", "size": [0.1,0.1,0.1], "usage": {}, "spatial_prior": [{},0,0.9]}}"#,
                k + 1,
                k as f64 * 0.7
            )
        })
        .collect();
    let mut receptacles: Vec<String> = KITCHEN_RECEPTACLES
        .iter()
        .zip(KITCHEN_PLACES)
        .enumerate()
        .map(|(k, (id, (z, a)))| {
            format!(
                r#"{{"id": "{id}", "accessibility": {a}, "surfaces": [{{"center": [{},0,{z}], "extent": [0.6,0.3]}}]}}"#,
                k as f64 * 0.8
            )
        })
        .collect();
    receptacles.push(
        r#"{"id": "oven_handle_bar", "surfaces": [{"center": [7,0,0.9], "extent": [0.6,0.3], "clearance": 0.05}]}"#.into(),
    );
    let mut cs = Vec::new();
    for (i, o) in KITCHEN_OBJECTS.iter().enumerate() {
        for (j, r) in KITCHEN_RECEPTACLES.iter().enumerate() {
            let score = ((i * 7 + j * 3) % 10) as f64 / 10.0;
            cs.push(format!(
                r#"{{"object": "{o}", "receptacle": "{r}", "score": {score}}}"#
            ));
        }
    }
    let json = format!(
        r#"{{"id": "k", "name": "test kitchen", "objects": [{}], "receptacles": [{}],
            "affinities": [{{"a": "apples", "b": "bananas", "value": 0.9, "reason": "fruit"}}],
            "commonsense": [{}]}}"#,
        objects.join(","),
        receptacles.join(","),
        cs.join(",")
    );
    Arc::new(from_json_str(&json, "test").expect("test kitchen is valid"))
}

/// `whereto --db DB`, ready for more arguments.
pub fn whereto(db: &Path) -> assert_cmd::Command {
    let mut cmd = cargo_bin_cmd!("whereto");
    cmd.env_remove("WHERETO_DB").arg("--db").arg(db);
    cmd
}

/// What `whereto --db DB ARGS` prints with the lexical embeddings (which know nothing
/// beyond the letters of names); it must succeed.
pub fn stdout_lexical(db: &Path, args: &[&str]) -> String {
    let out = whereto(db)
        .env("WHERETO_EMBED", "lexical")
        .args(args)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// [`stdout_lexical`], read as JSON.
pub fn json_lexical(db: &Path, args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&stdout_lexical(db, args)).expect("stdout is JSON")
}

/// The placement of `object` (an id) in a `plan --json`; it must be there.
pub fn placement<'a>(plan: &'a serde_json::Value, object: &str) -> &'a serde_json::Value {
    plan["placements"]
        .as_array()
        .expect("placements")
        .iter()
        .find(|p| p["object"] == object)
        .unwrap_or_else(|| panic!("no placement of {object}: {plan}"))
}

/// Run `whereto --db DB ARGS` with `stdin`: (success, stdout, stderr).
pub fn run(db: &Path, args: &[&str], stdin: &str) -> (bool, String, String) {
    run_cmd(whereto(db), args, stdin)
}

/// [`run`] with the lexical embeddings, so that what it prints does not depend on the
/// model installed.
pub fn run_lexical(db: &Path, args: &[&str], stdin: &str) -> (bool, String, String) {
    let mut cmd = whereto(db);
    cmd.env("WHERETO_EMBED", "lexical");
    run_cmd(cmd, args, stdin)
}

fn run_cmd(mut cmd: assert_cmd::Command, args: &[&str], stdin: &str) -> (bool, String, String) {
    let out = cmd
        .args(args)
        .write_stdin(stdin.to_string())
        .output()
        .expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A person with a complete questionnaire in the database at `db`.
pub fn new_user(db: &Path, user: &str) {
    let out = whereto(db)
        .args(["questionnaire", "--user", user, "--answers", P24_ANSWERS])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The lines of `tests/transcripts/NAME` without its `#` comment lines, as stdin text.
pub fn transcript(name: &str) -> String {
    std::fs::read_to_string(Path::new("tests/transcripts").join(name))
        .expect("transcript exists")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect()
}
