//! Current state of a profile, derived from its event stream (pure, no SQLite).
//!
//! Rules, for a user and a scene S (or `None` = all rooms):
//! - Events are taken in id order; only those whose scope is NULL or S count.
//! - An `undo` reverts its target (`undoes`), which is then skipped as if it never
//!   happened; `undo` and `imported` events are not themselves undoable.
//! - General answers (scope NULL) and S's answers are separate sets; a
//!   `questionnaire_restart` clears the answers of its own scope (the rows stay).
//! - Questionnaire weights: from S's answers if complete, else from the general answers
//!   if complete, else none.
//! - Current weights: the latest `weights_set` (either scope) made after the latest
//!   answer that left its set complete and after the latest `weights_reset`; else the
//!   questionnaire weights; else none.
//! - Facts: `usage_set` overrides usage; `pin` maps object → receptacle (a later pin of
//!   the object replaces it, `unpin` removes it); `ban`/`unban` add/remove
//!   (object, receptacle) pairs.
//! - Demonstrations ([`demonstrations`]): a `demo_add` of S counts unless it is undone
//!   or deleted by a `demo_delete` that is not itself undone; they are kept in id order.
//!   A demonstration belongs to one room, so the state for all rooms has none.

use super::demo::DemoPlacement;
use super::event::{Change, Event, EventId, Source};
use super::facts::Facts;
use crate::constructs::Weights;
use crate::questionnaire::{Answers, weights_from_answers};
use serde_json::Value;
use std::collections::BTreeSet;
use std::fmt;

/// Where the current weights come from.
#[derive(Debug, Clone, PartialEq)]
pub enum WeightsSource {
    /// No weights: the questionnaire is incomplete and none were set.
    None,
    /// Derived from the questionnaire answers of this scope (`None` = all rooms).
    Questionnaire { scope: Option<String> },
    /// Set explicitly by a `weights_set` event.
    Event {
        id: EventId,
        source: Source,
        scope: Option<String>,
        words: Option<String>,
    },
}

impl fmt::Display for WeightsSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WeightsSource::None => f.write_str("none"),
            WeightsSource::Questionnaire { scope: None } => {
                f.write_str("questionnaire (all rooms)")
            }
            WeightsSource::Questionnaire { scope: Some(s) } => write!(f, "questionnaire ({s})"),
            WeightsSource::Event { id, source, .. } => write!(f, "{source} (event {id})"),
        }
    }
}

/// The derived state of one profile for one scope.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileState {
    /// The scene the state was derived for (`None` = all rooms).
    pub scope: Option<String>,
    pub weights: Option<Weights>,
    pub weights_source: WeightsSource,
    /// Answers given for all rooms.
    pub general: Answers,
    /// The scene's own answers (`Some` iff `scope` is).
    pub scene: Option<Answers>,
    /// The answers in use ([`ProfileState::answers`]) are complete.
    pub complete: bool,
    /// Usage, pins and bans in force for the scope.
    pub facts: Facts,
    /// The scene's demonstrations in force, oldest first (none for all rooms).
    pub demonstrations: Vec<StoredDemo>,
}

/// A stored demonstration: a `demo_add` event's content and provenance.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredDemo {
    /// The id of its `demo_add` event: the demonstration's id.
    pub id: EventId,
    pub at: String,
    pub source: Source,
    /// The person's words (for `whereto demo add`: the file's name).
    pub words: Option<String>,
    pub scene: String,
    pub placements: Vec<DemoPlacement>,
}

impl StoredDemo {
    /// The demonstration by ids, `{"scene", "placements"}`, as stored (what
    /// `learn::Demonstration::parse` reads back against the scene).
    pub fn to_json(&self) -> Value {
        Change::DemoAdd {
            scene: self.scene.clone(),
            placements: self.placements.clone(),
        }
        .payload()
    }
}

impl ProfileState {
    /// The answer set in use and its scope: the scene's if complete, else the general
    /// ones if complete, else the scene's if it has any, else the general ones.
    pub fn answers(&self) -> (&Answers, Option<&str>) {
        let scope = self.scope.as_deref();
        match &self.scene {
            Some(s) if s.complete() => (s, scope),
            _ if self.general.complete() => (&self.general, None),
            Some(s) if !s.is_empty() => (s, scope),
            _ => (&self.general, None),
        }
    }

