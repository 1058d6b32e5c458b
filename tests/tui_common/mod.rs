//! The TUI driven key by key through the real runtime (store in a temporary directory,
//! planning on the worker thread), drawn into ratatui's `TestBackend`.
#![allow(dead_code)]

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;
use whereto::questionnaire::N_ITEMS;
use whereto::store::Store;
use whereto::tui::{
    App, AppOptions, DemoFiles, LoopEvent, Runtime, RuntimeOptions, SceneChoice, ShowMeOrder, ui,
};

pub struct Harness {
    pub dir: tempfile::TempDir,
    pub app: App,
    pub rt: Runtime,
    pub rx: Receiver<LoopEvent>,
}

pub fn harness(user: Option<&str>, scene: Option<&str>, scenes: Vec<SceneChoice>) -> Harness {
    harness_in_color(user, scene, scenes, false)
}

/// [`harness`], with colours or without (as with `NO_COLOR`).
pub fn harness_in_color(
    user: Option<&str>,
    scene: Option<&str>,
    scenes: Vec<SceneChoice>,
    color: bool,
) -> Harness {
    harness_with_files(user, scene, scenes, color, None)
}

/// [`harness_in_color`], with `tui --scene S --demo FILE…`'s demonstrations. "Show me"
/// asks in the room's order, so that scripted keys and snapshots do not depend on the
/// embedding backend installed ([`harness_with`] chooses).
pub fn harness_with_files(
    user: Option<&str>,
    scene: Option<&str>,
    scenes: Vec<SceneChoice>,
    color: bool,
    demo_files: Option<DemoFiles>,
) -> Harness {
    harness_with(user, scene, scenes, color, demo_files, ShowMeOrder::Room)
}

/// [`harness_with_files`], with the order "Show me" asks in.
pub fn harness_with(
    user: Option<&str>,
    scene: Option<&str>,
    scenes: Vec<SceneChoice>,
    color: bool,
    demo_files: Option<DemoFiles>,
    order: ShowMeOrder,
) -> Harness {
    let dir = tempfile::tempdir().unwrap();
    let (tx, rx) = channel();
    let mut opts = RuntimeOptions::new(dir.path().join("whereto.db"));
    opts.save_dir = dir.path().to_path_buf();
    opts.demo_files = demo_files;
    opts.show_me_order = order;
    let rt = Runtime::new(opts, tx).unwrap();
    let app = App::new(AppOptions {
        users: rt.users().unwrap(),
        user: user.map(str::to_string),
        scene: scene.map(str::to_string),
        scenes,
        color,
    });
    let mut h = Harness { dir, app, rt, rx };
    let cmds = h.app.start();
    h.rt.execute(&mut h.app, cmds);
    h
}

impl Harness {
    pub fn key(&mut self, code: KeyCode) {
        self.key_mod(code, KeyModifiers::NONE);
    }
    pub fn key_mod(&mut self, code: KeyCode, m: KeyModifiers) {
        self.rt
            .handle(&mut self.app, LoopEvent::Key(KeyEvent::new(code, m)));
    }
    pub fn type_str(&mut self, s: &str) {
        for c in s.chars() {
            self.key(KeyCode::Char(c));
        }
    }
    /// Process worker messages until the worker is idle.
    pub fn settle(&mut self) {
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
    pub fn store(&self) -> Store {
        Store::open(&self.dir.path().join("whereto.db")).unwrap()
    }
    pub fn screen(&self, w: u16, h: u16) -> String {
        redact(&self.terminal(w, h).backend().to_string())
    }
    /// The frame as drawn (symbols and styles).
    pub fn buffer(&self, w: u16, h: u16) -> Buffer {
        self.terminal(w, h).backend().buffer().clone()
    }
    fn terminal(&self, w: u16, h: u16) -> Terminal<TestBackend> {
        let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
        t.draw(|f| ui::draw(f, &self.app)).unwrap();
        t
    }
}

/// Replace timings ("158 ms") so snapshots do not depend on the machine.
pub fn redact(s: &str) -> String {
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

/// 12 answers in the order shown: a habitual-leaning person.
pub fn answer_for(item: &str) -> char {
    if item.starts_with("habitual") {
        '5'
    } else if item.starts_with("commonsense") {
        '2'
    } else {
        '3'
    }
}

pub fn to_plan(scene: &str) -> Harness {
    to_plan_in_color(scene, false)
}

/// [`to_plan`], with colours or without.
pub fn to_plan_in_color(scene: &str, color: bool) -> Harness {
    let mut h = harness_in_color(Some("carol"), Some(scene), Vec::new(), color);
    for _ in 0..N_ITEMS {
        let item = h.app.questionnaire().item().id;
        h.key(KeyCode::Char(answer_for(item)));
    }
    h.key(KeyCode::Enter);
    h.settle();
    h
}
