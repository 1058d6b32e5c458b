//! Scripted conversations through `Conversation::handle`, with no IO: the test plays
//! the driver — it runs the planner for `Replan` and feeds `Planned` back, keeps the
//! recorded events in a list and answers `Undo` the way the store does (the core's
//! `undo_target` and `derive`).

mod common;

use serde_json::json;
use std::sync::Arc;
use whereto::constructs::Weights;
use whereto::dialogue::{
    Conversation, Effect, Event, LearnedWeights, State, Undone, describe_change,
};
use whereto::planner::{Budget, PlanOptions, PlannerKind, plan};
use whereto::profile::{
    Change, Event as StoredEvent, NewEvent, Preferences, Source, derive, undo_target,
};
use whereto::situation::Situation;

const W0: [f64; 4] = [0.37, 0.29, 0.17, 0.17];

/// A conversation, its situation, and the events a store would hold.
struct Chat {
    conv: Conversation,
    s: Situation,
    events: Vec<StoredEvent>,
    base_weights: Weights,
    /// What the driver answers to `UseLearned` (nothing learned, unless a test says).
    learned: Result<LearnedWeights, String>,
}

impl Chat {
    fn new(llm: bool, questionnaire: Option<Weights>) -> Chat {
        let w = Weights::new(W0).unwrap();
        let (s, notices) =
            Situation::new(common::small_kitchen(), Preferences::new(w)).expect("applies");
        assert!(notices.is_empty());
        Chat {
            conv: Conversation::new(llm),
            s: s.with_questionnaire(questionnaire),
            events: Vec::new(),
            base_weights: w,
            learned: Err("you have not shown me the room yet".into()),
        }
    }

    fn started(llm: bool) -> Chat {
        let mut c = Chat::new(llm, Some(Weights::new(W0).unwrap()));
        let fx = c.conv.start(&c.s);
        let all = c.drive(fx);
        assert!(printed(&all).contains("Plan (R"), "{}", printed(&all));
        assert!(c.conv.plan().is_some());
        c
    }

    fn store(&mut self, e: NewEvent, undoes: Option<i64>) {
        let id = self.events.len() as i64 + 1;
        self.events.push(StoredEvent {
            id,
            at: "2026-01-01T00:00:00Z".into(),
            scope: e.scope,
            source: e.source,
            words: e.words,
            change: e.change,
            undoes,
        });
    }

    /// Undo as the store does: revert the latest undoable event, derive what follows.
    fn undo(&mut self, words: &str) -> Option<Undone> {
        let target = undo_target(&self.events)?;
        let undone = self.events.iter().find(|e| e.id == target)?.clone();
        let e = NewEvent::new(Change::Undo, Source::Conversation).with_words(Some(words));
        self.store(e, Some(target));
        let state = derive(&self.events, Some("k"));
        Some(Undone {
            what: describe_change(self.s.base(), &undone.change, undone.words.as_deref()),
            preferences: Preferences {
                weights: state.weights.unwrap_or(self.base_weights),
                facts: state.facts,
            },
        })
    }

    /// Carry out effects like a driver; returns every effect seen, follow-ups included.
    fn drive(&mut self, effects: Vec<Effect>) -> Vec<Effect> {
        let mut all = Vec::new();
        let mut queue = effects;
        while !queue.is_empty() {
            let mut next = Vec::new();
            for e in queue {
                let event = match &e {
                    Effect::Replan => {
                        let problem = self.s.problem().expect("machine checked the problem");
                        let p = plan(
                            &problem,
                            PlanOptions {
                                kind: PlannerKind::Exact,
                                seed: 1,
                                budget: Budget::iterations(1),
                                progress: None,
                            },
                        );
                        Some(Event::Planned {
                            arrangement: p.arrangement,
                            reward: p.reward,
                            settled: p.stats.settled,
                        })
                    }
                    Effect::Record(ev) => {
                        self.store(ev.clone(), None);
                        None
                    }
                    Effect::Undo { words } => Some(Event::Undone(Ok(self.undo(words)))),
                    Effect::UseLearned { words } => Some(Event::Learned {
                        words: words.clone(),
                        learned: self.learned.clone(),
                    }),
                    _ => None,
                };
                if let Some(ev) = event {
                    next.extend(self.conv.handle(&mut self.s, ev));
                }
                all.push(e);
            }
            queue = next;
        }
        all
    }