    /// The answers the questionnaire for this scope resumes from (the scene's own set
    /// when a scene was given, else the general set).
    pub fn own_answers(&self) -> &Answers {
        self.scene.as_ref().unwrap_or(&self.general)
    }
}

/// Ids of the events reverted by an `undo`.
pub fn undone_ids(events: &[Event]) -> BTreeSet<EventId> {
    events
        .iter()
        .filter(|e| matches!(e.change, Change::Undo))
        .filter_map(|e| e.undoes)
        .collect()
}

/// The event a new `undo` would revert: the latest undoable event not yet undone.
pub fn undo_target(events: &[Event]) -> Option<EventId> {
    let undone = undone_ids(events);
    events
        .iter()
        .rev()
        .find(|e| e.change.undoable() && !undone.contains(&e.id))
        .map(|e| e.id)
}

/// Derive the state for `scene` (`None` = all rooms) from a user's events in id order.
pub fn derive(events: &[Event], scene: Option<&str>) -> ProfileState {
    let undone = undone_ids(events);
    let mut d = Deriver::new(scene);
    for e in events {
        let in_scope = e.scope.is_none() || e.scope.as_deref() == scene;
        if in_scope && !undone.contains(&e.id) {
            d.apply(e);
        }
    }
    let mut st = d.finish();
    if scene.is_some() {
        st.demonstrations = demonstrations(events, scene);
    }
    st
}

/// The demonstrations in force, oldest first: of `scene`, or of every scene with
/// `None`. One counts when its `demo_add` is not undone and no `demo_delete` of it
/// (itself not undone, of any scope) exists; a `demo_add` whose scope is another scene
/// than its payload's is not a demonstration of either.
pub fn demonstrations(events: &[Event], scene: Option<&str>) -> Vec<StoredDemo> {
    let undone = undone_ids(events);
    let live = |e: &&Event| !undone.contains(&e.id);
    let deleted: BTreeSet<EventId> = events
        .iter()
        .filter(live)
        .filter_map(|e| match e.change {
            Change::DemoDelete { of } => Some(of),
            _ => None,
        })
        .collect();
    events
        .iter()
        .filter(live)
        .filter(|e| !deleted.contains(&e.id))
        .filter_map(|e| match &e.change {
            Change::DemoAdd {
                scene: s,
                placements,
            } if scene.is_none_or(|x| x == s) && e.scope.as_deref().is_none_or(|x| x == s) => {
                Some(StoredDemo {
                    id: e.id,
                    at: e.at.clone(),
                    source: e.source,
                    words: e.words.clone(),
                    scene: s.clone(),
                    placements: placements.clone(),
                })
            }
            _ => None,
        })
        .collect()
}

struct Deriver<'a> {
    scene: Option<&'a str>,
    general: Answers,
    scene_answers: Answers,
    manual: Option<(Weights, WeightsSource)>,
    facts: Facts,
}

impl<'a> Deriver<'a> {
    fn new(scene: Option<&'a str>) -> Self {
        Deriver {
            scene,
            general: Answers::new(),
            scene_answers: Answers::new(),
            manual: None,
            facts: Facts::default(),
        }
    }

    fn answers_of(&mut self, scope: &Option<String>) -> &mut Answers {
        if scope.is_some() {
            &mut self.scene_answers
        } else {
            &mut self.general
        }
    }

    fn apply(&mut self, e: &Event) {
        match &e.change {
            Change::Answer { item, value } => {
                let set = self.answers_of(&e.scope);
                // Stored answers were validated on the way in; a bad one is ignored.
                if set.set(item, *value).is_ok() && set.complete() {
                    self.manual = None;
                }
            }
            Change::QuestionnaireRestart => self.answers_of(&e.scope).clear(),
            Change::WeightsSet { weights } => {
                let src = WeightsSource::Event {
                    id: e.id,
                    source: e.source,
                    scope: e.scope.clone(),
                    words: e.words.clone(),
                };
                self.manual = Some((*weights, src));
            }
            Change::WeightsReset => self.manual = None,
            fact => self.facts.apply(fact),
        }
    }

