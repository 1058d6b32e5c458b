//! The development set of issue 11 (learning from demonstrations), measured through the
//! same path as `plan --demo`: a `Session` with balanced weights, the demonstration
//! attached, `Session::learn`, the seeded planner. Three parts, each reported as the
//! object accuracy on what was not shown, beside the same plan without the
//! demonstration:
//!
//! 1. personal arrangements of the two reference scenes (`tests/learning/personas.json`,
//!    written for this set, and `personas_blind.json`, eight more written blind a stop
//!    later, measured once, then read; `personas_blind_two.json`, written after it, is
//!    held out and not run here): several seeded half/half splits per person; and how
//!    many of the shown objects the plan puts where the person showed them;
//! 2. few-example sorting rooms given as names-only scenes: with receptacle names that
//!    tell the rule (`tests/learning/sorting.json`: "paper bin", "shoe rack") and with
//!    plain ones that do not (`tests/learning/sorting_generic.json`: "drawer", "left
//!    bin"), where only the examples carry it; and three sets of such rooms written
//!    after every mechanism was built, to estimate accuracy on rooms nothing was tuned
//!    on (`sorting_fresh.json`, `sorting_holdout.json`, `sorting_final.json`), and two
//!    more with fewer examples per receptacle, written together before either was
//!    measured (`sorting_sixth.json`, `sorting_blind.json`), ten written after the
//!    last change (`sorting_last.json`), thirty written blind a stop later
//!    (`sorting_unseen.json`, `sorting_blind_two.json`, `sorting_blind_three.json`) and
//!    ten more a stop after that (`sorting_blind_four.json`; see `docs/learning.md` for
//!    what was measured on each, and when). `sorting_blind_five.json`, written with it,
//!    is held out and not run here;
//! 3. rooms from Housekeep's annotations (`../shared/datasets/housekeep/`): per room, the
//!    categories with a clear most-voted receptacle, half shown; with and without
//!    Housekeep's votes in the commonsense prior (with them it is partly circular: the
//!    compiled table pools these same votes over rooms). Skipped, saying so, when the
//!    dataset is absent.
//!
//! Beside parts 1 and 2 it measures the asking of `whereto demo next`: as many objects
//! shown as the part shows, but asked for one at a time (`Session::questions`, each
//! answer learned from before the next question), scored over the whole room against a
//! random half (personas) and against the rooms' written examples (sorting).
//!
//! The figures depend on the sentence-embedding backend in use (the local MiniLM when
//! installed, else the lexical fallback), which is printed. The floors asserted are well
//! below the measured figures: they catch a mechanism that stops working, not noise.
//! Run with `--nocapture` to see the tables. `WHERETO_DEV_FILES=a.json,b.json` measures
//! only those sorting files of `tests/learning/` (a developer's quick look; it says that
//! it skipped the rest and asserts nothing); `WHERETO_DEV_PERSONAS=personas_blind.json`
//! measures only that persona file, the same way.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use whereto::constructs::Weights;
use whereto::embed::{EmbedSettings, build_embedder};
use whereto::learn::Demonstration;
use whereto::planner::{Constraints, Problem};
use whereto::scene::Scene;
use whereto::session::{Session, WeightsOrigin};

const SPLITS: u64 = 6;

fn backend() -> String {
    match EmbedSettings::default().resolve() {
        Ok(r) => match build_embedder(&r) {
            Ok((e, _)) => e.model_id().to_string(),
            Err(e) => format!("none ({e})"),
        },
        Err(e) => format!("none ({e})"),
    }
}

fn local_model() -> bool {
    backend().to_lowercase().contains("minilm")
}

/// The receptacle of every object in the plan of `scene`, with `shown` (object name →
/// receptacle name) as the demonstration, or none.
fn predict(scene: &Scene, shown: Option<&BTreeMap<String, String>>) -> Vec<usize> {
    predict_detail(scene, shown).0
}

/// [`predict`], with the session's weights and notices.
/// `shown` (object name → receptacle name) as a demonstration of `scene`.
fn demo_of(scene: &Scene, shown: &BTreeMap<String, String>) -> Demonstration {
    let placements: Vec<Value> = shown
        .iter()
        .map(|(o, r)| json!({"object": o, "receptacle": r}))
        .collect();
    let text = json!({"scene": scene.id, "placements": placements}).to_string();
    Demonstration::parse(&text, scene, "dev-set").expect("the dev set's demo parses")
}

