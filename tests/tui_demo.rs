//! "Show me" in the TUI (the study's Task 1), driven key by key through the real runtime
//! with the database in a temporary directory: the person puts each object of the room
//! somewhere, the result is stored as their demonstration (what `whereto demo list`
//! shows) and the plan is made again with it.

mod common;
mod tui_common;

use crossterm::event::KeyCode;
use ratatui::style::Color;
use tui_common::{Harness, answer_for, harness_in_color, harness_with};
use whereto::constructs::Weights;
use whereto::questionnaire::N_ITEMS;
use whereto::session::{Session, Whose};
use whereto::store::Source;
use whereto::tui::app::Who;
use whereto::tui::runtime::ASKED_ORDER_NOTE;
use whereto::tui::screens::Screen;
use whereto::tui::{SceneChoice, ShowMeOrder};

fn rooms() -> Vec<SceneChoice> {
    vec![
        SceneChoice {
            arg: "kitchen".into(),
            label: "Kitchen — 10 objects, 9 receptacles".into(),
        },
        SceneChoice {
            arg: "living_room".into(),
            label: "Living room — 10 objects, 8 receptacles".into(),
        },
    ]
}

/// A person with their questionnaire done, on the rooms screen.
fn at_rooms(color: bool) -> Harness {
    questionnaire_done(harness_in_color(Some("dora"), None, rooms(), color))
}

fn questionnaire_done(mut h: Harness) -> Harness {
    for _ in 0..N_ITEMS {
        let item = h.app.questionnaire().item().id;
        h.key(KeyCode::Char(answer_for(item)));
    }
    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen(), Screen::Scenes);
    h
}

/// Where `dora` put the kitchen's things, by key: apples 1 (fridge), potatoes ↓×6 Enter
/// (lower cabinet), bananas 8 (the bowl), cracker box skipped, cutlery 4 (drawers),
/// kettle 5 then ← and 3 (island), bags skipped, spice jar 6, cleaner 7, tea towel 9.
fn show_the_kitchen(h: &mut Harness) {
    h.key(KeyCode::Char('1'));
    for _ in 0..6 {
        h.key(KeyCode::Down);
    }
    h.key(KeyCode::Enter);
    h.key(KeyCode::Char('8'));
    h.key(KeyCode::Char('s'));
    h.key(KeyCode::Char('4'));
    h.key(KeyCode::Char('5'));
    h.key(KeyCode::Left);
    h.key(KeyCode::Char('3'));
    h.key(KeyCode::Char(' '));
    for k in ['6', '7', '9'] {
        h.key(KeyCode::Char(k));
    }
}

const SHOWN: [(&str, &str); 8] = [
    ("apples", "fridge_interior"),
    ("bag_of_potatoes", "lower_cabinet"),
    ("bananas", "bowl_on_kitchen_island"),
    ("cutlery", "drawers"),
    ("electric_kettle", "kitchen_island"),
    ("spice_jar", "upper_cupboards"),
    ("surface_cleaner_bottle", "lower_cabinet"),
    ("tea_towel", "oven_handle_bar"),
];

