//! The conversation as a pure state machine: [`Conversation::handle`] takes an
//! [`Event`] (a line typed, an LLM reply, a finished plan) and returns the [`Effect`]s
//! the driver must carry out (print, ask the LLM, replan, persist a change, quit). The
//! REPL and the TUI are two drivers of this one thing; its tests need no IO.
//!
//! Re-weighting rules (then renormalised with [`Weights::new`]):
//! - "more" multiplies the weight by `1 + 0.5·strength` (×1.5 plain, ×2 "much", ×1.25
//!   "a bit"); a weight at 0 is first raised to `0.1·strength`;
//! - "less" multiplies it by `max(1 − 0.5·strength, 0.25)` (×0.5 plain, ×0.75 "a bit",
//!   ×0.25 "much" — floored so that only "don't care at all"/"ignore" reach 0);
//! - zero sets it to 0; a number sets it and scales the others so the total stays 1.
//!
//! A change that would make every weight 0, or constraints the planner cannot satisfy
//! (checked with [`Problem::new`] before anything is applied), is refused with the reason
//! and nothing changes.

use super::intent::{Direction, Intent, WeightChange, parse_intent_json};
use super::parse::{EXAMPLES, NotUnderstood, parse};
use super::sanitize;
use crate::constructs::{Construct, Weights};
use crate::explain::{self, ExplainError};
use crate::planner::{Constraints, Problem};
use crate::scene::Scene;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::sync::Arc;

/// Something that happened, for the machine to react to.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// A line the person typed.
    Line(String),
    /// The LLM's reply to the last [`Effect::AskLlm`]: its JSON, or the client's error.
    IntentFromLlm(Result<Value, String>),
    /// The planner finished the last [`Effect::Replan`].
    Planned {
        arrangement: Vec<usize>,
        reward: f64,
    },
    /// The planner failed.
    PlanFailed(String),
}

/// Something the driver must do.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    Print(String),
    /// Ask the LLM for the intent of `text` (prompt: [`super::intent_prompt`]; then send
    /// [`Event::IntentFromLlm`]).
    AskLlm {
        text: String,
    },
    /// Plan with these weights and constraints on the scene with these usage overrides
    /// (object → uses per week; [`Conversation::scene`] already has them applied), then
    /// send [`Event::Planned`] or [`Event::PlanFailed`].
    Replan {
        weights: Weights,
        constraints: Constraints,
        usage: BTreeMap<usize, f64>,
    },
    /// Store this change (with the person's words) so a new chat continues from it.
    Persist(Change),
    Quit,
}

/// A change the person made, with their words. Indices are into the scene.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    Weights {
        before: Weights,
        after: Weights,
        words: String,
    },
    /// `before`: the override in force before (None = the scene's own value).
    Usage {
        object: usize,
        before: Option<f64>,
        after: f64,
        words: String,
    },
    /// `previous`: the receptacle the object was pinned to before, if any.
    Pin {
        object: usize,
        receptacle: usize,
        previous: Option<usize>,
        words: String,
    },
    Unpin {
        object: usize,
        receptacle: usize,
        words: String,
    },
    Ban {
        object: usize,
        receptacle: usize,
        words: String,
    },
    Unban {
        object: usize,
        receptacle: usize,
        words: String,
    },
    /// Walks back the last change not yet undone.
    Undo { words: String },
}

/// The state a conversation can be restored from.
#[derive(Debug, Clone, PartialEq)]
pub struct Facts {
    pub weights: Weights,
    pub usage: BTreeMap<usize, f64>,
    pub pins: Vec<(usize, usize)>,
    pub bans: Vec<(usize, usize)>,
}

/// One person's conversation about one scene.
#[derive(Debug, Clone)]
pub struct Conversation {
    base: Arc<Scene>,
    /// The base scene with the usage overrides applied.
    scene: Scene,
    questionnaire: Option<Weights>,
    weights: Weights,
    usage: BTreeMap<usize, f64>,
    constraints: Constraints,
    plan: Option<Vec<usize>>,
    previous: Option<Vec<usize>>,
    reward: Option<f64>,
    history: Vec<Change>,
    last_object: Option<usize>,
    llm_enabled: bool,
    pending: Option<String>,
    last_diff: Option<String>,
    last_change: Option<String>,
}

impl Conversation {
    /// A fresh conversation.
    pub fn new(
        scene: Arc<Scene>,
        questionnaire: Option<Weights>,
        weights: Weights,
        llm_enabled: bool,
    ) -> Conversation {
        Conversation {
            scene: (*scene).clone(),
            base: scene,
            questionnaire,
            weights,
            usage: BTreeMap::new(),
            constraints: Constraints::default(),
            plan: None,
            previous: None,
            reward: None,
            history: Vec::new(),
            last_object: None,
            llm_enabled,
            pending: None,
            last_diff: None,
            last_change: None,
        }
    }

