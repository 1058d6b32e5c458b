//! The kinship of names from WordNet's noun hierarchy (`learn::wordnet`), through the
//! real binary with the lexical embeddings (which know nothing of woks or toasters): a
//! names-only room's affinities say where they came from, and a demonstration
//! generalises by kind ("wok" with the frying pan, "coffee maker" with the toaster) and
//! says so ("like the frying pan, which you put there: both are kinds of pan").
//! Everything runs in a temporary directory.

mod common;

use common::json_lexical as lexical;

use serde_json::{Value, json};
use std::path::{Path, PathBuf};

fn write(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, v.to_string()).expect("write a file in the temp dir");
    p
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temp path")
}

fn galley(dir: &Path) -> PathBuf {
    write(
        dir,
        "galley.json",
        &json!({"id": "galley", "receptacles": ["cabinet", "counter"],
                "objects": ["frying pan", "toaster", "wok", "coffee maker", "socks"]}),
    )
}

#[test]
fn affinities_from_wordnet_say_so() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let scene = galley(dir.path());
    let shown = lexical(&db, &["scene", "show", s(&scene), "--json"]);
    let affinities = shown["affinities"].as_array().expect("affinities");
    let pair = |a: &str, b: &str| {
        affinities
            .iter()
            .find(|x| x["a"] == a && x["b"] == b || x["a"] == b && x["b"] == a)
            .cloned()
    };
    let pans = pair("frying_pan", "wok").expect("the wok and the frying pan are kin");
    assert!(
        pans["reason"]
            .as_str()
            .is_some_and(|r| r.starts_with("both kinds of pan in WordNet")),
        "{pans}"
    );
    assert!(pans["value"].as_f64().is_some_and(|v| v > 0.5), "{pans}");
    let appliances = pair("toaster", "coffee_maker").expect("kitchen appliances are kin");
    assert!(
        appliances["reason"]
            .as_str()
            .is_some_and(|r| r.contains("kitchen appliance")),
        "{appliances}"
    );
    assert!(pair("socks", "wok").is_none(), "{affinities:?}");
    assert!(
        shown["provenance"]["affinities"]
            .as_str()
            .is_some_and(|p| p.contains("WordNet")),
        "{}",
        shown["provenance"]
    );
}

#[test]
fn a_demonstration_generalises_by_kind() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let scene = galley(dir.path());
    let placed = |p: &Value, object: &str| -> (String, String) {
        let x = common::placement(p, object);
        (
            x["receptacle"].as_str().unwrap_or_default().to_string(),
            x["explanation"].as_str().unwrap_or_default().to_string(),
        )
    };
    // Both ways round, so that neither receptacle wins by its name alone.
    for (pans, appliances) in [("cabinet", "counter"), ("counter", "cabinet")] {
        let demo = write(
            dir.path(),
            "shown.json",
            &json!({"scene": "galley", "placements": [
                {"object": "frying pan", "receptacle": pans},
                {"object": "toaster", "receptacle": appliances}]}),
        );
        let p = lexical(
            &db,
            &["plan", "--scene", s(&scene), "--demo", s(&demo), "--json"],
        );
        let (r, why) = placed(&p, "wok");
        assert_eq!(r, pans, "wok: {why}");
        assert!(
            why.contains("like the frying pan, which you put there: both are kinds of pan"),
            "wok: {why}"
        );
        let (r, why) = placed(&p, "coffee_maker");
        assert_eq!(r, appliances, "coffee maker: {why}");
        assert!(
            why.contains(
                "like the toaster, which you put there: both are kinds of kitchen appliance"
            ),
            "coffee maker: {why}"
        );
    }
}

#[test]
fn scene_show_lists_the_strongest_affinities_and_why() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let scene = galley(dir.path());
    let show = |target: &str| common::stdout_lexical(&db, &["scene", "show", target]);
    let text = show(s(&scene));
    let section = text
        .split("affinities (σ, strongest first):")
        .nth(1)
        .unwrap_or_else(|| panic!("an affinities section in {text}"));
    let wok = section
        .lines()
        .find(|l| l.contains("frying_pan ~ wok"))
        .unwrap_or_else(|| panic!("the wok and the frying pan in {section}"));
    assert!(wok.contains("both kinds of pan in WordNet"), "{wok}");
    // The reference kitchen has 17 curated pairs: 12 shown, the rest counted.
    let kitchen = show("kitchen");
    assert!(kitchen.contains("apples ~ bananas"), "{kitchen}");
    assert!(kitchen.contains("… and 5 more"), "{kitchen}");
}
