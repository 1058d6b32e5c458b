//! The TUI driven key by key through the real runtime (store in a temporary directory,
//! planning on the worker thread), drawn into ratatui's `TestBackend` for snapshots.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;
use whereto::constructs::Construct;
use whereto::questionnaire::{self, N_ITEMS};
use whereto::store::Store;
use whereto::tui::app::{Focus, Screen, Who};
use whereto::tui::{App, AppOptions, LoopEvent, Runtime, RuntimeOptions, SceneChoice, ui};

struct Harness {
    dir: tempfile::TempDir,
    app: App,
    rt: Runtime,
    rx: Receiver<LoopEvent>,
}

fn harness(user: Option<&str>, scene: Option<&str>, scenes: Vec<SceneChoice>) -> Harness {
    let dir = tempfile::tempdir().unwrap();
    let (tx, rx) = channel();
    let mut opts = RuntimeOptions::new(dir.path().join("whereto.db"));
    opts.save_dir = dir.path().to_path_buf();
    let rt = Runtime::new(opts, tx).unwrap();
    let app = App::new(AppOptions {
        users: rt.users().unwrap(),
        user: user.map(str::to_string),
        scene: scene.map(str::to_string),
        scenes,
        color: false,
    });
    let mut h = Harness { dir, app, rt, rx };
    let cmds = h.app.start();
    h.rt.execute(&mut h.app, cmds);
    h
}

impl Harness {
    fn key(&mut self, code: KeyCode) {
        self.key_mod(code, KeyModifiers::NONE);
    }
    fn key_mod(&mut self, code: KeyCode, m: KeyModifiers) {
        self.rt
            .handle(&mut self.app, LoopEvent::Key(KeyEvent::new(code, m)));
    }
    fn type_str(&mut self, s: &str) {
        for c in s.chars() {
            self.key(KeyCode::Char(c));
        }
    }
    /// Process worker messages until the worker is idle.
    fn settle(&mut self) {
        while self.app.busy() {
            let ev = self
                .rx
                .recv_timeout(Duration::from_secs(120))
                .expect("the worker answers");
            self.rt.handle(&mut self.app, ev);
        }
        while let Ok(ev) = self.rx.try_recv() {
            self.rt.handle(&mut self.app, ev);
        }
    }
    fn store(&self) -> Store {
        Store::open(&self.dir.path().join("whereto.db")).unwrap()
    }
    fn screen(&self, w: u16, h: u16) -> String {
        let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
        t.draw(|f| ui::draw(f, &self.app)).unwrap();
        redact(&t.backend().to_string())
    }
}

/// Replace timings ("158 ms") so snapshots do not depend on the machine.
fn redact(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let chars: Vec<char> = s.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        if chars[i].is_ascii_digit() {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            let tail: String = chars[i..chars.len().min(i + 3)].iter().collect();
            if tail == " ms" {
                out.extend(std::iter::repeat_n('#', i - start));
            } else {
                out.extend(&chars[start..i]);
            }
        } else {
            out.push(chars[i]);
            i += 1;
        }
    }
    out
}

fn close(a: &whereto::constructs::Weights, b: &whereto::constructs::Weights) -> bool {
    a.as_array()
        .iter()
        .zip(b.as_array())
        .all(|(x, y)| (x - y).abs() < 1e-9)
}

/// 12 answers in the order shown: a habitual-leaning person.
fn answer_for(item: &str) -> char {
    if item.starts_with("habitual") {
        '5'
    } else if item.starts_with("commonsense") {
        '2'
    } else {
        '3'
    }
}

