//! The conversation driver: runs the pure [`Conversation`] state machine against the
//! real shells — the [`Session`] (planning), the [`Store`] (persistence, with the
//! person's words) and an optional LLM for intents. `whereto chat` and the TUI both
//! drive this one type, so every conversational feature exists once.
//!
//! The store is the source of truth across processes: a chat starts from the stored
//! weights and facts, every change is recorded as an event the moment it is made, and
//! "undo" walks back the person's latest stored change (any kind), after which the
//! conversation is rebuilt from the store.

use crate::constructs::Weights;
use crate::dialogue::{self, Conversation, Effect, Event, Intent};
use crate::questionnaire::weights_from_answers;
use crate::scene::Scene;
use crate::session::{PlanOutcome, Session};
use crate::store::{Change as StoreChange, NewEvent, Source, Store};
use std::collections::{BTreeMap, VecDeque};
use std::sync::Arc;

/// Something that turns an utterance into an intent JSON (an LLM, a recording, a mock).
pub trait IntentModel: Send {
    /// The model's JSON for the utterance, or a one-line error.
    fn intent(&mut self, scene: &Scene, utterance: &str) -> Result<serde_json::Value, String>;
}

/// What the driver hands back to its front-end.
#[derive(Debug, Clone)]
pub enum ChatOutput {
    Text(String),
    /// A replan finished: the new outcome, the objects whose receptacle changed, and the
    /// weights before → after the change that caused it.
    Planned {
        outcome: Box<PlanOutcome>,
        moved: Vec<usize>,
        weights_before: Weights,
        weights_after: Weights,
    },
    Quit,
}

#[derive(Debug, thiserror::Error)]
pub enum ChatError {
    #[error("cannot continue the stored conversation: {0}")]
    Restore(String),
    #[error(transparent)]
    Store(#[from] crate::store::StoreError),
}

pub struct ChatDriver {
    session: Session,
    conversation: Conversation,
    store: Option<Store>,
    llm: Option<Box<dyn IntentModel>>,
    outcome: Option<PlanOutcome>,
    base: Arc<Scene>,
    /// Weights before the change being processed (for the before → after display).
    weights_before: Weights,
    /// Where planner progress goes (the TUI's gauge).
    progress: Option<Box<dyn FnMut(crate::planner::Progress) + Send>>,
}

impl ChatDriver {
    /// A driver for `session` (whose user, if any, must exist in `store`).
    pub fn new(
        session: Session,
        store: Option<Store>,
        llm: Option<Box<dyn IntentModel>>,
    ) -> Result<ChatDriver, ChatError> {
        let base = Arc::new(session.priors_scene.clone());
        let conversation = build_conversation(&session, store.as_ref(), &base, llm.is_some())?;
        let weights_before = session.weights;
        Ok(ChatDriver {
            session,
            conversation,
            store,
            llm,
            outcome: None,
            base,
            weights_before,
            progress: None,
        })
    }

    /// Report planner progress of every replan to `sink` (about every 50 ms).
    pub fn set_progress(&mut self, sink: Option<Box<dyn FnMut(crate::planner::Progress) + Send>>) {
        self.progress = sink;
    }

    pub fn session(&self) -> &Session {
        &self.session
    }
    pub fn outcome(&self) -> Option<&PlanOutcome> {
        self.outcome.as_ref()
    }
    pub fn conversation(&self) -> &Conversation {
        &self.conversation
    }

    /// Greet (with anything the person must be told first, such as an LLM that could not
    /// be used) and make the first plan.
    pub fn start(&mut self) -> Vec<ChatOutput> {
        let mut out: Vec<ChatOutput> = self
            .session
            .notices
            .iter()
            .map(|n| ChatOutput::Text(format!("Note: {}", dialogue::sanitize(n))))
            .collect();
        let effects = self.conversation.start();
        out.extend(self.run(effects));
        out
    }

