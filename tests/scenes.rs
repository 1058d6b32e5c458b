//! The reference scenes: ids, geometry/feasibility, derived accessibility, provenance,
//! and the loader's error messages on broken copies of the kitchen.

use serde_json::{Value, json};
use std::collections::BTreeSet;
use whereto::scene::{self, Scene};

mod common;

use common::{KITCHEN_OBJECTS, KITCHEN_RECEPTACLES};

const LIVING_OBJECTS: &[&str] = &[
    "blanket",
    "candle",
    "charging_cable",
    "glasses_case",
    "headphones",
    "legos",
    "magazine",
    "notebook",
    "puzzle_box",
    "throw_pillow",
];
const LIVING_RECEPTACLES: &[&str] = &[
    "sofa",
    "fireplace_mantle",
    "coffee_table",
    "bottom_cupboard_units",
    "console_table",
    "side_table",
    "bottom_shelf_units",
    "decorative_bowl",
];
const PROVENANCE_KEYS: &[&str] = &[
    "spatial_prior",
    "usage",
    "accessibility",
    "affinities",
    "commonsense",
    "geometry",
    "initial",
];

fn load(id: &str) -> Scene {
    match whereto::scenes::load_scene(id) {
        Ok(s) => s,
        Err(e) => panic!("reference scene {id} must load: {e}"),
    }
}

fn set(ids: &[&str]) -> BTreeSet<String> {
    ids.iter().map(|s| s.to_string()).collect()
}

fn obj(s: &Scene, id: &str) -> usize {
    s.object_index(id)
        .unwrap_or_else(|| panic!("{}: no object {id}", s.id))
}

fn rec(s: &Scene, id: &str) -> usize {
    s.receptacle_index(id)
        .unwrap_or_else(|| panic!("{}: no receptacle {id}", s.id))
}

/// Does object `o` fit at least one slot of receptacle `r`?
fn fits_in(s: &Scene, o: &str, r: &str) -> bool {
    let (i, j) = (obj(s, o), rec(s, r));
    s.fits[i].iter().any(|&k| s.slots[k].receptacle == j)
}

fn slots_of(s: &Scene, r: &str) -> usize {
    let j = rec(s, r);
    s.slots.iter().filter(|sl| sl.receptacle == j).count()
}

#[test]
fn both_reference_scenes_load_with_the_fixed_ids() {
    for (id, objects, receptacles) in [
        ("kitchen", KITCHEN_OBJECTS, KITCHEN_RECEPTACLES),
        ("living_room", LIVING_OBJECTS, LIVING_RECEPTACLES),
    ] {
        let s = load(id);
        assert_eq!(s.id, id);
        let got_o: BTreeSet<String> = s.objects.iter().map(|o| o.id.clone()).collect();
        let got_r: BTreeSet<String> = s.receptacles.iter().map(|r| r.id.clone()).collect();
        assert_eq!(got_o, set(objects), "{id}: object ids");
        assert_eq!(got_r, set(receptacles), "{id}: receptacle ids");
        assert_eq!(s.objects.len(), objects.len(), "{id}: no duplicate objects");
        assert_eq!(
            s.receptacles.len(),
            receptacles.len(),
            "{id}: no duplicate receptacles"
        );
        // Readable names, not just the id with spaces.
        for o in &s.objects {
            assert!(
                !o.name.contains('_'),
                "{id}: object {} needs a readable name",
                o.id
            );
            assert!(
                o.spatial_anchor.is_some(),
                "{id}: object {} needs a spatial anchor",
                o.id
            );
            assert!(!o.tags.is_empty(), "{id}: object {} needs tags", o.id);
        }
        for r in &s.receptacles {
            assert!(
                !r.name.contains('_'),
                "{id}: receptacle {} needs a readable name",
                r.id
            );
        }
    }
    let k = load("kitchen");
    assert_eq!(
        k.objects[obj(&k, "electric_kettle")].name,
        "electric kettle"
    );
    assert_eq!(
        k.receptacles[rec(&k, "fridge_interior")].name,
        "fridge interior"
    );
    let l = load("living_room");
    assert_eq!(
        l.receptacles[rec(&l, "fireplace_mantle")].name,
        "fireplace mantle"
    );
}