/// The plan's receptacle for every object after the person was asked `k` times, one
/// object at a time, as `whereto demo next` asks (the first of `Session::questions`,
/// learned again after each answer), each answer taken from `truth`; and the part of
/// `truth` that was not asked about.
fn asked(
    scene: &Scene,
    truth: &BTreeMap<String, String>,
    k: usize,
) -> (Vec<usize>, BTreeMap<String, String>) {
    let mut s = Session::new(scene.clone(), Weights::uniform());
    s.weights_origin = WeightsOrigin::Default;
    let mut shown = BTreeMap::new();
    for _ in 0..k {
        // It learns from the answers so far before it asks.
        let Some(q) = s.questions(None).first().cloned() else {
            break;
        };
        let (name, place) = truth
            .iter()
            .find(|(o, _)| object_index(scene, o) == q.object)
            .expect("every object asked about has a true place");
        shown.insert(name.clone(), place.clone());
        s.demonstrations = vec![demo_of(scene, &shown)];
    }
    s.learn(None);
    let out = s.plan(None).expect("a feasible plan");
    let placed = out
        .plan
        .arrangement
        .iter()
        .map(|&slot| s.scene().slots[slot].receptacle)
        .collect();
    let rest = truth
        .iter()
        .filter(|(o, _)| !shown.contains_key(*o))
        .map(|(o, r)| (o.clone(), r.clone()))
        .collect();
    (placed, rest)
}

fn predict_detail(scene: &Scene, shown: Option<&BTreeMap<String, String>>) -> (Vec<usize>, String) {
    let mut s = Session::new(scene.clone(), Weights::uniform());
    s.weights_origin = WeightsOrigin::Default;
    if let Some(shown) = shown {
        s.demonstrations.push(demo_of(scene, shown));
        s.learn(None);
    }
    let out = s.plan(None).expect("a feasible plan");
    assert_eq!(
        out.explanations.len(),
        scene.n_objects(),
        "every object explained"
    );
    let again = s.plan(None).expect("a feasible plan");
    assert_eq!(
        out.plan.arrangement, again.plan.arrangement,
        "seeded-deterministic"
    );
    let placed = if std::env::var_os("WHERETO_DEV_ROWS").is_some() {
        // Diagnostic: the learned commonsense prior's own choice, not the plan's.
        let sc = s.scene();
        (0..sc.n_objects())
            .map(|o| {
                (0..sc.n_receptacles())
                    .max_by(|&a, &b| {
                        sc.commonsense_score(o, a)
                            .total_cmp(&sc.commonsense_score(o, b))
                    })
                    .unwrap_or(0)
            })
            .collect()
    } else {
        out.plan
            .arrangement
            .iter()
            .map(|&slot| s.scene().slots[slot].receptacle)
            .collect()
    };
    (placed, format!("{} {:?}", s.weights(), s.notices))
}

fn detail() -> bool {
    std::env::var_os("WHERETO_DEV_DETAIL").is_some()
}

/// Print what was predicted for `truth` when details are asked for.
fn show_detail(scene: &Scene, predicted: &[usize], truth: &BTreeMap<String, String>, what: &str) {
    if !detail() {
        return;
    }
    println!("      {what}");
    for (o, r) in truth {
        let i = object_index(scene, o);
        let got = &scene.receptacles[predicted[i]];
        let ok = predicted[i] == receptacle_index(scene, r);
        println!(
            "        {} {o:<24} -> {:<24} (truth {r})",
            if ok { " " } else { "x" },
            got.id
        );
    }
}

/// The index of the object named `name` (id or name); a test set naming nothing in the
/// scene is a broken test set.
fn object_index(scene: &Scene, name: &str) -> usize {
    scene
        .objects
        .iter()
        .position(|x| x.id == name || x.name.eq_ignore_ascii_case(name))
        .unwrap_or_else(|| panic!("no object {name} in {}", scene.id))
}

/// The index of the receptacle named `name` (id or name).
fn receptacle_index(scene: &Scene, name: &str) -> usize {
    scene
        .receptacles
        .iter()
        .position(|x| x.id == name || x.name.eq_ignore_ascii_case(name))
        .unwrap_or_else(|| panic!("no receptacle {name} in {}", scene.id))
}

