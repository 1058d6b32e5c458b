//! The conversation itself: what it waits for ([`State`]) and what it keeps, and
//! [`Conversation::handle`], which turns an [`Event`] into [`Effect`]s. The replies it
//! composes are in `answers`, the changes it makes in `apply`.

use super::events::{Effect, Event, Undone};
use super::format::{self, fmt_r, not_understood, same_weights, weights_diff, weights_line};
use crate::dialogue::intent::{Intent, parse_intent_json};
use crate::dialogue::parse::{Context, Question, Reading, texts_to_embed, understand};
use crate::dialogue::semantic::{Embeddings, vocabulary};
use crate::explain;
use crate::profile::Change;
use crate::situation::Situation;
use crate::text::sanitize;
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
    /// Which reading of `words` was meant (the answer picks one of the question's
    /// choices: "the first", "grouping", …).
    Clarifying { question: Question, words: String },
}

/// One person's conversation about one room.
#[derive(Debug, Clone, Default)]
pub struct Conversation {
    pub(super) state: State,
    llm_enabled: bool,
    pub(super) plan: Option<Vec<usize>>,
    reward: Option<f64>,
    pub(super) last_object: Option<usize>,
    pub(super) last_diff: Option<String>,
    pub(super) last_change: Option<String>,
    /// Vectors of the scene's vocabulary and of the spans of what was said.
    vectors: Embeddings,
}

