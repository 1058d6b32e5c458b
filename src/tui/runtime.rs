//! The runtime: carries out the app's [`AppCommand`]s (the store on this thread,
//! planning and the conversation on the [`super::worker`] thread) and runs the
//! loop — draw, wait for an event, update — generic over the ratatui [`Backend`] so tests
//! draw into a `TestBackend` and feed keys through the same channel the terminal uses.

use super::app::{App, AppCommand};
use super::asker::{Asker, Asking, demo_of_placements};
use super::log;
use super::model::WorkerMsg;
use super::screens::show_me::DemoRoom;
use super::text::sanitize_line;
use super::ui;
use super::worker::{self, ConversationFactory, MsgSink, WorkerCmd};
use crate::session::Whose;
use crate::session::{PlannerConfig, Session};
use crate::store::Store;
use crossterm::event::KeyEvent;
use ratatui::Terminal;
use ratatui::backend::Backend;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender};
use std::time::Duration;

pub use super::asker::DEMO_SOURCE;

/// Errors of the terminal interface.
#[derive(Debug, thiserror::Error)]
pub enum TuiError {
    #[error("drawing to the terminal failed: {0}")]
    Draw(String),
    #[error("terminal: {0}")]
    Io(#[from] std::io::Error),
    #[error(transparent)]
    Store(#[from] crate::store::StoreError),
    #[error("the planning thread stopped unexpectedly: {0}")]
    Worker(String),
}

/// Everything the loop reacts to, from one channel: keys and resizes from the terminal's
/// input thread (or a test), and messages from the worker thread.
#[derive(Debug)]
pub enum LoopEvent {
    Key(KeyEvent),
    Resize(u16, u16),
    Worker(WorkerMsg),
}

/// `tui --scene S --demo FILE…`: demonstrations read from files for one room. Every
/// plan of that room learns from them, after the person's stored demonstrations (as
/// `plan --user U --scene S --demo FILE` does), and "Show me" starts each object's choice
/// where they put it; nothing is stored until the person stores what they showed, which
/// then stands in for the files.
#[derive(Debug, Clone)]
pub struct DemoFiles {
    /// The scene as given (`--scene`).
    pub scene: String,
    pub demos: Vec<crate::learn::Demonstration>,
}

/// The order "Show me" asks about the room's objects in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShowMeOrder {
    /// What whereto is least sure of first, those most like the rest first, as
    /// `whereto demo next` lists them (from the stored demonstrations and `--demo`
    /// files, ranked again after every answer); then what they already show.
    #[default]
    Asked,
    /// The room's own order.
    Room,
}

/// What "Show me" says about its order when it asks in [`ShowMeOrder::Asked`]'s.
pub const ASKED_ORDER_NOTE: &str = "What whereto is least sure of comes first (as `whereto demo next` lists it): f finishes early.";

/// Settings of a [`Runtime`].
pub struct RuntimeOptions {
    /// The database file.
    pub db: PathBuf,
    /// Planner settings for every plan of this run.
    pub config: PlannerConfig,
    /// Where `s` saves plans (the file name is chosen there).
    pub save_dir: PathBuf,
    /// Makes the conversation for a session ([`worker::default_conversation`]).
    pub conversation: ConversationFactory,
    /// `--demo` files for the `--scene` room.
    pub demo_files: Option<DemoFiles>,
    /// The order "Show me" asks in.
    pub show_me_order: ShowMeOrder,
}

impl RuntimeOptions {
    pub fn new(db: PathBuf) -> RuntimeOptions {
        RuntimeOptions {
            db,
            config: PlannerConfig::default(),
            save_dir: PathBuf::from("."),
            conversation: Box::new(worker::default_conversation),
            demo_files: None,
            show_me_order: ShowMeOrder::default(),
        }
    }
}

/// Carries out [`AppCommand`]s: store access here, planning on the worker thread.
pub struct Runtime {
    store: Store,
    db: PathBuf,
    config: PlannerConfig,
    worker: worker::Worker,
    /// The `--demo` files, until the person stores a demonstration of their room.
    demo_files: Option<DemoFiles>,
    show_me_order: ShowMeOrder,
    /// Ranks what "Show me" asks next, on its own thread.
    asker: Asker,
}

impl Runtime {
    /// Open the store and start the worker; worker messages arrive on `events`.
    pub fn new(opts: RuntimeOptions, events: Sender<LoopEvent>) -> Result<Runtime, TuiError> {
        let store = Store::open(&opts.db)?;
        let send: MsgSink = Arc::new(move |m| {
            let _ = events.send(LoopEvent::Worker(m));
        });
        let asker = Asker::spawn(opts.db.clone(), send.clone());
        let worker = worker::Worker::spawn(send, opts.conversation, opts.db.clone(), opts.save_dir);
        Ok(Runtime {
            store,
            db: opts.db,
            config: opts.config,
            worker,
            demo_files: opts.demo_files,
            show_me_order: opts.show_me_order,
            asker,
        })
    }

    /// The people in the store, for the first screen.
    pub fn users(&self) -> Result<Vec<String>, TuiError> {
        Ok(self.store.users()?)
    }

