//! The TUI driven key by key through the real runtime (store in a temporary directory,
//! planning on the worker thread), drawn into ratatui's `TestBackend` for snapshots.

mod tui_common;

use crossterm::event::{KeyCode, KeyModifiers};
use std::sync::mpsc::channel;
use tui_common::{Harness, answer_for, harness, to_plan};
use whereto::constructs::Construct;
use whereto::questionnaire::{self, N_ITEMS};
use whereto::tui::app::{Focus, Who};
use whereto::tui::screens::Screen;
use whereto::tui::{App, AppOptions, Runtime, RuntimeOptions, SceneChoice};

fn close(a: &whereto::constructs::Weights, b: &whereto::constructs::Weights) -> bool {
    a.as_array()
        .iter()
        .zip(b.as_array())
        .all(|(x, y)| (x - y).abs() < 1e-9)
}

#[test]
fn scripted_new_user_to_plan_reweight_and_replan() {
    let mut h = harness(None, Some("kitchen"), Vec::new());
    assert_eq!(h.app.screen(), Screen::User);
    h.type_str("alice");
    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen(), Screen::Questionnaire);
    assert_eq!(h.app.user(), Some("alice"));
    assert_eq!(h.app.questionnaire().pos(), 0);
    let order = questionnaire::order_for("alice", None);
    assert_eq!(h.app.questionnaire().order(), order);

    for k in 0..N_ITEMS {
        assert_eq!(h.app.screen(), Screen::Questionnaire, "before answer {k}");
        assert_eq!(h.app.questionnaire().pos(), k);
        assert_eq!(h.app.questionnaire().answers().answered(), k);
        let item = h.app.questionnaire().item().id;
        h.key(KeyCode::Char(answer_for(item)));
        // Stored the moment it is given.
        let st = h.store().state("alice", None).unwrap();
        assert_eq!(st.general.answered(), k + 1);
        assert!(st.general.get(item).is_some());
        if k == 2 {
            // Back, and forward again over an answered item.
            h.key(KeyCode::Left);
            assert_eq!(h.app.questionnaire().pos(), 2);
            h.key(KeyCode::Backspace);
            assert_eq!(h.app.questionnaire().pos(), 1);
            h.key(KeyCode::Right);
            h.key(KeyCode::Right);
            assert_eq!(h.app.questionnaire().pos(), 3);
        }
    }
    assert_eq!(h.app.screen(), Screen::Profile);
    let w = h.app.weights().expect("weights after 12 answers");
    assert_eq!(w.dominant(), Construct::Habitual);
    assert!(whereto::tui::app::plain_words(&w).starts_with("You put habitual convenience first"));

    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen(), Screen::Plan);
    assert!(h.app.busy());
    h.settle();
    let plan = h.app.plan().cloned().expect("a plan");
    assert_eq!(plan.objects.len(), 10);
    assert_eq!(plan.explanations.len(), 10);
    assert!(plan.weights_before.is_none());
    assert!(plan.moved.is_empty());
    assert!(h.app.error.is_none(), "{:?}", h.app.error);
    assert!(
        h.app
            .plan_screen()
            .chat()
            .iter()
            .any(|l| l.who == Who::Whereto)
    );

    // Re-weight in the chat.
    h.key(KeyCode::Tab);
    assert_eq!(h.app.plan_screen().focus(), Focus::Chat);
    h.type_str("I don't care what other people would expect");
    h.key(KeyCode::Enter);
    assert!(h.app.busy());
    h.settle();
    let after = h.app.plan().cloned().unwrap();
    let before = after.weights_before.expect("before → after weights");
    assert!(close(&before, &w));
    assert_eq!(after.weights.get(Construct::Commonsense), 0.0);
    assert!(
        h.app
            .plan_screen()
            .chat()
            .iter()
            .any(|l| l.text.starts_with("Weights:"))
    );
    // The chat driver stored the change.
    let stored = h.store().weights_for("alice", Some("kitchen")).unwrap();
    assert!(close(&stored, &after.weights), "{stored:?}");

    // Esc leaves the input; q is a key again. Replan with `r`.
    h.key(KeyCode::Esc);
    assert_eq!(h.app.plan_screen().focus(), Focus::List);
    h.key(KeyCode::Char('r'));
    h.settle();
    let replanned = h.app.plan().cloned().unwrap();
    assert_eq!(replanned.placement, after.placement);
    assert!(replanned.moved.is_empty());

    // Undo walks the re-weight back.
    h.key(KeyCode::Char('u'));
    h.settle();
    assert!(close(&h.app.plan().unwrap().weights, &w));
    assert!(close(
        &h.store().weights_for("alice", Some("kitchen")).unwrap(),
        &w
    ));

    // Save as JSON (the plan --json contract).
    h.key(KeyCode::Char('s'));
    h.settle();
    let saved: Vec<_> = std::fs::read_dir(h.dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.starts_with("whereto-plan-kitchen-") && name.ends_with(".json")
        })
        .collect();
    assert_eq!(saved.len(), 1, "{:?}", h.app.status());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(saved[0].path()).unwrap()).unwrap();
    assert_eq!(json["scene"], "kitchen");
    assert_eq!(json["user"], "alice");
    assert_eq!(json["placements"].as_array().unwrap().len(), 10);
    assert!(h.app.status().unwrap().starts_with("Saved the plan to"));
    // Its picture goes next to it.
    let svg = std::fs::read_to_string(saved[0].path().with_extension("svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("the saved picture is XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");

    h.key(KeyCode::Char('q'));
    assert!(h.app.quit);
}

#[test]
fn questionnaire_resumes_where_the_person_stopped() {
    let mut h = harness(Some("bob"), Some("kitchen"), Vec::new());
    for _ in 0..4 {
        h.key(KeyCode::Char('4'));
    }
    let mut h2 = {
        let (tx, rx) = channel();
        let rt = Runtime::new(RuntimeOptions::new(h.dir.path().join("whereto.db")), tx).unwrap();
        let app = App::new(AppOptions {
            user: Some("bob".into()),
            ..AppOptions::default()
        });
        Harness {
            dir: tempfile::tempdir().unwrap(),
            app,
            rt,
            rx,
        }
    };
    let cmds = h2.app.start();
    h2.rt.execute(&mut h2.app, cmds);
    assert_eq!(h2.app.screen(), Screen::Questionnaire);
    assert_eq!(h2.app.questionnaire().pos(), 4);
    assert_eq!(h2.app.questionnaire().answers().answered(), 4);
    h.key(KeyCode::Char('q'));
    assert!(h.app.quit);
}

#[test]
fn ctrl_c_quits_everywhere() {
    let mut h = harness(None, None, Vec::new());
    h.key_mod(KeyCode::Char('c'), KeyModifiers::CONTROL);
    assert!(h.app.quit);
}

#[test]
fn snapshot_questionnaire() {
    let mut h = harness(Some("NEW"), Some("kitchen"), Vec::new());
    insta::assert_snapshot!("questionnaire_first", h.screen(80, 24));
    for c in ['4', '2', '5'] {
        h.key(KeyCode::Char(c));
    }
    h.key(KeyCode::Left);
    insta::assert_snapshot!("questionnaire_back", h.screen(80, 24));
}

#[test]
fn snapshot_person_screen() {
    let h = harness(None, None, Vec::new());
    insta::assert_snapshot!("person", h.screen(80, 24));
}

#[test]
fn snapshot_profile() {
    let mut h = harness(Some("carol"), Some("kitchen"), Vec::new());
    for _ in 0..N_ITEMS {
        let item = h.app.questionnaire().item().id;
        h.key(KeyCode::Char(answer_for(item)));
    }
    assert_eq!(h.app.screen(), Screen::Profile);
    insta::assert_snapshot!("profile", h.screen(80, 24));
}

#[test]
fn snapshot_scene_choice() {
    let scenes = vec![
        SceneChoice {
            arg: "kitchen".into(),
            label: "Kitchen — 10 objects, 9 receptacles".into(),
        },
        SceneChoice {
            arg: "living_room".into(),
            label: "Living room — 10 objects, 8 receptacles".into(),
        },
    ];
    let mut h = harness(Some("carol"), None, scenes);
    for _ in 0..N_ITEMS {
        let item = h.app.questionnaire().item().id;
        h.key(KeyCode::Char(answer_for(item)));
    }
    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen(), Screen::Scenes);
    h.key(KeyCode::Down);
    insta::assert_snapshot!("scenes", h.screen(80, 24));
    h.key(KeyCode::Enter);
    h.settle();
    assert_eq!(h.app.plan().unwrap().scene_id, "living_room");
}

