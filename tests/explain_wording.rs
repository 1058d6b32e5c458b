//! Exact wording of explanations on a tiny hand-made scene.

use whereto::constructs::Weights;
use whereto::explain::{ExplainError, explain_placement, explain_versus};
use whereto::planner::Constraints;
use whereto::scene::{Scene, from_json_str};

/// Four receptacles in a row along x (1 m apart), one slot each except the counter (2).
pub const TINY: &str = r#"{
  "id": "tiny",
  "slot_pitch": 0.3,
  "objects": [
    {"id": "surface_cleaner_bottle", "name": "surface cleaner bottle", "size": [0.1,0.1,0.25], "usage": 1, "spatial_prior": [0.0, 0.0, 0.9], "tags": ["cleaning"]},
    {"id": "electric_kettle", "name": "kettle", "size": [0.2,0.2,0.25], "usage": 14, "spatial_prior": [0.0, 0.0, 0.9], "spatial_anchor": "sink"},
    {"id": "apples", "size": [0.1,0.1,0.1], "usage": 7, "spatial_prior": [3.0, 0.0, 0.9]},
    {"id": "bananas", "size": [0.1,0.1,0.1], "usage": 7, "spatial_prior": [3.0, 0.0, 0.9]}
  ],
  "receptacles": [
    {"id": "countertop", "accessibility": 1.0, "surfaces": [{"center": [0.0, 0.0, 0.9], "extent": [0.6, 0.3]}]},
    {"id": "lower_cabinet", "name": "lower cabinet", "access": "door", "accessibility": 0.3, "surfaces": [{"center": [1.0, 0.0, 0.3], "extent": [0.3, 0.3], "clearance": 0.3}]},
    {"id": "upper_cupboards", "name": "upper cupboards", "access": "door", "accessibility": 0.5, "surfaces": [{"center": [2.0, 0.0, 1.6], "extent": [0.3, 0.3], "clearance": 0.2}]},
    {"id": "bowl_on_kitchen_island", "name": "bowl on the kitchen island", "accessibility": 0.9, "surfaces": [{"center": [3.0, 0.0, 0.9], "extent": [0.6, 0.3]}]}
  ],
  "affinities": [{"a": "apples", "b": "bananas", "value": 0.9, "reason": "fruit goes together"}],
  "commonsense": [
    {"object": "surface_cleaner_bottle", "receptacle": "countertop", "score": 0.3},
    {"object": "surface_cleaner_bottle", "receptacle": "lower_cabinet", "score": 1.0, "note": "cleaning products are kept away from food"},
    {"object": "surface_cleaner_bottle", "receptacle": "upper_cupboards", "score": 0.2},
    {"object": "surface_cleaner_bottle", "receptacle": "bowl_on_kitchen_island", "score": 0.0},
    {"object": "electric_kettle", "receptacle": "countertop", "score": 1.0},
    {"object": "electric_kettle", "receptacle": "lower_cabinet", "score": 0.3},
    {"object": "electric_kettle", "receptacle": "upper_cupboards", "score": 0.3},
    {"object": "electric_kettle", "receptacle": "bowl_on_kitchen_island", "score": 0.0},
    {"object": "apples", "receptacle": "countertop", "score": 0.5},
    {"object": "apples", "receptacle": "lower_cabinet", "score": 0.1},
    {"object": "apples", "receptacle": "upper_cupboards", "score": 0.2},
    {"object": "apples", "receptacle": "bowl_on_kitchen_island", "score": 1.0},
    {"object": "bananas", "receptacle": "countertop", "score": 0.5},
    {"object": "bananas", "receptacle": "lower_cabinet", "score": 0.1},
    {"object": "bananas", "receptacle": "upper_cupboards", "score": 0.2},
    {"object": "bananas", "receptacle": "bowl_on_kitchen_island", "score": 1.0}
  ]
}"#;

fn tiny() -> Scene {
    from_json_str(TINY, "tiny").expect("tiny scene is valid")
}

fn slot_in(scene: &Scene, receptacle: &str, k: usize) -> usize {
    let r = scene.receptacle_index(receptacle).unwrap();
    scene
        .slots
        .iter()
        .enumerate()
        .filter(|(_, s)| s.receptacle == r)
        .nth(k)
        .unwrap()
        .0
}

fn arrangement(s: &Scene) -> Vec<usize> {
    vec![
        slot_in(s, "lower_cabinet", 0),
        slot_in(s, "countertop", 0),
        slot_in(s, "bowl_on_kitchen_island", 0),
        slot_in(s, "bowl_on_kitchen_island", 1),
    ]
}