#[test]
fn every_object_fits_somewhere_and_slot_counts_are_planner_sized() {
    for id in ["kitchen", "living_room"] {
        let s = load(id);
        for (i, o) in s.objects.iter().enumerate() {
            assert!(!s.fits[i].is_empty(), "{id}: {} fits nowhere", o.id);
            // More than one receptacle, so the planner has a real choice.
            let recs: BTreeSet<usize> = s.fits[i].iter().map(|&k| s.slots[k].receptacle).collect();
            assert!(
                recs.len() >= 2 || o.id == "throw_pillow",
                "{id}: {} fits only {:?}",
                o.id,
                recs
            );
        }
        for r in &s.receptacles {
            let n = slots_of(&s, &r.id);
            assert!((2..=8).contains(&n), "{id}: {} has {n} slots", r.id);
            // Every receptacle can hold at least one object.
            let j = rec(&s, &r.id);
            assert!(
                s.fits
                    .iter()
                    .any(|f| f.iter().any(|&k| s.slots[k].receptacle == j)),
                "{id}: nothing fits in {}",
                r.id
            );
        }
        assert!(
            (27..=45).contains(&s.slots.len()),
            "{id}: {} slots in total",
            s.slots.len()
        );
    }
}

#[test]
fn physically_impossible_placements_do_not_fit() {
    let k = load("kitchen");
    for (o, r) in [
        ("bag_of_potatoes", "drawers"),
        ("bag_of_potatoes", "bowl_on_kitchen_island"),
        ("bag_of_potatoes", "oven_handle_bar"),
        ("electric_kettle", "drawers"),
        ("electric_kettle", "bowl_on_kitchen_island"),
        ("electric_kettle", "oven_handle_bar"),
        ("surface_cleaner_bottle", "drawers"),
        ("cracker_box", "drawers"),
        ("cracker_box", "oven_handle_bar"),
        ("spice_jar", "oven_handle_bar"),
        ("tea_towel", "bowl_on_kitchen_island"),
        ("cutlery", "bowl_on_kitchen_island"),
    ] {
        assert!(!fits_in(&k, o, r), "kitchen: {o} must not fit in {r}");
    }
    for (o, r) in [
        ("tea_towel", "oven_handle_bar"),
        // Folded (`folded` in the scene): flat into a drawer, or onto a fridge shelf.
        ("tea_towel", "drawers"),
        ("tea_towel", "fridge_interior"),
        ("cutlery", "drawers"),
        ("spice_jar", "drawers"),
        ("apples", "bowl_on_kitchen_island"),
        ("bananas", "bowl_on_kitchen_island"),
        ("bag_of_potatoes", "lower_cabinet"),
        ("electric_kettle", "countertop"),
        ("surface_cleaner_bottle", "lower_cabinet"),
        ("cracker_box", "upper_cupboards"),
        ("apples", "fridge_interior"),
        ("reusable_shopping_bags", "drawers"),
    ] {
        assert!(fits_in(&k, o, r), "kitchen: {o} should fit in {r}");
    }

    let l = load("living_room");
    for (o, r) in [
        ("blanket", "decorative_bowl"),
        ("throw_pillow", "decorative_bowl"),
        ("throw_pillow", "bottom_cupboard_units"),
        ("legos", "decorative_bowl"),
        ("puzzle_box", "decorative_bowl"),
        ("magazine", "decorative_bowl"),
        ("blanket", "fireplace_mantle"),
    ] {
        assert!(!fits_in(&l, o, r), "living room: {o} must not fit in {r}");
    }
    for (o, r) in [
        ("blanket", "sofa"),
        ("throw_pillow", "sofa"),
        ("blanket", "bottom_cupboard_units"),
        ("candle", "fireplace_mantle"),
        ("glasses_case", "side_table"),
        ("charging_cable", "decorative_bowl"),
        ("legos", "bottom_shelf_units"),
        ("puzzle_box", "coffee_table"),
        ("magazine", "coffee_table"),
    ] {
        assert!(fits_in(&l, o, r), "living room: {o} should fit in {r}");
    }
}