#[test]
fn scripted_new_user_to_plan_reweight_and_replan() {
    let mut h = harness(None, Some("kitchen"), Vec::new());
    assert_eq!(h.app.screen, Screen::User);
    h.type_str("alice");
    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen, Screen::Questionnaire);
    assert_eq!(h.app.user.as_deref(), Some("alice"));
    assert_eq!(h.app.pos, 0);
    let order = questionnaire::order_for("alice", None);
    assert_eq!(h.app.order, order);

    for k in 0..N_ITEMS {
        assert_eq!(h.app.screen, Screen::Questionnaire, "before answer {k}");
        assert_eq!(h.app.pos, k);
        assert_eq!(h.app.answers.answered(), k);
        let item = h.app.item().id;
        h.key(KeyCode::Char(answer_for(item)));
        // Stored the moment it is given.
        let st = h.store().state("alice", None).unwrap();
        assert_eq!(st.general.answered(), k + 1);
        assert!(st.general.get(item).is_some());
        if k == 2 {
            // Back, and forward again over an answered item.
            h.key(KeyCode::Left);
            assert_eq!(h.app.pos, 2);
            h.key(KeyCode::Backspace);
            assert_eq!(h.app.pos, 1);
            h.key(KeyCode::Right);
            h.key(KeyCode::Right);
            assert_eq!(h.app.pos, 3);
        }
    }
    assert_eq!(h.app.screen, Screen::Profile);
    let w = h.app.weights.expect("weights after 12 answers");
    assert_eq!(w.dominant(), Construct::Habitual);
    assert!(whereto::tui::app::plain_words(&w).starts_with("You put habitual convenience first"));

    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen, Screen::Plan);
    assert!(h.app.busy());
    h.settle();
    let plan = h.app.plan.clone().expect("a plan");
    assert_eq!(plan.objects.len(), 10);
    assert_eq!(plan.explanations.len(), 10);
    assert!(plan.weights_before.is_none());
    assert!(plan.moved.is_empty());
    assert!(h.app.error.is_none(), "{:?}", h.app.error);
    assert!(h.app.chat.iter().any(|l| l.who == Who::Whereto));

    // Re-weight in the chat.
    h.key(KeyCode::Tab);
    assert_eq!(h.app.focus, Focus::Chat);
    h.type_str("I don't care what other people would expect");
    h.key(KeyCode::Enter);
    assert!(h.app.busy());
    h.settle();
    let after = h.app.plan.clone().unwrap();
    let before = after.weights_before.expect("before → after weights");
    assert!(close(&before, &w));
    assert_eq!(after.weights.get(Construct::Commonsense), 0.0);
    assert!(h.app.chat.iter().any(|l| l.text.starts_with("Weights:")));
    // The chat driver stored the change.
    let stored = h.store().weights_for("alice", Some("kitchen")).unwrap();
    assert!(close(&stored, &after.weights), "{stored:?}");

    // Esc leaves the input; q is a key again. Replan with `r`.
    h.key(KeyCode::Esc);
    assert_eq!(h.app.focus, Focus::List);
    h.key(KeyCode::Char('r'));
    h.settle();
    let replanned = h.app.plan.clone().unwrap();
    assert_eq!(replanned.placement, after.placement);
    assert!(replanned.moved.is_empty());

    // Undo walks the re-weight back.
    h.key(KeyCode::Char('u'));
    h.settle();
    assert!(close(&h.app.plan.as_ref().unwrap().weights, &w));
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
            e.file_name()
                .to_string_lossy()
                .starts_with("whereto-plan-kitchen-")
        })
        .collect();
    assert_eq!(saved.len(), 1, "{:?}", h.app.status);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(saved[0].path()).unwrap()).unwrap();
    assert_eq!(json["scene"], "kitchen");
    assert_eq!(json["user"], "alice");
    assert_eq!(json["placements"].as_array().unwrap().len(), 10);
    assert!(
        h.app
            .status
            .as_deref()
            .unwrap()
            .starts_with("Saved the plan to")
    );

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
    assert_eq!(h2.app.screen, Screen::Questionnaire);
    assert_eq!(h2.app.pos, 4);
    assert_eq!(h2.app.answers.answered(), 4);
    h.key(KeyCode::Char('q'));
    assert!(h.app.quit);
}

#[test]
fn ctrl_c_quits_everywhere() {
    let mut h = harness(None, None, Vec::new());
    h.key_mod(KeyCode::Char('c'), KeyModifiers::CONTROL);
    assert!(h.app.quit);
}

fn to_plan(scene: &str) -> Harness {
    let mut h = harness(Some("carol"), Some(scene), Vec::new());
    for _ in 0..N_ITEMS {
        let item = h.app.item().id;
        h.key(KeyCode::Char(answer_for(item)));
    }
    h.key(KeyCode::Enter);
    h.settle();
    h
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
        let item = h.app.item().id;
        h.key(KeyCode::Char(answer_for(item)));
    }
    assert_eq!(h.app.screen, Screen::Profile);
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
        let item = h.app.item().id;
        h.key(KeyCode::Char(answer_for(item)));
    }
    h.key(KeyCode::Enter);
    assert_eq!(h.app.screen, Screen::Scenes);
    h.key(KeyCode::Down);
    insta::assert_snapshot!("scenes", h.screen(80, 24));
    h.key(KeyCode::Enter);
    h.settle();
    assert_eq!(h.app.plan.as_ref().unwrap().scene_id, "living_room");
}

#[test]
fn snapshot_plan_with_explanation() {
    let mut h = to_plan("kitchen");
    h.key(KeyCode::Down);
    h.key(KeyCode::Down);
    assert_eq!(h.app.selected, 2);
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
    assert!(h.app.plan.as_ref().unwrap().weights_before.is_some());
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
    assert_eq!(h.app.screen, Screen::Scenes);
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
    let plan = h.app.plan.clone().expect("plan of the evil scene");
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