    /// Carry out commands, reporting results to `app` (which may produce more).
    pub fn execute(&mut self, app: &mut App, cmds: Vec<AppCommand>) {
        let mut queue = std::collections::VecDeque::from(cmds);
        while let Some(cmd) = queue.pop_front() {
            log::line(&format!("command: {}", cmd.describe()));
            let for_worker = matches!(
                cmd,
                AppCommand::Plan { .. } | AppCommand::Chat(_) | AppCommand::Save(_)
            );
            let more = match self.execute_one(app, cmd) {
                Ok(more) => more,
                Err(e) => {
                    log::line(&format!("error: {e}"));
                    if for_worker {
                        // It never reached the worker: finish it here.
                        app.on_worker(WorkerMsg::Failed(e));
                        app.on_worker(WorkerMsg::Done);
                    } else {
                        app.on_error(&e);
                    }
                    Vec::new()
                }
            };
            queue.extend(more);
        }
    }

    fn execute_one(&mut self, app: &mut App, cmd: AppCommand) -> Result<Vec<AppCommand>, String> {
        match cmd {
            AppCommand::OpenUser(name) => {
                let name = crate::store::validate_user_name(&name)
                    .map_err(|why| format!("that name {why}"))?;
                self.store.ensure_user(&name).map_err(|e| e.to_string())?;
                let st = self.store.state(&name, None).map_err(|e| e.to_string())?;
                Ok(app.on_user_loaded(&name, *st.own_answers(), st.weights))
            }
            AppCommand::RecordAnswer { user, item, value } => {
                let ev = crate::store::NewEvent::new(
                    crate::store::Change::Answer { item, value },
                    crate::store::Source::Questionnaire,
                )
                .scoped(None);
                self.store.record(&user, ev).map_err(|e| e.to_string())?;
                let st = self.store.state(&user, None).map_err(|e| e.to_string())?;
                app.on_answer_saved(st.weights);
                Ok(Vec::new())
            }
            AppCommand::Plan { user, scene } => {
                let session = self.session_for(user.as_deref(), &scene)?;
                self.worker.send(WorkerCmd::Start(Box::new(session)))?;
                Ok(Vec::new())
            }
            AppCommand::Chat(line) => {
                self.worker.send(WorkerCmd::Chat(line))?;
                Ok(Vec::new())
            }
            AppCommand::Save(path) => {
                self.worker.send(WorkerCmd::Save(path))?;
                Ok(Vec::new())
            }
            AppCommand::OpenShowMe { user, scene } => {
                app.on_show_me(self.demo_room(&user, &scene)?);
                Ok(Vec::new())
            }
            AppCommand::SkipToRoom { user, scene } => {
                let id = crate::scenes::load_scene(&scene)
                    .map_err(|e| e.to_string())?
                    .id;
                let stored = self
                    .store
                    .demos(&user, Some(&id))
                    .map_err(|e| e.to_string())?;
                let shown = !stored.is_empty() || self.files_for(&scene).is_some();
                Ok(app.on_skipped(scene, shown))
            }
            AppCommand::AskNext {
                scene,
                placements,
                serial,
                ..
            } => {
                self.asker.next(serial, &scene, placements)?;
                Ok(Vec::new())
            }
            AppCommand::StoreDemo {
                user,
                scene,
                placements,
            } => {
                let (id, n) = self.store_demo(&user, &scene, &placements)?;
                self.asker.close();
                log::line(&format!("stored demonstration #{id} of {scene} for {user}"));
                if self.files_for(&scene).is_some() {
                    // "Show me" started from the files: what the person stored is theirs.
                    self.demo_files = None;
                    log::line("the --demo files are set aside for the stored demonstration");
                }
                Ok(app.on_demo_stored(id, scene, n))
            }
        }
    }

    /// The room for "Show me": its objects and receptacles, and where the person's
    /// stored demonstrations of it (then the `--demo` files) put things (a stored one
    /// that no longer fits is left out, and the person told). Asking in `demo next`'s
    /// order, the session it asks with goes to the [`Asker`] for the answers.
    fn demo_room(&mut self, user: &str, scene_arg: &str) -> Result<DemoRoom, String> {
        let scene = crate::scenes::load_scene(scene_arg).map_err(|e| e.to_string())?;
        let state = self
            .store
            .state(user, Some(&scene.id))
            .map_err(|e| e.to_string())?;
        let (mut demos, notices) =
            crate::session::stored_demonstrations(&scene, &state.demonstrations);
        if let Some(files) = self.files_for(scene_arg) {
            demos.extend(files.iter().cloned());
        }
        let before = crate::learn::Demonstration::merge(&demos).receptacle_of(scene.n_objects());
        let mut room = DemoRoom::new(scene_arg, &scene, before);
        room.notices = notices.iter().map(|n| sanitize_line(n)).collect();
        self.asker.close();
        if self.show_me_order == ShowMeOrder::Asked {
            let mut session = Session::new(scene, crate::constructs::Weights::uniform());
            session.demonstrations = demos.clone();
            let order: Vec<usize> = session
                .questions(Some(&self.store))
                .iter()
                .map(|q| q.object)
                .collect();
            room = room.in_order(&order, ASKED_ORDER_NOTE);
            self.asker.open(Asking {
                scene_arg: scene_arg.to_string(),
                session,
                before: demos,
            });
        }
        Ok(room)
    }