    /// Continue from stored facts (weights, usage overrides, pins, bans). Errors name
    /// the fact that does not fit the scene.
    pub fn restore(
        scene: Arc<Scene>,
        questionnaire: Option<Weights>,
        facts: Facts,
        llm_enabled: bool,
    ) -> Result<Conversation, String> {
        let mut c = Conversation::new(scene, questionnaire, facts.weights, llm_enabled);
        c.usage = facts.usage;
        c.scene = c.scene_with(&c.usage)?;
        c.constraints = Constraints {
            pins: facts.pins,
            bans: facts.bans,
        };
        c.check_constraints(&c.constraints)?;
        Problem::new(&c.scene, c.weights, c.constraints.clone()).map_err(|e| e.to_string())?;
        Ok(c)
    }

    /// Continue by replaying stored changes in order (an `Undo` walks back the last
    /// change not yet undone), starting from `weights`.
    pub fn replay(
        scene: Arc<Scene>,
        questionnaire: Option<Weights>,
        weights: Weights,
        changes: &[Change],
        llm_enabled: bool,
    ) -> Result<Conversation, String> {
        let mut c = Conversation::new(scene, questionnaire, weights, llm_enabled);
        for (k, ch) in changes.iter().enumerate() {
            c.replay_one(ch)
                .map_err(|e| format!("stored change {}: {e}", k + 1))?;
        }
        Problem::new(&c.scene, c.weights, c.constraints.clone()).map_err(|e| e.to_string())?;
        Ok(c)
    }

    fn replay_one(&mut self, ch: &Change) -> Result<(), String> {
        match ch {
            Change::Undo { .. } => {
                let last = self.history.pop().ok_or("undo with nothing to undo")?;
                self.revert(&last)
            }
            other => {
                self.validate_change(other)?;
                self.apply(other)?;
                self.history.push(other.clone());
                Ok(())
            }
        }
    }

    fn validate_change(&self, ch: &Change) -> Result<(), String> {
        let (n, m) = (self.base.n_objects(), self.base.n_receptacles());
        let pair = |o: usize, r: usize| {
            if o < n && r < m {
                Ok(())
            } else {
                Err(format!("object {o} or receptacle {r} is not in the scene"))
            }
        };
        match ch {
            Change::Usage { object, .. } => pair(*object, 0),
            Change::Pin {
                object, receptacle, ..
            }
            | Change::Unpin {
                object, receptacle, ..
            }
            | Change::Ban {
                object, receptacle, ..
            }
            | Change::Unban {
                object, receptacle, ..
            } => pair(*object, *receptacle),
            Change::Weights { .. } | Change::Undo { .. } => Ok(()),
        }
    }

    /// The start of a chat: a greeting and the first plan.
    pub fn start(&mut self) -> Vec<Effect> {
        let mut out = vec![Effect::Print(sanitize(&format!(
            "Talking about the {}. Your weights: {}. Say 'help' for examples.",
            self.base.name,
            weights_line(&self.weights)
        )))];
        out.push(self.replan());
        out
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }
    pub fn weights(&self) -> Weights {
        self.weights
    }
    pub fn constraints(&self) -> &Constraints {
        &self.constraints
    }
    pub fn usage(&self) -> &BTreeMap<usize, f64> {
        &self.usage
    }
    pub fn plan(&self) -> Option<&[usize]> {
        self.plan.as_deref()
    }
    /// The changes that undo would walk back, oldest first.
    pub fn history(&self) -> &[Change] {
        &self.history
    }
    pub fn last_object(&self) -> Option<usize> {
        self.last_object
    }
    /// Whether the machine waits for [`Event::IntentFromLlm`].
    pub fn awaiting_llm(&self) -> bool {
        self.pending.is_some()
    }
    /// The current state as storable facts.
    pub fn facts(&self) -> Facts {
        Facts {
            weights: self.weights,
            usage: self.usage.clone(),
            pins: self.constraints.pins.clone(),
            bans: self.constraints.bans.clone(),
        }
    }

    /// React to one event.
    pub fn handle(&mut self, ev: Event) -> Vec<Effect> {
        let out = match ev {
            Event::Line(text) => self.on_line(&text),
            Event::IntentFromLlm(reply) => self.on_llm(reply),
            Event::Planned {
                arrangement,
                reward,
            } => self.on_planned(arrangement, reward),
            Event::PlanFailed(why) => vec![print(format!("Planning failed: {why}"))],
        };
        out.into_iter()
            .map(|e| match e {
                Effect::Print(s) => Effect::Print(sanitize(&s)),
                other => other,
            })
            .collect()
    }

