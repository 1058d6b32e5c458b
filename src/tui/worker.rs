//! The background thread that plans and runs the conversation, so that drawing and keys
//! never wait for the planner. Commands arrive over a channel ([`WorkerCmd`]); results,
//! progress and chat text go back as [`WorkerMsg`]s through a [`MsgSink`].
//!
//! The conversation is the shared [`ChatDriver`] (the same as `whereto chat`), reached
//! through the small [`ConversationPort`] trait so tests can put something else behind
//! it. (Not to be confused with [`crate::llm::ChatBackend`], a language model's chat
//! completion API.)

use super::log;
use super::model::{PlanView, Saved, WorkerMsg, default_save_name, save_paths};
use super::text::sanitize_text;
use crate::chat::ChatDriver;
pub use crate::chat::ChatOutput;
use crate::dialogue::IntentModel;
use crate::planner::Progress;
use crate::session::{PlanOutcome, Session};
use crate::store::Store;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{self, Sender};

/// Where planner progress goes.
pub type ProgressSink = Box<dyn FnMut(Progress) + Send>;

/// Where the worker's messages go (the loop's event channel).
pub type MsgSink = Arc<dyn Fn(WorkerMsg) + Send + Sync>;

/// The port through which the plan worker drives a conversation about a plan: it owns
/// the session, carries out the conversation's effects (replan, persist, ask a language
/// model) and reports what happened. [`ChatDriver`] is the one implementation `whereto
/// tui` uses.
pub trait ConversationPort: Send {
    /// The greeting and the first plan.
    fn start(&mut self) -> Vec<ChatOutput>;
    /// One line the person typed.
    fn send(&mut self, line: &str) -> Vec<ChatOutput>;
    /// The session as it is now (weights, facts, scene).
    fn session(&self) -> &Session;
    /// The current plan, once there is one.
    fn outcome(&self) -> Option<&PlanOutcome>;
}

impl ConversationPort for ChatDriver {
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

/// How the worker makes the conversation for a session.
pub type ConversationFactory = Box<
    dyn Fn(Session, &Path, ProgressSink) -> Result<Box<dyn ConversationPort>, String>
        + Send
        + 'static,
>;

/// The conversation for `session`: the shared [`ChatDriver`], storing every change of a
/// stored person in `store`, understanding the person with `intents` (a language model)
/// or, without one, the built-in rules; planner progress goes to `progress`.
pub fn conversation(
    session: Session,
    store: Option<Store>,
    intents: Option<Box<dyn IntentModel>>,
    embedder: Option<crate::chat::SharedVectors>,
    progress: ProgressSink,
) -> Result<Box<dyn ConversationPort>, String> {
    let mut driver = ChatDriver::new(session, store, intents).map_err(|e| e.to_string())?;
    if let Some(e) = embedder {
        driver = driver.with_embedder(e);
    }
    driver.set_progress(Some(progress));
    Ok(Box::new(driver))
}

/// The conversation `whereto tui` uses without a language model: the database at `db`
/// holds a stored person's changes.
pub fn default_conversation(
    session: Session,
    db: &Path,
    progress: ProgressSink,
) -> Result<Box<dyn ConversationPort>, String> {
    let store = match &session.user {
        Some(_) => Some(Store::open(db).map_err(|e| e.to_string())?),
        None => None,
    };
    conversation(session, store, None, None, progress)
}

/// Commands for the worker.
#[derive(Debug)]
pub enum WorkerCmd {
    /// A new session: make its conversation and the first plan.
    Start(Box<Session>),
    Chat(String),
    /// Write the current plan as `plan --json` and its picture as `plan --svg` (to this
    /// file, or a fresh name).
    Save(Option<PathBuf>),
}

/// Handle of the worker thread.
pub struct Worker {
    tx: Sender<WorkerCmd>,
}

struct CrashGuard<'a>(&'a MsgSink);