/// Correct and total over `truth` (object name → receptacle name).
fn score(scene: &Scene, predicted: &[usize], truth: &BTreeMap<String, String>) -> (usize, usize) {
    let mut right = 0;
    for (o, r) in truth {
        let (i, want) = (object_index(scene, o), receptacle_index(scene, r));
        right += usize::from(predicted[i] == want);
    }
    (right, truth.len())
}

#[derive(Default, Clone, Copy)]
struct Tally {
    right: usize,
    total: usize,
}

impl Tally {
    fn add(&mut self, (r, t): (usize, usize)) {
        self.right += r;
        self.total += t;
    }
    fn rate(&self) -> f64 {
        self.right as f64 / self.total.max(1) as f64
    }
}

fn map_of(v: &Value) -> BTreeMap<String, String> {
    v.as_object()
        .expect("an object of name → receptacle")
        .iter()
        .map(|(k, v)| {
            (
                k.clone(),
                v.as_str().expect("a receptacle name").to_string(),
            )
        })
        .collect()
}

/// The personas: (hidden objects with the demonstration, hidden without, shown objects
/// planned where they were shown, and asked: every object when half of them were shown
/// as `demo next` asks for them).
fn personas(file: &str) -> (Tally, Tally, Tally, Tally) {
    let text = std::fs::read_to_string(format!("tests/learning/{file}")).expect(file);
    let data: Value = serde_json::from_str(&text).expect("a persona file is JSON");
    let (mut with, mut without, mut kept) = (Tally::default(), Tally::default(), Tally::default());
    let (mut asked_room, mut asked_hidden) = (Tally::default(), Tally::default());
    println!("\n  personal arrangements, {file} ({SPLITS} half/half splits each): with / without");
    for room in ["kitchen", "living_room"] {
        let scene = whereto::scenes::load_scene(room).expect("a reference scene");
        let baseline = predict(&scene, None);
        for (person, arrangement) in data[room].as_object().expect("persons") {
            let full = map_of(arrangement);
            // A truth no plan can reach would count against every method alike.
            let pins = full
                .iter()
                .map(|(o, r)| (object_index(&scene, o), receptacle_index(&scene, r)))
                .collect();
            let all_pinned = Constraints { pins, bans: vec![] };
            if let Err(e) = Problem::new(&scene, Weights::uniform(), all_pinned) {
                panic!("{file}: {person}'s arrangement is not feasible: {e}");
            }
            let names: Vec<String> = full.keys().cloned().collect();
            let (mut w, mut wo) = (Tally::default(), Tally::default());
            for split in 0..SPLITS {
                let mut order = names.clone();
                order.shuffle(&mut ChaCha8Rng::seed_from_u64(split));
                let (shown, hidden) = order.split_at(order.len() / 2);
                let pick = |keys: &[String]| -> BTreeMap<String, String> {
                    keys.iter().map(|k| (k.clone(), full[k].clone())).collect()
                };
                let (shown, hidden) = (pick(shown), pick(hidden));
                let (p, how) = predict_detail(&scene, Some(&shown));
                if detail() {
                    println!(
                        "    {person} split {split}: shown {:?}",
                        shown.keys().collect::<Vec<_>>()
                    );
                }
                show_detail(&scene, &p, &hidden, &how);
                w.add(score(&scene, &p, &hidden));
                kept.add(score(&scene, &p, &shown));
                wo.add(score(&scene, &baseline, &hidden));
            }
            let (p, rest) = asked(&scene, &full, names.len() / 2);
            asked_room.add(score(&scene, &p, &full));
            asked_hidden.add(score(&scene, &p, &rest));
            println!(
                "    {room:<12} {:<58} {:.2} / {:.2}",
                person.chars().take(58).collect::<String>(),
                w.rate(),
                wo.rate()
            );
            with.add((w.right, w.total));
            without.add((wo.right, wo.total));
        }
    }
    println!(
        "    all: {:.3} / {:.3} ({} predictions)",
        with.rate(),
        without.rate(),
        with.total
    );
    println!(
        "    shown objects planned where they were shown: {} of {}",
        kept.right, kept.total
    );
    println!(
        "    asked for half the objects, one at a time (`demo next`): {} of {} of the room right ({:.3}), against {} of {} with a random half shown ({:.3}); of the objects not asked about, {} of {} ({:.3}), against {:.3} of the hidden half",
        asked_room.right,
        asked_room.total,
        asked_room.rate(),
        with.right + kept.right,
        with.total + kept.total,
        (with.right + kept.right) as f64 / (with.total + kept.total).max(1) as f64,
        asked_hidden.right,
        asked_hidden.total,
        asked_hidden.rate(),
        with.rate()
    );
    (with, without, kept, asked_room)
}

