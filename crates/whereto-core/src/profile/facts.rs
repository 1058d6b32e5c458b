//! What a person has told whereto about one room, by id: how often they use things
//! (usage overrides), where things must go (pins) and must not go (bans). [`Facts::apply`]
//! is the one place a fact change takes effect: the store's derivation folds events
//! through it, and so does the conversation.

use super::event::Change;
use crate::constructs::Weights;
use std::collections::{BTreeMap, BTreeSet};

/// Usage overrides, pins and bans, by object and receptacle id.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Facts {
    /// Object id → uses per week (≥ 0).
    pub usage: BTreeMap<String, f64>,
    /// Object id → the receptacle id it always goes in.
    pub pins: BTreeMap<String, String>,
    /// (object id, receptacle id) pairs it never goes in.
    pub bans: BTreeSet<(String, String)>,
}

impl Facts {
    /// Apply one change; changes that are not facts (answers, weights, …) change nothing.
    pub fn apply(&mut self, change: &Change) {
        match change {
            Change::UsageSet { object, usage } => {
                self.usage.insert(object.clone(), *usage);
            }
            Change::Pin { object, receptacle } => {
                self.pins.insert(object.clone(), receptacle.clone());
            }
            Change::Unpin { object } => {
                self.pins.remove(object);
            }
            Change::Ban { object, receptacle } => {
                self.bans.insert((object.clone(), receptacle.clone()));
            }
            Change::Unban { object, receptacle } => {
                self.bans.remove(&(object.clone(), receptacle.clone()));
            }
            Change::BanAll {
                objects,
                receptacle,
            } => {
                for object in objects {
                    self.bans.insert((object.clone(), receptacle.clone()));
                }
            }
            Change::Answer { .. }
            | Change::QuestionnaireRestart
            | Change::WeightsSet { .. }
            | Change::WeightsReset
            | Change::Undo
            | Change::Imported { .. }
            | Change::DemoAdd { .. }
            | Change::DemoDelete { .. } => {}
        }
    }

    pub fn is_empty(&self) -> bool {
        self.usage.is_empty() && self.pins.is_empty() && self.bans.is_empty()
    }
}

/// The weights and facts a plan is made with.
#[derive(Debug, Clone, PartialEq)]
pub struct Preferences {
    pub weights: Weights,
    pub facts: Facts,
}

impl Preferences {
    /// Weights and no facts.
    pub fn new(weights: Weights) -> Preferences {
        Preferences {
            weights,
            facts: Facts::default(),
        }
    }

    /// Apply one change: `weights_set` replaces the weights, facts go to [`Facts::apply`].
    pub fn apply(&mut self, change: &Change) {
        match change {
            Change::WeightsSet { weights } => self.weights = *weights,
            other => self.facts.apply(other),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn facts_follow_changes() {
        let mut f = Facts::default();
        let pin = |o: &str, r: &str| Change::Pin {
            object: o.into(),
            receptacle: r.into(),
        };
        f.apply(&pin("mug", "shelf"));
        f.apply(&pin("mug", "sink"));
        assert_eq!(f.pins["mug"], "sink");
        f.apply(&Change::Unpin {
            object: "mug".into(),
        });
        assert!(f.pins.is_empty());
        f.apply(&Change::Ban {
            object: "mug".into(),
            receptacle: "floor".into(),
        });
        f.apply(&Change::UsageSet {
            object: "mug".into(),
            usage: 7.0,
        });
        assert_eq!(f.usage["mug"], 7.0);
        assert!(f.bans.contains(&("mug".into(), "floor".into())));
        f.apply(&Change::Unban {
            object: "mug".into(),
            receptacle: "floor".into(),
        });
        assert!(f.bans.is_empty());
        f.apply(&Change::WeightsReset);
        assert_eq!(f.usage.len(), 1);
    }

    #[test]
    fn preferences_take_weights_and_facts() {
        let mut p = Preferences::new(Weights::uniform());
        let w = Weights::new([1.0, 0.0, 0.0, 0.0]).expect("valid");
        p.apply(&Change::WeightsSet { weights: w });
        p.apply(&Change::UsageSet {
            object: "mug".into(),
            usage: 2.0,
        });
        assert_eq!(p.weights, w);
        assert_eq!(p.facts.usage["mug"], 2.0);
    }
}