#[test]
fn accessibility_is_derived_from_the_reach_model() {
    use whereto::scene::AccessibilitySource;
    for id in ["kitchen", "living_room"] {
        let s = load(id);
        for r in &s.receptacles {
            assert_eq!(
                r.accessibility_source,
                AccessibilitySource::Derived,
                "{id}: {}",
                r.id
            );
            assert!((0.0..=1.0).contains(&r.accessibility));
            println!(
                "{id:12} {:24} {:>6} alpha={:.3} slots={}",
                r.id,
                format!("{:?}", r.access),
                r.accessibility,
                slots_of(&s, &r.id)
            );
        }
    }
    let k = load("kitchen");
    let a = |id: &str| k.receptacles[rec(&k, id)].accessibility;
    assert!(a("upper_cupboards") < a("countertop"));
    assert!(a("lower_cabinet") < a("countertop"));
    assert!(a("drawers") < a("countertop"));
    assert!((a("countertop") - 1.0).abs() < 1e-12);
    // Hand-computed from the README rule: shelves at 1.50 and 1.85 m, door.
    let h = |z: f64| 1.0 - 0.7 * (z - 1.35) / 0.55;
    assert!((a("upper_cupboards") - 0.85 * (h(1.5) + h(1.85)) / 2.0).abs() < 1e-9);

    let l = load("living_room");
    let b = |id: &str| l.receptacles[rec(&l, id)].accessibility;
    // Seated band: the sofa is fully accessible, low cupboards are not.
    assert!((b("sofa") - 1.0).abs() < 1e-12);
    assert!(b("bottom_cupboard_units") < b("coffee_table"));
    assert!(b("bottom_shelf_units") < b("side_table"));
}

#[test]
fn provenance_covers_every_prior() {
    for id in ["kitchen", "living_room"] {
        let s = load(id);
        for key in PROVENANCE_KEYS {
            let p = s
                .provenance
                .get(*key)
                .unwrap_or_else(|| panic!("{id}: provenance.{key} missing"));
            assert!(
                p.get("source").and_then(Value::as_str).is_some(),
                "{id}: provenance.{key}.source"
            );
            assert!(
                p.get("method").and_then(Value::as_str).is_some(),
                "{id}: provenance.{key}.method"
            );
        }
        let cs = &s.provenance["commonsense"];
        assert!(cs.get("mapping").is_some(), "{id}: commonsense mapping");
        assert!(
            cs.get("curated").and_then(Value::as_array).is_some(),
            "{id}: curated list"
        );
        assert!(
            s.provenance["spatial_prior"].get("anchors").is_some(),
            "{id}: anchors"
        );
    }
}

#[test]
fn commonsense_notes_are_short_lowercase_evidence() {
    for id in ["kitchen", "living_room"] {
        let s = load(id);
        assert!(!s.commonsense_notes.is_empty());
        for ((i, j), note) in &s.commonsense_notes {
            let who = format!(
                "{id}: note on ({}, {})",
                s.objects[*i].id, s.receptacles[*j].id
            );
            assert!(!note.ends_with('.'), "{who} ends with a period");
            assert_eq!(note.to_lowercase(), *note, "{who} is not lower-case");
            assert!(note.split_whitespace().count() <= 8, "{who} is too long");
        }
    }
    let k = load("kitchen");
    let cleaner = obj(&k, "surface_cleaner_bottle");
    assert_eq!(
        k.commonsense_notes
            .get(&(cleaner, rec(&k, "lower_cabinet")))
            .map(String::as_str),
        Some("away from food")
    );
    assert!(k.commonsense_score(cleaner, rec(&k, "fridge_interior")) < 0.1);
    assert!(
        k.commonsense_score(obj(&k, "apples"), rec(&k, "bowl_on_kitchen_island"))
            > k.commonsense_score(obj(&k, "apples"), rec(&k, "drawers"))
    );
}

#[test]
fn initial_arrangement_is_complete_and_feasible() {
    for id in ["kitchen", "living_room"] {
        let s = load(id);
        let init = s
            .initial
            .as_ref()
            .unwrap_or_else(|| panic!("{id}: no initial arrangement"));
        assert_eq!(init.len(), s.n_objects());
        for (i, &j) in init.iter().enumerate() {
            assert!(
                j < s.n_receptacles(),
                "{id}: object {} has no initial receptacle",
                s.objects[i].id
            );
            assert!(
                s.fits[i].iter().any(|&k| s.slots[k].receptacle == j),
                "{id}: {} does not fit its initial receptacle",
                s.objects[i].id
            );
        }
    }
}

#[test]
fn affinities_have_reasons_and_cleaner_repels_food() {
    for id in ["kitchen", "living_room"] {
        let s = load(id);
        let n = s.n_objects();
        let nonzero = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .filter(|&(i, j)| s.sigma(i, j) != 0.0)
            .count();
        assert_eq!(
            nonzero,
            s.affinity_reasons.len(),
            "{id}: every affinity has a reason"
        );
    }
    let k = load("kitchen");
    assert!(k.sigma(obj(&k, "surface_cleaner_bottle"), obj(&k, "apples")) <= -0.6);
    assert!(k.sigma(obj(&k, "apples"), obj(&k, "bananas")) >= 0.8);
}

