//! Answers that change nothing: why an object is where it is, why not somewhere else,
//! what moved in the last replan, the weights and facts in force.

use super::conversation::{Conversation, print};
use super::events::Effect;
use super::format::{at_place, fmt_num, fmt_r, weights_line};
use crate::explain::{self, ExplainError};
use crate::situation::Situation;

/// How many moves a replan's message lists before it says how many more there are (the
/// whole list is what "what changed" answers).
const MOVES_LISTED: usize = 12;

impl Conversation {
    pub(super) fn why_here(&mut self, s: &Situation, object: usize) -> Vec<Effect> {
        let Some(plan) = self.plan.as_deref() else {
            return vec![print("I have no plan yet; say 'replan'.")];
        };
        if explain::check_arrangement(s.scene(), plan).is_err() {
            return vec![print(
                "The current plan does not match the scene; say 'replan'.",
            )];
        }
        self.last_object = Some(object);
        let ex = explain::explain_placement(s.scene(), &s.weights(), plan, object, s.constraints());
        vec![print(ex.text)]
    }

    pub(super) fn why_not(
        &mut self,
        s: &Situation,
        object: Option<usize>,
        receptacle: usize,
    ) -> Vec<Effect> {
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
            s.scene(),
            &s.weights(),
            plan,
            object,
            receptacle,
            s.constraints(),
        ) {
            Ok(ex) => vec![print(ex.text)],
            Err(ExplainError::AlreadyThere { object, .. }) => {
                let scene = s.scene();
                let o = scene.object_index(&object).unwrap_or(usize::MAX);
                let verb = match scene.objects.get(o) {
                    Some(x) if explain::is_plural(x) => "are",
                    _ => "is",
                };
                vec![print(format!(
                    "The {} {verb} {} already.",
                    super::format::object_name(scene, o),
                    at_place(scene, receptacle)
                ))]
            }
            Err(e) => vec![print(explain::capitalise(&format!("{e}.")))],
        }
    }

    /// "3 objects moved: electric kettle: countertop → kitchen island (you pinned it); …",
    /// every move listed when `all`, else the first [`MOVES_LISTED`] and how many more.
    pub(super) fn diff(&self, s: &Situation, prev: &[usize], all: bool) -> String {
        let Some(now) = self.plan.as_deref() else {
            return "Nothing moved.".into();
        };
        let scene = s.scene();
        let moved: Vec<String> = (0..scene.n_objects())
            .filter(|&i| {
                prev.get(i).is_some_and(|&p| {
                    p < scene.slots.len()
                        && scene.slots[p].receptacle != scene.slots[now[i]].receptacle
                })
            })
            .map(|i| {
                let (from, to) = (
                    scene.slots[prev[i]].receptacle,
                    scene.slots[now[i]].receptacle,
                );
                format!(
                    "{}: {} → {} ({})",
                    scene.objects[i].name,
                    scene.receptacles[from].name,
                    scene.receptacles[to].name,
                    self.move_reason(s, now, i, from)
                )
            })
            .collect();
        match moved.len() {
            0 => "Nothing moved.".into(),
            1 => format!("1 object moved: {}.", moved[0]),
            k if all || k <= MOVES_LISTED => format!("{k} objects moved: {}.", moved.join("; ")),
            k => format!(
                "{k} objects moved: {}; and {} more (say 'what changed' for every one).",
                moved[..MOVES_LISTED].join("; "),
                k - MOVES_LISTED
            ),
        }
    }

    /// What a replan kept where it was although planning afresh would have moved it
    /// (`planner::settle`): each thing by name when there are at most three ("The lego
    /// set stays in the sideboard: in the toy box it would add less than 0.0005 to R."),
    /// else how many.
    pub(super) fn kept_note(
        &self,
        s: &Situation,
        k: &crate::planner::Settled,
        nothing_moved: bool,
    ) -> String {
        let scene = s.scene();
        let tol = crate::planner::SETTLE_TOLERANCE;
        let now = self.plan.as_deref().unwrap_or(&[]);
        let named = k.kept_objects.len() <= 3
            && k.kept_objects.iter().all(|&(o, r)| {
                o < now.len() && now[o] < scene.slots.len() && r < scene.n_receptacles()
            });
        if !named {
            let other = if nothing_moved { "" } else { " other" };
            return match k.kept() {
                1 => format!(
                    "1{other} thing stays where it was: moving it would add less than {tol} to R."
                ),
                n => format!(
                    "{n}{other} things stay where they were: moving them would add less than {tol} to R."
                ),
            };
        }
        k.kept_objects
            .iter()
            .map(|&(o, r)| {
                let plural = explain::is_plural(&scene.objects[o]);
                format!(
                    "The {} {} {}: {} {} would add less than {tol} to R.",
                    scene.objects[o].name,
                    if plural { "stay" } else { "stays" },
                    at_place(scene, scene.slots[now[o]].receptacle),
                    at_place(scene, r),
                    if plural { "they" } else { "it" },
                )
            })
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// Why object `i` is now where it is rather than in `from`.
    fn move_reason(&self, s: &Situation, now: &[usize], i: usize, from: usize) -> String {
        let c = s.constraints();
        if c.pinned(i).is_some() {
            return "you pinned it".into();
        }
        if c.banned(i, from) {
            return "you banned it from there".into();
        }
        match explain::explain_versus(s.scene(), &s.weights(), now, i, from, c) {
            Ok(ex) if ex.margin > explain::EPS && !ex.evidence.is_empty() => {
                format!("{}: {}", ex.primary.title(), ex.evidence)
            }
            Ok(ex) if ex.margin > explain::EPS => ex.primary.title().to_string(),
            _ => "to make room for the others".into(),
        }
    }

    pub(super) fn summary(&self, s: &Situation, reward: f64) -> String {
        let Some(now) = self.plan.as_deref() else {
            return String::new();
        };
        let scene = s.scene();
        let lines: Vec<String> = now
            .iter()
            .enumerate()
            .map(|(i, &slot)| {
                format!(
                    "  {} → {}",
                    scene.objects[i].name, scene.receptacles[scene.slots[slot].receptacle].name
                )
            })
            .collect();
        format!("Plan (R {}):\n{}", fmt_r(reward), lines.join("\n"))
    }

    pub(super) fn show_weights(&self, s: &Situation) -> String {
        let mut lines = vec![format!("Weights: {}", weights_line(&s.weights()))];
        if let Some(q) = s.questionnaire() {
            lines.push(format!("Questionnaire: {}", weights_line(&q)));
        }
        let b = s.scene();
        let c = s.constraints();
        for &(o, r) in &c.pins {
            lines.push(format!(
                "Pinned: the {} {} {}",
                b.objects[o].name,
                if explain::is_plural(&b.objects[o]) {
                    "stay"
                } else {
                    "stays"
                },
                at_place(b, r)
            ));
        }
        for &(o, r) in &c.bans {
            lines.push(format!(
                "Banned: the {} never {} {}",
                b.objects[o].name,
                if explain::is_plural(&b.objects[o]) {
                    "go"
                } else {
                    "goes"
                },
                at_place(b, r)
            ));
        }
        for (id, &u) in &s.facts().usage {
            if let Some(o) = b.object_index(id) {
                lines.push(format!(
                    "Usage: the {} {} a week",
                    b.objects[o].name,
                    fmt_num(u)
                ));
            }
        }
        lines.join("\n")
    }

    pub(super) fn what_changed(&self) -> String {
        match (&self.last_change, &self.last_diff) {
            (Some(c), Some(d)) => format!("Last change: the {c}. {d}"),
            (Some(c), None) => format!("Last change: the {c}; no new plan yet."),
            (None, Some(d)) => d.clone(),
            (None, None) => "Nothing has changed yet.".into(),
        }
    }
}