    fn on_line(&mut self, text: &str) -> Vec<Effect> {
        let text = sanitize(text).trim().to_string();
        if text.is_empty() {
            return Vec::new();
        }
        let quick = matches!(
            parse(&text, &self.scene),
            Ok(Intent::Help
                | Intent::Quit
                | Intent::Undo
                | Intent::Replan
                | Intent::ShowWeights
                | Intent::WhatChanged)
        );
        if self.llm_enabled && !quick {
            let mut out = Vec::new();
            if self.pending.is_some() {
                out.push(print(
                    "(Dropping the previous message, which had no answer yet.)",
                ));
            }
            self.pending = Some(text.clone());
            out.push(Effect::AskLlm { text });
            return out;
        }
        match parse(&text, &self.scene) {
            Ok(intent) => self.dispatch(intent, &text),
            Err(e) => vec![not_understood(&e, false)],
        }
    }

    fn on_llm(&mut self, reply: Result<Value, String>) -> Vec<Effect> {
        let Some(words) = self.pending.take() else {
            return vec![print(
                "(Ignored a language-model reply nobody was waiting for.)",
            )];
        };
        let problem = match reply.map(|v| parse_intent_json(&v, &self.scene, &words)) {
            Ok(Ok(intent)) => return self.dispatch(intent, &words),
            Ok(Err(e)) | Err(e) => e,
        };
        let mut out = vec![print(format!(
            "(The language model's answer could not be used: {problem}. Using the built-in rules instead.)"
        ))];
        match parse(&words, &self.scene) {
            Ok(intent) => out.extend(self.dispatch(intent, &words)),
            Err(e) => out.push(not_understood(&e, true)),
        }
        out
    }

    fn dispatch(&mut self, intent: Intent, words: &str) -> Vec<Effect> {
        let words = sanitize(words);
        match intent {
            Intent::Reweight(changes) => {
                self.change_weights(reweight(&self.weights, &changes), &words)
            }
            Intent::SetWeight { construct, value } => {
                self.change_weights(set_weight(&self.weights, construct, value), &words)
            }
            Intent::ResetWeights => match self.questionnaire {
                Some(q) => self.change_weights(Ok(q), &words),
                None => vec![print(
                    "There are no questionnaire weights to go back to (whereto questionnaire sets them).",
                )],
            },
            Intent::Usage {
                object, per_week, ..
            } => self.change_usage(object, per_week, &words),
            Intent::Pin { object, receptacle } => self.pin(object, receptacle, &words),
            Intent::Unpin { object } => self.unpin(object, &words),
            Intent::Ban { object, receptacle } => self.ban(object, receptacle, &words),
            Intent::Unban { object, receptacle } => self.unban(object, receptacle, &words),
            Intent::WhyHere { object } => self.why_here(object),
            Intent::WhyNot { object, receptacle } => self.why_not(object, receptacle),
            Intent::ShowWeights => vec![print(self.show_weights())],
            Intent::WhatChanged => vec![print(self.what_changed())],
            Intent::Help => vec![print(help_text())],
            Intent::Replan => vec![self.replan()],
            Intent::Undo => self.undo(&words),
            Intent::Quit => vec![print("Bye."), Effect::Quit],
        }
    }

    fn replan(&self) -> Effect {
        Effect::Replan {
            weights: self.weights,
            constraints: self.constraints.clone(),
            usage: self.usage.clone(),
        }
    }

    /// Record an applied change: persist it, remember it for undo, replan.
    fn commit(&mut self, change: Change, mut out: Vec<Effect>) -> Vec<Effect> {
        self.last_change = Some(describe(&self.base, &change));
        self.history.push(change.clone());
        out.push(Effect::Persist(change));
        out.push(self.replan());
        out
    }

    fn change_weights(&mut self, after: Result<Weights, String>, words: &str) -> Vec<Effect> {
        let after = match after {
            Ok(w) => w,
            Err(e) => return vec![print(format!("{e}. Nothing changed."))],
        };
        let before = self.weights;
        if same_weights(&before, &after) {
            return vec![print(format!(
                "Your weights are already {}.",
                weights_line(&before)
            ))];
        }
        self.weights = after;
        let out = vec![print(format!("Weights: {}", weights_diff(&before, &after)))];
        self.commit(
            Change::Weights {
                before,
                after,
                words: words.to_string(),
            },
            out,
        )
    }