#[test]
fn snapshot_plan_with_explanation() {
    let mut h = to_plan("kitchen");
    h.key(KeyCode::Down);
    h.key(KeyCode::Down);
    assert_eq!(h.app.plan_screen().selected(), 2);
    insta::assert_snapshot!("plan_explanation_80x24", h.screen(80, 24));
    insta::assert_snapshot!("plan_explanation_120x40", h.screen(120, 40));
}

#[test]
fn snapshot_chat_after_reweight() {
    let mut h = to_plan("kitchen");
    h.key(KeyCode::Tab);
    h.type_str("convenience matters much more to me");
    h.key(KeyCode::Enter);
    h.settle();
    assert!(h.app.plan().unwrap().weights_before.is_some());
    h.type_str("why not the drawers?");
    insta::assert_snapshot!("chat_after_reweight", h.screen(80, 24));
}

#[test]
fn snapshot_error_state() {
    let scenes = vec![SceneChoice {
        arg: "/nonexistent/room.json".into(),
        label: "/nonexistent/room.json".into(),
    }];
    let mut h = harness(Some("dan"), None, scenes);
    for _ in 0..N_ITEMS {
        h.key(KeyCode::Char('3'));
    }
    h.key(KeyCode::Enter);
    h.key(KeyCode::Enter);
    h.settle();
    assert!(h.app.error.is_some());
    insta::assert_snapshot!("error", h.screen(80, 24));
    h.key(KeyCode::Enter);
    assert!(h.app.error.is_none());
    assert_eq!(h.app.screen(), Screen::Scenes);
}