    /// One line the person typed.
    pub fn handle_line(&mut self, line: &str) -> Vec<ChatOutput> {
        let line = line.trim();
        if line.is_empty() {
            return Vec::new();
        }
        self.weights_before = self.conversation.weights();
        if self.store.is_some()
            && self.session.user.is_some()
            && matches!(
                dialogue::parse(line, self.conversation.scene()),
                Ok(Intent::Undo)
            )
        {
            return self.undo_stored(line);
        }
        let effects = self.conversation.handle(Event::Line(line.to_string()));
        self.run(effects)
    }

    fn run(&mut self, effects: Vec<Effect>) -> Vec<ChatOutput> {
        let mut out = Vec::new();
        let mut queue: VecDeque<Effect> = effects.into();
        while let Some(effect) = queue.pop_front() {
            match effect {
                Effect::Print(text) => out.push(ChatOutput::Text(dialogue::sanitize(&text))),
                Effect::Quit => out.push(ChatOutput::Quit),
                Effect::AskLlm { text } => {
                    let reply = match self.llm.as_mut() {
                        Some(m) => m.intent(self.conversation.scene(), &text),
                        None => Err("no LLM is configured".into()),
                    };
                    queue.extend(self.conversation.handle(Event::IntentFromLlm(reply)));
                }
                Effect::Persist(change) => {
                    if let Err(e) = self.persist(&change) {
                        out.push(ChatOutput::Text(format!(
                            "warning: this change could not be saved: {e}"
                        )));
                    }
                }
                Effect::Replan {
                    weights,
                    constraints,
                    usage,
                } => {
                    let events = self.replan(weights, constraints, &usage, &mut out);
                    queue.extend(events);
                }
            }
        }
        out
    }

    fn replan(
        &mut self,
        weights: Weights,
        constraints: crate::planner::Constraints,
        usage: &BTreeMap<usize, f64>,
        out: &mut Vec<ChatOutput>,
    ) -> Vec<Effect> {
        self.session.weights = weights;
        self.session.constraints = constraints;
        if let Err(e) = self.session.set_usage(usage) {
            return self.conversation.handle(Event::PlanFailed(e.to_string()));
        }
        let planned = match self.progress.as_mut() {
            Some(sink) => self.session.plan(Some(&mut **sink)),
            None => self.session.plan(None),
        };
        match planned {
            Ok(outcome) => {
                let before = self
                    .outcome
                    .as_ref()
                    .map(|o| o.plan.receptacles(&self.session.scene));
                let after = outcome.plan.receptacles(&self.session.scene);
                let moved = match &before {
                    Some(b) => (0..after.len()).filter(|&i| b[i] != after[i]).collect(),
                    None => Vec::new(),
                };
                let (arrangement, reward) = (outcome.plan.arrangement.clone(), outcome.plan.reward);
                out.push(ChatOutput::Planned {
                    outcome: Box::new(outcome.clone()),
                    moved,
                    weights_before: self.weights_before,
                    weights_after: weights,
                });
                self.outcome = Some(outcome);
                self.weights_before = weights;
                self.conversation.handle(Event::Planned {
                    arrangement,
                    reward,
                })
            }
            Err(e) => self.conversation.handle(Event::PlanFailed(e.to_string())),
        }
    }

    fn persist(&self, change: &dialogue::Change) -> Result<(), crate::store::StoreError> {
        let (Some(store), Some(user)) = (&self.store, &self.session.user) else {
            return Ok(());
        };
        let scene = &self.base;
        let scope = Some(scene.id.as_str());
        let (c, scoped, words) = match change {
            dialogue::Change::Weights { after, words, .. } => {
                (StoreChange::WeightsSet { weights: *after }, false, words)
            }
            dialogue::Change::Usage {
                object,
                after,
                words,
                ..
            } => (
                StoreChange::UsageSet {
                    object: scene.objects[*object].id.clone(),
                    usage: *after,
                },
                true,
                words,
            ),
            dialogue::Change::Pin {
                object,
                receptacle,
                words,
                ..
            } => (
                StoreChange::Pin {
                    object: scene.objects[*object].id.clone(),
                    receptacle: scene.receptacles[*receptacle].id.clone(),
                },
                true,
                words,
            ),
            dialogue::Change::Unpin { object, words, .. } => (
                StoreChange::Unpin {
                    object: scene.objects[*object].id.clone(),
                },
                true,
                words,
            ),
            dialogue::Change::Ban {
                object,
                receptacle,
                words,
            } => (
                StoreChange::Ban {
                    object: scene.objects[*object].id.clone(),
                    receptacle: scene.receptacles[*receptacle].id.clone(),
                },
                true,
                words,
            ),
            dialogue::Change::Unban {
                object,
                receptacle,
                words,
            } => (
                StoreChange::Unban {
                    object: scene.objects[*object].id.clone(),
                    receptacle: scene.receptacles[*receptacle].id.clone(),
                },
                true,
                words,
            ),
            dialogue::Change::Undo { words } => {
                store.undo_last(user, scope, Source::Conversation, Some(words))?;
                return Ok(());
            }
        };
        let ev = NewEvent::new(c, Source::Conversation)
            .scoped(if scoped { scope } else { None })
            .with_words(Some(words));
        store.record(user, ev)?;
        Ok(())
    }

