//! Scripted conversations through `Conversation::handle`, with no IO: the test plays
//! the driver (runs the planner for `Replan`, feeds `Planned` back).

use serde_json::json;
use std::sync::Arc;
use whereto::constructs::Weights;
use whereto::dialogue::{Change, Conversation, Effect, Event};
use whereto::planner::{Budget, PlanOptions, PlannerKind, Problem, plan};
use whereto::scene::{Scene, from_json_str};

const OBJECTS: &[&str] = &[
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
const RECEPTACLES: &[(&str, f64, f64)] = &[
    // id, height z, accessibility
    ("fridge_interior", 0.9, 0.7),
    ("black_metal_rack", 0.5, 0.5),
    ("kitchen_island", 0.9, 1.0),
    ("drawers", 0.7, 0.8),
    ("countertop", 0.9, 0.95),
    ("upper_cupboards", 1.7, 0.4),
    ("lower_cabinet", 0.3, 0.3),
    ("bowl_on_kitchen_island", 0.95, 0.9),
];

/// A small kitchen: the oven handle bar has 5 cm of clearance, so nothing fits there.
fn kitchen() -> Arc<Scene> {
    let objects: Vec<String> = OBJECTS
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
    let mut receptacles: Vec<String> = RECEPTACLES
        .iter()
        .enumerate()
        .map(|(k, (id, z, a))| {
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
    for (i, o) in OBJECTS.iter().enumerate() {
        for (j, r) in RECEPTACLES
            .iter()
            .map(|r| r.0)
            .chain(["oven_handle_bar"])
            .enumerate()
        {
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

const W0: [f64; 4] = [0.37, 0.29, 0.17, 0.17];

fn new_chat(llm: bool) -> Conversation {
    let w = Weights::new(W0).unwrap();
    Conversation::new(kitchen(), Some(w), w, llm)
}

/// Carry out effects like a driver: plan (exactly) for `Replan` and feed `Planned`
/// back. Returns every effect seen, follow-ups included.
fn drive(conv: &mut Conversation, effects: Vec<Effect>) -> Vec<Effect> {
    let mut all = Vec::new();
    let mut queue = effects;
    while !queue.is_empty() {
        let mut next = Vec::new();
        for e in queue {
            if let Effect::Replan {
                weights,
                constraints,
                ..
            } = &e
            {
                let scene = conv.scene().clone();
                let problem = Problem::new(&scene, *weights, constraints.clone())
                    .expect("machine checked the problem");
                let p = plan(
                    &problem,
                    PlanOptions {
                        kind: PlannerKind::Exact,
                        seed: 1,
                        budget: Budget::iterations(1),
                        progress: None,
                    },
                );
                next.extend(conv.handle(Event::Planned {
                    arrangement: p.arrangement,
                    reward: p.reward,
                }));
            }
            all.push(e);
        }
        queue = next;
    }
    all
}

fn say(conv: &mut Conversation, line: &str) -> Vec<Effect> {
    let effects = conv.handle(Event::Line(line.into()));
    drive(conv, effects)
}

fn printed(effects: &[Effect]) -> String {
    effects
        .iter()
        .filter_map(|e| match e {
            Effect::Print(s) => Some(s.as_str()),
            _ => None,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn persisted(effects: &[Effect]) -> Vec<Change> {
    effects
        .iter()
        .filter_map(|e| match e {
            Effect::Persist(c) => Some(c.clone()),
            _ => None,
        })
        .collect()
}

fn replans(effects: &[Effect]) -> usize {
    effects
        .iter()
        .filter(|e| matches!(e, Effect::Replan { .. }))
        .count()
}

fn started() -> Conversation {
    let mut c = new_chat(false);
    let fx = c.start();
    let all = drive(&mut c, fx);
    assert!(printed(&all).contains("Plan (R"), "{}", printed(&all));
    assert!(c.plan().is_some());
    c
}

fn idx(c: &Conversation, id: &str) -> usize {
    c.scene().object_index(id).unwrap()
}
fn ridx(c: &Conversation, id: &str) -> usize {
    c.scene().receptacle_index(id).unwrap()
}

#[test]
fn reweight_persists_and_replans_with_the_new_weights() {
    let mut c = started();
    let fx = c.handle(Event::Line("convenience matters more to me".into()));
    let expected = Weights::new([W0[0], W0[1] * 1.5, W0[2], W0[3]]).unwrap();
    assert!(
        printed(&fx).contains("habitual 0.29 → "),
        "{}",
        printed(&fx)
    );
    match persisted(&fx).as_slice() {
        [
            Change::Weights {
                before,
                after,
                words,
            },
        ] => {
            assert_eq!(before.as_array(), W0.map(|x| x / W0.iter().sum::<f64>()));
            assert_eq!(*after, expected);
            assert_eq!(words, "convenience matters more to me");
        }
        other => panic!("{other:?}"),
    }
    match fx.last() {
        Some(Effect::Replan {
            weights,
            constraints,
            usage,
        }) => {
            assert_eq!(*weights, expected);
            assert!(constraints.is_empty() && usage.is_empty());
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(c.weights(), expected);
    // Planned → a diff is printed.
    let all = drive(&mut c, fx);
    let text = printed(&all);
    assert!(
        text.contains("moved") || text.contains("Nothing moved"),
        "{text}"
    );
    assert!(text.contains("(R "), "{text}");
}

#[test]
fn set_weight_scales_the_others_and_bad_values_change_nothing() {
    let mut c = started();
    say(&mut c, "make spatial 0.5");
    let w = c.weights().as_array();
    assert!((w[0] - 0.5).abs() < 1e-12 && (w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    let others = W0[1] + W0[2] + W0[3];
    assert!((w[1] - 0.5 * W0[1] / others).abs() < 1e-12);
    let before = c.weights();
    let fx = say(&mut c, "make spatial 5");
    assert!(printed(&fx).contains("out of range"), "{}", printed(&fx));
    assert!(persisted(&fx).is_empty() && replans(&fx) == 0);
    assert_eq!(c.weights(), before);
}

#[test]
fn zeroing_every_weight_is_refused() {
    let mut c = started();
    for line in ["ignore the layout", "ignore convenience", "ignore grouping"] {
        let fx = say(&mut c, line);
        assert_eq!(persisted(&fx).len(), 1, "{line}: {}", printed(&fx));
    }
    let fx = say(&mut c, "I don't care what other people would expect");
    assert!(
        printed(&fx).contains("every weight zero"),
        "{}",
        printed(&fx)
    );
    assert!(persisted(&fx).is_empty() && replans(&fx) == 0);
    assert_eq!(c.weights().as_array(), [0.0, 0.0, 0.0, 1.0]);
}

#[test]
fn a_pin_moves_the_object_and_the_diff_names_it() {
    let mut c = started();
    let kettle = idx(&c, "electric_kettle");
    let drawers = ridx(&c, "drawers");
    let here = c.scene().slots[c.plan().unwrap()[kettle]].receptacle;
    let target = if here == drawers {
        ridx(&c, "lower_cabinet")
    } else {
        drawers
    };
    let target_name = c.scene().receptacles[target].name.clone();
    let fx = say(&mut c, &format!("keep the kettle in the {target_name}"));
    assert!(
        matches!(persisted(&fx).as_slice(), [Change::Pin { object, receptacle, .. }] if *object == kettle && *receptacle == target)
    );
    assert_eq!(c.constraints().pinned(kettle), Some(target));
    assert_eq!(
        c.scene().slots[c.plan().unwrap()[kettle]].receptacle,
        target
    );
    let text = printed(&fx);
    let from = &c.scene().receptacles[here].id;
    let to = &c.scene().receptacles[target].id;
    assert!(
        text.contains(&format!("electric_kettle {from} → {to} (you pinned it)")),
        "{text}"
    );
    assert!(text.contains("moved:"), "{text}");
    // why here? says it was asked for
    let fx = say(&mut c, "why is the kettle there?");
    assert!(
        printed(&fx).contains("you asked for it to be here"),
        "{}",
        printed(&fx)
    );
}

#[test]
fn an_unsatisfiable_pin_gets_a_clear_answer_and_changes_nothing() {
    let mut c = started();
    let fx = say(&mut c, "keep the kettle on the oven handle bar");
    let text = printed(&fx);
    assert!(
        text.contains("can't") && text.contains("does not fit") && text.contains("Nothing changed"),
        "{text}"
    );
    assert!(persisted(&fx).is_empty() && replans(&fx) == 0);
    assert!(c.constraints().is_empty());
    // A pin and a ban on the same place contradict each other.
    say(&mut c, "never put the kettle in the drawers");
    let fx = say(&mut c, "keep the kettle in the drawers");
    assert!(printed(&fx).contains("banned"), "{}", printed(&fx));
    assert!(c.constraints().pins.is_empty());
}

#[test]
fn usage_fact_updates_the_scene_and_the_replan() {
    let mut c = started();
    let towel = idx(&c, "tea_towel");
    let fx = c.handle(Event::Line("I use the tea towel every day".into()));
    assert!(printed(&fx).contains("every day"), "{}", printed(&fx));
    match persisted(&fx).as_slice() {
        [
            Change::Usage {
                object,
                before,
                after,
                words,
            },
        ] => {
            assert_eq!((*object, *before, *after), (towel, None, 7.0));
            assert_eq!(words, "I use the tea towel every day");
        }
        other => panic!("{other:?}"),
    }
    assert!(
        matches!(fx.last(), Some(Effect::Replan { usage, .. }) if usage.get(&towel) == Some(&7.0))
    );
    assert_eq!(c.scene().objects[towel].usage, 7.0);
}

#[test]
fn undo_walks_back_each_kind_of_change() {
    let mut c = started();
    let w0 = c.weights();
    let towel = idx(&c, "tea_towel");
    let kettle = idx(&c, "electric_kettle");
    let cleaner = idx(&c, "surface_cleaner_bottle");
    let upper = ridx(&c, "upper_cupboards");
    let u0 = c.scene().objects[towel].usage;
    type Check = Box<dyn Fn(&Conversation) -> bool>;
    let steps: Vec<(&str, Check)> = vec![
        (
            "group related things together much more",
            Box::new(move |c: &Conversation| c.weights() != w0),
        ),
        (
            "I use the tea towel twice a day",
            Box::new(move |c: &Conversation| c.scene().objects[towel].usage == 14.0),
        ),
        (
            "keep the kettle on the island",
            Box::new(move |c: &Conversation| c.constraints().pinned(kettle).is_some()),
        ),
        (
            "never put the cleaner in the upper cupboards",
            Box::new(move |c: &Conversation| c.constraints().banned(cleaner, upper)),
        ),
        (
            "you can move the kettle again",
            Box::new(move |c: &Conversation| c.constraints().pinned(kettle).is_none()),
        ),
        (
            "allow the cleaner in the upper cupboards",
            Box::new(move |c: &Conversation| !c.constraints().banned(cleaner, upper)),
        ),
    ];
    let mut states = vec![c.facts()];
    for (line, check) in &steps {
        let fx = say(&mut c, line);
        assert_eq!(persisted(&fx).len(), 1, "{line}: {}", printed(&fx));
        assert!(check(&c), "{line} did not apply");
        states.push(c.facts());
    }
    assert_eq!(c.history().len(), steps.len());
    for k in (0..steps.len()).rev() {
        let fx = say(&mut c, "undo");
        assert!(printed(&fx).starts_with("Undid"), "{}", printed(&fx));
        assert!(matches!(persisted(&fx).as_slice(), [Change::Undo { words }] if words == "undo"));
        assert_eq!(replans(&fx), 1);
        assert_eq!(c.facts(), states[k], "undo of step {}", k + 1);
    }
    assert_eq!(c.scene().objects[towel].usage, u0);
    assert_eq!(c.weights(), w0);
    let fx = say(&mut c, "undo");
    assert!(printed(&fx).contains("Nothing to undo") && persisted(&fx).is_empty());
}

#[test]
fn stored_changes_restore_the_conversation() {
    let mut c = started();
    let mut stored = Vec::new();
    for line in [
        "convenience matters more to me",
        "I use the kettle twice a day",
        "keep the kettle on the island",
        "undo",
        "never put the cleaner in the upper cupboards",
    ] {
        stored.extend(persisted(&say(&mut c, line)));
    }
    // Through JSON, as a store would keep them.
    let scene = kitchen();
    let json: Vec<_> = stored.iter().map(|ch| ch.to_json(&scene)).collect();
    let back: Vec<Change> = json
        .iter()
        .map(|j| Change::from_json(j, &scene).unwrap())
        .collect();
    assert_eq!(back, stored);
    let w = Weights::new(W0).unwrap();
    let r = Conversation::replay(scene.clone(), Some(w), w, &back, false).unwrap();
    assert_eq!(r.facts(), c.facts());
    let f = Conversation::restore(scene.clone(), Some(w), c.facts(), false).unwrap();
    assert_eq!(f.facts(), c.facts());
    assert_eq!(f.scene().objects[idx(&f, "electric_kettle")].usage, 14.0);
    // Bad stored facts are an error, not a panic.
    let mut bad = c.facts();
    bad.pins.push((99, 0));
    assert!(Conversation::restore(scene.clone(), None, bad, false).is_err());
    assert!(
        Change::from_json(
            &json!({"kind": "pin", "object": "piano", "receptacle": "drawers"}),
            &scene
        )
        .is_err()
    );
}

#[test]
fn questions_and_commands_answer_without_changing_anything() {
    let mut c = started();
    let fx = say(&mut c, "why is the kettle on the countertop?");
    let t = printed(&fx);
    assert!(t.starts_with("Electric kettle → "), "{t}");
    assert!(persisted(&fx).is_empty() && replans(&fx) == 0);
    let fx = say(&mut c, "why not the fridge?");
    assert!(!printed(&fx).is_empty());
    assert_eq!(c.last_object(), Some(idx(&c, "electric_kettle")));
    let fx = say(&mut c, "why not the oven handle bar?");
    assert!(printed(&fx).contains("too tall"), "{}", printed(&fx));
    assert!(printed(&say(&mut c, "show weights")).contains("spatial 0.37"));
    assert!(printed(&say(&mut c, "help")).contains("keep the kettle on the island"));
    assert!(printed(&say(&mut c, "what changed?")).contains("Nothing has changed"));
    say(&mut c, "keep the kettle in the lower cabinet");
    assert!(printed(&say(&mut c, "what changed?")).contains("pin of the electric kettle"));
    assert_eq!(replans(&say(&mut c, "replan")), 1);
    let fx = say(&mut c, "quit");
    assert!(matches!(fx.last(), Some(Effect::Quit)));
    // Not understood: says so with examples, never guesses.
    let fx = say(&mut c, "blorp the zizzle");
    assert!(printed(&fx).contains("didn't understand") && printed(&fx).contains("You could say"));
    assert!(persisted(&fx).is_empty() && replans(&fx) == 0);
}

#[test]
fn reset_to_the_questionnaire() {
    let mut c = started();
    say(&mut c, "make spatial 0.9");
    let fx = say(&mut c, "reset to my questionnaire");
    assert_eq!(c.weights(), Weights::new(W0).unwrap());
    assert_eq!(persisted(&fx).len(), 1);
    let w = Weights::uniform();
    let mut n = Conversation::new(kitchen(), None, w, false);
    let fx = n.handle(Event::Line("reset to my questionnaire".into()));
    assert!(
        printed(&fx).contains("no questionnaire"),
        "{}",
        printed(&fx)
    );
}

#[test]
fn llm_path_uses_valid_intents_and_falls_back_on_invalid_ones() {
    let mut c = new_chat(true);
    let fx = c.start();
    drive(&mut c, fx);
    // Valid intent.
    let fx = c.handle(Event::Line("make things handier".into()));
    assert_eq!(
        fx,
        vec![Effect::AskLlm {
            text: "make things handier".into()
        }]
    );
    assert!(c.awaiting_llm());
    let reply = json!({"intent": "reweight", "changes": [{"construct": "habitual", "direction": "more", "strength": 2}]});
    let fx = c.handle(Event::IntentFromLlm(Ok(reply)));
    let expected = Weights::new([W0[0], W0[1] * 2.0, W0[2], W0[3]]).unwrap();
    assert!(
        matches!(persisted(&fx).as_slice(), [Change::Weights { after, words, .. }] if *after == expected && words == "make things handier")
    );
    assert_eq!(replans(&fx), 1);
    drive(&mut c, fx);
    // Invalid intent (unknown object): fall back to the rules, and say so.
    c.handle(Event::Line("keep the kettle on the island".into()));
    let fx = c.handle(Event::IntentFromLlm(Ok(
        json!({"intent": "pin", "object": "piano", "receptacle": "kitchen_island"}),
    )));
    let t = printed(&fx);
    assert!(
        t.contains("could not be used") && t.contains("built-in rules"),
        "{t}"
    );
    assert!(matches!(persisted(&fx).as_slice(), [Change::Pin { .. }]));
    // Out-of-range value from the model: fall back too.
    c.handle(Event::Line("spatial to 0.5 please".into()));
    let fx = c.handle(Event::IntentFromLlm(Ok(
        json!({"intent": "set_weight", "construct": "spatial", "value": 5}),
    )));
    assert!(printed(&fx).contains("outside 0..1"), "{}", printed(&fx));
    assert!((c.weights().as_array()[0] - 0.5).abs() < 1e-12);
    // LLM error and rules do not understand either.
    c.handle(Event::Line("blorp the zizzle".into()));
    let fx = c.handle(Event::IntentFromLlm(Err("timed out".into())));
    let t = printed(&fx);
    assert!(
        t.contains("timed out") && t.contains("Neither the language model nor the built-in rules"),
        "{t}"
    );
    assert!(persisted(&fx).is_empty());
    // Quick commands skip the LLM.
    assert!(
        !c.handle(Event::Line("undo".into()))
            .iter()
            .any(|e| matches!(e, Effect::AskLlm { .. }))
    );
    // A reply nobody waits for is ignored.
    assert!(persisted(&c.handle(Event::IntentFromLlm(Ok(json!({"intent": "quit"}))))).is_empty());
}

#[test]
fn printed_text_has_no_control_characters() {
    let mut c = started();
    for line in [
        "\u{1b}[2Jkeep the kettle on the \u{7}island",
        "why is the \u{1b}kettle here",
        "\u{1b}]0;x\u{7}",
    ] {
        for e in say(&mut c, line) {
            if let Effect::Print(s) = &e {
                assert!(!s.chars().any(|ch| ch.is_control() && ch != '\n'), "{s:?}");
            }
            if let Effect::Persist(ch) = &e {
                assert!(!ch.words().chars().any(char::is_control));
            }
        }
    }
}

#[test]
fn a_bad_plan_from_the_driver_is_reported_not_used() {
    let mut c = started();
    let before = c.plan().map(<[usize]>::to_vec);
    let fx = c.handle(Event::Planned {
        arrangement: vec![9999; 3],
        reward: 0.0,
    });
    assert!(printed(&fx).contains("unusable"));
    assert_eq!(c.plan().map(<[usize]>::to_vec), before);
    let fx = c.handle(Event::PlanFailed("boom".into()));
    assert!(printed(&fx).contains("boom"));
}

#[test]
#[ignore]
fn transcript() {
    let mut c = started();
    for line in [
        "group related things together much more",
        "why are the apples there?",
        "why not the drawers?",
        "I don't care what other people would expect",
        "keep the kettle on the island",
        "what changed?",
        "undo",
        "show weights",
    ] {
        println!("> {line}");
        for e in say(&mut c, line) {
            match e {
                Effect::Print(s) => println!("{s}"),
                other => println!(
                    "  [{}]",
                    format!("{other:?}").chars().take(90).collect::<String>()
                ),
            }
        }
    }
}