fn text(w: [f64; 4], object: usize, c: &Constraints) -> String {
    let s = tiny();
    let w = Weights::new(w).unwrap();
    explain_placement(&s, &w, &arrangement(&s), object, c).text
}

const CLEANER: usize = 0;
const KETTLE: usize = 1;
const BANANAS: usize = 3;

#[test]
fn primary_with_secondary_and_trade_off() {
    assert_eq!(
        text([0.25; 4], CLEANER, &Constraints::default()),
        "Surface cleaner bottle → lower cabinet, mainly for habitual convenience: you use it about once a week, \
         less often than your most-used things, so a less reachable spot suits it and keeps the handiest places \
         free; commonsense appropriateness helps too: cleaning products are \
         kept away from food. The countertop would be closer to its usual spot (spatial practicality), but it \
         made less of a difference here."
    );
    // "Mattered less to you" only when that construct's weight really is lower.
    assert!(
        text([0.1, 0.5, 0.1, 0.3], CLEANER, &Constraints::default())
            .ends_with("(spatial practicality), but that mattered less to you."),
        "{}",
        text([0.1, 0.5, 0.1, 0.3], CLEANER, &Constraints::default())
    );
}

#[test]
fn balanced_weights_never_say_it_mattered_less_to_you() {
    let s = tiny();
    for object in 0..s.n_objects() {
        let t = text([0.25; 4], object, &Constraints::default());
        assert!(!t.contains("mattered less to you"), "{t}");
    }
}

#[test]
fn a_daily_item_is_not_called_rarely_used() {
    // Apples (7 uses a week) in the lower cabinet under habitual-heavy weights: the
    // evidence says other things are used more often, not "less often than …".
    let s = tiny();
    let x = vec![
        slot_in(&s, "lower_cabinet", 0),
        slot_in(&s, "countertop", 0),
        slot_in(&s, "upper_cupboards", 0),
        slot_in(&s, "bowl_on_kitchen_island", 1),
    ];
    let w = Weights::new([0.0, 1.0, 0.0, 0.0]).unwrap();
    let e = explain_placement(&s, &w, &x, 2, &Constraints::default());
    if e.primary == whereto::constructs::Construct::Habitual {
        assert!(
            !e.text.contains("less often than your most-used"),
            "{}",
            e.text
        );
    }
}

#[test]
fn commonsense_note_is_the_evidence() {
    assert_eq!(
        text([0.1, 0.1, 0.1, 0.7], CLEANER, &Constraints::default()),
        "Surface cleaner bottle → lower cabinet, mainly for commonsense appropriateness: cleaning products are kept away from food."
    );
}

#[test]
fn a_better_alternative_is_admitted() {
    assert_eq!(
        text([0.6, 0.1, 0.2, 0.1], CLEANER, &Constraints::default()),
        "Surface cleaner bottle → lower cabinet, although the countertop would score slightly higher (mostly spatial practicality)."
    );
}

#[test]
fn pinned_objects_say_so() {
    let s = tiny();
    let pin = Constraints {
        pins: vec![(CLEANER, s.receptacle_index("lower_cabinet").unwrap())],
        bans: vec![],
    };
    assert_eq!(
        text([0.6, 0.1, 0.2, 0.1], CLEANER, &pin),
        "Surface cleaner bottle → lower cabinet: you asked for it to be here. Without the pin, the countertop would \
         suit your preferences better (mostly spatial practicality)."
    );
    assert_eq!(
        text([0.1, 0.1, 0.1, 0.7], CLEANER, &pin),
        "Surface cleaner bottle → lower cabinet: you asked for it to be here. It would be my choice anyway \
         (commonsense appropriateness: cleaning products are kept away from food)."
    );
}

#[test]
fn no_free_alternative() {
    let ex = {
        let s = tiny();
        let w = Weights::uniform();
        explain_placement(&s, &w, &arrangement(&s), KETTLE, &Constraints::default())
    };
    assert!(ex.runner_up.is_none());
    assert_eq!(ex.contributions, [0.0; 4]);
    assert_eq!(
        ex.text,
        "Kettle → countertop: the other places it fits are all taken."
    );
}

#[test]
fn neighbours_with_their_reason() {
    let t = text([0.05, 0.05, 0.85, 0.05], BANANAS, &Constraints::default());
    assert!(
        t.starts_with("Bananas → bowl on the kitchen island, mainly for semantic coherence: they are next to the apples (fruit goes together)."),
        "{t}"
    );
}