#[test]
fn scripted_show_me_stores_a_demonstration_that_demo_list_shows() {
    let mut h = at_rooms(false);
    h.key(KeyCode::Char('d'));
    assert_eq!(h.app.screen(), Screen::ShowMe);
    assert_eq!(h.app.show_me().pos(), 0);
    assert!(h.screen(80, 24).contains("1 / 10"));
    show_the_kitchen(&mut h);
    assert!(h.app.show_me().done());
    assert!(h.screen(80, 24).contains("10 / 10"));
    assert!(h.store().demos("dora", None).unwrap().is_empty(), "not yet");
    h.key(KeyCode::Enter);
    assert!(h.app.error.is_none(), "{:?}", h.app.error);
    assert_eq!(h.app.screen(), Screen::Plan);
    h.settle();
    assert!(h.app.plan().is_some(), "planned again");

    let store = h.store();
    let demos = store.demos("dora", Some("kitchen")).unwrap();
    assert_eq!(demos.len(), 1);
    let d = &demos[0];
    assert_eq!(d.source, Source::Manual);
    assert_eq!(d.words.as_deref(), Some(whereto::tui::runtime::DEMO_SOURCE));
    let got: Vec<(&str, &str)> = d
        .placements
        .iter()
        .map(|p| (p.object.as_str(), p.receptacle.as_str()))
        .collect();
    assert_eq!(got, SHOWN);
    // What the plan is made with from now on.
    let session = Session::open("kitchen", Whose::User("dora".into()), Some(&store)).unwrap();
    assert_eq!(session.demonstrations.len(), 1);
    assert_eq!(session.demonstrations[0].placements.len(), 8);

    let db = h.dir.path().join("whereto.db");
    let out = common::whereto(&db)
        .args(["demo", "list", "--user", "dora"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains(&format!("#{}", d.id)), "{text}");
    assert!(
        text.contains("kitchen")
            && text.contains("8 placements")
            && text.contains("shown in the TUI"),
        "{text}"
    );
}

/// The object ids in the order `whereto demo next` lists them for the kitchen after
/// `shown` (the same `Session::questions`, the same embedding backend), then the rest.
fn demo_next_order(shown: &[(&str, &str)]) -> Vec<String> {
    let scene = whereto::scenes::load_scene("kitchen").unwrap();
    let mut s = Session::new(scene.clone(), Weights::uniform());
    if !shown.is_empty() {
        let list: Vec<_> = shown
            .iter()
            .map(|(o, r)| serde_json::json!({"object": o, "receptacle": r}))
            .collect();
        let text = serde_json::json!({"scene": "kitchen", "placements": list}).to_string();
        s.demonstrations
            .push(whereto::learn::Demonstration::parse(&text, &scene, "test").unwrap());
    }
    let mut ids: Vec<String> = s
        .questions(None)
        .iter()
        .map(|q| scene.objects[q.object].id.clone())
        .collect();
    for o in &scene.objects {
        if !ids.contains(&o.id) {
            ids.push(o.id.clone());
        }
    }
    ids
}

#[test]
fn show_me_asks_in_demo_next_order_and_f_finishes_early() {
    let h = harness_with(Some("dora"), None, rooms(), false, None, ShowMeOrder::Asked);
    let mut h = questionnaire_done(h);
    h.key(KeyCode::Char('d'));
    assert_eq!(h.app.screen(), Screen::ShowMe);
    let asked = h.app.show_me().room().unwrap().object_ids.clone();
    assert_eq!(asked, demo_next_order(&[]));
    let note = &ASKED_ORDER_NOTE[..40];
    assert!(h.screen(120, 40).contains(note), "{}", h.screen(120, 40));
    let first = asked[0].clone();
    // The first object into the fridge: what is still to come is asked in the order
    // `demo next` gives after that answer.
    h.key(KeyCode::Char('1'));
    assert_eq!(h.app.show_me().pos(), 1);
    // The ranking runs on its own thread: until it comes back the screen says so, and a
    // choice waits rather than landing on an object that may still change.
    assert!(h.app.ranking() && h.app.busy());
    assert!(
        h.screen(80, 24).contains("Choosing what to ask next"),
        "{}",
        h.screen(80, 24)
    );
    h.key(KeyCode::Char('2'));
    assert_eq!(h.app.show_me().pos(), 1, "no choice while ranking");
    h.settle();
    assert!(!h.app.ranking());
    assert!(!h.screen(80, 24).contains("Choosing what to ask next"));
    let rest: Vec<String> = demo_next_order(&[(first.as_str(), "fridge_interior")])
        .into_iter()
        .filter(|id| *id != first)
        .collect();
    assert_eq!(h.app.show_me().room().unwrap().object_ids[1..], rest[..]);
    // Then `f`: only what was shown is stored.
    h.key(KeyCode::Char('f'));
    assert!(h.app.show_me().done());
    assert!(h.screen(80, 24).contains("1 of 10 put somewhere"));
    h.key(KeyCode::Enter);
    assert!(h.app.error.is_none(), "{:?}", h.app.error);
    let demos = h.store().demos("dora", Some("kitchen")).unwrap();
    assert_eq!(demos.len(), 1);
    assert_eq!(demos[0].placements.len(), 1);
    assert_eq!(demos[0].placements[0].object, first);
    assert_eq!(demos[0].placements[0].receptacle, "fridge_interior");
    // Asked again, it starts from what is still unshown; the shown one comes last, where
    // it was put.
    h.settle();
    h.key(KeyCode::Char('d'));
    assert_eq!(h.app.screen(), Screen::ShowMe);
    let again = h.app.show_me().room().unwrap();
    assert_eq!(
        again.object_ids,
        demo_next_order(&[(first.as_str(), "fridge_interior")])
    );
    assert_eq!(again.object_ids.last(), Some(&first));
    assert_eq!(again.before.last(), Some(&Some(0)));
}

#[test]
fn a_ranking_for_a_show_me_that_was_left_is_dropped() {
    let h = harness_with(Some("dora"), None, rooms(), false, None, ShowMeOrder::Asked);
    let mut h = questionnaire_done(h);
    h.key(KeyCode::Char('d'));
    let asked = h.app.show_me().room().unwrap().object_ids.clone();
    h.key(KeyCode::Char('1'));
    assert!(h.app.ranking());
    // Esc still works while it ranks; the answer to that "what next?" comes back for a
    // "Show me" that is gone, and must not reorder the one opened after it.
    h.key(KeyCode::Esc);
    assert_eq!(h.app.screen(), Screen::Scenes);
    assert!(!h.app.busy());
    h.key(KeyCode::Char('d'));
    assert_eq!(h.app.screen(), Screen::ShowMe);
    std::thread::sleep(std::time::Duration::from_millis(200));
    h.settle();
    assert_eq!(h.app.show_me().room().unwrap().object_ids, asked);
    assert_eq!(h.app.show_me().pos(), 0);
    assert!(!h.app.ranking());
}

#[test]
fn esc_leaves_without_saving_and_the_plan_screen_opens_it_too() {
    let mut h = at_rooms(false);
    h.key(KeyCode::Char('d'));
    h.key(KeyCode::Char('1'));
    h.key(KeyCode::Esc);
    assert_eq!(h.app.screen(), Screen::Scenes);
    assert!(h.store().demos("dora", None).unwrap().is_empty());

    // From the plan: the stored choices come back as the starting point, and storing
    // keeps the conversation.
    h.key(KeyCode::Enter);
    h.settle();
    assert_eq!(h.app.screen(), Screen::Plan);
    h.key(KeyCode::Char('d'));
    assert_eq!(h.app.screen(), Screen::ShowMe);
    show_the_kitchen(&mut h);
    h.key(KeyCode::Enter);
    h.settle();
    let chat_before = h.app.plan_screen().chat().len();
    assert!(chat_before > 0);
    h.key(KeyCode::Char('d'));
    h.key(KeyCode::Enter);
    assert_eq!(
        h.app.show_me().cursor(),
        6,
        "the potatoes start in the lower cabinet"
    );
    h.key(KeyCode::Esc);
    assert_eq!(h.app.screen(), Screen::Plan, "back where it was opened");
    assert_eq!(h.store().demos("dora", None).unwrap().len(), 1);

    h.key(KeyCode::Char('d'));
    for _ in 0..10 {
        h.key(KeyCode::Char('s'));
    }
    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen(), Screen::ShowMe, "nothing to store");
    assert!(
        h.app
            .status()
            .is_some_and(|s| s.contains("nothing to store"))
    );
    h.key(KeyCode::Left);
    h.key(KeyCode::Char('2'));
    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen(), Screen::Plan);
    h.settle();
    let chat = h.app.plan_screen().chat();
    assert!(chat.len() > chat_before, "the conversation is kept");
    assert!(
        chat.iter()
            .any(|l| l.who == Who::Note && l.text.contains("Stored your demonstration")),
        "{chat:?}"
    );
    let demos = h.store().demos("dora", Some("kitchen")).unwrap();
    assert_eq!(demos.len(), 2);
    assert_eq!(demos[1].placements.len(), 1);
    assert_eq!(demos[1].placements[0].object, "tea_towel");
    // And `profile undo` takes it back like any change.
    h.store()
        .undo_last("dora", None, Source::Manual, None)
        .unwrap();
    assert_eq!(h.store().demos("dora", None).unwrap().len(), 1);
}

