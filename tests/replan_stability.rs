//! A replan moves only what is worth moving (`planner::settle`): after a pin in a room of
//! many like things, the plan changes where the pin says and keeps the rest where it was,
//! giving up at most `SETTLE_TOLERANCE` of R against planning afresh.

use whereto::constructs::Weights;
use whereto::planner::{
    Budget, Constraints, PlanOptions, PlannerKind, Problem, SETTLE_TOLERANCE, plan, replan,
};
use whereto::scene::Scene;

const COLOURS: [&str; 8] = [
    "red", "blue", "green", "black", "white", "grey", "pink", "brown",
];
const THINGS: [&str; 16] = [
    "mug", "plate", "towel", "shirt", "sock", "book", "pen", "cup", "bowl", "lamp", "scarf",
    "spoon", "jar", "candle", "pillow", "toy",
];
const RECEPTACLES: [&str; 12] = [
    "kitchen drawer",
    "top shelf",
    "bottom shelf",
    "wardrobe",
    "toy box",
    "bookshelf",
    "sideboard",
    "linen cupboard",
    "storage box 1",
    "storage box 2",
    "storage box 3",
    "storage box 4",
];

/// 128 names in 12 receptacles, embedded with the lexical fallback (the same on every
/// machine).
fn room() -> Scene {
    let objects: Vec<String> = COLOURS
        .iter()
        .flat_map(|c| THINGS.iter().map(move |t| format!("{c} {t}")))
        .collect();
    let v = serde_json::json!({"id": "many", "receptacles": RECEPTACLES, "objects": objects});
    whereto::scenes::scene_with_embedder(&v, "many.json", &whereto::embed::LexicalEmbedder)
        .expect("the room derives")
}

fn opts(kind: PlannerKind) -> PlanOptions<'static> {
    PlanOptions {
        kind,
        seed: 7,
        budget: Budget::iterations(200),
        progress: None,
    }
}

fn receptacles(scene: &Scene, x: &[usize]) -> Vec<usize> {
    x.iter().map(|&s| scene.slots[s].receptacle).collect()
}

#[test]
fn a_pin_moves_the_pinned_thing_and_little_else() {
    let scene = room();
    let w = Weights::uniform();
    for kind in [PlannerKind::Mcts, PlannerKind::Greedy] {
        let free = Problem::new(&scene, w, Constraints::default()).expect("satisfiable");
        let first = plan(&free, opts(kind));
        let before = receptacles(&scene, &first.arrangement);
        // Pin three things, each to a receptacle it is not in.
        let mut pins = Vec::new();
        for &o in &[0usize, 37, 90] {
            let r = (before[o] + 5) % scene.n_receptacles();
            pins.push((o, r));
        }
        let pinned = Constraints {
            pins: pins.clone(),
            bans: Vec::new(),
        };
        let p = Problem::new(&scene, w, pinned).expect("satisfiable");
        let again = replan(&p, opts(kind), &first.arrangement);
        scene
            .check_arrangement(&again.arrangement)
            .expect("feasible");
        let after = receptacles(&scene, &again.arrangement);
        for &(o, r) in &pins {
            assert_eq!(after[o], r, "{kind:?}: the pin of object {o} is kept");
        }
        let moved: Vec<usize> = (0..scene.n_objects())
            .filter(|&i| before[i] != after[i] && !pins.iter().any(|&(o, _)| o == i))
            .collect();
        // Each pin can push out at most the thing in its place, and a move worth making
        // (more than SETTLE_TOLERANCE / N of R) may follow: a handful, not a reshuffle.
        assert!(
            moved.len() <= 2 * pins.len(),
            "{kind:?}: {} unpinned things moved for three pins: {moved:?}",
            moved.len()
        );
        // Against a plan made afresh, at most the tolerance is given up.
        let fresh = plan(&p, opts(kind));
        assert!(
            again.reward >= fresh.reward - SETTLE_TOLERANCE - 1e-12,
            "{kind:?}: the replan's R {} is more than the tolerance below a fresh plan's {}",
            again.reward,
            fresh.reward
        );
        if let Some(s) = &again.stats.settled {
            assert!(s.given_up <= SETTLE_TOLERANCE + 1e-12, "{s:?}");
        }
        // Scripts see what the replan kept in the plan's `planner` block.
        let j = whereto::report::planner_json(&again.stats);
        assert_eq!(
            j["settled"]["kept"].as_u64(),
            again.stats.settled.as_ref().map(|s| s.kept() as u64)
        );
    }
}

#[test]
fn a_replan_with_nothing_changed_moves_nothing() {
    let scene = room();
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("ok");
    for kind in [PlannerKind::Mcts, PlannerKind::Greedy] {
        let first = plan(&p, opts(kind));
        let again = replan(&p, opts(kind), &first.arrangement);
        assert_eq!(
            receptacles(&scene, &again.arrangement),
            receptacles(&scene, &first.arrangement),
            "{kind:?}"
        );
        assert!(again.reward >= first.reward - 1e-12, "{kind:?}");
    }
}

