//! The conversation driver: runs the pure [`Conversation`] state machine against the
//! real shells — the [`Session`] (the situation and planning), the [`Store`] (every
//! change, with the person's words) and an optional LLM for intents. `whereto chat` and
//! the TUI both drive this one type, so every conversational feature exists once.
//!
//! The store is the source of truth across processes: a chat starts from the stored
//! weights and facts, every change is recorded as an event the moment it is made, and
//! "undo" walks back the person's latest stored change (any kind) and continues from
//! what the store then derives. A chat without a stored person keeps its events in an
//! in-memory store, so undo works the same way there.

use crate::constructs::Weights;
use crate::dialogue::{
    Conversation, Effect, Embeddings, Event, IntentModel, LearnedWeights, Undone, describe_change,
};
use crate::embed::{CachedEmbedder, Embedder};
use crate::profile::{Change, NewEvent, Preferences, Source};
use crate::questionnaire::weights_from_answers;
use crate::session::{PlanOutcome, Session};
use crate::store::Store;
use crate::text::sanitize;
use std::collections::VecDeque;
use std::sync::Arc;

/// The name events of a chat without a stored person are kept under (in memory only).
const GUEST: &str = "guest";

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
    #[error(transparent)]
    Store(#[from] crate::store::StoreError),
}

/// Where the chat's changes are kept.
struct Keeper {
    store: Store,
    user: String,
    /// The weights when the stored events give none (a guest's starting weights).
    base_weights: Weights,
}

pub struct ChatDriver {
    session: Session,
    conversation: Conversation,
    keeper: Keeper,
    llm: Option<Box<dyn IntentModel>>,
    outcome: Option<PlanOutcome>,
    /// Weights before the change being processed (for the before → after display).
    weights_before: Weights,
    /// Where planner progress goes (the TUI's gauge).
    progress: Option<Box<dyn FnMut(crate::planner::Progress) + Send>>,
    /// Lines for the log (how the LLM and the rules read each utterance).
    log: Vec<String>,
    /// Sentence embeddings for understanding what the person says (none: grammar only).
    embedder: Option<SharedVectors>,
    /// What the person must be told after the change being processed.
    told: Vec<String>,
}

/// An embedding backend shared by the conversations of one process.
pub type SharedVectors = Arc<dyn Embedder + Send + Sync>;

pub use crate::embed::vector_kind;

impl ChatDriver {
    /// A driver for `session`, whose user (if any) must exist in `store`. Without a
    /// stored user the chat keeps its changes in memory.
    pub fn new(
        session: Session,
        store: Option<Store>,
        llm: Option<Box<dyn IntentModel>>,
    ) -> Result<ChatDriver, ChatError> {
        let keeper = match (store, &session.user) {
            (Some(store), Some(user)) => {
                store.require_user(user)?;
                Keeper {
                    store,
                    user: user.clone(),
                    base_weights: session.weights(),
                }
            }
            _ => {
                let store = Store::open_in_memory()?;
                store.ensure_user(GUEST)?;
                Keeper {
                    store,
                    user: GUEST.into(),
                    base_weights: session.weights(),
                }
            }
        };
        let weights_before = session.weights();
        Ok(ChatDriver {
            conversation: Conversation::new(llm.is_some()),
            session,
            keeper,
            llm,
            outcome: None,
            weights_before,
            progress: None,
            log: Vec::new(),
            embedder: None,
            told: Vec::new(),
        })
    }

    /// Understand with sentence embeddings from `embedder` (cached in the store by model
    /// and text, so a replan or a repeated phrase embeds nothing).
    pub fn with_embedder(mut self, embedder: SharedVectors) -> ChatDriver {
        let kind = vector_kind(embedder.as_ref());
        self.conversation =
            std::mem::take(&mut self.conversation).with_vectors(Embeddings::new(kind));
        self.embedder = Some(embedder);
        self
    }

