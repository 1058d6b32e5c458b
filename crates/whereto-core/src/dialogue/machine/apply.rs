//! What an understood intent does: changes go through [`Situation::apply`] and are
//! recorded with the person's words; questions go to the answers.

use super::changes::{rank, relate, reweight, set_weight, what_matters, zeroed};
use super::conversation::{Conversation, State, print};
use super::events::{Effect, LearnedWeights};
use super::format::{
    at_place, describe_change, fmt_num, help_text, object_name, same_weights, weights_diff,
    weights_line,
};
use crate::constructs::Weights;
use crate::dialogue::intent::Intent;
use crate::explain::{is_plural, usage_words};
use crate::profile::{Change, NewEvent, Source};
use crate::situation::Situation;
use crate::text::sanitize;

impl Conversation {
    /// Carry out an intent. `from_llm`: the LLM read it (a change that turns a construct
    /// off, pins or bans then waits for the person's yes).
    pub(super) fn dispatch(
        &mut self,
        s: &mut Situation,
        intent: Intent,
        words: &str,
        from_llm: bool,
    ) -> Vec<Effect> {
        let words = sanitize(words);
        match intent {
            Intent::Reweight(changes) => {
                let after = reweight(&s.weights(), &changes);
                self.change_weights(s, after, &words, from_llm)
            }
            Intent::SetWeight { construct, value } => {
                let after = set_weight(&s.weights(), construct, value);
                self.change_weights(s, after, &words, from_llm)
            }
            Intent::Rank { construct, top } => {
                let after = rank(&s.weights(), construct, top);
                if after.as_ref().is_ok_and(|a| same_weights(a, &s.weights())) {
                    let which = if top { "most" } else { "least" };
                    return vec![print(format!(
                        "{} already matters {which} to you.",
                        crate::explain::capitalise(construct.title())
                    ))];
                }
                self.change_weights(s, after, &words, from_llm)
            }
            Intent::Relate {
                construct,
                to,
                factor,
            } => {
                let after = relate(&s.weights(), construct, to, factor);
                self.change_weights(s, after, &words, from_llm)
            }
            Intent::WhatMatters => vec![print(what_matters(&s.weights()))],
            Intent::ResetWeights => match s.questionnaire() {
                Some(q) => self.change_weights(s, Ok(q), &words, from_llm),
                None => vec![print(
                    "There are no questionnaire weights to go back to (whereto questionnaire sets them).",
                )],
            },
            Intent::Usage {
                object, per_week, ..
            } => self.change_usage(s, object, per_week, &words),
            Intent::Pin { object, receptacle } => {
                self.pin(s, object, receptacle, None, &words, from_llm)
            }
            Intent::PinWith { object, with } => self.pin_with(s, object, with, &words, from_llm),
            Intent::Unpin { object } => self.unpin(s, object, &words),
            Intent::PlaceGroup {
                objects,
                receptacle,
            } => self.place_group(s, &objects, receptacle, &words, from_llm),
            Intent::BanGroup {
                objects,
                receptacle,
            } => self.ban_group(s, &objects, receptacle, &words, from_llm),
            Intent::Ban { object, receptacle } => self.ban(s, object, receptacle, &words, from_llm),
            Intent::Unban { object, receptacle } => self.unban(s, object, receptacle, &words),
            Intent::WhyHere { object } => self.why_here(s, object),
            Intent::WhyNot { object, receptacle } => self.why_not(s, object, receptacle),
            Intent::ShowWeights => vec![print(self.show_weights(s))],
            Intent::WhatChanged => vec![print(self.what_changed())],
            Intent::Help => vec![print(help_text())],
            Intent::Replan => vec![Effect::Replan],
            Intent::Undo => vec![Effect::Undo { words }],
            Intent::UseLearned => vec![Effect::UseLearned { words }],
            Intent::Quit => vec![print("Bye."), Effect::Quit],
        }
    }

    /// Apply `change` (or explain why not), record it with the person's words, replan.
    /// `what` completes "I can't …" when the change cannot be planned.
    pub(super) fn commit(
        &mut self,
        s: &mut Situation,
        change: Change,
        words: &str,
        done: String,
        what: &str,
    ) -> Vec<Effect> {
        if let Err(e) = s.apply(&change) {
            return vec![print(if what.is_empty() {
                format!("{e}. Nothing changed.")
            } else {
                format!("I can't {what}: {e}. Nothing changed.")
            })];
        }
        self.last_change = Some(describe_change(s.base(), &change, Some(words)));
        let scope = match change {
            Change::WeightsSet { .. } => None,
            _ => Some(s.base().id.clone()),
        };
        let event = NewEvent::new(change, Source::Conversation)
            .scoped(scope.as_deref())
            .with_words(Some(words));
        vec![print(done), Effect::Record(event), Effect::Replan]
    }