#[test]
fn snapshot_show_me() {
    let mut h = at_rooms(false);
    h.key(KeyCode::Char('d'));
    h.key(KeyCode::Char('1'));
    for _ in 0..6 {
        h.key(KeyCode::Down);
    }
    h.key(KeyCode::Enter);
    h.key(KeyCode::Down);
    assert_eq!(h.app.show_me().pos(), 2);
    insta::assert_snapshot!("show_me_80x24", h.screen(80, 24));
    insta::assert_snapshot!("show_me_120x40", h.screen(120, 40));
    // With 9 receptacles "1" is chosen at once; "0" is no receptacle.
    h.key(KeyCode::Char('1'));
    h.key(KeyCode::Char('0'));
    assert_eq!(h.app.show_me().pos(), 3);
    insta::assert_snapshot!("show_me_no_such_number_80x24", h.screen(80, 24));
    for _ in 3..10 {
        h.key(KeyCode::Char('s'));
    }
    h.key(KeyCode::Char('5'));
    assert!(h.app.show_me().done());
    insta::assert_snapshot!("show_me_done_80x24", h.screen(80, 24));
    insta::assert_snapshot!("show_me_done_120x40", h.screen(120, 40));
}

fn colours(b: &ratatui::buffer::Buffer) -> bool {
    b.content()
        .iter()
        .any(|c| c.fg != Color::Reset || c.bg != Color::Reset)
}