fn names_scene(v: &Value, housekeep: bool) -> Scene {
    whereto::scenes::scene_with(v, "dev-set", housekeep).expect("a names-only scene")
}

/// The sorting rooms of `tests/learning/{file}`: (unseen objects with the examples,
/// without them, every object of the room with the examples, and with as many objects
/// asked for one at a time as `demo next` asks instead).
fn sorting(file: &str, what: &str) -> (Tally, Tally, Tally, Tally) {
    let text = std::fs::read_to_string(format!("tests/learning/{file}")).expect(file);
    let data: Value = serde_json::from_str(&text).expect("a sorting file is JSON");
    let (mut with, mut without) = (Tally::default(), Tally::default());
    let (mut room_shown, mut room_asked) = (Tally::default(), Tally::default());
    println!("\n  few-example sorting rooms ({what}): with / without");
    for room in data["rooms"].as_array().expect("rooms") {
        let scene = names_scene(&room["scene"], true);
        let (examples, unseen) = (map_of(&room["examples"]), map_of(&room["unseen"]));
        let (p, how) = predict_detail(&scene, Some(&examples));
        show_detail(&scene, &p, &unseen, &format!("{}: {how}", scene.id));
        let w = score(&scene, &p, &unseen);
        let wo = score(&scene, &predict(&scene, None), &unseen);
        println!("    {:<16} {}/{} / {}/{}", scene.id, w.0, w.1, wo.0, wo.1);
        with.add(w);
        without.add(wo);
        let mut truth = unseen.clone();
        truth.extend(examples.clone());
        room_shown.add(score(&scene, &p, &truth));
        room_asked.add(score(
            &scene,
            &asked(&scene, &truth, examples.len()).0,
            &truth,
        ));
    }
    println!(
        "    all: {:.3} / {:.3} ({} predictions)",
        with.rate(),
        without.rate(),
        with.total
    );
    println!(
        "    the whole room: {:.3} with these examples, {:.3} with as many objects asked for one at a time (`demo next`) ({} objects)",
        room_shown.rate(),
        room_asked.rate(),
        room_shown.total
    );
    (with, without, room_shown, room_asked)
}

/// A Housekeep room: (room, receptacles, [(category, most-voted receptacle)]).
type HkRoom = (String, Vec<String>, Vec<(String, String)>);
/// (receptacle, people who ranked it correct, mean rank).
type Vote = (String, u32, f64);

/// Housekeep rooms with a clear most-voted receptacle for at least 8 categories.
fn housekeep_rooms() -> Option<Vec<HkRoom>> {
    let dir = std::path::Path::new("../shared/datasets/housekeep");
    let csv = std::fs::read_to_string(dir.join("housekeep_counts_long.csv")).ok()?;
    // (room, object) → [(receptacle, n_correct, mean rank)]
    let mut votes: BTreeMap<(String, String), Vec<Vote>> = BTreeMap::new();
    let mut receptacles: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() < 7 {
            continue;
        }
        let (object, room, rec) = (f[0], f[1], f[2]);
        let n: u32 = f[3].parse().unwrap_or(0);
        let rank: f64 = f[6].parse().unwrap_or(f64::INFINITY);
        votes
            .entry((room.to_string(), object.to_string()))
            .or_default()
            .push((rec.to_string(), n, rank));
        let rs = receptacles.entry(room.to_string()).or_default();
        if !rs.iter().any(|r| r == rec) {
            rs.push(rec.to_string());
        }
    }
    let mut rooms = Vec::new();
    for (room, recs) in receptacles {
        let mut clear: Vec<(String, String)> = votes
            .iter()
            .filter(|((r, _), _)| *r == room)
            .filter_map(|((_, object), vs)| {
                let mut vs = vs.clone();
                vs.sort_by(|a, b| b.1.cmp(&a.1).then(a.2.total_cmp(&b.2)));
                let (top, second) = (vs.first()?, vs.get(1).map_or(0, |v| v.1));
                (top.1 >= 6 && top.1 > second + 1)
                    .then(|| (object.replace('_', " "), top.0.clone()))
            })
            .collect();
        if clear.len() < 8 {
            continue;
        }
        // At most 16 categories per room, spread over the alphabet.
        let step = clear.len().div_ceil(16);
        clear = clear.into_iter().step_by(step).collect();
        rooms.push((room, recs, clear));
    }
    Some(rooms)
}

