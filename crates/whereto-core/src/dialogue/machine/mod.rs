//! The conversation as a pure state machine: [`Conversation::handle`] takes an
//! [`Event`] (a line typed, an LLM reply, a finished plan, a finished undo) together
//! with the [`Situation`] it is about, and returns the [`Effect`]s the driver must carry
//! out (print, ask the LLM, record a change, undo, replan, quit). The REPL and the TUI
//! are two drivers of this one thing; its tests need no IO.
//!
//! The situation owns the person's preferences; the machine changes them only through
//! [`Situation::apply`] (which refuses what cannot be planned) and, after an undo,
//! [`Situation::replace`] with what the store derives. What the machine itself keeps is
//! the conversation: what it waits for ([`State`]), the plan on screen, the object last
//! talked about, and what changed last.

mod answers;
mod apply;
mod changes;
mod events;
mod format;

pub use changes::{reweight, set_weight};
pub use events::{Effect, Event, Undone};
pub use format::{describe_change, help_text, weights_diff, weights_line};

use super::intent::{Intent, parse_intent_json};
use super::parse::parse;
use crate::explain;
use crate::profile::Change;
use crate::situation::Situation;
use crate::text::sanitize;
use format::{fmt_r, not_understood, same_weights};
use serde_json::Value;

/// What the conversation is waiting for.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum State {
    /// The person's next line.
    #[default]
    Idle,
    /// The LLM's reading of `words` ([`Event::IntentFromLlm`]).
    AwaitingIntent { words: String },
    /// A yes or no: the LLM proposed `change` for `words`, and it turns a construct off
    /// or pins or bans something, so the person confirms it first.
    Confirming {
        change: Change,
        words: String,
        done: String,
        what: String,
    },
}

/// One person's conversation about one room.
#[derive(Debug, Clone, Default)]
pub struct Conversation {
    state: State,
    llm_enabled: bool,
    plan: Option<Vec<usize>>,
    reward: Option<f64>,
    last_object: Option<usize>,
    last_diff: Option<String>,
    last_change: Option<String>,
}

fn print(s: impl Into<String>) -> Effect {
    Effect::Print(s.into())
}

/// Intents answered without asking the LLM.
fn quick(intent: &Intent) -> bool {
    matches!(
        intent,
        Intent::Help
            | Intent::Quit
            | Intent::Undo
            | Intent::Replan
            | Intent::ShowWeights
            | Intent::WhatChanged
    )
}

impl Conversation {
    /// A fresh conversation; with `llm_enabled`, utterances go to the LLM first.
    pub fn new(llm_enabled: bool) -> Conversation {
        Conversation {
            llm_enabled,
            ..Conversation::default()
        }
    }

    /// The start of a chat: a greeting and the first plan.
    pub fn start(&mut self, s: &Situation) -> Vec<Effect> {
        vec![
            print(sanitize(&format!(
                "Talking about the {}. Your weights: {}. Say 'help' for examples.",
                s.base().name,
                weights_line(&s.weights())
            ))),
            Effect::Replan,
        ]
    }

    pub fn state(&self) -> &State {
        &self.state
    }
    /// The arrangement of the plan last shown.
    pub fn plan(&self) -> Option<&[usize]> {
        self.plan.as_deref()
    }
    /// The object last talked about ("why not the drawers?" refers to it).
    pub fn last_object(&self) -> Option<usize> {
        self.last_object
    }
    /// Whether the machine waits for [`Event::IntentFromLlm`].
    pub fn awaiting_llm(&self) -> bool {
        matches!(self.state, State::AwaitingIntent { .. })
    }

    /// React to one event.
    pub fn handle(&mut self, s: &mut Situation, ev: Event) -> Vec<Effect> {
        let out = match ev {
            Event::Line(text) => self.on_line(s, &text),
            Event::IntentFromLlm(reply) => self.on_llm(s, reply),
            Event::Planned {
                arrangement,
                reward,
            } => self.on_planned(s, arrangement, reward),
            Event::PlanFailed(why) => vec![print(format!("Planning failed: {why}"))],
            Event::Undone(result) => self.on_undone(s, result),
        };
        out.into_iter()
            .map(|e| match e {
                Effect::Print(text) => Effect::Print(sanitize(&text)),
                other => other,
            })
            .collect()
    }