#[test]
fn tiny_terminal_and_resize_do_not_panic() {
    let mut h = to_plan("living_room");
    insta::assert_snapshot!("too_small", h.screen(50, 12));
    for (w, h_) in [(60, 16), (61, 17), (80, 24), (200, 60), (1, 1), (3, 2)] {
        let _ = h.screen(w, h_);
    }
    h.key(KeyCode::Tab);
    h.type_str(&"long input ".repeat(30));
    let _ = h.screen(60, 16);
}

#[test]
fn scene_text_is_sanitized_before_drawing() {
    let dir = tempfile::tempdir().unwrap();
    let text = whereto::scene::REFERENCE_SCENES[0].1;
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["name"] = "Evil\u{1b}[2J\u{1b}]0;pwned\u{7} kitchen".into();
    v["objects"][0]["name"] = "app\u{1b}[31mles".into();
    let path = dir.path().join("evil.json");
    std::fs::write(&path, v.to_string()).unwrap();
    let mut h = to_plan(path.to_str().unwrap());
    let plan = h.app.plan().cloned().expect("plan of the evil scene");
    // No control character (ESC, BEL) survives to the screen.
    assert!(
        !plan.scene_name.chars().any(char::is_control),
        "{:?}",
        plan.scene_name
    );
    assert!(plan.scene_name.starts_with("Evil") && plan.scene_name.ends_with("kitchen"));
    assert!(!plan.objects[0].chars().any(char::is_control));
    let screen = h.screen(80, 24);
    assert!(!screen.contains('\u{1b}'));
    h.key(KeyCode::Char('q'));
}