    /// Commit now, or first ask when the LLM proposed something the person must confirm.
    pub(super) fn commit_or_ask(
        &mut self,
        s: &mut Situation,
        change: Change,
        words: &str,
        done: String,
        what: String,
        question: Option<String>,
    ) -> Vec<Effect> {
        match question {
            Some(q) => {
                self.state = State::Confirming {
                    change,
                    words: words.to_string(),
                    done,
                    what,
                };
                vec![print(format!("{q} (y/n)"))]
            }
            None => self.commit(s, change, words, done, &what),
        }
    }

    fn change_weights(
        &mut self,
        s: &mut Situation,
        after: Result<Weights, String>,
        words: &str,
        from_llm: bool,
    ) -> Vec<Effect> {
        let after = match after {
            Ok(w) => w,
            Err(e) => return vec![print(format!("{e}. Nothing changed."))],
        };
        let before = s.weights();
        if same_weights(&before, &after) {
            return vec![print(format!(
                "Your weights are already {}.",
                weights_line(&before)
            ))];
        }
        let off = zeroed(&before, &after);
        let question = (from_llm && !off.is_empty()).then(|| {
            let names: Vec<&str> = off.iter().map(|c| c.key()).collect();
            format!(
                "Set {} to 0? The weights would become {}.",
                names.join(" and "),
                weights_diff(&before, &after)
            )
        });
        let done = format!("Weights: {}", weights_diff(&before, &after));
        self.commit_or_ask(
            s,
            Change::WeightsSet { weights: after },
            words,
            done,
            String::new(),
            question,
        )
    }

    /// Adopt the weights learned from the person's demonstrations (a change of weights
    /// like any other: recorded, replanned, undoable), or say honestly that nothing was
    /// learned yet and how to show the room.
    pub(super) fn on_learned(
        &mut self,
        s: &mut Situation,
        learned: Result<LearnedWeights, String>,
        words: &str,
    ) -> Vec<Effect> {
        let room = s.base().name.clone();
        let learned = match learned {
            Ok(l) => l,
            Err(why) => {
                return vec![print(format!(
                    "There is nothing learned to use yet: {why}. Show me how you arrange it (\"Show me\" in whereto tui, or whereto demo add --user NAME --scene {} FILE), then say \"use what you learned\". Nothing changed.",
                    s.base().id
                ))];
            }
        };
        let how = format!(
            "from how you arranged {} object{} of the {room} (confidence {:.2})",
            learned.objects,
            if learned.objects == 1 { "" } else { "s" },
            learned.confidence
        );
        if same_weights(&s.weights(), &learned.weights) {
            return vec![print(format!(
                "You already use the weights I learned {how}: {}.",
                weights_line(&learned.weights)
            ))];
        }
        let mut out = vec![print(format!("Using the weights I learned {how}."))];
        out.extend(self.change_weights(s, Ok(learned.weights), words, false));
        out
    }

    fn change_usage(
        &mut self,
        s: &mut Situation,
        object: usize,
        per_week: f64,
        words: &str,
    ) -> Vec<Effect> {
        self.last_object = Some(object);
        let o = &s.scene().objects[object];
        let (name, id, was) = (o.name.clone(), o.id.clone(), o.usage);
        let done = format!(
            "Noted: you use the {name} {} ({} a week; it was {}).",
            usage_words(per_week),
            fmt_num(per_week),
            fmt_num(was)
        );
        let change = Change::UsageSet {
            object: id,
            usage: per_week,
        };
        self.commit(s, change, words, done, "")
    }

    fn names(&self, s: &Situation, object: usize, receptacle: usize) -> (String, String) {
        let scene = s.scene();
        (
            object_name(scene, object).to_string(),
            at_place(scene, receptacle),
        )
    }

    fn ids(s: &Situation, object: usize, receptacle: usize) -> (String, String) {
        let scene = s.scene();
        (
            scene.objects[object].id.clone(),
            scene.receptacles[receptacle].id.clone(),
        )
    }

    fn verb(s: &Situation, object: usize, singular: &str, plural: &str) -> String {
        if is_plural(&s.scene().objects[object]) {
            plural.to_string()
        } else {
            singular.to_string()
        }
    }