    fn on_line(&mut self, s: &mut Situation, text: &str) -> Vec<Effect> {
        let text = sanitize(text).trim().to_string();
        if text.is_empty() {
            return Vec::new();
        }
        let mut out = Vec::new();
        match std::mem::take(&mut self.state) {
            State::Confirming {
                change,
                words,
                done,
                what,
            } => match yes_or_no(&text) {
                Some(true) => return self.commit(s, change, &words, done, &what),
                Some(false) => return vec![print("OK, I changed nothing.")],
                None => out.push(print(format!(
                    "(Not doing it: you did not say yes to \"{words}\".)"
                ))),
            },
            State::AwaitingIntent { .. } => out.push(print(
                "(Dropping the previous message, which had no answer yet.)",
            )),
            State::Idle => {}
        }
        let parsed = parse(&text, s.scene());
        if self.llm_enabled && !parsed.as_ref().is_ok_and(quick) {
            self.state = State::AwaitingIntent {
                words: text.clone(),
            };
            out.push(Effect::AskLlm { text });
            return out;
        }
        out.extend(match parsed {
            Ok(intent) => self.dispatch(s, intent, &text, false),
            Err(e) => vec![print(not_understood(&e, false))],
        });
        out
    }

    fn on_llm(&mut self, s: &mut Situation, reply: Result<Value, String>) -> Vec<Effect> {
        let State::AwaitingIntent { words } = std::mem::take(&mut self.state) else {
            return vec![print(
                "(Ignored a language-model reply nobody was waiting for.)",
            )];
        };
        let problem = match reply.map(|v| parse_intent_json(&v, s.scene(), &words)) {
            Ok(Ok(intent)) => return self.dispatch(s, intent, &words, true),
            Ok(Err(e)) | Err(e) => e,
        };
        let mut out = vec![print(format!(
            "(The language model's answer could not be used: {problem}. Using the built-in rules instead.)"
        ))];
        match parse(&words, s.scene()) {
            Ok(intent) => out.extend(self.dispatch(s, intent, &words, false)),
            Err(e) => out.push(print(not_understood(&e, true))),
        }
        out
    }

    fn on_planned(&mut self, s: &Situation, arrangement: Vec<usize>, reward: f64) -> Vec<Effect> {
        if let Err(e) = explain::check_arrangement(s.scene(), &arrangement) {
            return vec![print(format!(
                "The planner's answer is unusable ({e}); the plan is unchanged."
            ))];
        }
        let previous = self.plan.replace(arrangement);
        let previous_reward = self.reward.replace(reward);
        let text = match (previous, previous_reward) {
            (Some(prev), Some(r0)) => {
                let diff = self.diff(s, &prev);
                self.last_diff = Some(diff.clone());
                format!("{diff} (R {} → {})", fmt_r(r0), fmt_r(reward))
            }
            _ => self.summary(s, reward),
        };
        vec![print(text)]
    }

    fn on_undone(
        &mut self,
        s: &mut Situation,
        result: Result<Option<Undone>, String>,
    ) -> Vec<Effect> {
        let undone = match result {
            Ok(Some(u)) => u,
            Ok(None) => return vec![print("There is nothing to undo.")],
            Err(e) => return vec![print(format!("Undo failed: {e}"))],
        };
        let before = s.weights();
        let mut out = vec![print(format!("Undid: the {}.", undone.what))];
        match s.replace(undone.preferences) {
            Ok(notices) => out.extend(notices.into_iter().map(|n| print(format!("Note: {n}")))),
            Err(e) => {
                out.push(print(format!(
                    "The state after the undo cannot be planned here ({e}); the plan stays as it was."
                )));
                return out;
            }
        }
        if !same_weights(&before, &s.weights()) {
            out.push(print(format!(
                "Weights: {}",
                weights_diff(&before, &s.weights())
            )));
        }
        self.last_change = Some(format!("undo of the {}", undone.what));
        out.push(Effect::Replan);
        out
    }
}

/// "yes" / "no" (and their everyday forms); `None` for anything else.
fn yes_or_no(text: &str) -> Option<bool> {
    let t = text.trim().trim_end_matches(['.', '!']).to_lowercase();
    match t.as_str() {
        "y" | "yes" | "yeah" | "yep" | "yes please" | "ok" | "okay" | "sure" | "do it"
        | "go ahead" | "confirm" => Some(true),
        "n" | "no" | "nope" | "no thanks" | "cancel" | "don't" | "do not" | "never mind" => {
            Some(false)
        }
        _ => None,
    }
}