    fn change_usage(&mut self, object: usize, per_week: f64, words: &str) -> Vec<Effect> {
        let before = self.usage.get(&object).copied();
        let mut usage = self.usage.clone();
        usage.insert(object, per_week);
        let scene = match self.scene_with(&usage) {
            Ok(s) => s,
            Err(e) => return vec![print(format!("{e}. Nothing changed."))],
        };
        let was = self.scene.objects[object].usage;
        self.usage = usage;
        self.scene = scene;
        let name = &self.base.objects[object].name;
        let out = vec![print(format!(
            "Noted: you use the {name} {} ({} a week; it was {}).",
            explain_usage(per_week),
            fmt_num(per_week),
            fmt_num(was)
        ))];
        self.commit(
            Change::Usage {
                object,
                before,
                after: per_week,
                words: words.to_string(),
            },
            out,
        )
    }

    /// The base scene with usage overrides applied; refuses a scene nobody uses anything in.
    fn scene_with(&self, usage: &BTreeMap<usize, f64>) -> Result<Scene, String> {
        let mut scene = (*self.base).clone();
        for (&o, &u) in usage {
            if o >= scene.n_objects() {
                return Err(format!("object {o} is not in the scene"));
            }
            scene.set_usage(o, u).map_err(|e| e.to_string())?;
        }
        if scene.usage_max() <= 0.0 {
            return Err("at least one thing has to be used sometimes (usage is compared with the most used object)".into());
        }
        Ok(scene)
    }

    fn check_constraints(&self, c: &Constraints) -> Result<(), String> {
        let (n, m) = (self.base.n_objects(), self.base.n_receptacles());
        match c
            .pins
            .iter()
            .chain(&c.bans)
            .find(|(o, r)| *o >= n || *r >= m)
        {
            Some((o, r)) => Err(format!("object {o} or receptacle {r} is not in the scene")),
            None => Ok(()),
        }
    }

    /// Apply new constraints if the planner can satisfy them; else explain and keep the old.
    fn try_constraints(&mut self, new: Constraints, what: &str) -> Result<(), Vec<Effect>> {
        match Problem::new(&self.scene, self.weights, new.clone()) {
            Ok(_) => {
                self.constraints = new;
                Ok(())
            }
            Err(e) => Err(vec![print(format!(
                "I can't {what}: {e}. Nothing changed."
            ))]),
        }
    }

    fn names(&self, object: usize, receptacle: usize) -> (String, String) {
        (
            self.base.objects[object].name.clone(),
            self.base.receptacles[receptacle].name.clone(),
        )
    }

    fn pin(&mut self, object: usize, receptacle: usize, words: &str) -> Vec<Effect> {
        let (o, r) = self.names(object, receptacle);
        let previous = self.constraints.pinned(object);
        if previous == Some(receptacle) {
            return vec![print(format!("The {o} is already kept in the {r}."))];
        }
        let mut new = self.constraints.clone();
        new.pins.retain(|(p, _)| *p != object);
        new.pins.push((object, receptacle));
        if let Err(out) = self.try_constraints(new, &format!("keep the {o} in the {r}")) {
            return out;
        }
        let out = vec![print(format!("Pinned: the {o} stays in the {r}."))];
        self.commit(
            Change::Pin {
                object,
                receptacle,
                previous,
                words: words.to_string(),
            },
            out,
        )
    }

    fn unpin(&mut self, object: usize, words: &str) -> Vec<Effect> {
        let Some(receptacle) = self.constraints.pinned(object) else {
            return vec![print(format!(
                "The {} isn't pinned anywhere.",
                self.base.objects[object].name
            ))];
        };
        let (o, r) = self.names(object, receptacle);
        let mut new = self.constraints.clone();
        new.pins.retain(|(p, _)| *p != object);
        if let Err(out) = self.try_constraints(new, &format!("let the {o} move")) {
            return out;
        }
        let out = vec![print(format!("The {o} no longer has to stay in the {r}."))];
        self.commit(
            Change::Unpin {
                object,
                receptacle,
                words: words.to_string(),
            },
            out,
        )
    }

    fn ban(&mut self, object: usize, receptacle: usize, words: &str) -> Vec<Effect> {
        let (o, r) = self.names(object, receptacle);
        if self.constraints.banned(object, receptacle) {
            return vec![print(format!("The {o} is already kept out of the {r}."))];
        }
        let mut new = self.constraints.clone();
        new.bans.push((object, receptacle));
        if let Err(out) = self.try_constraints(new, &format!("keep the {o} out of the {r}")) {
            return out;
        }
        let out = vec![print(format!("Banned: the {o} will never go in the {r}."))];
        self.commit(
            Change::Ban {
                object,
                receptacle,
                words: words.to_string(),
            },
            out,
        )
    }