fn housekeep() -> Option<[Tally; 4]> {
    let Some(rooms) = housekeep_rooms() else {
        println!("\n  SKIPPED the Housekeep part: ../shared/datasets/housekeep/ is absent");
        return None;
    };
    // [with HK: demo, no demo], [without HK: demo, no demo]
    let mut t = [Tally::default(); 4];
    println!(
        "\n  Housekeep rooms (half the clear categories shown): with votes demo/none, without votes demo/none"
    );
    for (room, recs, objects) in rooms {
        let v = json!({
            "id": room.replace(' ', "_"),
            "receptacles": recs,
            "objects": objects.iter().map(|(o, _)| o.clone()).collect::<Vec<_>>(),
        });
        let mut order = objects.clone();
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(0));
        let (shown, hidden) = order.split_at(order.len() / 2);
        let shown: BTreeMap<String, String> = shown.iter().cloned().collect();
        let hidden: BTreeMap<String, String> = hidden.iter().cloned().collect();
        let mut row = Vec::new();
        for (k, hk) in [true, false].into_iter().enumerate() {
            let scene = names_scene(&v, hk);
            let a = score(&scene, &predict(&scene, Some(&shown)), &hidden);
            let b = score(&scene, &predict(&scene, None), &hidden);
            t[2 * k].add(a);
            t[2 * k + 1].add(b);
            row.push(format!("{}/{}", a.0, a.1));
            row.push(format!("{}/{}", b.0, b.1));
        }
        println!("    {room:<14} {}", row.join("  "));
    }
    println!(
        "    all: with votes {:.3} / {:.3}, without votes {:.3} / {:.3} ({} predictions)",
        t[0].rate(),
        t[1].rate(),
        t[2].rate(),
        t[3].rate(),
        t[0].total
    );
    Some(t)
}

/// Does the demonstration beat the plan without it by more than `margin`?
fn helps(what: &str, with: &Tally, without: &Tally, margin: f64) {
    assert!(
        with.rate() > without.rate() + margin,
        "{what}: demo {:.3} vs none {:.3}",
        with.rate(),
        without.rate()
    );
}

/// The sorting sets written after the mechanisms were built (`docs/learning.md` says
/// what was measured on each, and when): file, and what it is.
const WRITTEN_LAST: [(&str, &str); 10] = [
    ("sorting_fresh.json", "names-only, written last"),
    (
        "sorting_holdout.json",
        "names-only, written last, kept back",
    ),
    (
        "sorting_final.json",
        "names-only, written last, measured once",
    ),
    (
        "sorting_sixth.json",
        "names-only, fewer examples, written last",
    ),
    (
        "sorting_blind.json",
        "names-only, fewer examples, written last, measured once",
    ),
    (
        "sorting_last.json",
        "names-only, written after the last change, measured once",
    ),
    (
        "sorting_unseen.json",
        "names-only, written blind a stop later, measured once before its misses were read",
    ),
    (
        "sorting_blind_two.json",
        "names-only, written blind before the place names, measured once on each code",
    ),
    (
        "sorting_blind_three.json",
        "names-only, written blind before the centred geometry, measured once on each code",
    ),
    (
        "sorting_blind_four.json",
        "names-only, written blind two stops later, measured once before its misses were read",
    ),
];

