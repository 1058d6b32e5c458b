//! The rule parser on a table of phrasings, and on phrasings it must refuse.

use whereto::constructs::Construct::{self, *};
use whereto::dialogue::{
    Context, Direction, Embeddings, Intent, Reading, WeightChange, parse, understand,
};
use whereto::scene::Scene;

mod common;

/// The shared small kitchen (reference ids, names derived from them).
fn kitchen() -> Scene {
    (*common::small_kitchen()).clone()
}

fn o(s: &Scene, id: &str) -> usize {
    s.object_index(id).unwrap()
}
fn r(s: &Scene, id: &str) -> usize {
    s.receptacle_index(id).unwrap()
}
fn more(c: Construct, strength: f64) -> Intent {
    Intent::Reweight(vec![WeightChange {
        construct: c,
        direction: Direction::More,
        strength,
        zero: false,
    }])
}
fn less(c: Construct, strength: f64) -> Intent {
    Intent::Reweight(vec![WeightChange {
        construct: c,
        direction: Direction::Less,
        strength,
        zero: false,
    }])
}
fn zero(c: Construct) -> Intent {
    Intent::Reweight(vec![WeightChange {
        construct: c,
        direction: Direction::Less,
        strength: 1.0,
        zero: true,
    }])
}
fn set(c: Construct, v: f64) -> Intent {
    Intent::SetWeight {
        construct: c,
        value: v,
    }
}

/// Usage intents are compared without their words.
fn strip_words(i: Intent) -> Intent {
    match i {
        Intent::Usage {
            object, per_week, ..
        } => Intent::Usage {
            object,
            per_week,
            words: String::new(),
        },
        other => other,
    }
}