    fn unban(&mut self, object: usize, receptacle: usize, words: &str) -> Vec<Effect> {
        let (o, r) = self.names(object, receptacle);
        if !self.constraints.banned(object, receptacle) {
            return vec![print(format!("The {o} was not banned from the {r}."))];
        }
        let mut new = self.constraints.clone();
        new.bans.retain(|b| *b != (object, receptacle));
        if let Err(out) = self.try_constraints(new, &format!("allow the {o} in the {r}")) {
            return out;
        }
        let out = vec![print(format!("The {o} may go in the {r} again."))];
        self.commit(
            Change::Unban {
                object,
                receptacle,
                words: words.to_string(),
            },
            out,
        )
    }

    fn undo(&mut self, words: &str) -> Vec<Effect> {
        let Some(last) = self.history.pop() else {
            return vec![print("Nothing to undo.")];
        };
        let before = self.weights;
        if let Err(e) = self.revert(&last) {
            self.history.push(last);
            return vec![print(format!("I couldn't undo that: {e}."))];
        }
        let mut out = vec![print(format!("Undid the {}.", describe(&self.base, &last)))];
        if !same_weights(&before, &self.weights) {
            out.push(print(format!(
                "Weights: {}",
                weights_diff(&before, &self.weights)
            )));
        }
        self.last_change = Some(format!("undo of the {}", describe(&self.base, &last)));
        out.push(Effect::Persist(Change::Undo {
            words: words.to_string(),
        }));
        out.push(self.replan());
        out
    }

    /// Apply a change to the state (no checks beyond the scene's own).
    fn apply(&mut self, ch: &Change) -> Result<(), String> {
        match ch {
            Change::Weights { after, .. } => self.weights = *after,
            Change::Usage { object, after, .. } => {
                self.set_usage_override(*object, Some(*after))?
            }
            Change::Pin {
                object, receptacle, ..
            } => {
                self.constraints.pins.retain(|(p, _)| p != object);
                self.constraints.pins.push((*object, *receptacle));
            }
            Change::Unpin { object, .. } => self.constraints.pins.retain(|(p, _)| p != object),
            Change::Ban {
                object, receptacle, ..
            } => self.constraints.bans.push((*object, *receptacle)),
            Change::Unban {
                object, receptacle, ..
            } => self
                .constraints
                .bans
                .retain(|b| *b != (*object, *receptacle)),
            Change::Undo { .. } => return Err("an undo is not a change to apply".into()),
        }
        Ok(())
    }

    /// Walk a change back.
    fn revert(&mut self, ch: &Change) -> Result<(), String> {
        match ch {
            Change::Weights { before, .. } => self.weights = *before,
            Change::Usage { object, before, .. } => self.set_usage_override(*object, *before)?,
            Change::Pin {
                object, previous, ..
            } => {
                self.constraints.pins.retain(|(p, _)| p != object);
                if let Some(r) = previous {
                    self.constraints.pins.push((*object, *r));
                }
            }
            Change::Unpin {
                object, receptacle, ..
            } => self.constraints.pins.push((*object, *receptacle)),
            Change::Ban {
                object, receptacle, ..
            } => self
                .constraints
                .bans
                .retain(|b| *b != (*object, *receptacle)),
            Change::Unban {
                object, receptacle, ..
            } => self.constraints.bans.push((*object, *receptacle)),
            Change::Undo { .. } => return Err("an undo cannot be undone here".into()),
        }
        Ok(())
    }

    fn set_usage_override(&mut self, object: usize, value: Option<f64>) -> Result<(), String> {
        let mut usage = self.usage.clone();
        match value {
            Some(v) => usage.insert(object, v),
            None => usage.remove(&object),
        };
        self.scene = self.scene_with(&usage)?;
        self.usage = usage;
        Ok(())
    }

    fn why_here(&mut self, object: usize) -> Vec<Effect> {
        let Some(plan) = self.plan.as_deref() else {
            return vec![print("I have no plan yet; say 'replan'.")];
        };
        if explain::check_arrangement(&self.scene, plan).is_err() {
            return vec![print(
                "The current plan does not match the scene; say 'replan'.",
            )];
        }
        self.last_object = Some(object);
        let ex =
            explain::explain_placement(&self.scene, &self.weights, plan, object, &self.constraints);
        vec![print(ex.text)]
    }