impl Drop for CrashGuard<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            (self.0)(WorkerMsg::Crashed(
                "a panic in the planning thread (see the log)".into(),
            ));
        }
    }
}

/// The conversation of the current session, and the last plan's moves (for pictures).
struct Current {
    port: Box<dyn ConversationPort>,
    /// The arrangement of the last plan reported.
    last: Option<Vec<usize>>,
    /// The arrangement before it, and what moved.
    moves: Option<(Vec<usize>, Vec<usize>)>,
}

impl Worker {
    /// Start the thread; everything it reports goes to `send`.
    pub fn spawn(
        send: MsgSink,
        factory: ConversationFactory,
        db: PathBuf,
        save_dir: PathBuf,
    ) -> Worker {
        let (tx, rx) = mpsc::channel::<WorkerCmd>();
        std::thread::Builder::new()
            .name("whereto-planner".into())
            .spawn(move || {
                let _guard = CrashGuard(&send);
                let mut current: Option<Current> = None;
                for cmd in rx {
                    match cmd {
                        WorkerCmd::Start(session) => match factory(*session, &db, {
                            let send = send.clone();
                            Box::new(move |p| send(WorkerMsg::Progress(p)))
                        }) {
                            Ok(port) => {
                                let mut c = Current {
                                    port,
                                    last: None,
                                    moves: None,
                                };
                                let outs = c.port.start();
                                forward(&mut c, outs, &send);
                                current = Some(c);
                            }
                            Err(e) => send(WorkerMsg::Failed(e)),
                        },
                        WorkerCmd::Chat(line) => match current.as_mut() {
                            Some(c) => {
                                let outs = c.port.send(&line);
                                forward(c, outs, &send);
                            }
                            None => send(WorkerMsg::Failed(
                                "there is no plan to talk about yet".into(),
                            )),
                        },
                        WorkerCmd::Save(path) => match current.as_ref() {
                            Some(c) => match save(c, path, &save_dir) {
                                Ok(saved) => send(WorkerMsg::Saved(saved)),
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

fn forward(c: &mut Current, outs: Vec<ChatOutput>, send: &MsgSink) {
    for o in outs {
        match o {
            ChatOutput::Text(s) => send(WorkerMsg::Text(sanitize_text(&s, true))),
            ChatOutput::Planned {
                outcome,
                moved,
                weights_before,
                weights_after,
            } => {
                let before = (weights_before != weights_after || !moved.is_empty())
                    .then_some(weights_before);
                let previous = c.last.take();
                let view = PlanView::new(
                    c.port.session(),
                    &outcome,
                    moved.clone(),
                    before,
                    previous.as_deref(),
                );
                c.moves = previous.map(|p| (p, moved));
                c.last = Some(outcome.plan.arrangement.clone());
                send(WorkerMsg::Planned(Box::new(view)));
            }
            ChatOutput::Quit => send(WorkerMsg::Quit),
        }
    }
}

fn save(c: &Current, path: Option<PathBuf>, dir: &Path) -> Result<Saved, String> {
    let outcome = c.port.outcome().ok_or("there is no plan to save yet")?;
    let session = c.port.session();
    let path = path.unwrap_or_else(|| dir.join(default_save_name(&session.scene().id)));
    let to = save_paths(&path);
    let json = crate::report::plan_json(session, outcome);
    let text = serde_json::to_string_pretty(&json).map_err(|e| e.to_string())? + "\n";
    let moves = c
        .moves
        .as_ref()
        .map(|(previous, moved)| crate::svg::Moves { previous, moved });
    let svg = crate::svg::plan_svg(session, outcome, moves);
    for (p, bytes) in [(&to.json, text.as_bytes()), (&to.svg, svg.as_bytes())] {
        crate::output::write_file(p, bytes).map_err(|e| e.to_string())?;
    }
    log::line(&format!(
        "saved the plan to {} and {}",
        to.json.display(),
        to.svg.display()
    ));
    Ok(to)
}