pub(super) fn print(s: impl Into<String>) -> Effect {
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
            | Intent::WhatMatters
            | Intent::WhatChanged
            | Intent::UseLearned
            // The LLM's intents name one object; a rule about several is the grammar's.
            | Intent::PlaceGroup { .. }
            | Intent::BanGroup { .. }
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

    /// Use sentence-embedding vectors of this kind (fill them with [`Conversation::learn`]).
    pub fn with_vectors(mut self, vectors: Embeddings) -> Conversation {
        self.vectors = vectors;
        self
    }

    /// The texts of the scene to embed once (names, construct descriptions, examples).
    pub fn vocabulary(&self, s: &Situation) -> Vec<String> {
        vocabulary(s.scene())
            .into_iter()
            .filter(|t| !self.vectors.contains(t))
            .collect()
    }

    /// The spans of `line` whose vectors would help to understand it (embed them and
    /// [`Conversation::learn`] them before sending the line; repeat until none are
    /// asked for, since a span settled can lead to the next).
    pub fn texts_to_embed(&self, s: &Situation, line: &str) -> Vec<String> {
        if self.vectors.kind() == crate::dialogue::semantic::VectorKind::None {
            return Vec::new();
        }
        texts_to_embed(&sanitize(line), &self.context(s))
    }

    /// Add vectors of texts.
    pub fn learn(&mut self, vectors: impl IntoIterator<Item = (String, Vec<f32>)>) {
        for (t, v) in vectors {
            self.vectors.insert(&t, v);
        }
    }

    pub fn vectors(&self) -> &Embeddings {
        &self.vectors
    }

    fn context<'a>(&'a self, s: &'a Situation) -> Context<'a> {
        Context {
            scene: s.scene(),
            vectors: &self.vectors,
            last_object: self.last_object,
        }
    }

    /// What the grammar and the vectors make of `text`.
    pub fn read(&self, s: &Situation, text: &str) -> Reading {
        understand(text, &self.context(s))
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
                settled,
            } => self.on_planned(s, arrangement, reward, settled),
            Event::PlanFailed(why) => vec![print(format!("Planning failed: {why}"))],
            Event::Undone(result) => self.on_undone(s, result),
            Event::Learned { words, learned } => self.on_learned(s, learned, &words),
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
            State::Clarifying { question, words } => match pick(&question, &text) {
                Pick::Choice(k) => {
                    let intent = question.choices[k].intent.clone();
                    return self.dispatch(s, intent, &words, false);
                }
                Pick::Cancel => return vec![print("OK, I changed nothing.")],
                Pick::Other => out.push(print(
                    "(Leaving that question; reading this as something new.)",
                )),
            },
            State::AwaitingIntent { .. } => out.push(print(
                "(Dropping the previous message, which had no answer yet.)",
            )),
            State::Idle => {}
        }
        let reading = self.read(s, &text);
        let is_quick = matches!(&reading, Reading::Intent(i) if quick(i));
        if self.llm_enabled && !is_quick {
            self.state = State::AwaitingIntent {
                words: text.clone(),
            };
            out.push(Effect::AskLlm { text });
            return out;
        }
        out.extend(self.act_on(s, reading, &text, false));
        out
    }

    /// Carry out a reading: an intent, a question back, or a refusal.
    fn act_on(
        &mut self,
        s: &mut Situation,
        reading: Reading,
        words: &str,
        after_llm: bool,
    ) -> Vec<Effect> {
        match reading {
            Reading::Intent(intent) => self.dispatch(s, intent, words, false),
            Reading::Ask(question) => {
                let text = question.text.clone();
                self.state = State::Clarifying {
                    question,
                    words: words.to_string(),
                };
                vec![print(text)]
            }
            Reading::Refuse(e) => vec![print(not_understood(&e, after_llm))],
        }
    }

    fn on_llm(&mut self, s: &mut Situation, reply: Result<Value, String>) -> Vec<Effect> {
        let State::AwaitingIntent { words } = std::mem::take(&mut self.state) else {
            return vec![print(
                "(Ignored a language-model reply nobody was waiting for.)",
            )];
        };
        let rules = self.read(s, &words);
        let problem = match reply.map(|v| parse_intent_json(&v, s.scene(), &words)) {
            Ok(Ok(intent)) => {
                let mut out = vec![Effect::Log(format!(
                    "intent of {words:?}: the LLM read {intent:?}; the rules read {rules:?}"
                ))];
                out.extend(self.checked(s, intent, rules, &words));
                return out;
            }
            Ok(Err(e)) | Err(e) => e,
        };
        let mut out = vec![
            Effect::Log(format!(
                "intent of {words:?}: the LLM's answer was unusable ({problem}); the rules read {rules:?}"
            )),
            print(format!(
                "(The language model's answer could not be used: {problem}. Using the built-in rules instead.)"
            )),
        ];
        out.extend(self.act_on(s, rules, &words, true));
        out
    }

    /// The LLM's reading, checked against the rules': when the rules read the opposite
    /// (the same construct the other way, say), the person is asked which was meant.
    fn checked(
        &mut self,
        s: &mut Situation,
        llm: Intent,
        rules: Reading,
        words: &str,
    ) -> Vec<Effect> {
        match rules {
            Reading::Intent(r) if conflicts(&llm, &r) => {
                let question = Question {
                    text: format!(
                        "I'm not sure what you mean: {} or {}?",
                        summary(s, &llm),
                        summary(s, &r)
                    ),
                    choices: vec![
                        crate::dialogue::parse::Choice {
                            label: summary(s, &llm),
                            keys: Vec::new(),
                            intent: llm,
                        },
                        crate::dialogue::parse::Choice {
                            label: summary(s, &r),
                            keys: Vec::new(),
                            intent: r,
                        },
                    ],
                };
                self.act_on(s, Reading::Ask(question), words, false)
            }
            _ => self.dispatch(s, llm, words, true),
        }
    }

    fn on_planned(
        &mut self,
        s: &Situation,
        arrangement: Vec<usize>,
        reward: f64,
        settled: Option<crate::planner::Settled>,
    ) -> Vec<Effect> {
        if let Err(e) = explain::check_arrangement(s.scene(), &arrangement) {
            return vec![print(format!(
                "The planner's answer is unusable ({e}); the plan is unchanged."
            ))];
        }
        let previous = self.plan.replace(arrangement);
        let previous_reward = self.reward.replace(reward);
        let text = match (previous, previous_reward) {
            (Some(prev), Some(r0)) => {
                let mut diff = self.diff(s, &prev, false);
                let mut full = self.diff(s, &prev, true);
                if let Some(k) = settled.filter(|k| k.kept() > 0) {
                    let kept = self.kept_note(s, &k, diff.starts_with("Nothing"));
                    diff.push(' ');
                    diff.push_str(&kept);
                    full.push(' ');
                    full.push_str(&kept);
                }
                self.last_diff = Some(full);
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

/// Whether two readings of one utterance contradict each other: a construct moved in
/// opposite directions, or a different object or place for the same kind of rule.
fn conflicts(a: &Intent, b: &Intent) -> bool {
    use crate::dialogue::intent::Direction;
    match (a, b) {
        (Intent::Reweight(x), Intent::Reweight(y)) => x.iter().any(|p| {
            y.iter().any(|q| {
                p.construct == q.construct
                    && (p.direction != q.direction || p.zero != q.zero)
                    && !(p.direction == Direction::Less && q.direction == Direction::Less)
            })
        }),
        (
            Intent::Pin {
                object: o1,
                receptacle: r1,
            },
            Intent::Pin {
                object: o2,
                receptacle: r2,
            },
        )
        | (
            Intent::Ban {
                object: o1,
                receptacle: r1,
            },
            Intent::Ban {
                object: o2,
                receptacle: r2,
            },
        ) => o1 != o2 || r1 != r2,
        (
            Intent::Pin {
                object: o1,
                receptacle: r1,
            },
            Intent::Ban {
                object: o2,
                receptacle: r2,
            },
        )
        | (
            Intent::Ban {
                object: o1,
                receptacle: r1,
            },
            Intent::Pin {
                object: o2,
                receptacle: r2,
            },
        ) => o1 == o2 && r1 == r2,
        _ => false,
    }
}

/// A reading in a few words, for a question back.
fn summary(s: &Situation, i: &Intent) -> String {
    use crate::dialogue::intent::Direction;
    let scene = s.scene();
    match i {
        Intent::Reweight(changes) => changes
            .iter()
            .map(|c| {
                let way = match (c.zero, c.direction) {
                    (true, _) => "not at all",
                    (_, Direction::More) => "more",
                    (_, Direction::Less) => "less",
                };
                format!("{} {way}", c.construct.title())
            })
            .collect::<Vec<_>>()
            .join(", "),
        Intent::Pin { object, receptacle } => format!(
            "always keep the {} {}",
            format::object_name(scene, *object),
            format::at_place(scene, *receptacle)
        ),
        Intent::Ban { object, receptacle } => format!(
            "never put the {} {}",
            format::object_name(scene, *object),
            format::at_place(scene, *receptacle)
        ),
        other => format!("{other:?}"),
    }
}

/// What an answer to a question back picks.
#[derive(Debug, PartialEq)]
enum Pick {
    Choice(usize),
    Cancel,
    Other,
}

fn pick(q: &Question, reply: &str) -> Pick {
    let words = crate::dialogue::parse::normalize(reply);
    let w: Vec<&str> = words
        .iter()
        .map(String::as_str)
        .filter(|t| {
            !matches!(
                *t,
                "the" | "one" | "i" | "mean" | "meant" | "please" | "," | "a"
            )
        })
        .collect();
    let ordinal = |t: &str| match t {
        "first" | "1" | "1st" | "former" => Some(0),
        "second" | "2" | "2nd" | "latter" | "other" => Some(1),
        "third" | "3" | "3rd" => Some(2),
        _ => None,
    };
    if let [t] = w.as_slice()
        && let Some(k) = ordinal(t)
        && k < q.choices.len()
    {
        return Pick::Choice(k);
    }
    if w.is_empty() {
        return Pick::Other;
    }
    if matches!(
        w.join(" ").as_str(),
        "no" | "neither"
            | "none"
            | "cancel"
            | "never mind"
            | "nevermind"
            | "forget it"
            | "neither of them"
            | "nothing"
    ) {
        return Pick::Cancel;
    }
    if w.len() > 6 {
        return Pick::Other;
    }
    let hits: Vec<usize> = q
        .choices
        .iter()
        .map(|c| {
            w.iter()
                .filter(|t| c.keys.iter().any(|k| crate::dialogue::names::word_eq(t, k)))
                .count()
        })
        .collect();
    let best = hits.iter().copied().max().unwrap_or(0);
    let winners: Vec<usize> = (0..hits.len()).filter(|&k| hits[k] == best).collect();
    match winners.as_slice() {
        [k] if best > 0 => Pick::Choice(*k),
        _ => Pick::Other,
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
