//! The thread that ranks what "Show me" asks next, so that the keys and the drawing never
//! wait for the learning: after each answer it learns again from the demonstrations
//! read when "Show me" opened plus the answers so far, and ranks the objects still to
//! come as `whereto demo next` does ([`Session::questions`]). At whole-home scale that
//! takes a good part of a second per answer (`cargo bench --bench planner --
//! learn-n1000`: `personalize` and `ask-next`).
//!
//! It owns the session it asks with ([`Asking`], handed over when "Show me" opens, so the
//! room's similarity is computed once) and its own connection to the store (the
//! embeddings' cache). Answers that come faster than it ranks are not queued up: it ranks
//! for the latest. Each ranking goes back as a [`WorkerMsg::AskOrder`] with the serial of
//! the request it answers.

use super::model::WorkerMsg;
use super::worker::MsgSink;
use crate::session::Session;
use crate::store::Store;
use std::path::PathBuf;
use std::sync::mpsc::{self, Receiver, Sender};

/// How a demonstration made in "Show me" is named (its `words` in the store).
pub const DEMO_SOURCE: &str = "shown in the TUI";

/// The session "Show me" asks with, for the room `scene_arg`, and the demonstrations
/// stored before it opened (then the `--demo` files).
pub struct Asking {
    pub scene_arg: String,
    pub session: Session,
    pub before: Vec<crate::learn::Demonstration>,
}

enum AskCmd {
    Open(Box<Asking>),
    Next {
        serial: u64,
        scene_arg: String,
        placements: Vec<(String, String)>,
    },
    Close,
}

/// The handle of the ranking thread; dropping it ends the thread.
pub struct Asker {
    tx: Option<Sender<AskCmd>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Asker {
    /// Start the thread; its rankings go to `send`; it reads the store at `db`.
    pub fn spawn(db: PathBuf, send: MsgSink) -> Asker {
        let (tx, rx) = mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("whereto-asker".into())
            .spawn(move || run(&rx, &db, &send))
            .ok();
        Asker {
            tx: thread.is_some().then_some(tx),
            thread,
        }
    }

    /// "Show me" opened in `demo next`'s order: ask with this session from now on.
    pub fn open(&self, asking: Asking) {
        self.send(AskCmd::Open(Box::new(asking)));
    }

    /// "Show me" closed (or asks in the room's order): forget the session.
    pub fn close(&self) {
        self.send(AskCmd::Close);
    }

    /// Rank what is still to come once the person showed `placements`; the answer comes
    /// back as [`WorkerMsg::AskOrder`] with `serial`. An error when the thread is gone.
    pub fn next(
        &self,
        serial: u64,
        scene_arg: &str,
        placements: Vec<(String, String)>,
    ) -> Result<(), String> {
        let cmd = AskCmd::Next {
            serial,
            scene_arg: scene_arg.to_string(),
            placements,
        };
        match &self.tx {
            Some(tx) if tx.send(cmd).is_ok() => Ok(()),
            _ => Err("the thread that chooses what to ask next has stopped".into()),
        }
    }

    fn send(&self, cmd: AskCmd) {
        if let Some(tx) = &self.tx {
            let _ = tx.send(cmd);
        }
    }
}

impl Drop for Asker {
    fn drop(&mut self) {
        self.tx = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn run(rx: &Receiver<AskCmd>, db: &std::path::Path, send: &MsgSink) {
    // Without the store, rankings go on without the embeddings' cache.
    let store = Store::open(db).ok();
    let mut asking: Option<Asking> = None;
    while let Ok(first) = rx.recv() {
        // What arrived meanwhile: only the latest request after the latest open counts.
        let mut next = None;
        for cmd in std::iter::once(first).chain(rx.try_iter()) {
            match cmd {
                AskCmd::Open(a) => {
                    asking = Some(*a);
                    next = None;
                }
                AskCmd::Close => {
                    asking = None;
                    next = None;
                }
                AskCmd::Next {
                    serial,
                    scene_arg,
                    placements,
                } => next = Some((serial, scene_arg, placements)),
            }
        }
        let Some((serial, scene_arg, placements)) = next else {
            continue;
        };
        let order = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            rank(asking.as_mut(), &scene_arg, &placements, store.as_ref())
        }))
        .unwrap_or_else(|_| Err("choosing what to ask next failed".into()));
        send(WorkerMsg::AskOrder {
            serial,
            scene: scene_arg,
            order,
        });
    }
}

/// The order of the objects still to come (object ids, first to ask first) once the
/// person showed `placements`: learned from the demonstrations read when "Show me"
/// opened, then what was shown so far. No session for that room: no order.
fn rank(
    asking: Option<&mut Asking>,
    scene_arg: &str,
    placements: &[(String, String)],
    store: Option<&Store>,
) -> Result<Vec<String>, String> {
    let Some(asking) = asking.filter(|a| a.scene_arg == scene_arg) else {
        return Ok(Vec::new());
    };
    let mut demos = asking.before.clone();
    if !placements.is_empty() {
        demos.push(demo_of_placements(
            asking.session.priors_scene(),
            placements,
        )?);
    }
    asking.session.demonstrations = demos;
    let questions = asking.session.questions(store);
    let objects = &asking.session.priors_scene().objects;
    Ok(questions
        .iter()
        .filter_map(|q| objects.get(q.object).map(|o| o.id.clone()))
        .collect())
}

/// What the person showed in "Show me" (object id, receptacle id pairs) as a
/// demonstration of `scene`, read as a file would be.
pub fn demo_of_placements(
    scene: &crate::scene::Scene,
    placements: &[(String, String)],
) -> Result<crate::learn::Demonstration, String> {
    let list: Vec<serde_json::Value> = placements
        .iter()
        .map(|(o, r)| serde_json::json!({"object": o, "receptacle": r}))
        .collect();
    let text = serde_json::json!({"scene": scene.id, "placements": list}).to_string();
    crate::learn::Demonstration::parse(&text, scene, DEMO_SOURCE)
        .map_err(|e| format!("the room changed while you showed it: {e}"))
}