#[test]
fn natural_spot_and_easiest_reach() {
    let s = tiny();
    let x = arrangement(&s);
    let t = explain_versus(
        &s,
        &Weights::new([0.1, 0.6, 0.1, 0.2]).unwrap(),
        &x,
        KETTLE,
        1,
        &Constraints::default(),
    )
    .unwrap()
    .text;
    assert_eq!(
        t,
        "Kettle → countertop rather than the lower cabinet, mainly for habitual convenience: you use it several \
         times a day, and this is the easiest place to reach. (Putting it there would mean swapping it with the \
         surface cleaner bottle.)"
    );
    let t = explain_versus(
        &s,
        &Weights::new([0.6, 0.1, 0.2, 0.1]).unwrap(),
        &x,
        KETTLE,
        3,
        &Constraints::default(),
    )
    .unwrap()
    .text;
    assert!(
        t.contains("mainly for spatial practicality: this is its natural spot, by the sink."),
        "{t}"
    );
}

#[test]
fn why_not_a_place_it_cannot_fit() {
    let s = tiny();
    let x = arrangement(&s);
    let upper = s.receptacle_index("upper_cupboards").unwrap();
    let e = explain_versus(
        &s,
        &Weights::uniform(),
        &x,
        KETTLE,
        upper,
        &Constraints::default(),
    )
    .unwrap_err();
    assert!(matches!(e, ExplainError::DoesNotFit { .. }));
    assert_eq!(
        e.to_string(),
        "the kettle cannot go in the upper cupboards: it is too tall (0.25 m; there is 0.20 m of room)"
    );
    let here = explain_versus(
        &s,
        &Weights::uniform(),
        &x,
        KETTLE,
        0,
        &Constraints::default(),
    )
    .unwrap_err();
    assert!(matches!(here, ExplainError::AlreadyThere { .. }));
    assert_eq!(here.to_string(), "the kettle is already on the countertop");
    // Plural objects agree, and each place has its own in/on.
    let bowl = s.receptacle_index("bowl_on_kitchen_island").unwrap();
    let apples = explain_versus(
        &s,
        &Weights::uniform(),
        &x,
        2,
        bowl,
        &Constraints::default(),
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        apples,
        "the apples are already on the bowl on the kitchen island"
    );
}

#[test]
fn json_form_has_the_fields_plan_json_needs() {
    let s = tiny();
    let w = Weights::uniform();
    let ex = explain_placement(&s, &w, &arrangement(&s), CLEANER, &Constraints::default());
    let j = ex.to_json(&s);
    assert_eq!(j["primary_construct"], "habitual");
    assert_eq!(j["runner_up"]["receptacle"], "countertop");
    assert_eq!(j["runner_up"]["position"].as_array().map(Vec::len), Some(3));
    assert_eq!(j["explanation"], ex.text.as_str());
    let sum: f64 = ["spatial", "habitual", "semantic", "commonsense"]
        .iter()
        .map(|k| j["contributions"][k].as_f64().unwrap())
        .sum();
    assert!((sum - j["runner_up"]["margin"].as_f64().unwrap()).abs() < 1e-12);
}

#[test]
fn receptacles_take_the_right_preposition() {
    use whereto::explain::preposition;
    let kitchen = whereto::scenes::load_scene("kitchen").expect("kitchen");
    let prep =
        |id: &str| preposition(&kitchen.receptacles[kitchen.receptacle_index(id).expect("id")]);
    assert_eq!(prep("countertop"), "on");
    assert_eq!(prep("oven_handle_bar"), "on");
    assert_eq!(prep("drawers"), "in");
    assert_eq!(prep("fridge_interior"), "in");
    assert_eq!(prep("bowl_on_kitchen_island"), "in");
    // And the wording uses it: no "in the countertop" in any explanation of a plan.
    let w = whereto::constructs::Weights::new([0.37, 0.29, 0.17, 0.17]).unwrap();
    let p = whereto::planner::Problem::new(&kitchen, w, Constraints::default()).unwrap();
    let plan = whereto::planner::mcts(&p, &whereto::planner::MctsConfig::default(), None);
    for e in whereto::explain::explain_all(&kitchen, &w, &plan.arrangement, &Constraints::default())
    {
        for open in [
            "countertop",
            "kitchen island",
            "black metal rack",
            "oven handle bar",
        ] {
            assert!(!e.text.contains(&format!("in the {open}")), "{}", e.text);
        }
    }
}

