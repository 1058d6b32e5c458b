//! The background thread that plans and runs the conversation, so that drawing and keys
//! never wait for the planner. Commands arrive over a channel ([`WorkerCmd`]); results,
//! progress and chat text go back as [`WorkerMsg`]s on the loop's event channel.
//!
//! The conversation is the shared [`ChatDriver`] (the same as `whereto chat`), reached
//! through the small [`ChatBackend`] trait so tests can put something else behind it.

use super::{LoopEvent, log, sanitize_line, sanitize_text};
use crate::chat::ChatDriver;
pub use crate::chat::ChatOutput;
use crate::constructs::Weights;
use crate::explain::{self, Explanation};
use crate::planner::Progress;
use crate::session::{PlanOutcome, Session};
use crate::store::Store;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Sender};

/// Where planner progress goes.
pub type ProgressSink = Box<dyn FnMut(Progress) + Send>;

/// What the plan view needs of a conversation driver: it owns the session, executes the
/// conversation's effects (replan, persist, ask a language model) and reports what
/// happened. [`ChatDriver`] is the one implementation `whereto tui` uses.
pub trait ChatBackend: Send {
    /// The greeting and the first plan.
    fn start(&mut self) -> Vec<ChatOutput>;
    /// One line the person typed.
    fn send(&mut self, line: &str) -> Vec<ChatOutput>;
    /// The session as it is now (weights, facts, scene).
    fn session(&self) -> &Session;
    /// The current plan, once there is one.
    fn outcome(&self) -> Option<&PlanOutcome>;
}

impl ChatBackend for ChatDriver {
    fn start(&mut self) -> Vec<ChatOutput> {
        ChatDriver::start(self)
    }
    fn send(&mut self, line: &str) -> Vec<ChatOutput> {
        self.handle_line(line)
    }
    fn session(&self) -> &Session {
        ChatDriver::session(self)
    }
    fn outcome(&self) -> Option<&PlanOutcome> {
        ChatDriver::outcome(self)
    }
}

/// The back-end `whereto tui` uses: the shared [`ChatDriver`], storing every change of a
/// stored person in the database at `db` (no language model: the built-in rules).
pub fn default_backend(
    session: Session,
    db: &Path,
    progress: ProgressSink,
) -> Result<Box<dyn ChatBackend>, String> {
    let store = match &session.user {
        Some(_) => Some(Store::open(db).map_err(|e| e.to_string())?),
        None => None,
    };
    let mut driver = ChatDriver::new(session, store, None).map_err(|e| e.to_string())?;
    driver.set_progress(Some(progress));
    Ok(Box::new(driver))
}

/// A plan as the plan view shows it: names already sanitized, explanations computed.
#[derive(Debug, Clone)]
pub struct PlanView {
    pub scene_id: String,
    pub scene_name: String,
    pub user: Option<String>,
    pub weights: Weights,
    /// The weights before the change that led to this plan (None for the first plan).
    pub weights_before: Option<Weights>,
    pub objects: Vec<String>,
    pub receptacles: Vec<String>,
    /// Receptacle centres (x, y) in the room frame (mean of the surface centres).
    pub receptacle_xy: Vec<(f64, f64)>,
    /// Receptacle of each object.
    pub placement: Vec<usize>,
    pub pinned: Vec<bool>,
    pub moved: Vec<usize>,
    pub explanations: Vec<Explanation>,
    pub scores: [f64; 4],
    pub reward: f64,
    pub notices: Vec<String>,
    pub planner: String,
}

impl PlanView {
    pub fn new(
        session: &Session,
        outcome: &PlanOutcome,
        moved: Vec<usize>,
        weights_before: Option<Weights>,
    ) -> PlanView {
        let scene = session.scene();
        let arrangement = &outcome.plan.arrangement;
        let placement: Vec<usize> = arrangement
            .iter()
            .map(|&s| scene.slots.get(s).map_or(0, |sl| sl.receptacle))
            .collect();
        let explanations = match explain::check_arrangement(scene, arrangement) {
            Ok(()) => explain::explain_all(
                scene,
                &session.weights(),
                arrangement,
                session.constraints(),
            )
            .into_iter()
            .map(|mut e| {
                e.text = sanitize_text(&e.text, true);
                e.evidence = sanitize_line(&e.evidence);
                e
            })
            .collect(),
            Err(_) => Vec::new(),
        };
        let receptacle_xy = scene
            .receptacles
            .iter()
            .map(|r| {
                let n = r.surfaces.len().max(1) as f64;
                let x = r.surfaces.iter().map(|s| s.center.x).sum::<f64>() / n;
                let y = r.surfaces.iter().map(|s| s.center.y).sum::<f64>() / n;
                (x, y)
            })
            .collect();
        let st = &outcome.plan.stats;
        PlanView {
            scene_id: sanitize_line(&scene.id),
            scene_name: sanitize_line(&scene.name),
            user: session.user.as_deref().map(sanitize_line),
            weights: session.weights(),
            weights_before,
            objects: scene
                .objects
                .iter()
                .map(|o| sanitize_line(&o.name))
                .collect(),
            receptacles: scene
                .receptacles
                .iter()
                .map(|r| sanitize_line(&r.name))
                .collect(),
            receptacle_xy,
            pinned: (0..scene.n_objects())
                .map(|i| session.constraints().pinned(i).is_some())
                .collect(),
            placement,
            moved,
            explanations,
            scores: outcome.plan.scores.0,
            reward: outcome.plan.reward,
            notices: session.notices.iter().map(|n| sanitize_line(n)).collect(),
            planner: format!("{}, {} iterations", st.planner.name(), st.iterations),
        }
    }
}