    fn why_not(&mut self, object: Option<usize>, receptacle: usize) -> Vec<Effect> {
        let Some(object) = object.or(self.last_object) else {
            return vec![print(
                "Which object? For example: 'why not put the kettle in the drawers?'",
            )];
        };
        let Some(plan) = self.plan.as_deref() else {
            return vec![print("I have no plan yet; say 'replan'.")];
        };
        self.last_object = Some(object);
        match explain::explain_versus(
            &self.scene,
            &self.weights,
            plan,
            object,
            receptacle,
            &self.constraints,
        ) {
            Ok(ex) => vec![print(ex.text)],
            Err(ExplainError::AlreadyThere { object, receptacle }) => {
                vec![print(format!(
                    "The {object} is in the {receptacle} already."
                ))]
            }
            Err(e) => vec![print(explain::capitalise(&format!("{e}.")))],
        }
    }

    fn on_planned(&mut self, arrangement: Vec<usize>, reward: f64) -> Vec<Effect> {
        if let Err(e) = explain::check_arrangement(&self.scene, &arrangement) {
            return vec![print(format!(
                "The planner's answer is unusable ({e}); the plan is unchanged."
            ))];
        }
        let previous = self.plan.replace(arrangement);
        let previous_reward = self.reward.replace(reward);
        self.previous = previous;
        let text = match (&self.previous, previous_reward) {
            (Some(prev), Some(r0)) => {
                let diff = self.diff(prev);
                self.last_diff = Some(diff.clone());
                format!("{diff} (R {} → {})", fmt_r(r0), fmt_r(reward))
            }
            _ => self.summary(reward),
        };
        vec![print(text)]
    }

    /// "3 objects moved: apples fridge_interior → bowl_on_kitchen_island (semantic coherence: …); …"
    fn diff(&self, prev: &[usize]) -> String {
        let Some(now) = self.plan.as_deref() else {
            return "Nothing moved.".into();
        };
        let scene = &self.scene;
        let moved: Vec<String> = (0..scene.n_objects())
            .filter(|&i| {
                prev.get(i).is_some_and(|&s| {
                    s < scene.slots.len()
                        && scene.slots[s].receptacle != scene.slots[now[i]].receptacle
                })
            })
            .map(|i| {
                let (from, to) = (
                    scene.slots[prev[i]].receptacle,
                    scene.slots[now[i]].receptacle,
                );
                format!(
                    "{} {} → {} ({})",
                    scene.objects[i].id,
                    scene.receptacles[from].id,
                    scene.receptacles[to].id,
                    self.move_reason(now, i, from)
                )
            })
            .collect();
        match moved.len() {
            0 => "Nothing moved.".into(),
            1 => format!("1 object moved: {}.", moved[0]),
            k => format!("{k} objects moved: {}.", moved.join("; ")),
        }
    }

    /// Why object `i` is now where it is rather than in `from`.
    fn move_reason(&self, now: &[usize], i: usize, from: usize) -> String {
        if self.constraints.pinned(i).is_some() {
            return "you pinned it".into();
        }
        if self.constraints.banned(i, from) {
            return "you banned it from there".into();
        }
        match explain::explain_versus(&self.scene, &self.weights, now, i, from, &self.constraints) {
            Ok(ex) if ex.margin > explain::EPS && !ex.evidence.is_empty() => {
                format!("{}: {}", ex.primary.title(), ex.evidence)
            }
            Ok(ex) if ex.margin > explain::EPS => ex.primary.title().to_string(),
            _ => "to make room for the others".into(),
        }
    }

    fn summary(&self, reward: f64) -> String {
        let Some(now) = self.plan.as_deref() else {
            return String::new();
        };
        let lines: Vec<String> = now
            .iter()
            .enumerate()
            .map(|(i, &s)| {
                format!(
                    "  {} → {}",
                    self.scene.objects[i].name,
                    self.scene.receptacles[self.scene.slots[s].receptacle].name
                )
            })
            .collect();
        format!("Plan (R {}):\n{}", fmt_r(reward), lines.join("\n"))
    }

    fn show_weights(&self) -> String {
        let mut lines = vec![format!("Weights: {}", weights_line(&self.weights))];
        if let Some(q) = self.questionnaire {
            lines.push(format!("Questionnaire: {}", weights_line(&q)));
        }
        let b = &self.base;
        for &(o, r) in &self.constraints.pins {
            lines.push(format!(
                "Pinned: the {} stays in the {}",
                b.objects[o].name, b.receptacles[r].name
            ));
        }
        for &(o, r) in &self.constraints.bans {
            lines.push(format!(
                "Banned: the {} never goes in the {}",
                b.objects[o].name, b.receptacles[r].name
            ));
        }
        for (&o, &u) in &self.usage {
            lines.push(format!(
                "Usage: the {} {} a week",
                b.objects[o].name,
                fmt_num(u)
            ));
        }
        lines.join("\n")
    }