#[test]
fn plural_objects_read_as_plurals() {
    use whereto::explain::is_plural;
    let kitchen = whereto::scenes::load_scene("kitchen").expect("kitchen");
    let living = whereto::scenes::load_scene("living_room").expect("living room");
    let plural = |s: &whereto::scene::Scene, id: &str| {
        is_plural(&s.objects[s.object_index(id).expect("id")])
    };
    for id in ["apples", "bananas", "reusable_shopping_bags"] {
        assert!(plural(&kitchen, id), "{id}");
    }
    for id in [
        "bag_of_potatoes",
        "cutlery",
        "electric_kettle",
        "spice_jar",
        "tea_towel",
    ] {
        assert!(!plural(&kitchen, id), "{id}");
    }
    assert!(plural(&living, "headphones") && plural(&living, "legos"));
    assert!(!plural(&living, "glasses_case") && !plural(&living, "puzzle_box"));
}

#[test]
fn commonsense_read_from_the_names_is_not_called_what_most_people_expect() {
    let w = Weights::new([0.05, 0.05, 0.05, 0.85]).unwrap();
    let c = Constraints::default();
    let mut s = tiny();
    let x = arrangement(&s);
    let said = |s: &Scene| explain_placement(s, &w, &x, BANANAS, &c).text;
    let curated = said(&s);
    assert!(
        curated.contains("this is where most people would expect them"),
        "{curated}"
    );
    // A names-only room's scores, read from the names' similarity alone.
    let m = s.n_receptacles();
    s.commonsense_from_names = (0..m).map(|r| (BANANAS, r)).collect();
    let by_names = said(&s);
    assert!(
        by_names.contains("going by the names, this is the likeliest place for them"),
        "{by_names}"
    );
    assert!(!by_names.contains("most people"), "{by_names}");
    // An LLM's scores replace them: people's expectations again.
    for r in 0..m {
        let score = s.commonsense_score(BANANAS, r);
        s.replace_commonsense(BANANAS, r, score);
    }
    assert!(s.commonsense_from_names.is_empty());
    assert_eq!(said(&s), curated);
}

#[test]
fn a_trade_off_against_a_noted_receptacle_gives_its_reason() {
    // The cleaner on the countertop by its usual spot; the lower cabinet's commonsense
    // has a note of its own, and the trade-off says it rather than "most people".
    let s = tiny();
    let x = vec![
        slot_in(&s, "countertop", 1),
        slot_in(&s, "countertop", 0),
        slot_in(&s, "bowl_on_kitchen_island", 0),
        slot_in(&s, "bowl_on_kitchen_island", 1),
    ];
    let w = Weights::new([0.8, 0.0, 0.1, 0.1]).unwrap();
    let e = explain_placement(&s, &w, &x, CLEANER, &Constraints::default()).text;
    assert!(
        e.contains(
            "The lower cabinet would suit commonsense appropriateness better (cleaning products are kept away from food), but"
        ),
        "{e}"
    );
    assert!(!e.contains("Most people would sooner"), "{e}");
}

#[test]
fn commonsense_blended_with_the_persons_examples_says_so() {
    let w = Weights::new([0.05, 0.05, 0.05, 0.85]).unwrap();
    let c = Constraints::default();
    let mut s = tiny();
    let x = arrangement(&s);
    let said = |s: &Scene| explain_placement(s, &w, &x, BANANAS, &c).text;
    s.commonsense_learned.insert(BANANAS);
    let learned = said(&s);
    assert!(
        learned.contains(
            "going by your examples and what most people expect, this is the likeliest place for them"
        ),
        "{learned}"
    );
    let m = s.n_receptacles();
    s.commonsense_from_names = (0..m).map(|r| (BANANAS, r)).collect();
    let by_names = said(&s);
    assert!(
        by_names.contains("going by your examples and the names, this is the likeliest place"),
        "{by_names}"
    );

    // Through the learning itself: half the kitchen shown, the objects not shown whose
    // scores were blended are marked, and none of their explanations calls the blend
    // what most people expect. An analogy says how many people would keep the two
    // together: the cracker box and the cleaner share a receptacle with a chance of 0.38
    // under the population's profiles, so "many", not "most".
    let kitchen = whereto::scenes::load_scene("kitchen").expect("kitchen");
    let demo = whereto::learn::Demonstration::parse(
        r#"{"placements": [
            {"object": "bag_of_potatoes", "receptacle": "lower_cabinet"},
            {"object": "bananas", "receptacle": "fridge_interior"},
            {"object": "reusable_shopping_bags", "receptacle": "drawers"},
            {"object": "surface_cleaner_bottle", "receptacle": "lower_cabinet"},
            {"object": "tea_towel", "receptacle": "drawers"}]}"#,
        &kitchen,
        "hider",
    )
    .expect("parses");
    let (learned, _) = whereto::learn::personalize(&kitchen, &[demo], None);
    assert!(!learned.commonsense_learned.is_empty());
    let w = Weights::new([0.1, 0.1, 0.1, 0.7]).unwrap();
    let outcome = whereto::session::Session::new(learned.clone(), w)
        .plan(None)
        .expect("plans");
    let mut blended = 0;
    for &o in &learned.commonsense_learned {
        let text = &outcome.explanations[o].text;
        blended += usize::from(text.contains("going by your examples and what most people expect"));
        assert!(
            !text.contains("most people would sooner expect")
                && !text.contains("where most people would expect"),
            "{text}"
        );
    }
    assert!(blended > 0, "some explanation cites the blend");
    let cracker = learned.object_index("cracker_box").expect("cracker box");
    let text = &outcome.explanations[cracker].text;
    assert!(
        text.contains(
            "where you put the surface cleaner bottle; many people keep the two together"
        ),
        "{text}"
    );
}