#[test]
fn a_worthwhile_change_is_still_made() {
    // A re-weight that makes semantic coherence all that matters must still move things
    // (R rises by about 0.015 here): the stable candidate keeps only what is not worth
    // moving.
    let scene = room();
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("ok");
    let first = plan(&p, opts(PlannerKind::Mcts));
    let w = Weights::new([0.0, 0.0, 1.0, 0.0]).expect("valid weights");
    let p2 = p.with_weights(w);
    let again = replan(&p2, opts(PlannerKind::Mcts), &first.arrangement);
    let fresh = plan(&p2, opts(PlannerKind::Mcts));
    assert!(again.reward >= fresh.reward - SETTLE_TOLERANCE - 1e-12);
    assert!(again.reward > p2.eval.reward(&first.arrangement) + SETTLE_TOLERANCE);
}

#[test]
fn a_replan_that_moves_many_things_lists_a_dozen_and_what_changed_lists_all() {
    use whereto::dialogue::{Conversation, Effect, Event};
    use whereto::profile::Preferences;
    use whereto::situation::Situation;
    let scene = room();
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("ok");
    let first = plan(&p, opts(PlannerKind::Mcts));
    let w = Weights::new([0.0, 0.0, 1.0, 0.0]).expect("valid weights");
    let second = plan(&p.with_weights(w), opts(PlannerKind::Mcts));
    let (a, b) = (
        receptacles(&scene, &first.arrangement),
        receptacles(&scene, &second.arrangement),
    );
    let moved = (0..a.len()).filter(|&i| a[i] != b[i]).count();
    assert!(moved > 12, "the test needs a big change, got {moved} moves");
    let (mut s, _) = Situation::new(
        std::sync::Arc::new(scene.clone()),
        Preferences::new(Weights::uniform()),
    )
    .expect("applies");
    let mut conv = Conversation::new(false);
    let text = |fx: Vec<Effect>| {
        fx.into_iter()
            .filter_map(|e| match e {
                Effect::Print(t) => Some(t),
                _ => None,
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    for x in [&first, &second] {
        let said = text(conv.handle(
            &mut s,
            Event::Planned {
                arrangement: x.arrangement.clone(),
                reward: x.reward,
                settled: None,
            },
        ));
        if std::ptr::eq(x, &second) {
            assert!(
                said.starts_with(&format!("{moved} objects moved: ")),
                "{said}"
            );
            assert!(
                said.contains(&format!("; and {} more (say 'what changed'", moved - 12)),
                "{said}"
            );
            // Twelve moves and "(R a → b)".
            assert_eq!(said.matches(" → ").count(), 12 + 1, "{said}");
        }
    }
    let all = text(conv.handle(&mut s, Event::Line("what changed".into())));
    assert_eq!(all.matches(" → ").count(), moved, "{all}");
    assert!(!all.contains("more (say"), "{all}");
}

#[test]
fn the_chat_names_what_a_replan_kept() {
    use whereto::dialogue::{Conversation, Effect, Event};
    use whereto::planner::Settled;
    use whereto::profile::Preferences;
    use whereto::situation::Situation;
    let scene = room();
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("ok");
    let first = plan(&p, opts(PlannerKind::Greedy));
    let (mut s, _) = Situation::new(
        std::sync::Arc::new(scene.clone()),
        Preferences::new(Weights::uniform()),
    )
    .expect("applies");
    let mut conv = Conversation::new(false);
    let here = scene.slots[first.arrangement[0]].receptacle;
    let there = (here + 1) % scene.n_receptacles();
    let said = |conv: &mut Conversation, s: &mut Situation, settled| {
        conv.handle(
            s,
            Event::Planned {
                arrangement: first.arrangement.clone(),
                reward: first.reward,
                settled,
            },
        )
        .into_iter()
        .filter_map(|e| match e {
            Effect::Print(t) => Some(t),
            _ => None,
        })
        .collect::<Vec<_>>()
        .join("\n")
    };
    said(&mut conv, &mut s, None);
    let one = said(
        &mut conv,
        &mut s,
        Some(Settled {
            kept_objects: vec![(0, there)],
            given_up: 1e-5,
        }),
    );
    let expected = format!(
        "Nothing moved. The {} stays {} the {}: ",
        scene.objects[0].name,
        if one.contains(" stays in the ") {
            "in"
        } else {
            "on"
        },
        scene.receptacles[here].name
    );
    assert!(one.starts_with(&expected), "{one}");
    assert!(one.contains(&scene.receptacles[there].name), "{one}");
    let many = said(
        &mut conv,
        &mut s,
        Some(Settled {
            kept_objects: (0..5).map(|o| (o, there)).collect(),
            given_up: 1e-5,
        }),
    );
    assert!(
        many.starts_with("Nothing moved. 5 things stay where they were: moving them would add less than 0.0005 to R."),
        "{many}"
    );
}