    fn what_changed(&self) -> String {
        match (&self.last_change, &self.last_diff) {
            (Some(c), Some(d)) => format!("Last change: the {c}. {d}"),
            (Some(c), None) => format!("Last change: the {c}; no new plan yet."),
            (None, Some(d)) => d.clone(),
            (None, None) => "Nothing has changed yet.".into(),
        }
    }
}

fn print(s: impl Into<String>) -> Effect {
    Effect::Print(s.into())
}

fn not_understood(e: &NotUnderstood, after_llm: bool) -> Effect {
    let lead = if after_llm {
        "Neither the language model nor the built-in rules understood that"
    } else {
        "Sorry, I didn't understand that"
    };
    let mut text = format!("{lead}: {}.", e.reason);
    if !e.suggestions.is_empty() {
        let shown: Vec<String> = e
            .suggestions
            .iter()
            .take(8)
            .map(|s| format!("  {s}"))
            .collect();
        text.push_str(&format!("\nYou could say:\n{}", shown.join("\n")));
    }
    print(text)
}

/// The "help" text.
pub fn help_text() -> String {
    let examples: Vec<String> = EXAMPLES.iter().map(|e| format!("  {e}")).collect();
    format!(
        "Tell me what matters to you, how you use things, or where things must (not) go; ask why. For example:\n{}",
        examples.join("\n")
    )
}

/// New weights after relative changes (see the module docs for the factors).
pub fn reweight(w: &Weights, changes: &[WeightChange]) -> Result<Weights, String> {
    let mut raw = w.as_array();
    for ch in changes {
        let k = ch.construct.index();
        let s = ch.strength.clamp(0.0, 4.0);
        raw[k] = if ch.zero {
            0.0
        } else {
            match ch.direction {
                Direction::More if raw[k] < 1e-9 => 0.1 * s,
                Direction::More => raw[k] * (1.0 + 0.5 * s),
                Direction::Less => raw[k] * (1.0 - 0.5 * s).max(0.25),
            }
        };
    }
    finish_weights(raw)
}

/// Set one weight to `value` and scale the others so the total is 1.
pub fn set_weight(w: &Weights, c: Construct, value: f64) -> Result<Weights, String> {
    if !(0.0..=1.0).contains(&value) {
        return Err(format!(
            "a weight must be between 0 and 1 (0% to 100%), not {value}"
        ));
    }
    let mut raw = w.as_array();
    let k = c.index();
    let others: f64 = (0..4).filter(|&j| j != k).map(|j| raw[j]).sum();
    for (j, x) in raw.iter_mut().enumerate() {
        if j != k {
            *x = if others > 1e-12 {
                *x * (1.0 - value) / others
            } else {
                (1.0 - value) / 3.0
            };
        }
    }
    raw[k] = value;
    finish_weights(raw)
}

fn finish_weights(raw: [f64; 4]) -> Result<Weights, String> {
    if raw.iter().all(|&x| x <= 0.0) {
        return Err(
            "that would make every weight zero, and at least one construct has to matter".into(),
        );
    }
    Weights::new(raw).map_err(|e| e.to_string())
}

fn same_weights(a: &Weights, b: &Weights) -> bool {
    a.as_array()
        .iter()
        .zip(b.as_array())
        .all(|(x, y)| (x - y).abs() < 1e-9)
}