    /// "undo" with a store: walk back the latest stored change and rebuild from the store.
    fn undo_stored(&mut self, words: &str) -> Vec<ChatOutput> {
        let (Some(store), Some(user)) = (&self.store, &self.session.user) else {
            return Vec::new();
        };
        let undone =
            match store.undo_last(user, Some(&self.base.id), Source::Conversation, Some(words)) {
                Ok(Some(ev)) => ev,
                Ok(None) => return vec![ChatOutput::Text("There is nothing to undo.".into())],
                Err(e) => return vec![ChatOutput::Text(format!("Undo failed: {e}"))],
            };
        let mut out = vec![ChatOutput::Text(format!(
            "Undid: {}.",
            undone.change.describe()
        ))];
        if let Err(e) = self.reload() {
            out.push(ChatOutput::Text(format!("warning: {e}")));
            return out;
        }
        let weights = self.conversation.weights();
        let constraints = self.conversation.constraints().clone();
        let usage = self.conversation.usage().clone();
        let events = self.replan(weights, constraints, &usage, &mut out);
        out.extend(self.run(events));
        out
    }

    /// Rebuild the session facts and the conversation from the store.
    fn reload(&mut self) -> Result<(), ChatError> {
        let (Some(store), Some(user)) = (&self.store, &self.session.user) else {
            return Ok(());
        };
        let state = store.state(user, Some(&self.base.id))?;
        if let Some(w) = state.weights {
            self.session.weights = w;
        }
        let facts = crate::session::Facts {
            usage: state.usage.clone(),
            pins: state.pins.clone(),
            bans: state.bans.iter().cloned().collect(),
        };
        self.session
            .apply_facts(&facts)
            .map_err(|e| ChatError::Restore(e.to_string()))?;
        let previous = self.conversation.plan().map(<[usize]>::to_vec);
        self.conversation =
            build_conversation(&self.session, Some(store), &self.base, self.llm.is_some())?;
        if let (Some(arrangement), Some(o)) = (previous, &self.outcome) {
            // Let the rebuilt conversation know the current plan, so it can show what moves.
            let _ = self.conversation.handle(Event::Planned {
                arrangement,
                reward: o.plan.reward,
            });
        }
        Ok(())
    }
}

fn build_conversation(
    session: &Session,
    store: Option<&Store>,
    base: &Arc<Scene>,
    llm: bool,
) -> Result<Conversation, ChatError> {
    let questionnaire = match (store, &session.user) {
        (Some(store), Some(user)) => {
            let state = store.state(user, Some(&base.id))?;
            weights_from_answers(state.answers().0).ok()
        }
        _ => None,
    };
    let usage: BTreeMap<usize, f64> = (0..base.n_objects())
        .filter(|&i| session.scene.objects[i].usage != base.objects[i].usage)
        .map(|i| (i, session.scene.objects[i].usage))
        .collect();
    let facts = dialogue::Facts {
        weights: session.weights,
        usage,
        pins: session.constraints.pins.clone(),
        bans: session.constraints.bans.clone(),
    };
    Conversation::restore(base.clone(), questionnaire, facts, llm).map_err(ChatError::Restore)
}