    fn handle(&mut self, ev: Event) -> Vec<Effect> {
        self.conv.handle(&mut self.s, ev)
    }

    fn say(&mut self, line: &str) -> Vec<Effect> {
        let effects = self.handle(Event::Line(line.into()));
        self.drive(effects)
    }

    fn idx(&self, id: &str) -> usize {
        self.s.scene().object_index(id).unwrap()
    }
    fn ridx(&self, id: &str) -> usize {
        self.s.scene().receptacle_index(id).unwrap()
    }
    fn weights(&self) -> Weights {
        self.s.weights()
    }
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

fn recorded(effects: &[Effect]) -> Vec<NewEvent> {
    effects
        .iter()
        .filter_map(|e| match e {
            Effect::Record(c) => Some(c.clone()),
            _ => None,
        })
        .collect()
}

fn replans(effects: &[Effect]) -> usize {
    effects
        .iter()
        .filter(|e| matches!(e, Effect::Replan))
        .count()
}

#[test]
fn reweight_records_and_replans_with_the_new_weights() {
    let mut c = Chat::started(false);
    let before = c.weights();
    assert_eq!(before.as_array(), W0.map(|x| x / W0.iter().sum::<f64>()));
    let fx = c.handle(Event::Line("convenience matters more to me".into()));
    let expected = Weights::new([W0[0], W0[1] * 1.5, W0[2], W0[3]]).unwrap();
    assert!(
        printed(&fx).contains("habitual 0.29 → "),
        "{}",
        printed(&fx)
    );
    match recorded(&fx).as_slice() {
        [e] => {
            assert_eq!(e.change, Change::WeightsSet { weights: expected });
            assert_eq!(e.words.as_deref(), Some("convenience matters more to me"));
            assert_eq!(e.scope, None, "weights hold for all rooms");
            assert_eq!(e.source, Source::Conversation);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(fx.last(), Some(Effect::Replan)));
    assert_eq!(c.weights(), expected);
    assert!(c.s.constraints().is_empty() && c.s.facts().usage.is_empty());
    // Planned → a diff is printed.
    let all = c.drive(fx);
    let text = printed(&all);
    assert!(
        text.contains("moved") || text.contains("Nothing moved"),
        "{text}"
    );
    assert!(text.contains("(R "), "{text}");
}

#[test]
fn set_weight_scales_the_others_and_bad_values_change_nothing() {
    let mut c = Chat::started(false);
    c.say("make spatial 0.5");
    let w = c.weights().as_array();
    assert!((w[0] - 0.5).abs() < 1e-12 && (w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    let others = W0[1] + W0[2] + W0[3];
    assert!((w[1] - 0.5 * W0[1] / others).abs() < 1e-12);
    let before = c.weights();
    let fx = c.say("make spatial 5");
    assert!(printed(&fx).contains("out of range"), "{}", printed(&fx));
    assert!(recorded(&fx).is_empty() && replans(&fx) == 0);
    assert_eq!(c.weights(), before);
}

#[test]
fn zeroing_every_weight_is_refused() {
    let mut c = Chat::started(false);
    for line in ["ignore the layout", "ignore convenience", "ignore grouping"] {
        let fx = c.say(line);
        assert_eq!(recorded(&fx).len(), 1, "{line}: {}", printed(&fx));
    }
    let fx = c.say("I don't care what other people would expect");
    assert!(
        printed(&fx).contains("every weight zero"),
        "{}",
        printed(&fx)
    );
    assert!(recorded(&fx).is_empty() && replans(&fx) == 0);
    assert_eq!(c.weights().as_array(), [0.0, 0.0, 0.0, 1.0]);
}

#[test]
fn a_pin_moves_the_object_and_the_diff_names_it() {
    let mut c = Chat::started(false);
    let kettle = c.idx("electric_kettle");
    let drawers = c.ridx("drawers");
    let here = c.s.scene().slots[c.conv.plan().unwrap()[kettle]].receptacle;
    let target = if here == drawers {
        c.ridx("lower_cabinet")
    } else {
        drawers
    };
    let target_name = c.s.scene().receptacles[target].name.clone();
    let target_id = c.s.scene().receptacles[target].id.clone();
    let fx = c.say(&format!("keep the kettle in the {target_name}"));
    match recorded(&fx).as_slice() {
        [e] => {
            assert_eq!(
                e.change,
                Change::Pin {
                    object: "electric_kettle".into(),
                    receptacle: target_id
                }
            );
            assert_eq!(e.scope.as_deref(), Some("k"), "facts hold for their room");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(c.s.constraints().pinned(kettle), Some(target));
    assert_eq!(
        c.s.scene().slots[c.conv.plan().unwrap()[kettle]].receptacle,
        target
    );
    let text = printed(&fx);
    let from = &c.s.scene().receptacles[here].name;
    assert!(
        text.contains(&format!(
            "electric kettle: {from} → {target_name} (you pinned it)"
        )),
        "{text}"
    );
    assert!(!text.contains("electric_kettle"), "no ids: {text}");
    assert!(text.contains("moved:"), "{text}");
    // why here? says it was asked for
    let fx = c.say("why is the kettle there?");
    assert!(
        printed(&fx).contains("you asked for it to be here"),
        "{}",
        printed(&fx)
    );
}

#[test]
fn keeping_one_thing_with_another_pins_it_where_the_other_is() {
    let mut c = Chat::started(false);
    let (kettle, jar) = (c.idx("electric_kettle"), c.idx("spice_jar"));
    let place = |c: &Chat, o: usize| c.s.scene().slots[c.conv.plan().unwrap()[o]].receptacle;
    let there = place(&c, jar);
    let (name, id) = {
        let r = &c.s.scene().receptacles[there];
        (r.name.clone(), r.id.clone())
    };
    let fx = c.say("keep the kettle next to the spice jar");
    match recorded(&fx).as_slice() {
        [e] => assert_eq!(
            e.change,
            Change::Pin {
                object: "electric_kettle".into(),
                receptacle: id
            }
        ),
        other => panic!("{other:?}"),
    }
    let text = printed(&fx);
    assert!(
        text.contains(&format!("{name}, with the spice jar")),
        "{text}"
    );
    assert_eq!(c.s.constraints().pinned(kettle), Some(there));
    assert_eq!(place(&c, kettle), there);
    // Said again, it is already so; with itself, it is refused and nothing changes.
    assert!(printed(&c.say("put the kettle with the spice jar")).contains("already kept"));
    let fx = c.say("keep the spice jar with the spice jar");
    assert!(printed(&fx).contains("with itself"), "{}", printed(&fx));
    assert!(recorded(&fx).is_empty());
    // Undo takes the pin back, as any pin.
    c.say("undo");
    assert_eq!(c.s.constraints().pinned(kettle), None);
}

#[test]
fn why_not_refers_to_the_object_last_talked_about() {
    let mut c = Chat::started(false);
    c.say("keep the kettle on the island");
    let fx = c.say("why not the drawers?");
    let t = printed(&fx);
    assert!(!t.contains("Which object"), "{t}");
    assert!(t.to_lowercase().contains("kettle"), "{t}");
    assert_eq!(c.conv.last_object(), Some(c.idx("electric_kettle")));
}

#[test]
fn an_unsatisfiable_pin_gets_a_clear_answer_and_changes_nothing() {
    let mut c = Chat::started(false);
    let fx = c.say("keep the kettle on the oven handle bar");
    let text = printed(&fx);
    assert!(
        text.contains("can't") && text.contains("does not fit") && text.contains("Nothing changed"),
        "{text}"
    );
    assert!(recorded(&fx).is_empty() && replans(&fx) == 0);
    assert!(c.s.constraints().is_empty() && c.s.facts().pins.is_empty());
    // A pin and a ban on the same place contradict each other.
    c.say("never put the kettle in the drawers");
    let fx = c.say("keep the kettle in the drawers");
    assert!(printed(&fx).contains("banned"), "{}", printed(&fx));
    assert!(c.s.constraints().pins.is_empty());
}

#[test]
fn usage_fact_updates_the_scene_and_the_replan() {
    let mut c = Chat::started(false);
    let towel = c.idx("tea_towel");
    let fx = c.handle(Event::Line("I use the tea towel every day".into()));
    assert!(printed(&fx).contains("every day"), "{}", printed(&fx));
    match recorded(&fx).as_slice() {
        [e] => {
            assert_eq!(
                e.change,
                Change::UsageSet {
                    object: "tea_towel".into(),
                    usage: 7.0
                }
            );
            assert_eq!(e.words.as_deref(), Some("I use the tea towel every day"));
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(fx.last(), Some(Effect::Replan)));
    assert_eq!(c.s.scene().objects[towel].usage, 7.0);
    assert_eq!(c.s.facts().usage["tea_towel"], 7.0);
}

#[test]
fn undo_walks_back_each_kind_of_change() {
    let mut c = Chat::started(false);
    let w0 = c.weights();
    let towel = c.idx("tea_towel");
    let kettle = c.idx("electric_kettle");
    let cleaner = c.idx("surface_cleaner_bottle");
    let upper = c.ridx("upper_cupboards");
    let u0 = c.s.scene().objects[towel].usage;
    type Check = Box<dyn Fn(&Situation) -> bool>;
    let steps: Vec<(&str, Check)> = vec![
        (
            "group related things together much more",
            Box::new(move |s: &Situation| s.weights() != w0),
        ),
        (
            "I use the tea towel twice a day",
            Box::new(move |s: &Situation| s.scene().objects[towel].usage == 14.0),
        ),
        (
            "keep the kettle on the island",
            Box::new(move |s: &Situation| s.constraints().pinned(kettle).is_some()),
        ),
        (
            "never put the cleaner in the upper cupboards",
            Box::new(move |s: &Situation| s.constraints().banned(cleaner, upper)),
        ),
        (
            "you can move the kettle again",
            Box::new(move |s: &Situation| s.constraints().pinned(kettle).is_none()),
        ),
        (
            "allow the cleaner in the upper cupboards",
            Box::new(move |s: &Situation| !s.constraints().banned(cleaner, upper)),
        ),
    ];
    let mut states = vec![c.s.preferences().clone()];
    for (line, check) in &steps {
        let fx = c.say(line);
        assert_eq!(recorded(&fx).len(), 1, "{line}: {}", printed(&fx));
        assert!(check(&c.s), "{line} did not apply");
        states.push(c.s.preferences().clone());
    }
    for k in (0..steps.len()).rev() {
        let fx = c.say("undo");
        assert!(printed(&fx).starts_with("Undid: the "), "{}", printed(&fx));
        assert!(matches!(fx.first(), Some(Effect::Undo { words }) if words == "undo"));
        assert_eq!(replans(&fx), 1);
        assert_eq!(c.s.preferences(), &states[k], "undo of step {}", k + 1);
    }
    assert_eq!(c.s.scene().objects[towel].usage, u0);
    assert_eq!(c.weights(), w0);
    let fx = c.say("undo");
    assert!(printed(&fx).contains("nothing to undo") && recorded(&fx).is_empty());
    assert_eq!(replans(&fx), 0);
}

#[test]
fn recorded_events_are_what_the_conversation_continues_from() {
    let mut c = Chat::started(false);
    for line in [
        "convenience matters more to me",
        "I use the kettle twice a day",
        "keep the kettle on the island",
        "undo",
        "never put the cleaner in the upper cupboards",
    ] {
        c.say(line);
    }
    // The store's derivation of the recorded events gives the situation's preferences…
    let state = derive(&c.events, Some("k"));
    let restored = Preferences {
        weights: state.weights.expect("a weights_set was recorded"),
        facts: state.facts,
    };
    assert_eq!(&restored, c.s.preferences());
    // …and a new situation built from it is the same situation.
    let (s, notices) = Situation::new(c.s.base().clone(), restored).expect("applies");
    assert!(notices.is_empty());
    assert_eq!(s.scene().objects[c.idx("electric_kettle")].usage, 14.0);
    assert_eq!(s.constraints(), c.s.constraints());
    // Stored facts with ids the scene lacks are noticed and skipped, never a panic.
    let mut bad = c.s.preferences().clone();
    bad.facts.pins.insert("piano".into(), "drawers".into());
    let (s, notices) = Situation::new(Arc::clone(c.s.base()), bad).expect("applies");
    assert_eq!(notices.len(), 1, "{notices:?}");
    assert!(notices[0].contains("piano"));
    assert_eq!(s.constraints(), c.s.constraints());
}

#[test]
fn questions_and_commands_answer_without_changing_anything() {
    let mut c = Chat::started(false);
    let fx = c.say("why is the kettle on the countertop?");
    let t = printed(&fx);
    assert!(t.starts_with("Electric kettle → "), "{t}");
    assert!(recorded(&fx).is_empty() && replans(&fx) == 0);
    let fx = c.say("why not the fridge?");
    assert!(!printed(&fx).is_empty());
    assert_eq!(c.conv.last_object(), Some(c.idx("electric_kettle")));
    let fx = c.say("why not the oven handle bar?");
    assert!(printed(&fx).contains("too tall"), "{}", printed(&fx));
    assert!(printed(&c.say("show weights")).contains("spatial 0.37"));
    assert!(printed(&c.say("help")).contains("keep the kettle on the island"));
    assert!(printed(&c.say("what changed?")).contains("Nothing has changed"));
    c.say("keep the kettle in the lower cabinet");
    assert!(printed(&c.say("what changed?")).contains("pin of the electric kettle"));
    assert_eq!(replans(&c.say("replan")), 1);
    let fx = c.say("quit");
    assert!(matches!(fx.last(), Some(Effect::Quit)));
    // Not understood: says so with examples, never guesses.
    let fx = c.say("blorp the zizzle");
    let t = printed(&fx);
    assert!(t.contains("didn't understand") && t.contains("You could say"));
    assert_eq!(
        t.matches("understand").count(),
        1,
        "says it once, not twice: {t}"
    );
    assert!(recorded(&fx).is_empty() && replans(&fx) == 0);
}

#[test]
fn use_what_you_learned_adopts_the_learned_weights_as_an_undoable_change() {
    let mut c = Chat::started(false);
    // Nothing learned: said honestly, with how to show the room; nothing changes.
    let fx = c.say("use what you learned");
    assert!(
        matches!(fx.first(), Some(Effect::UseLearned { words }) if words == "use what you learned")
    );
    let t = printed(&fx);
    assert!(
        t.starts_with("There is nothing learned to use yet: you have not shown me the room yet.")
            && t.contains("Show me")
            && t.contains("whereto demo add --user NAME --scene k FILE")
            && t.ends_with("Nothing changed."),
        "{t}"
    );
    assert!(recorded(&fx).is_empty() && replans(&fx) == 0);
    assert_eq!(c.weights(), Weights::new(W0).unwrap());

    // Learned: a change of weights like any other — recorded with the words, replanned.
    let learned = Weights::new([0.1, 0.2, 0.3, 0.4]).unwrap();
    c.learned = Ok(LearnedWeights {
        weights: learned,
        confidence: 0.42,
        objects: 3,
    });
    let fx = c.say("adopt the learned weights");
    let t = printed(&fx);
    assert!(
        t.contains(
            "Using the weights I learned from how you arranged 3 objects of the test kitchen (confidence 0.42)."
        ),
        "{t}"
    );
    assert!(t.contains("Weights: spatial 0.37 → 0.10"), "{t}");
    let rec = recorded(&fx);
    assert_eq!(rec.len(), 1);
    assert_eq!(rec[0].change, Change::WeightsSet { weights: learned });
    assert_eq!(rec[0].words.as_deref(), Some("adopt the learned weights"));
    assert_eq!(replans(&fx), 1);
    assert_eq!(c.weights(), learned);
    // Again: already in use, nothing recorded.
    let fx = c.say("learn from what I showed you");
    assert!(
        printed(&fx).starts_with("You already use the weights I learned"),
        "{}",
        printed(&fx)
    );
    assert!(recorded(&fx).is_empty() && replans(&fx) == 0);
    // Undo takes it back.
    let fx = c.say("undo");
    assert!(printed(&fx).starts_with("Undid: the "), "{}", printed(&fx));
    assert_eq!(c.weights(), Weights::new(W0).unwrap());
    // With an LLM configured, it is answered by the rules without asking it.
    let mut l = Chat::started(true);
    let fx = l.handle(Event::Line("use what you learned".into()));
    assert!(
        !fx.iter().any(|e| matches!(e, Effect::AskLlm { .. })),
        "{fx:?}"
    );
    assert!(matches!(fx.first(), Some(Effect::UseLearned { .. })));
}

#[test]
fn reset_to_the_questionnaire() {
    let mut c = Chat::started(false);
    c.say("make spatial 0.9");
    let fx = c.say("reset to my questionnaire");
    assert_eq!(c.weights(), Weights::new(W0).unwrap());
    assert_eq!(recorded(&fx).len(), 1);
    let mut n = Chat::new(false, None);
    let fx = n.handle(Event::Line("reset to my questionnaire".into()));
    assert!(
        printed(&fx).contains("no questionnaire"),
        "{}",
        printed(&fx)
    );
}

#[test]
fn llm_path_uses_valid_intents_and_falls_back_on_invalid_ones() {
    let mut c = Chat::started(true);
    // Valid intent.
    let fx = c.handle(Event::Line("make things handier".into()));
    assert_eq!(
        fx,
        vec![Effect::AskLlm {
            text: "make things handier".into()
        }]
    );
    assert!(c.conv.awaiting_llm());
    let reply = json!({"intent": "reweight", "changes": [{"construct": "habitual", "direction": "more", "strength": 2}]});
    let fx = c.handle(Event::IntentFromLlm(Ok(reply)));
    let expected = Weights::new([W0[0], W0[1] * 2.0, W0[2], W0[3]]).unwrap();
    assert!(
        matches!(recorded(&fx).as_slice(), [e] if e.change == Change::WeightsSet { weights: expected } && e.words.as_deref() == Some("make things handier"))
    );
    assert_eq!(replans(&fx), 1);
    c.drive(fx);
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
    // The rules read the person's own words: no confirmation needed.
    assert!(matches!(recorded(&fx).as_slice(), [e] if matches!(e.change, Change::Pin { .. })));
    c.drive(fx);
    // Out-of-range value from the model: fall back too.
    c.handle(Event::Line("spatial to 0.5 please".into()));
    let fx = c.handle(Event::IntentFromLlm(Ok(
        json!({"intent": "set_weight", "construct": "spatial", "value": 5}),
    )));
    assert!(printed(&fx).contains("outside 0..1"), "{}", printed(&fx));
    assert!((c.weights().as_array()[0] - 0.5).abs() < 1e-12);
    c.drive(fx);
    // LLM error and rules do not understand either.
    c.handle(Event::Line("blorp the zizzle".into()));
    let fx = c.handle(Event::IntentFromLlm(Err("timed out".into())));
    let t = printed(&fx);
    assert!(
        t.contains("timed out") && t.contains("Neither the language model nor the built-in rules"),
        "{t}"
    );
    assert!(recorded(&fx).is_empty());
    // Quick commands skip the LLM.
    assert!(
        !c.handle(Event::Line("undo".into()))
            .iter()
            .any(|e| matches!(e, Effect::AskLlm { .. }))
    );
    // A reply nobody waits for is ignored.
    assert!(recorded(&c.handle(Event::IntentFromLlm(Ok(json!({"intent": "quit"}))))).is_empty());
}

#[test]
fn llm_changes_that_turn_a_construct_off_or_pin_ask_first() {
    let mut c = Chat::started(true);
    // The model proposes dropping commonsense: asked, and "no" changes nothing.
    c.handle(Event::Line("appearances don't matter".into()));
    let fx = c.handle(Event::IntentFromLlm(Ok(
        json!({"intent": "reweight", "changes": [{"construct": "commonsense", "direction": "less", "zero": true}]}),
    )));
    let t = printed(&fx);
    assert!(
        t.contains("Set commonsense to 0?") && t.contains("(y/n)"),
        "{t}"
    );
    assert!(recorded(&fx).is_empty() && replans(&fx) == 0);
    assert!(matches!(c.conv.state(), State::Confirming { .. }));
    let fx = c.say("no");
    assert!(printed(&fx).contains("changed nothing"), "{}", printed(&fx));
    assert!(recorded(&fx).is_empty());
    assert_eq!(c.weights(), Weights::new(W0).unwrap());
    // A pin proposed by the model: asked, and "yes" applies it with the person's words.
    c.handle(Event::Line("the kettle lives on the island".into()));
    let fx = c.handle(Event::IntentFromLlm(Ok(
        json!({"intent": "pin", "object": "electric_kettle", "receptacle": "kitchen_island"}),
    )));
    assert!(printed(&fx).contains("Always keep the electric kettle on the kitchen island?"));
    assert!(recorded(&fx).is_empty());
    let fx = c.say("y");
    match recorded(&fx).as_slice() {
        [e] => {
            assert!(matches!(e.change, Change::Pin { .. }));
            assert_eq!(e.words.as_deref(), Some("the kettle lives on the island"));
        }
        other => panic!("{other:?}"),
    }
    assert!(c.s.constraints().pinned(c.idx("electric_kettle")).is_some());
    // Anything but yes or no drops the proposal and is read as a new message.
    c.handle(Event::Line("never put the kettle near the sink".into()));
    c.handle(Event::IntentFromLlm(Ok(
        json!({"intent": "ban", "object": "electric_kettle", "receptacle": "drawers"}),
    )));
    let fx = c.handle(Event::Line("show weights".into()));
    let t = printed(&fx);
    assert!(t.contains("Not doing it") && t.contains("Weights:"), "{t}");
    assert!(
        !c.s.constraints()
            .banned(c.idx("electric_kettle"), c.ridx("drawers"))
    );
}

#[test]
fn printed_text_has_no_control_characters() {
    let mut c = Chat::started(false);
    for line in [
        "\u{1b}[2Jkeep the kettle on the \u{7}island",
        "why is the \u{1b}kettle here",
        "\u{1b}]0;x\u{7}",
    ] {
        for e in c.say(line) {
            if let Effect::Print(s) = &e {
                assert!(!s.chars().any(|ch| ch.is_control() && ch != '\n'), "{s:?}");
            }
            if let Effect::Record(ev) = &e {
                assert!(!ev.words.iter().any(|w| w.chars().any(char::is_control)));
            }
        }
    }
}

#[test]
fn a_bad_plan_from_the_driver_is_reported_not_used() {
    let mut c = Chat::started(false);
    let before = c.conv.plan().map(<[usize]>::to_vec);
    let fx = c.handle(Event::Planned {
        arrangement: vec![9999; 3],
        reward: 0.0,
        settled: None,
    });
    assert!(printed(&fx).contains("unusable"));
    assert_eq!(c.conv.plan().map(<[usize]>::to_vec), before);
    let fx = c.handle(Event::PlanFailed("boom".into()));
    assert!(printed(&fx).contains("boom"));
}

#[test]
#[ignore = "prints a transcript for reading; run with --ignored --nocapture"]
fn transcript() {
    let mut c = Chat::started(false);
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
        for e in c.say(line) {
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