/// "spatial 0.37, habitual 0.29, semantic 0.17, commonsense 0.17"
pub fn weights_line(w: &Weights) -> String {
    Construct::ALL
        .iter()
        .map(|c| format!("{} {:.2}", c.key(), w.get(*c)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// "spatial 0.37 → 0.31, habitual 0.29 → 0.40, …"
pub fn weights_diff(a: &Weights, b: &Weights) -> String {
    Construct::ALL
        .iter()
        .map(|c| format!("{} {:.2} → {:.2}", c.key(), a.get(*c), b.get(*c)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn explain_usage(per_week: f64) -> String {
    crate::explain::usage_words(per_week)
}

fn fmt_num(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn fmt_r(x: f64) -> String {
    format!("{x:.3}")
}

/// A short description of a change ("pin of the kettle to the kitchen island").
pub fn describe(scene: &Scene, ch: &Change) -> String {
    let o = |i: usize| scene.objects.get(i).map(|x| x.name.as_str()).unwrap_or("?");
    let r = |i: usize| {
        scene
            .receptacles
            .get(i)
            .map(|x| x.name.as_str())
            .unwrap_or("?")
    };
    match ch {
        Change::Weights { words, .. } => format!("weight change (\"{words}\")"),
        Change::Usage { object, .. } => format!("usage of the {}", o(*object)),
        Change::Pin {
            object, receptacle, ..
        } => format!("pin of the {} to the {}", o(*object), r(*receptacle)),
        Change::Unpin {
            object, receptacle, ..
        } => format!(
            "unpinning of the {} from the {}",
            o(*object),
            r(*receptacle)
        ),
        Change::Ban {
            object, receptacle, ..
        } => format!("ban of the {} from the {}", o(*object), r(*receptacle)),
        Change::Unban {
            object, receptacle, ..
        } => format!(
            "lifted ban of the {} from the {}",
            o(*object),
            r(*receptacle)
        ),
        Change::Undo { .. } => "undo".into(),
    }
}

impl Change {
    /// The person's words.
    pub fn words(&self) -> &str {
        match self {
            Change::Weights { words, .. }
            | Change::Usage { words, .. }
            | Change::Pin { words, .. }
            | Change::Unpin { words, .. }
            | Change::Ban { words, .. }
            | Change::Unban { words, .. }
            | Change::Undo { words } => words,
        }
    }

    /// A storable JSON form with scene ids (see [`Change::from_json`]).
    pub fn to_json(&self, scene: &Scene) -> Value {
        let o = |i: &usize| scene.objects.get(*i).map(|x| x.id.clone());
        let r = |i: &usize| scene.receptacles.get(*i).map(|x| x.id.clone());
        match self {
            Change::Weights {
                before,
                after,
                words,
            } => {
                json!({"kind": "weights", "before": before.as_array(), "after": after.as_array(), "words": words})
            }
            Change::Usage {
                object,
                before,
                after,
                words,
            } => {
                json!({"kind": "usage", "object": o(object), "before": before, "after": after, "words": words})
            }
            Change::Pin {
                object,
                receptacle,
                previous,
                words,
            } => json!({
                "kind": "pin", "object": o(object), "receptacle": r(receptacle),
                "previous": previous.as_ref().and_then(r), "words": words,
            }),
            Change::Unpin {
                object,
                receptacle,
                words,
            } => {
                json!({"kind": "unpin", "object": o(object), "receptacle": r(receptacle), "words": words})
            }
            Change::Ban {
                object,
                receptacle,
                words,
            } => {
                json!({"kind": "ban", "object": o(object), "receptacle": r(receptacle), "words": words})
            }
            Change::Unban {
                object,
                receptacle,
                words,
            } => {
                json!({"kind": "unban", "object": o(object), "receptacle": r(receptacle), "words": words})
            }
            Change::Undo { words } => json!({"kind": "undo", "words": words}),
        }
    }

    /// Read a stored change back (ids must exist in the scene; weights are re-validated).
    pub fn from_json(v: &Value, scene: &Scene) -> Result<Change, String> {
        let s = |k: &str| {
            v.get(k)
                .and_then(Value::as_str)
                .ok_or_else(|| format!("missing \"{k}\""))
        };
        let words = s("words").unwrap_or_default().to_string();
        let object = || {
            let id = s("object")?;
            scene
                .object_index(id)
                .ok_or_else(|| format!("unknown object \"{id}\""))
        };
        let receptacle = |k: &str| {
            let id = s(k)?;
            scene
                .receptacle_index(id)
                .ok_or_else(|| format!("unknown receptacle \"{id}\""))
        };
        let weights = |k: &str| -> Result<Weights, String> {
            let a: [f64; 4] = serde_json::from_value(v.get(k).cloned().unwrap_or(Value::Null))
                .map_err(|e| format!("\"{k}\": {e}"))?;
            Weights::new(a).map_err(|e| e.to_string())
        };
        let number = |k: &str| {
            v.get(k)
                .and_then(Value::as_f64)
                .filter(|x| x.is_finite() && *x >= 0.0)
        };
        Ok(match s("kind")? {
            "weights" => Change::Weights {
                before: weights("before")?,
                after: weights("after")?,
                words,
            },
            "usage" => Change::Usage {
                object: object()?,
                before: number("before"),
                after: number("after").ok_or("\"after\" must be a number >= 0")?,
                words,
            },
            "pin" => Change::Pin {
                object: object()?,
                receptacle: receptacle("receptacle")?,
                previous: match v.get("previous") {
                    Some(Value::String(_)) => Some(receptacle("previous")?),
                    _ => None,
                },
                words,
            },
            "unpin" => Change::Unpin {
                object: object()?,
                receptacle: receptacle("receptacle")?,
                words,
            },
            "ban" => Change::Ban {
                object: object()?,
                receptacle: receptacle("receptacle")?,
                words,
            },
            "unban" => Change::Unban {
                object: object()?,
                receptacle: receptacle("receptacle")?,
                words,
            },
            "undo" => Change::Undo { words },
            other => return Err(format!("unknown change kind \"{other}\"")),
        })
    }
}