#[test]
fn no_color_draws_show_me_without_colours() {
    for color in [false, true] {
        let mut h = at_rooms(color);
        h.key(KeyCode::Char('d'));
        h.key(KeyCode::Char('3'));
        assert_eq!(colours(&h.buffer(80, 24)), color, "colour {color}");
        // Without colour the selection is still visible (reverse video).
        if !color {
            let b = h.buffer(80, 24);
            assert!(
                b.content()
                    .iter()
                    .any(|c| c.modifier.contains(ratatui::style::Modifier::REVERSED))
            );
        }
    }
}

#[test]
fn a_stored_demonstration_that_no_longer_fits_is_told_not_fatal() {
    let dir = tempfile::tempdir().unwrap();
    let v: serde_json::Value = serde_json::from_str(whereto::scene::REFERENCE_SCENES[0].1).unwrap();
    let path = dir.path().join("kitchen.json");
    std::fs::write(&path, v.to_string()).unwrap();
    let path = path.to_str().unwrap().to_string();
    let mut h = harness_in_color(
        Some("erin"),
        None,
        vec![SceneChoice {
            arg: path.clone(),
            label: "my kitchen".into(),
        }],
        false,
    );
    for _ in 0..N_ITEMS {
        h.key(KeyCode::Char('3'));
    }
    h.key(KeyCode::Enter);
    h.key(KeyCode::Char('d'));
    h.key(KeyCode::Char('1'));
    for _ in 1..10 {
        h.key(KeyCode::Char('s'));
    }
    h.key(KeyCode::Enter);
    h.settle();
    assert_eq!(h.store().demos("erin", None).unwrap().len(), 1);
    // The apples are renamed away in the file: the stored demonstration no longer fits.
    let renamed = v.to_string().replace("\"apples\"", "\"green_apples\"");
    std::fs::write(&path, renamed).unwrap();
    h.key(KeyCode::Char('d'));
    assert!(h.app.error.is_none(), "{:?}", h.app.error);
    assert_eq!(h.app.screen(), Screen::ShowMe);
    assert!(
        h.app.status().is_some_and(|s| s.contains("no longer fits")),
        "{:?}",
        h.app.status()
    );
}

/// `tui --scene kitchen --demo FILE`: the plan learns from the file (the plan `plan
/// --user U --scene kitchen --demo FILE` makes), "Show me" starts where the file put
/// things, and once the person stores what they showed, that stands in for the file (an
/// undo in the chat then leaves no demonstration at all).
#[test]
fn demonstration_files_feed_the_plan_and_show_me_until_the_person_stores_their_own() {
    let kitchen = whereto::scenes::load_scene("kitchen").unwrap();
    let file = whereto::learn::Demonstration::parse(
        &serde_json::json!({"scene": "kitchen", "placements": [
            {"object": "bag_of_potatoes", "receptacle": "lower_cabinet"},
            {"object": "bananas", "receptacle": "fridge_interior"},
            {"object": "reusable_shopping_bags", "receptacle": "drawers"},
            {"object": "surface_cleaner_bottle", "receptacle": "lower_cabinet"},
            {"object": "tea_towel", "receptacle": "drawers"}]})
        .to_string(),
        &kitchen,
        "hider.json",
    )
    .unwrap();
    let files = whereto::tui::DemoFiles {
        scene: "kitchen".into(),
        demos: vec![file.clone()],
    };
    let mut h =
        tui_common::harness_with_files(Some("hana"), Some("kitchen"), rooms(), false, Some(files));
    for _ in 0..N_ITEMS {
        let item = h.app.questionnaire().item().id;
        h.key(KeyCode::Char(answer_for(item)));
    }
    h.key(KeyCode::Enter);
    h.settle();
    let shown = h.app.plan().expect("planned").placement.clone();
    // The same plan as the CLI's session with the file, and not the one without it.
    let store = h.store();
    let plan_of = |demos: Vec<whereto::learn::Demonstration>| {
        let mut s = Session::open("kitchen", Whose::User("hana".into()), Some(&store)).unwrap();
        s.demonstrations.extend(demos);
        s.learn(Some(&store));
        let plan = s.plan(None).unwrap().plan;
        let slots = &s.scene().slots;
        plan.arrangement
            .iter()
            .map(|&slot| slots[slot].receptacle)
            .collect::<Vec<_>>()
    };
    let without = plan_of(Vec::new());
    assert_eq!(shown, plan_of(vec![file]), "the plan learns from the file");
    assert_ne!(shown, without, "the file changes the plan");
    assert!(
        store.demos("hana", None).unwrap().is_empty(),
        "nothing stored"
    );

    // "Show me" starts where the file put things; storing keeps them as the person's.
    h.key(KeyCode::Char('d'));
    assert_eq!(h.app.screen(), Screen::ShowMe);
    h.key(KeyCode::Char('s'));
    assert_eq!(
        h.app.show_me().cursor(),
        6,
        "the potatoes start in the lower cabinet"
    );
    for k in ['\n', '\n', 's', 's', 's', '\n', 's', '\n', '\n'] {
        h.key(if k == '\n' {
            KeyCode::Enter
        } else {
            KeyCode::Char(k)
        });
    }
    assert!(h.app.show_me().done());
    h.key(KeyCode::Enter);
    h.settle();
    assert!(h.app.error.is_none(), "{:?}", h.app.error);
    let demos = h.store().demos("hana", Some("kitchen")).unwrap();
    assert_eq!(demos.len(), 1);
    let got: Vec<(&str, &str)> = demos[0]
        .placements
        .iter()
        .map(|p| (p.object.as_str(), p.receptacle.as_str()))
        .collect();
    assert_eq!(
        got,
        [
            ("bag_of_potatoes", "lower_cabinet"),
            ("bananas", "fridge_interior"),
            ("reusable_shopping_bags", "drawers"),
            ("surface_cleaner_bottle", "lower_cabinet"),
            ("tea_towel", "drawers")
        ]
    );
    assert_eq!(h.app.plan().unwrap().placement, shown, "the same evidence");
    // The stored one stands in for the file: undoing it leaves nothing to learn from.
    h.key(KeyCode::Tab);
    h.type_str("undo");
    h.key(KeyCode::Enter);
    h.settle();
    assert_eq!(h.app.plan().unwrap().placement, without);
}