#[test]
fn understands_the_table() {
    let s = kitchen();
    let usage = |id: &str, per_week: f64| Intent::Usage {
        object: o(&s, id),
        per_week,
        words: String::new(),
    };
    let pin = |a: &str, b: &str| Intent::Pin {
        object: o(&s, a),
        receptacle: r(&s, b),
    };
    let ban = |a: &str, b: &str| Intent::Ban {
        object: o(&s, a),
        receptacle: r(&s, b),
    };
    let table: Vec<(&str, Intent)> = vec![
        // re-weighting
        ("convenience matters more to me", more(Habitual, 1.0)),
        (
            "I don't care what other people would expect",
            zero(Commonsense),
        ),
        (
            "group related things together much more",
            more(Semantic, 2.0),
        ),
        ("a bit less about layout", less(Spatial, 0.5)),
        ("make spatial 0.5", set(Spatial, 0.5)),
        ("set convenience to 40%", set(Habitual, 0.4)),
        ("set convenience to 40 percent", set(Habitual, 0.4)),
        ("semantic = 0.25", set(Semantic, 0.25)),
        ("make commonsense zero", set(Commonsense, 0.0)),
        ("ignore the layout", zero(Spatial)),
        ("layout doesn't matter", zero(Spatial)),
        ("I don't care at all about convenience", zero(Habitual)),
        ("I care a lot more about convenience", more(Habitual, 2.0)),
        (
            "habitual convenience is way more important",
            more(Habitual, 2.0),
        ),
        (
            "slightly more weight on what most people would expect",
            more(Commonsense, 0.5),
        ),
        ("layout matters less", less(Spatial, 1.0)),
        ("I don't care so much about grouping", less(Semantic, 1.0)),
        (
            "prioritise keeping similar things together",
            more(Semantic, 1.0),
        ),
        (
            "what is normal matters a little more",
            more(Commonsense, 0.5),
        ),
        ("reduce spatial practicality", less(Spatial, 1.0)),
        (
            "convenience matters more, and layout less",
            Intent::Reweight(vec![
                WeightChange {
                    construct: Habitual,
                    direction: Direction::More,
                    strength: 1.0,
                    zero: false,
                },
                WeightChange {
                    construct: Spatial,
                    direction: Direction::Less,
                    strength: 1.0,
                    zero: false,
                },
            ]),
        ),
        (
            "convenience matters more than layout",
            Intent::Reweight(vec![
                WeightChange {
                    construct: Habitual,
                    direction: Direction::More,
                    strength: 1.0,
                    zero: false,
                },
                WeightChange {
                    construct: Spatial,
                    direction: Direction::Less,
                    strength: 1.0,
                    zero: false,
                },
            ]),
        ),
        ("reset to my questionnaire", Intent::ResetWeights),
        ("go back to my questionnaire weights", Intent::ResetWeights),
        // usage facts
        ("I use the tea towel every day", usage("tea_towel", 7.0)),
        ("I rarely use the kettle", usage("electric_kettle", 0.25)),
        (
            "I use the kettle twice a day",
            usage("electric_kettle", 14.0),
        ),
        ("I use the cutlery 3 times a day", usage("cutlery", 21.0)),
        ("we use the spice jar once a week", usage("spice_jar", 1.0)),
        ("I never use the cracker box", usage("cracker_box", 0.0)),
        (
            "the shopping bags get used weekly",
            usage("reusable_shopping_bags", 1.0),
        ),
        (
            "I hardly ever use the kettel",
            usage("electric_kettle", 0.25),
        ),
        ("I use the apples 4 times a week", usage("apples", 4.0)),
        // pins and bans
        (
            "keep the kettle on the island",
            pin("electric_kettle", "kitchen_island"),
        ),
        (
            "put the apples in the bowl on the island",
            pin("apples", "bowl_on_kitchen_island"),
        ),
        (
            "the tea towel goes on the oven handle bar",
            pin("tea_towel", "oven_handle_bar"),
        ),
        (
            "always keep the bananas in the fruit bowl",
            pin("bananas", "bowl_on_kitchen_island"),
        ),
        (
            "the cutlery belongs in the drawers",
            pin("cutlery", "drawers"),
        ),
        (
            "never put the cleaner in the upper cupboards",
            ban("surface_cleaner_bottle", "upper_cupboards"),
        ),
        (
            "keep the cleaner out of the fridge",
            ban("surface_cleaner_bottle", "fridge_interior"),
        ),
        (
            "not the countertop for the potatoes",
            ban("bag_of_potatoes", "countertop"),
        ),
        (
            "the spice jar should not go in the fridge",
            ban("spice_jar", "fridge_interior"),
        ),
        (
            "don't put the crackers on the rack",
            ban("cracker_box", "black_metal_rack"),
        ),
        (
            "you can move the kettle again",
            Intent::Unpin {
                object: o(&s, "electric_kettle"),
            },
        ),
        (
            "unpin the tea towel",
            Intent::Unpin {
                object: o(&s, "tea_towel"),
            },
        ),
        (
            "allow the cleaner in the upper cupboards",
            Intent::Unban {
                object: o(&s, "surface_cleaner_bottle"),
                receptacle: r(&s, "upper_cupboards"),
            },
        ),
        (
            "the cleaner can go in the lower cabinet again",
            Intent::Unban {
                object: o(&s, "surface_cleaner_bottle"),
                receptacle: r(&s, "lower_cabinet"),
            },
        ),
        // questions and commands
        (
            "why is the kettle on the countertop?",
            Intent::WhyHere {
                object: o(&s, "electric_kettle"),
            },
        ),
        (
            "Why the tea towel?",
            Intent::WhyHere {
                object: o(&s, "tea_towel"),
            },
        ),
        (
            "where are the bananas?",
            Intent::WhyHere {
                object: o(&s, "bananas"),
            },
        ),
        (
            "why not the drawers?",
            Intent::WhyNot {
                object: None,
                receptacle: r(&s, "drawers"),
            },
        ),
        (
            "why isn't the kettle in the drawers?",
            Intent::WhyNot {
                object: Some(o(&s, "electric_kettle")),
                receptacle: r(&s, "drawers"),
            },
        ),
        (
            "why not put the cleaner in the lower cabinet",
            Intent::WhyNot {
                object: Some(o(&s, "surface_cleaner_bottle")),
                receptacle: r(&s, "lower_cabinet"),
            },
        ),
        (
            "what about the fridge?",
            Intent::WhyNot {
                object: None,
                receptacle: r(&s, "fridge_interior"),
            },
        ),
        ("show weights", Intent::ShowWeights),
        ("what are my weights?", Intent::ShowWeights),
        ("what changed?", Intent::WhatChanged),
        ("help", Intent::Help),
        ("replan", Intent::Replan),
        ("undo", Intent::Undo),
        ("Undo that, please", Intent::Undo),
        ("quit", Intent::Quit),
        ("bye", Intent::Quit),
        ("use what you learned", Intent::UseLearned),
        ("adopt the learned weights", Intent::UseLearned),
        ("learn from what I showed you", Intent::UseLearned),
    ];
    assert!(table.len() >= 40);
    let mut failures = Vec::new();
    for (text, expected) in table {
        match parse(text, &s) {
            Ok(got) if strip_words(got.clone()) == expected => {}
            other => failures.push(format!("{text:?}: expected {expected:?}, got {other:?}")),
        }
    }
    assert!(
        failures.is_empty(),
        "{} misparsed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn usage_keeps_the_persons_words() {
    let s = kitchen();
    match parse("I use the tea towel every day", &s) {
        Ok(Intent::Usage { words, .. }) => assert_eq!(words, "I use the tea towel every day"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn refuses_what_it_does_not_understand() {
    let s = kitchen();
    let refusals = [
        ("asdf qwerty", ""),
        ("", ""),
        ("what's the weather like tomorrow?", ""),
        ("make spatial 5", "range"),
        ("set convenience to 40", "range"),
        ("make spatial 0.5 and habitual 0.3", "one"),
        (
            "convenience matters more and convenience matters less",
            "both",
        ),
        ("convenience", "more or less"),
        ("more please", "of what"),
        ("keep the piano in the fridge", "piano"),
        ("keep the kettle in the garage", "garage"),
        (
            "never put the kettle next to the spice jar",
            "object, not a place",
        ),
        ("I use the kettle a lot", "how often"),
        ("why?", "which object"),
        ("convenience, grouping", "more or less"),
        ("\u{1b}[31m", ""),
        // A group no name, tag or kind tells: a rule the parser cannot read, not a
        // re-weight ("keep" and "all" are weight words too).
        (
            "keep all the electronics on the countertop",
            "which things 'electronics' are",
        ),
        (
            "put all the gadgets in the drawers",
            "which things 'gadgets' are",
        ),
    ];
    for (text, must_mention) in refusals {
        match parse(text, &s) {
            Err(e) => {
                assert!(
                    e.reason.contains(must_mention),
                    "{text:?}: reason {:?} should mention {must_mention:?}",
                    e.reason
                );
                assert!(
                    !e.suggestions.is_empty() || must_mention == "which object",
                    "{text:?}: no suggestions"
                );
                assert!(!e.reason.chars().any(char::is_control));
            }
            Ok(i) => panic!("{text:?} should be refused, got {i:?}"),
        }
    }
}

#[test]
fn ambiguous_names_ask_which_one() {
    let s = kitchen();
    let none = Embeddings::none();
    let cx = Context::plain(&s, &none);
    let Reading::Ask(q) = understand("keep the bag in the drawers", &cx) else {
        panic!("expected a question");
    };
    assert!(
        q.text.contains("bag of potatoes") && q.text.contains("reusable shopping bags"),
        "{}",
        q.text
    );
    let pins: Vec<Intent> = q.choices.iter().map(|c| c.intent.clone()).collect();
    assert_eq!(
        pins,
        vec![
            Intent::Pin {
                object: o(&s, "bag_of_potatoes"),
                receptacle: r(&s, "drawers")
            },
            Intent::Pin {
                object: o(&s, "reusable_shopping_bags"),
                receptacle: r(&s, "drawers")
            },
        ]
    );
}