    fn questionnaire_weights(&self) -> Option<(Weights, WeightsSource)> {
        let scene = self.scene.map(|s| (s, &self.scene_answers));
        if let Some((s, a)) = scene.filter(|(_, a)| a.complete()) {
            let w = weights_from_answers(a).ok()?;
            return Some((
                w,
                WeightsSource::Questionnaire {
                    scope: Some(s.to_string()),
                },
            ));
        }
        let w = weights_from_answers(&self.general).ok()?;
        Some((w, WeightsSource::Questionnaire { scope: None }))
    }

    fn finish(self) -> ProfileState {
        let (weights, weights_source) =
            match self.manual.clone().or_else(|| self.questionnaire_weights()) {
                Some((w, s)) => (Some(w), s),
                None => (None, WeightsSource::None),
            };
        let mut st = ProfileState {
            scope: self.scene.map(str::to_string),
            weights,
            weights_source,
            general: self.general,
            scene: self.scene.map(|_| self.scene_answers),
            complete: false,
            facts: self.facts,
            demonstrations: Vec::new(),
        };
        st.complete = st.answers().0.complete();
        st
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::questionnaire::ITEMS;
    use std::collections::BTreeMap;

    /// Builds event streams with increasing ids.
    #[derive(Default)]
    struct Stream(Vec<Event>);

    impl Stream {
        fn push(&mut self, change: Change, scope: Option<&str>) -> EventId {
            let id = self.0.len() as EventId + 1;
            let undoes = if matches!(change, Change::Undo) {
                undo_target(&self.0)
            } else {
                None
            };
            self.0.push(Event {
                id,
                at: "2025-01-01T00:00:00Z".into(),
                scope: scope.map(str::to_string),
                source: Source::Manual,
                words: None,
                change,
                undoes,
            });
            id
        }
        fn answer_all(&mut self, values: [u8; 12], scope: Option<&str>) {
            for (it, v) in ITEMS.iter().zip(values) {
                self.push(
                    Change::Answer {
                        item: it.id,
                        value: v,
                    },
                    scope,
                );
            }
        }
        fn set(&mut self, w: [f64; 4], scope: Option<&str>) -> EventId {
            self.push(
                Change::WeightsSet {
                    weights: Weights::new(w).unwrap(),
                },
                scope,
            )
        }
    }

    const P24: [u8; 12] = [4, 4, 5, 5, 5, 5, 2, 2, 3, 1, 1, 1];
    const FLAT: [u8; 12] = [3; 12];

    fn w(a: [f64; 4]) -> Option<Weights> {
        Some(Weights::new(a).unwrap())
    }

    fn p24() -> Option<Weights> {
        Some(weights_from_answers(&Answers::from_canonical(P24).unwrap()).unwrap())
    }

    #[test]
    fn empty_stream_has_no_weights() {
        let st = derive(&[], None);
        assert_eq!(st.weights, None);
        assert_eq!(st.weights_source, WeightsSource::None);
        assert!(!st.complete);
    }

    #[test]
    fn complete_answers_give_questionnaire_weights() {
        let mut s = Stream::default();
        s.answer_all(P24, None);
        let st = derive(&s.0, None);
        assert_eq!(st.weights, p24());
        assert_eq!(
            st.weights_source,
            WeightsSource::Questionnaire { scope: None }
        );
        assert!(st.complete);
    }

    #[test]
    fn partial_answers_give_none() {
        let mut s = Stream::default();
        s.push(
            Change::Answer {
                item: "spatial_1",
                value: 5,
            },
            None,
        );
        let st = derive(&s.0, None);
        assert_eq!(st.weights, None);
        assert_eq!(st.general.answered(), 1);
    }

    #[test]
    fn scene_answers_take_precedence_over_general() {
        let mut s = Stream::default();
        s.answer_all(FLAT, None);
        s.answer_all(P24, Some("kitchen"));
        let kitchen = derive(&s.0, Some("kitchen"));
        assert_eq!(kitchen.weights, p24());
        assert_eq!(
            kitchen.weights_source,
            WeightsSource::Questionnaire {
                scope: Some("kitchen".into())
            }
        );
        assert_eq!(kitchen.answers().1, Some("kitchen"));
        let living = derive(&s.0, Some("living_room"));
        assert_eq!(living.weights, Some(Weights::uniform()));
        assert_eq!(
            living.weights_source,
            WeightsSource::Questionnaire { scope: None }
        );
        assert_eq!(derive(&s.0, None).weights, Some(Weights::uniform()));
    }

    #[test]
    fn incomplete_scene_answers_fall_back_to_general() {
        let mut s = Stream::default();
        s.answer_all(FLAT, None);
        s.push(
            Change::Answer {
                item: "spatial_1",
                value: 5,
            },
            Some("kitchen"),
        );
        let st = derive(&s.0, Some("kitchen"));
        assert_eq!(st.weights, Some(Weights::uniform()));
        assert!(st.complete, "the answers in use (general) are complete");
        assert_eq!(st.own_answers().answered(), 1);
    }

    #[test]
    fn weights_set_overrides_until_reset() {
        let mut s = Stream::default();
        s.answer_all(P24, None);
        let id = s.set([1.0, 0.0, 0.0, 0.0], None);
        let st = derive(&s.0, None);
        assert_eq!(st.weights, w([1.0, 0.0, 0.0, 0.0]));
        assert!(matches!(st.weights_source, WeightsSource::Event { id: i, .. } if i == id));
        s.push(Change::WeightsReset, None);
        assert_eq!(derive(&s.0, None).weights, p24());
    }

    #[test]
    fn completing_the_questionnaire_supersedes_earlier_weights_set() {
        let mut s = Stream::default();
        s.set([1.0, 0.0, 0.0, 0.0], None);
        assert_eq!(derive(&s.0, None).weights, w([1.0, 0.0, 0.0, 0.0]));
        s.answer_all(P24, None);
        assert_eq!(derive(&s.0, None).weights, p24());
        // A set after completion wins again.
        s.set([0.0, 1.0, 0.0, 0.0], None);
        assert_eq!(derive(&s.0, None).weights, w([0.0, 1.0, 0.0, 0.0]));
    }

    #[test]
    fn scene_weights_set_applies_only_to_that_scene() {
        let mut s = Stream::default();
        s.answer_all(P24, None);
        s.set([0.0, 0.0, 1.0, 0.0], Some("kitchen"));
        assert_eq!(
            derive(&s.0, Some("kitchen")).weights,
            w([0.0, 0.0, 1.0, 0.0])
        );
        assert_eq!(derive(&s.0, Some("living_room")).weights, p24());
        assert_eq!(derive(&s.0, None).weights, p24());
    }

    #[test]
    fn undo_reverts_the_latest_change_including_answers() {
        let mut s = Stream::default();
        s.answer_all(P24, None);
        s.set([1.0, 0.0, 0.0, 0.0], None);
        s.push(Change::Undo, None);
        assert_eq!(derive(&s.0, None).weights, p24());
        // The next undo reverts the last answer, not the first undo.
        let u2 = s.push(Change::Undo, None);
        assert_eq!(s.0[u2 as usize - 1].undoes, Some(12));
        let st = derive(&s.0, None);
        assert_eq!(st.weights, None);
        assert_eq!(st.general.answered(), 11);
        assert_eq!(st.general.get(ITEMS[11].id), None);
    }

    #[test]
    fn undo_of_a_restart_brings_the_answers_back() {
        let mut s = Stream::default();
        s.answer_all(P24, None);
        s.push(Change::QuestionnaireRestart, None);
        let st = derive(&s.0, None);
        assert_eq!((st.weights, st.general.answered()), (None, 0));
        s.push(Change::Undo, None);
        assert_eq!(derive(&s.0, None).weights, p24());
    }

    #[test]
    fn restart_clears_only_its_scope() {
        let mut s = Stream::default();
        s.answer_all(FLAT, None);
        s.answer_all(P24, Some("kitchen"));
        s.push(Change::QuestionnaireRestart, Some("kitchen"));
        let st = derive(&s.0, Some("kitchen"));
        assert_eq!(st.weights, Some(Weights::uniform()));
        assert_eq!(st.own_answers().answered(), 0);
        assert!(st.general.complete());
    }

    #[test]
    fn undo_with_nothing_to_undo_targets_nothing() {
        let mut s = Stream::default();
        assert_eq!(undo_target(&s.0), None);
        s.push(
            Change::Imported {
                description: None,
                events: 0,
            },
            None,
        );
        assert_eq!(undo_target(&s.0), None);
    }

    fn demo(scene: &str, object: &str) -> Change {
        Change::DemoAdd {
            scene: scene.into(),
            placements: vec![DemoPlacement {
                object: object.into(),
                receptacle: "shelf".into(),
                position: None,
            }],
        }
    }

    fn ids(v: &[StoredDemo]) -> Vec<EventId> {
        v.iter().map(|d| d.id).collect()
    }

    #[test]
    fn demonstrations_in_force_follow_adds_deletes_and_undos() {
        let mut s = Stream::default();
        let a = s.push(demo("kitchen", "mug"), Some("kitchen"));
        let b = s.push(demo("kitchen", "plate"), Some("kitchen"));
        let c = s.push(demo("living_room", "book"), Some("living_room"));
        assert_eq!(ids(&derive(&s.0, Some("kitchen")).demonstrations), [a, b]);
        assert_eq!(ids(&derive(&s.0, Some("living_room")).demonstrations), [c]);
        assert!(derive(&s.0, None).demonstrations.is_empty());
        assert_eq!(ids(&demonstrations(&s.0, None)), [a, b, c]);
        // Deleting one, undoing the delete, undoing the add.
        s.push(Change::DemoDelete { of: a }, Some("kitchen"));
        assert_eq!(ids(&derive(&s.0, Some("kitchen")).demonstrations), [b]);
        s.push(Change::Undo, None);
        assert_eq!(ids(&derive(&s.0, Some("kitchen")).demonstrations), [a, b]);
        // The next undo reverts the latest change left: the living room's demonstration.
        s.push(Change::Undo, None);
        assert!(derive(&s.0, Some("living_room")).demonstrations.is_empty());
        assert_eq!(ids(&derive(&s.0, Some("kitchen")).demonstrations), [a, b]);
        s.push(Change::Undo, None);
        assert_eq!(ids(&derive(&s.0, Some("kitchen")).demonstrations), [a]);
        // A delete of any scope counts; a demo_add scoped to another scene does not.
        let d = s.push(demo("kitchen", "cup"), Some("living_room"));
        s.push(Change::DemoDelete { of: a }, None);
        assert!(derive(&s.0, Some("kitchen")).demonstrations.is_empty());
        assert!(ids(&demonstrations(&s.0, None)).iter().all(|&i| i != d));
        let st = derive(&s.0, Some("kitchen"));
        assert_eq!(st.weights, None, "demonstrations are not weights");
    }

    #[test]
    fn a_stored_demonstration_reads_back_as_its_payload() {
        let mut s = Stream::default();
        s.push(demo("kitchen", "mug"), Some("kitchen"));
        let d = &derive(&s.0, Some("kitchen")).demonstrations[0];
        assert_eq!(
            Change::from_parts("demo_add", &d.to_json()).unwrap(),
            demo("kitchen", "mug")
        );
    }

    #[test]
    fn facts_pins_bans_usage() {
        let mut s = Stream::default();
        let pin = |o: &str, r: &str| Change::Pin {
            object: o.into(),
            receptacle: r.into(),
        };
        s.push(pin("mug", "shelf"), None);
        s.push(pin("mug", "cabinet"), Some("kitchen"));
        s.push(pin("plate", "rack"), None);
        s.push(
            Change::Unpin {
                object: "plate".into(),
            },
            None,
        );
        s.push(
            Change::Ban {
                object: "knife".into(),
                receptacle: "table".into(),
            },
            None,
        );
        s.push(
            Change::Ban {
                object: "knife".into(),
                receptacle: "sofa".into(),
            },
            None,
        );
        s.push(
            Change::Unban {
                object: "knife".into(),
                receptacle: "sofa".into(),
            },
            None,
        );
        s.push(
            Change::UsageSet {
                object: "mug".into(),
                usage: 9.0,
            },
            None,
        );
        s.push(
            Change::UsageSet {
                object: "mug".into(),
                usage: 2.0,
            },
            Some("kitchen"),
        );
        let k = derive(&s.0, Some("kitchen"));
        assert_eq!(
            k.facts.pins,
            BTreeMap::from([("mug".to_string(), "cabinet".to_string())])
        );
        assert_eq!(
            k.facts.bans,
            BTreeSet::from([("knife".to_string(), "table".to_string())])
        );
        assert_eq!(k.facts.usage["mug"], 2.0);
        let g = derive(&s.0, None);
        assert_eq!(g.facts.pins["mug"], "shelf");
        assert_eq!(g.facts.usage["mug"], 9.0);
    }
}