#[test]
fn a_usage_learned_from_the_demonstration_says_so_and_a_stated_one_is_kept() {
    // The shopping bags on the countertop and the kettle in the low cabinet: the
    // demonstration implies the bags are used more than the room assumes and the kettle
    // less. A habitual explanation of a learned usage says where it comes from.
    let kitchen = whereto::scenes::load_scene("kitchen").expect("kitchen");
    let text = r#"{"placements": [
        {"object": "electric_kettle", "receptacle": "lower_cabinet"},
        {"object": "reusable_shopping_bags", "receptacle": "countertop"},
        {"object": "apples", "receptacle": "fridge_interior"}]}"#;
    let demo = whereto::learn::Demonstration::parse(text, &kitchen, "t").expect("parses");
    let (learned, info) = whereto::learn::personalize(&kitchen, std::slice::from_ref(&demo), None);
    let kettle = kitchen.object_index("electric_kettle").expect("kettle");
    let bags = kitchen
        .object_index("reusable_shopping_bags")
        .expect("bags");
    assert!(learned.usage_learned.contains(&kettle) && learned.usage_learned.contains(&bags));
    assert!(learned.objects[kettle].usage < kitchen.objects[kettle].usage);
    assert!(learned.objects[bags].usage > kitchen.objects[bags].usage);
    assert!(
        info.provenance
            .iter()
            .any(|p| p.starts_with("usage: of 3 shown object(s)")),
        "{:?}",
        info.provenance
    );
    let w = Weights::new([0.0, 1.0, 0.0, 0.0]).unwrap();
    let x = whereto::session::Session::new(learned.clone(), w)
        .plan(None)
        .expect("plans")
        .plan
        .arrangement;
    let drawers = kitchen.receptacle_index("drawers").expect("drawers");
    let e =
        explain_versus(&learned, &w, &x, bags, drawers, &Constraints::default()).expect("explains");
    assert!(
        e.text.contains("(going by where you put them)"),
        "{}",
        e.text
    );

    // Stated in so many words, a usage is the person's: the placement does not move it,
    // and the explanation does not call it learned.
    let stated = std::collections::BTreeMap::from([(bags, 2.0)]);
    let (kept, info) = whereto::learn::personalize_with(&kitchen, &[demo], None, &stated);
    assert!(!kept.usage_learned.contains(&bags));
    assert_eq!(kept.objects[bags].usage, kitchen.objects[bags].usage);
    assert!(
        info.provenance
            .iter()
            .any(|p| p.ends_with("kept as stated: reusable shopping bags")),
        "{:?}",
        info.provenance
    );
    let x = whereto::session::Session::new(kept.clone(), w)
        .plan(None)
        .expect("plans")
        .plan
        .arrangement;
    let e =
        explain_versus(&kept, &w, &x, bags, drawers, &Constraints::default()).expect("explains");
    assert!(
        e.text.contains("you use them") && !e.text.contains("going by where you put"),
        "{}",
        e.text
    );
    // Setting a usage (a fact applied on top) forgets that it was learned.
    let mut set = learned.clone();
    set.set_usage(kettle, 21.0).expect("a valid usage");
    assert!(!set.usage_learned.contains(&kettle));
}