    /// Embed `texts` (through the cache) and hand the vectors to the conversation; a
    /// failure is logged and the conversation goes on with the grammar alone.
    fn learn(&mut self, texts: Vec<String>) {
        let Some(embedder) = self.embedder.as_deref() else {
            return;
        };
        if texts.is_empty() {
            return;
        }
        let cached = CachedEmbedder::new(embedder, &self.keeper.store);
        let refs: Vec<&str> = texts.iter().map(String::as_str).collect();
        match cached.embed(&refs) {
            Ok(vectors) => self.conversation.learn(texts.into_iter().zip(vectors)),
            Err(e) => self.log.push(format!("embeddings unavailable: {e}")),
        }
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

    /// The log lines since the last call (for the log file; never shown on screen).
    pub fn take_log(&mut self) -> Vec<String> {
        std::mem::take(&mut self.log)
    }

    /// Greet (with anything the person must be told first, such as an LLM that could not
    /// be used) and make the first plan.
    pub fn start(&mut self) -> Vec<ChatOutput> {
        let mut out: Vec<ChatOutput> = self
            .session
            .notices
            .iter()
            .map(|n| ChatOutput::Text(format!("Note: {}", sanitize(n))))
            .collect();
        let vocabulary = self.conversation.vocabulary(&self.session.situation);
        self.learn(vocabulary);
        let effects = self.conversation.start(&self.session.situation);
        out.extend(self.run(effects));
        out
    }

    /// One line the person typed.
    pub fn handle_line(&mut self, line: &str) -> Vec<ChatOutput> {
        let line = line.trim();
        if line.is_empty() {
            return Vec::new();
        }
        self.weights_before = self.session.weights();
        // The spans the parser asks about, a few rounds (a settled span can lead on).
        for _ in 0..3 {
            let wanted = self
                .conversation
                .texts_to_embed(&self.session.situation, line);
            if wanted.is_empty() || self.embedder.is_none() {
                break;
            }
            self.learn(wanted);
        }
        self.feed(Event::Line(line.to_string()))
    }

    fn feed(&mut self, event: Event) -> Vec<ChatOutput> {
        let effects = self.conversation.handle(&mut self.session.situation, event);
        self.run(effects)
    }

    fn run(&mut self, effects: Vec<Effect>) -> Vec<ChatOutput> {
        let mut out = Vec::new();
        let mut queue: VecDeque<Effect> = effects.into();
        while let Some(effect) = queue.pop_front() {
            let event = match effect {
                Effect::Print(text) => {
                    out.push(ChatOutput::Text(sanitize(&text)));
                    continue;
                }
                Effect::Quit => {
                    out.push(ChatOutput::Quit);
                    continue;
                }
                Effect::Log(line) => {
                    self.log.push(line);
                    continue;
                }
                Effect::Record(event) => {
                    let demonstrated = matches!(event.change, Change::DemoAdd { .. });
                    if let Err(e) = self.record(event) {
                        out.push(ChatOutput::Text(format!(
                            "warning: this change could not be saved: {e}"
                        )));
                    } else if demonstrated {
                        // A rule about several objects is a demonstration the person
                        // stated: learn from it before the replan that follows.
                        self.relearn_from_store();
                    }
                    continue;
                }
                Effect::AskLlm { text } => {
                    let reply = match self.llm.as_mut() {
                        Some(m) => m.intent(self.session.scene(), &text),
                        None => Err("no LLM is configured".into()),
                    };
                    Event::IntentFromLlm(reply)
                }
                Effect::Undo { words } => {
                    let rules = self.session.rules.clone();
                    let undone = self.undo(&words);
                    // Re-learning after an undone demonstration may read new rules.
                    if self.session.rules != rules
                        && let Some(r) = &self.session.rules
                    {
                        out.push(ChatOutput::Text(format!(
                            "Note: {}{}",
                            crate::session::RULES_NOTICE,
                            sanitize(r)
                        )));
                    }
                    Event::Undone(undone)
                }
                Effect::UseLearned { words } => Event::Learned {
                    words,
                    learned: self.learned_weights(),
                },
                Effect::Replan => self.replan(&mut out),
            };
            queue.extend(self.conversation.handle(&mut self.session.situation, event));
        }
        for note in std::mem::take(&mut self.told) {
            out.push(ChatOutput::Text(format!("Note: {}", sanitize(&note))));
        }
        out
    }

    fn record(&self, event: NewEvent) -> Result<(), crate::store::StoreError> {
        self.keeper.store.record(&self.keeper.user, event)?;
        Ok(())
    }

    /// Walk back the latest stored change and derive the preferences that follow.
    fn undo(&mut self, words: &str) -> Result<Option<Undone>, String> {
        let k = &self.keeper;
        let scope = self.session.priors_scene().id.clone();
        let undone = k
            .store
            .undo_last(&k.user, Some(&scope), Source::Conversation, Some(words))
            .map_err(|e| e.to_string())?;
        let Some(event) = undone else {
            return Ok(None);
        };
        let state = k
            .store
            .state(&k.user, Some(&scope))
            .map_err(|e| e.to_string())?;
        // An undone demonstration (or deletion of one) changes what was learned: read the
        // person's demonstrations again and learn from them anew (a guest's too: a rule
        // stated in the chat is one).
        if matches!(
            event.change,
            Change::DemoAdd { .. } | Change::DemoDelete { .. }
        ) {
            // The weights the remaining demonstrations imply (balanced without any) are
            // now the person's when their stored events give none; the conversation
            // applies them below, from the weights the person saw, and says what changed.
            self.keeper.base_weights = self.relearn(&state.demonstrations);
            if state.weights.is_none()
                && let Err(e) = self.session.require_weights()
            {
                self.told
                    .push(format!("{e}; meanwhile the plan uses balanced weights"));
            }
        }
        let k = &self.keeper;
        self.session
            .situation
            .set_questionnaire(weights_from_answers(state.answers().0).ok());
        let preferences = Preferences {
            weights: state.weights.unwrap_or(k.base_weights),
            facts: state.facts,
        };
        Ok(Some(Undone {
            what: describe_change(
                self.session.priors_scene(),
                &event.change,
                event.words.as_deref(),
            ),
            preferences,
        }))
    }

    /// Read the person's stored demonstrations of the room again and learn from them,
    /// keeping the weights in force (the conversation owns them; "use what you learned"
    /// adopts the ones learned anew).
    fn relearn_from_store(&mut self) {
        let k = &self.keeper;
        let scope = self.session.priors_scene().id.clone();
        match k.store.state(&k.user, Some(&scope)) {
            Ok(state) => {
                self.relearn(&state.demonstrations);
            }
            Err(e) => self.told.push(format!(
                "the demonstrations could not be read again ({e}); the plan learns from them next time"
            )),
        }
    }

    /// Learn again from the person's stored demonstrations `stored` (then the `--demo`
    /// files), keeping the weights in force; returns the weights the learning implies.
    fn relearn(&mut self, stored: &[crate::profile::StoredDemo]) -> Weights {
        let shown = self.session.weights();
        let notices = self
            .session
            .refresh_demonstrations(stored, Some(&self.keeper.store));
        self.log.extend(notices);
        let learned = self.session.weights();
        self.session.situation.set_weights(shown);
        learned
    }

    /// The weights learned from the session's demonstrations, or why there are none.
    fn learned_weights(&self) -> Result<LearnedWeights, String> {
        if self.session.demonstrations.is_empty() {
            return Err(format!(
                "you have not shown me how you arrange the {} yet",
                self.session.priors_scene().name
            ));
        }
        let objects = crate::learn::Demonstration::merge(&self.session.demonstrations)
            .placements
            .len();
        let inferred = self.session.inferred_weights().ok_or_else(|| {
            "none of the things you showed me could have gone anywhere else, so your demonstration says nothing about what matters to you".to_string()
        })?;
        Ok(LearnedWeights {
            weights: inferred.weights,
            confidence: inferred.confidence,
            objects,
        })
    }

    /// Plan the situation as it is; the event for the conversation.
    fn replan(&mut self, out: &mut Vec<ChatOutput>) -> Event {
        // A usage the person just stated (or took back) is read into what their
        // demonstrations taught before the plan is made.
        self.session
            .relearn_if_usage_changed(Some(&self.keeper.store));
        // A replan after a change starts from the plan on screen (warm start).
        let previous = self.outcome.as_ref().map(|o| o.plan.arrangement.clone());
        let planned = match self.progress.as_mut() {
            Some(sink) => self
                .session
                .plan_from(previous.as_deref(), Some(&mut **sink)),
            None => self.session.plan_from(previous.as_deref(), None),
        };
        let outcome = match planned {
            Ok(o) => o,
            Err(e) => return Event::PlanFailed(e.to_string()),
        };
        let scene = self.session.scene();
        let after = outcome.plan.receptacles(scene);
        let moved = match &self.outcome {
            Some(b) => {
                let before = b.plan.receptacles(scene);
                (0..after.len())
                    .filter(|&i| before[i] != after[i])
                    .collect()
            }
            None => Vec::new(),
        };
        let weights = self.session.weights();
        let event = Event::Planned {
            arrangement: outcome.plan.arrangement.clone(),
            reward: outcome.plan.reward,
            settled: outcome.plan.stats.settled.clone(),
        };
        out.push(ChatOutput::Planned {
            outcome: Box::new(outcome.clone()),
            moved,
            weights_before: self.weights_before,
            weights_after: weights,
        });
        self.outcome = Some(outcome);
        self.weights_before = weights;
        event
    }
}