    /// Store what the person showed as a demonstration of the scene (read against the
    /// scene as it is now, as a file would be): its id and how many placements.
    fn store_demo(
        &self,
        user: &str,
        scene_arg: &str,
        placements: &[(String, String)],
    ) -> Result<(i64, usize), String> {
        let scene = crate::scenes::load_scene(scene_arg).map_err(|e| e.to_string())?;
        let demo = demo_of_placements(&scene, placements)?;
        let id = self
            .store
            .add_demo(
                user,
                &scene,
                &demo,
                crate::store::Source::Manual,
                Some(DEMO_SOURCE),
            )
            .map_err(|e| e.to_string())?;
        Ok((id, demo.placements.len()))
    }

    /// The `--demo` files' demonstrations when `scene_arg` is their room.
    fn files_for(&self, scene_arg: &str) -> Option<&[crate::learn::Demonstration]> {
        self.demo_files
            .as_ref()
            .filter(|f| f.scene == scene_arg)
            .map(|f| f.demos.as_slice())
    }

    /// The session for a stored person (their weights for the scene, usage, pins and
    /// bans), built as `whereto plan --user` builds it ([`Session::open_unlearned`]),
    /// then learning once from their stored demonstrations and the room's `--demo` files;
    /// balanced weights for nobody in particular (or, with the files, the weights they
    /// imply).
    fn session_for(&self, user: Option<&str>, scene_arg: &str) -> Result<Session, String> {
        let files = self.files_for(scene_arg);
        let whose = match (user, files) {
            (Some(user), _) => Whose::User(user.to_string()),
            (None, Some(_)) => Whose::Default,
            (None, None) => Whose::Weights(crate::constructs::Weights::uniform()),
        };
        let mut session = Session::open_unlearned(scene_arg, whose, Some(&self.store))
            .map_err(|e| format!("{e:#}"))?;
        if let Some(files) = files {
            session.demonstrations.extend(files.iter().cloned());
        }
        if !session.demonstrations.is_empty() {
            session.learn(Some(&self.store));
        }
        if session.require_weights().is_err() {
            // The store's words name CLI commands: say what to do here instead.
            return Err(format!(
                "{} has no weights yet: answer the questionnaire, or show me how you arrange the {} (d on the room screen) and I will learn them from that",
                user.unwrap_or("this person"),
                session.priors_scene().name
            ));
        }
        session.config = self.config;
        Ok(session)
    }

    /// The database file.
    pub fn db(&self) -> &Path {
        &self.db
    }

    /// React to one loop event (what [`run`] does per event; tests call it directly).
    pub fn handle(&mut self, app: &mut App, ev: LoopEvent) {
        let cmds = match ev {
            LoopEvent::Key(k) => app.on_key(k),
            LoopEvent::Resize(..) => Vec::new(),
            LoopEvent::Worker(m) => app.on_worker(m),
        };
        self.execute(app, cmds);
    }
}

/// How long the loop waits for "Show me"'s next object before drawing "choosing…".
const RANKING_GRACE: Duration = Duration::from_millis(80);

/// The loop: draw, wait for an event (keys, resizes, worker messages), update, until the
/// app quits. Generic over the backend so tests can use ratatui's `TestBackend`.
pub fn run<B: Backend>(
    terminal: &mut Terminal<B>,
    app: &mut App,
    runtime: &mut Runtime,
    events: &Receiver<LoopEvent>,
) -> Result<(), TuiError> {
    let cmds = app.start();
    runtime.execute(app, cmds);
    loop {
        terminal
            .draw(|f| ui::draw(f, app))
            .map_err(|e| TuiError::Draw(e.to_string()))?;
        if app.quit {
            return Ok(());
        }
        if let Some(why) = app.fatal.take() {
            return Err(TuiError::Worker(why));
        }
        // A timeout redraws (the elapsed time of a running plan keeps moving).
        let ev = match events.recv_timeout(Duration::from_millis(250)) {
            Ok(ev) => ev,
            Err(RecvTimeoutError::Timeout) => continue,
            Err(RecvTimeoutError::Disconnected) => return Ok(()),
        };
        runtime.handle(app, ev);
        // Take whatever else is already queued before drawing again. After an answer in
        // "Show me", give the ranking of what comes next a moment to arrive first, so
        // that in a room of a few dozen things the next object simply appears; in a
        // whole home the screen says it is choosing, and Esc, ← and f still work.
        let mut grace = app.ranking();
        while !app.quit {
            let next = if std::mem::take(&mut grace) {
                events.recv_timeout(RANKING_GRACE).ok()
            } else {
                events.try_recv().ok()
            };
            match next {
                Some(ev) => runtime.handle(app, ev),
                None => break,
            }
        }
    }
}