    /// Pin `object` to `receptacle`; `with`: the object it is kept with, which chose the
    /// place ("Pinned: the popcorn stays on the bottom shelf, with the crisps").
    fn pin(
        &mut self,
        s: &mut Situation,
        object: usize,
        receptacle: usize,
        with: Option<usize>,
        words: &str,
        from_llm: bool,
    ) -> Vec<Effect> {
        self.last_object = Some(object);
        let (o, at) = self.names(s, object, receptacle);
        let at = match with {
            Some(j) => format!("{at}, with the {}", object_name(s.scene(), j)),
            None => at,
        };
        if s.constraints().pinned(object) == Some(receptacle) {
            let verb = Self::verb(s, object, "is", "are");
            return vec![print(format!("The {o} {verb} already kept {at}."))];
        }
        let (oid, rid) = Self::ids(s, object, receptacle);
        let stays = Self::verb(s, object, "stays", "stay");
        let question = from_llm.then(|| format!("Always keep the {o} {at}?"));
        self.commit_or_ask(
            s,
            Change::Pin {
                object: oid,
                receptacle: rid,
            },
            words,
            format!("Pinned: the {o} {stays} {at}."),
            format!("keep the {o} {at}"),
            question,
        )
    }

    /// "Put the popcorn with the crisps": pin it where the crisps are in the plan now.
    fn pin_with(
        &mut self,
        s: &mut Situation,
        object: usize,
        with: usize,
        words: &str,
        from_llm: bool,
    ) -> Vec<Effect> {
        if object == with {
            return vec![print(format!(
                "Keep the {} with itself? Name another object, or a place.",
                object_name(s.scene(), object)
            ))];
        }
        let place = self
            .plan
            .as_deref()
            .filter(|plan| crate::explain::check_arrangement(s.scene(), plan).is_ok())
            .and_then(|plan| plan.get(with))
            .and_then(|&slot| s.scene().slots.get(slot))
            .map(|slot| slot.receptacle);
        match place {
            Some(receptacle) => self.pin(s, object, receptacle, Some(with), words, from_llm),
            None => vec![print(format!(
                "I have no plan that says where the {} is; say 'replan'.",
                object_name(s.scene(), with)
            ))],
        }
    }

    fn unpin(&mut self, s: &mut Situation, object: usize, words: &str) -> Vec<Effect> {
        self.last_object = Some(object);
        let Some(receptacle) = s.constraints().pinned(object) else {
            let verb = Self::verb(s, object, "isn't", "aren't");
            return vec![print(format!(
                "The {} {verb} pinned anywhere.",
                object_name(s.scene(), object)
            ))];
        };
        let (o, at) = self.names(s, object, receptacle);
        let has = Self::verb(s, object, "has", "have");
        let oid = s.scene().objects[object].id.clone();
        self.commit(
            s,
            Change::Unpin { object: oid },
            words,
            format!("The {o} no longer {has} to stay {at}."),
            &format!("let the {o} move"),
        )
    }

    fn ban(
        &mut self,
        s: &mut Situation,
        object: usize,
        receptacle: usize,
        words: &str,
        from_llm: bool,
    ) -> Vec<Effect> {
        self.last_object = Some(object);
        let (o, at) = self.names(s, object, receptacle);
        let rec = &s.scene().receptacles[receptacle].name;
        if s.constraints().banned(object, receptacle) {
            let verb = Self::verb(s, object, "is", "are");
            return vec![print(format!(
                "The {o} {verb} already kept out of the {rec}."
            ))];
        }
        let (oid, rid) = Self::ids(s, object, receptacle);
        let question = from_llm.then(|| format!("Never put the {o} {at}?"));
        let what = format!("keep the {o} out of the {rec}");
        self.commit_or_ask(
            s,
            Change::Ban {
                object: oid,
                receptacle: rid,
            },
            words,
            format!("Banned: the {o} will never go {at}."),
            what,
            question,
        )
    }

    fn unban(
        &mut self,
        s: &mut Situation,
        object: usize,
        receptacle: usize,
        words: &str,
    ) -> Vec<Effect> {
        self.last_object = Some(object);
        let (o, at) = self.names(s, object, receptacle);
        if !s.constraints().banned(object, receptacle) {
            let verb = Self::verb(s, object, "was", "were");
            let rec = &s.scene().receptacles[receptacle].name;
            return vec![print(format!("The {o} {verb} not banned from the {rec}."))];
        }
        let (oid, rid) = Self::ids(s, object, receptacle);
        self.commit(
            s,
            Change::Unban {
                object: oid,
                receptacle: rid,
            },
            words,
            format!("The {o} may go {at} again."),
            &format!("allow the {o} {at}"),
        )
    }
}