// ----- validation errors on modified copies of the kitchen -----

fn kitchen_value() -> Value {
    let text = scene::REFERENCE_SCENES
        .iter()
        .find(|(id, _)| *id == "kitchen")
        .expect("kitchen is embedded")
        .1;
    serde_json::from_str(text).expect("kitchen.json is valid JSON")
}

fn load_err(v: &Value) -> String {
    let text = serde_json::to_string(v).expect("serialise test scene");
    load_text_err(&text)
}

fn load_text_err(text: &str) -> String {
    match scene::from_json_str(text, "test.json") {
        Ok(_) => panic!("the modified scene should be rejected"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    assert!(
        msg.starts_with("test.json"),
        "error should name the file: {msg}"
    );
    for p in parts {
        assert!(msg.contains(p), "error should mention {p:?}: {msg}");
    }
}

/// The index of object `id` in a scene file's `objects`.
fn object_at(v: &Value, id: &str) -> usize {
    v["objects"]
        .as_array()
        .expect("objects")
        .iter()
        .position(|o| o["id"] == id)
        .unwrap_or_else(|| panic!("no object {id}"))
}

fn find_commonsense(v: &Value, o: &str, r: &str) -> usize {
    v["commonsense"]
        .as_array()
        .expect("commonsense array")
        .iter()
        .position(|c| c["object"] == o && c["receptacle"] == r)
        .expect("pair present")
}

#[test]
fn unmodified_copy_loads_from_a_string() {
    let v = kitchen_value();
    let text = serde_json::to_string(&v).expect("serialise");
    let s = scene::from_json_str(&text, "test.json").expect("an unmodified copy loads");
    assert_eq!(s.source, "test.json");
}

#[test]
fn duplicate_object_id_is_rejected() {
    let mut v = kitchen_value();
    v["objects"][1]["id"] = json!("apples");
    assert_mentions(
        &load_err(&v),
        &["objects[1].id", "duplicate object id 'apples'"],
    );
}

#[test]
fn unknown_receptacle_in_commonsense_is_rejected() {
    let mut v = kitchen_value();
    v["commonsense"][3]["receptacle"] = json!("garage");
    assert_mentions(
        &load_err(&v),
        &[
            "commonsense[3].receptacle",
            "unknown receptacle id 'garage'",
        ],
    );
}

#[test]
fn score_out_of_range_is_rejected() {
    let mut v = kitchen_value();
    let k = find_commonsense(&v, "cutlery", "drawers");
    v["commonsense"][k]["score"] = json!(1.5);
    assert_mentions(&load_err(&v), &[&format!("commonsense[{k}].score"), "1.5"]);
}

#[test]
fn non_finite_or_non_numeric_scores_are_rejected() {
    // JSON has no NaN. A string where a number belongs is a serde type error; serde_json
    // reports it with line and column but not the field path (see the data-branch report).
    let mut v = kitchen_value();
    v["commonsense"][0]["score"] = json!("NaN");
    assert_mentions(
        &load_err(&v),
        &[
            "not a valid scene file",
            "invalid type: string \"NaN\", expected f64",
            "line 1",
        ],
    );
    // 1e999 does not parse as infinity: serde_json refuses it as out of range, so the
    // validator's finiteness check is never reached from JSON text.
    let mut v = kitchen_value();
    v["commonsense"][0]["score"] = json!(0.123456789);
    let text = serde_json::to_string(&v).expect("serialise");
    assert!(
        text.contains("0.123456789"),
        "sentinel score is serialised verbatim"
    );
    let broken = text.replacen("0.123456789", "1e999", 1);
    assert_mentions(
        &load_text_err(&broken),
        &["not a valid scene file", "number out of range", "line 1"],
    );
}

#[test]
fn missing_commonsense_pair_is_rejected() {
    let mut v = kitchen_value();
    let k = find_commonsense(&v, "tea_towel", "oven_handle_bar");
    v["commonsense"].as_array_mut().expect("array").remove(k);
    assert_mentions(
        &load_err(&v),
        &["commonsense", "1 missing", "(tea_towel, oven_handle_bar)"],
    );
}

#[test]
fn object_too_large_for_every_slot_is_rejected() {
    let mut v = kitchen_value();
    let i = object_at(&v, "bananas");
    v["objects"][i]["size"] = json!([2.5, 2.0, 0.1]);
    assert_mentions(
        &load_err(&v),
        &[
            &format!("objects[{i}] (bananas).size"),
            "fits on no receptacle",
        ],
    );
}

#[test]
fn a_folded_size_is_validated_and_can_make_an_object_fit() {
    let v = kitchen_value();
    let i = object_at(&v, "bananas");
    for bad in [
        json!([0.0, 0.1, 0.1]),
        json!([0.1, -1.0, 0.1]),
        json!([0.1, 0.1, 11.0]),
    ] {
        let mut w = v.clone();
        w["objects"][i]["folded"] = bad;
        assert_mentions(&load_err(&w), &[&format!("objects[{i}] (bananas).folded[")]);
    }
    // A structural error names the item it is in.
    let mut w = v.clone();
    w["objects"][i]["folded"] = json!([0.1, 0.1]);
    assert_mentions(
        &load_err(&w),
        &[
            &format!("objects[{i}] (bananas)"),
            "expected an array of length 3",
        ],
    );
    // Too big for every slot as it is, but not folded: it loads, and fits only folded.
    let mut w = v.clone();
    w["objects"][i]["size"] = json!([2.5, 2.0, 0.1]);
    w["objects"][i]["folded"] = json!([0.2, 0.1, 0.05]);
    let text = serde_json::to_string(&w).expect("serialise");
    let s = scene::from_json_str(&text, "test.json").expect("folded, it fits");
    let o = obj(&s, "bananas");
    assert!(!s.fits[o].is_empty());
    for &slot in &s.fits[o] {
        assert!(s.shape(o, slot).expect("a shape").folded);
    }
}

#[test]
fn more_objects_than_slots_is_rejected() {
    let mut v = kitchen_value();
    // Keep only the fruit bowl (2 slots): ten objects cannot be placed.
    let bowl = v["receptacles"]
        .as_array()
        .expect("receptacles")
        .iter()
        .find(|r| r["id"] == "bowl_on_kitchen_island")
        .expect("bowl")
        .clone();
    let mut bowl = bowl;
    bowl["surfaces"][0]["clearance"] = json!(0.5);
    bowl["surfaces"][0]["extent"] = json!([1.0, 1.0]);
    v["receptacles"] = json!([bowl]);
    v["commonsense"] = json!(
        KITCHEN_OBJECTS
            .iter()
            .map(|o| json!({"object": o, "receptacle": "bowl_on_kitchen_island", "score": 0.5}))
            .collect::<Vec<_>>()
    );
    v.as_object_mut().expect("object").remove("initial");
    assert_mentions(
        &load_err(&v),
        &["receptacles", "more objects (10) than placement slots (2)"],
    );
}

#[test]
fn unknown_field_is_rejected() {
    let mut v = kitchen_value();
    v["objects"][0]["usage_per_week"] = json!(3);
    assert_mentions(&load_err(&v), &["unknown field `usage_per_week`"]);
    let mut v = kitchen_value();
    v["receptacles"][0]["surfaces"][0]["height"] = json!(1.0);
    assert_mentions(&load_err(&v), &["unknown field `height`"]);
}

// ----- Table 3 profiles -----

#[test]
fn table3_profiles_are_valid_weight_files() {
    use whereto::constructs::{Construct, Weights};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles");
    for (user, pid, want) in [
        ("spatial-dominant", "P23", [0.37, 0.29, 0.17, 0.17]),
        ("balanced", "P32", [0.25, 0.25, 0.25, 0.25]),
        ("habitual-dominant", "P24", [0.34, 0.40, 0.18, 0.08]),
        ("semantic-dominant", "P16", [0.26, 0.21, 0.30, 0.23]),
    ] {
        let path = dir.join(format!("{user}.json"));
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let v: Value =
            serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(v["format"], "whereto-profile");
        assert_eq!(v["version"], 1);
        assert_eq!(v["user"], user);
        let desc = v["description"].as_str().expect("description");
        assert!(desc.contains("Table 3") && desc.contains(pid), "{desc}");
        let weights = v["weights"].as_object().expect("weights object");
        assert_eq!(weights.len(), 4, "{user}: exactly four weights");
        let raw = Construct::ALL.map(|c| weights[c.key()].as_f64().expect("numeric weight"));
        assert_eq!(raw, want, "{user}: weights as in Table 3");
        let w = Weights::new(raw).expect("valid weights");
        assert!((w.as_array().iter().sum::<f64>() - 1.0).abs() < 1e-9);
    }
}