#[test]
fn development_set() {
    let model = local_model();
    println!("\n  sentence embeddings: {}", backend());
    if let Ok(file) = std::env::var("WHERETO_DEV_PERSONAS") {
        personas(&file);
        println!(
            "  skipped: the rest of the development set and its assertions (WHERETO_DEV_PERSONAS)"
        );
        return;
    }
    if let Ok(files) = std::env::var("WHERETO_DEV_FILES") {
        let mut all = Tally::default();
        for f in files.split(',').filter(|f| !f.is_empty()) {
            let t = sorting(f, f).0;
            all.add((t.right, t.total));
        }
        println!("  TOTAL {} / {} = {:.3}", all.right, all.total, all.rate());
        println!(
            "  skipped: the rest of the development set and its assertions (WHERETO_DEV_FILES)"
        );
        return;
    }
    let (p_with, p_without, p_kept, p_asked) = personas("personas.json");
    // Written blind a stop later and measured once, then read: the demonstration did not
    // help there (docs/learning.md), so it is held only to its shown objects.
    let (_, _, blind_kept, _) = personas("personas_blind.json");
    let (s_with, s_without, mut room_shown, mut room_asked) =
        sorting("sorting.json", "names-only, telling names");
    let (g_with, g_without, g_shown, g_asked) =
        sorting("sorting_generic.json", "names-only, plain names");
    room_shown.add((g_shown.right, g_shown.total));
    room_asked.add((g_asked.right, g_asked.total));
    // The sets written after the mechanisms, each held to "a demonstration helps".
    let written_last: Vec<(&str, Tally, Tally)> = WRITTEN_LAST
        .iter()
        .map(|&(file, what)| {
            let (with, without, shown, asked) = sorting(file, what);
            room_shown.add((shown.right, shown.total));
            room_asked.add((asked.right, asked.total));
            (what, with, without)
        })
        .collect();
    println!(
        "\n  asking (`demo next`), every sorting room: {} of {} objects right with the examples the rooms were written with, {} with as many asked for",
        room_shown.right, room_shown.total, room_asked.right
    );
    let hk = housekeep();

    // A demonstration must help, whatever the backend.
    helps("personas", &p_with, &p_without, 0.08);
    helps("sorting", &s_with, &s_without, 0.0);
    helps("sorting with plain names", &g_with, &g_without, 0.1);
    for (what, with, without) in &written_last {
        helps(what, with, without, 0.05);
    }
    if let Some(t) = hk {
        assert!(
            t[2].rate() > t[3].rate(),
            "housekeep without votes: demo {:.3} vs none {:.3}",
            t[2].rate(),
            t[3].rate()
        );
    }
    // What the person showed is planned where they showed it (a few may move where the
    // planner trades them off against the rest).
    // Asking for the objects whereto is least sure of, weighted by their reach, does
    // better than a random half on the personas and about as well as examples written
    // to show the rule on the sorting rooms (measured: MiniLM 0.850 against 0.800 and
    // 0.884 against 0.889; lexical 0.800 against 0.783 and 0.801 against 0.815).
    let random_room = (p_with.right + p_kept.right) as f64 / (p_with.total + p_kept.total) as f64;
    assert!(
        p_asked.rate() >= random_room - 0.02,
        "personas: asked {:.3} vs a random half {random_room:.3}",
        p_asked.rate()
    );
    assert!(
        room_asked.rate() >= room_shown.rate() - 0.04,
        "sorting rooms: asked {:.3} vs the written examples {:.3}",
        room_asked.rate(),
        room_shown.rate()
    );
    for (what, kept) in [("personas", &p_kept), ("blind personas", &blind_kept)] {
        assert!(
            kept.rate() >= 0.9,
            "{what}: shown objects planned where shown {:.3}",
            kept.rate()
        );
    }
    // Floors well below the figures measured with each backend (the lexical sorting
    // floors sit above what it reached before the kinship of names in WordNet: 0.410
    // and 0.592).
    let (p_floor, s_floor, g_floor) = if model {
        (0.52, 0.80, 0.85)
    } else {
        (0.42, 0.45, 0.65)
    };
    assert!(
        g_with.rate() >= g_floor,
        "sorting with plain names {:.3} < {g_floor}",
        g_with.rate()
    );
    assert!(
        p_with.rate() >= p_floor,
        "personas {:.3} < {p_floor}",
        p_with.rate()
    );
    assert!(
        s_with.rate() >= s_floor,
        "sorting {:.3} < {s_floor}",
        s_with.rate()
    );
}