/// A new person may skip the questionnaire (Tab) and show whereto the room instead: the
/// plan then uses the weights their demonstration implies. Without a room given, Tab
/// leads to the room screen, where planning a room not yet shown says how to give weights.
#[test]
fn tab_skips_the_questionnaire_for_show_me_whose_demonstration_gives_the_weights() {
    let mut h = harness_in_color(Some("ivy"), Some("kitchen"), rooms(), false);
    assert_eq!(h.app.screen(), Screen::Questionnaire);
    assert!(h.screen(80, 24).contains("Tab"), "the key is offered");
    h.key(KeyCode::Tab);
    assert_eq!(h.app.screen(), Screen::ShowMe);
    show_the_kitchen(&mut h);
    h.key(KeyCode::Enter);
    h.settle();
    assert!(h.app.error.is_none(), "{:?}", h.app.error);
    let plan = h.app.plan().expect("planned");
    assert!(
        plan.notices
            .iter()
            .any(|n| n.starts_with("weights from your demonstration (8 choices)")),
        "{:?}",
        plan.notices
    );
    assert_eq!(h.store().demos("ivy", Some("kitchen")).unwrap().len(), 1);
    // Next time, Tab plans the room at once: it has been shown.
    h.app = whereto::tui::App::new(whereto::tui::AppOptions {
        users: h.rt.users().unwrap(),
        user: Some("ivy".into()),
        scene: Some("kitchen".into()),
        scenes: rooms(),
        color: false,
    });
    let cmds = h.app.start();
    h.rt.execute(&mut h.app, cmds);
    assert_eq!(h.app.screen(), Screen::Questionnaire);
    h.key(KeyCode::Tab);
    assert_eq!(h.app.screen(), Screen::Plan);
    h.settle();
    assert!(h.app.error.is_none(), "{:?}", h.app.error);
    assert!(h.app.plan().is_some());

    let mut h = harness_in_color(Some("jo"), None, rooms(), false);
    h.key(KeyCode::Char('3'));
    h.key(KeyCode::Tab);
    assert_eq!(h.app.screen(), Screen::Scenes);
    h.key(KeyCode::Enter);
    h.settle();
    let error = h.app.error.clone().unwrap_or_default();
    assert!(
        error.contains("jo has no weights yet") && error.contains("(d on the room screen)"),
        "{error}"
    );
    // Dismissed, it is back on the room screen, where d shows me the room.
    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen(), Screen::Scenes);
    h.key(KeyCode::Char('d'));
    assert_eq!(h.app.screen(), Screen::ShowMe);
}