/// Commands for the worker.
#[derive(Debug)]
pub enum WorkerCmd {
    /// A new session: make its conversation and the first plan.
    Start(Box<Session>),
    Chat(String),
    /// Write the current plan as `plan --json` (to this file, or a fresh name).
    Save(Option<PathBuf>),
}

/// What the worker reports.
#[derive(Debug, Clone)]
pub enum WorkerMsg {
    Progress(Progress),
    Planned(Box<PlanView>),
    /// Conversation text (sanitized).
    Text(String),
    Saved(PathBuf),
    /// A command failed (the message says why).
    Failed(String),
    /// The conversation asked to end.
    Quit,
    /// One command is finished.
    Done,
    /// The worker thread panicked.
    Crashed(String),
}

/// Handle of the worker thread.
pub struct Worker {
    tx: Sender<WorkerCmd>,
}

struct CrashGuard(Sender<LoopEvent>);

impl Drop for CrashGuard {
    fn drop(&mut self) {
        if std::thread::panicking() {
            let _ = self.0.send(LoopEvent::Worker(WorkerMsg::Crashed(
                "a panic in the planning thread (see the log)".into(),
            )));
        }
    }
}

impl Worker {
    /// Start the thread.
    pub fn spawn(
        events: Sender<LoopEvent>,
        factory: super::BackendFactory,
        db: PathBuf,
        save_dir: PathBuf,
    ) -> Worker {
        let (tx, rx) = mpsc::channel::<WorkerCmd>();
        std::thread::Builder::new()
            .name("whereto-planner".into())
            .spawn(move || {
                let _guard = CrashGuard(events.clone());
                let mut backend: Option<Box<dyn ChatBackend>> = None;
                let send = |m: WorkerMsg| {
                    let _ = events.send(LoopEvent::Worker(m));
                };
                for cmd in rx {
                    match cmd {
                        WorkerCmd::Start(session) => {
                            let sink = events.clone();
                            let progress: ProgressSink = Box::new(move |p| {
                                let _ = sink.send(LoopEvent::Worker(WorkerMsg::Progress(p)));
                            });
                            match factory(*session, &db, progress) {
                                Ok(mut b) => {
                                    let outs = b.start();
                                    forward(&*b, outs, &send);
                                    backend = Some(b);
                                }
                                Err(e) => send(WorkerMsg::Failed(e)),
                            }
                        }
                        WorkerCmd::Chat(line) => match backend.as_mut() {
                            Some(b) => {
                                let outs = b.send(&line);
                                forward(&**b, outs, &send);
                            }
                            None => send(WorkerMsg::Failed(
                                "there is no plan to talk about yet".into(),
                            )),
                        },
                        WorkerCmd::Save(path) => match backend.as_deref() {
                            Some(b) => match save(b, path, &save_dir) {
                                Ok(p) => send(WorkerMsg::Saved(p)),
                                Err(e) => send(WorkerMsg::Failed(e)),
                            },
                            None => send(WorkerMsg::Failed("there is no plan to save yet".into())),
                        },
                    }
                    send(WorkerMsg::Done);
                }
            })
            .map(|_| ())
            .unwrap_or_else(|e| log::line(&format!("could not start the planning thread: {e}")));
        Worker { tx }
    }

    pub fn send(&self, cmd: WorkerCmd) -> Result<(), String> {
        self.tx
            .send(cmd)
            .map_err(|_| "the planning thread has stopped".to_string())
    }
}

fn forward(b: &dyn ChatBackend, outs: Vec<ChatOutput>, send: &dyn Fn(WorkerMsg)) {
    for o in outs {
        match o {
            ChatOutput::Text(s) => send(WorkerMsg::Text(sanitize_text(&s, true))),
            ChatOutput::Planned {
                outcome,
                moved,
                weights_before,
                weights_after,
            } => {
                let session = b.session();
                let before = (weights_before != weights_after || !moved.is_empty())
                    .then_some(weights_before);
                send(WorkerMsg::Planned(Box::new(PlanView::new(
                    session, &outcome, moved, before,
                ))));
            }
            ChatOutput::Quit => send(WorkerMsg::Quit),
        }
    }
}

/// The default file name for a saved plan: `whereto-plan-<scene>-<timestamp>.json`.
pub fn default_save_name(scene_id: &str) -> String {
    let stamp: String = crate::store::now_rfc3339()
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .collect();
    let scene: String = scene_id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("whereto-plan-{scene}-{stamp}.json")
}

fn save(b: &dyn ChatBackend, path: Option<PathBuf>, dir: &Path) -> Result<PathBuf, String> {
    let outcome = b.outcome().ok_or("there is no plan to save yet")?;
    let session = b.session();
    let path = path.unwrap_or_else(|| dir.join(default_save_name(&session.scene().id)));
    let json = crate::report::plan_json(session, outcome);
    let text = serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?;
    std::fs::write(&path, text + "\n").map_err(|e| format!("writing {}: {e}", path.display()))?;
    log::line(&format!("saved the plan to {}", path.display()));
    Ok(path)
}
