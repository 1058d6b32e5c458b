//! What the person would do best to show next ([`whereto_core::learn::ask`]), from the
//! session's room as it plans it: the learned priors when there are demonstrations, the
//! room's own otherwise.

use super::Session;
use crate::learn::ask::Question;
use crate::scene::Scene;
use crate::store::Store;

impl Session {
    /// The objects no demonstration of the session showed, most worth showing first
    /// ([`whereto_core::learn::ask::questions`]). Learns from the session's
    /// demonstrations first ([`Session::learn`], so that the margins are those of the
    /// priors as they now are); the similarity of the room's objects is computed once
    /// and kept (cached in `store` when there is one). Without it (no embedding backend),
    /// the least sure object comes first, and a notice says why.
    pub fn questions(&mut self, store: Option<&Store>) -> Vec<Question> {
        if !self.demonstrations.is_empty() {
            self.learn(store);
        }
        let population = self
            .population
            .clone()
            .unwrap_or_else(|| (**self.situation.base()).clone());
        self.ensure_similarity(&population, store);
        let scene = self.scene();
        let mut shown = vec![false; scene.n_objects()];
        for d in &self.demonstrations {
            for p in &d.placements {
                if let Some(s) = shown.get_mut(p.object) {
                    *s = true;
                }
            }
        }
        crate::learn::ask::questions(scene, &shown, self.similarity.as_ref())
    }

    /// The similarity of `population`'s objects, computed once per session (a notice
    /// when there is no embedding backend: then the objects not shown learn nothing
    /// from the ones shown).
    pub(super) fn ensure_similarity(&mut self, population: &Scene, store: Option<&Store>) {
        if self.similarity.is_some() {
            return;
        }
        match crate::learning::similarity(population, store) {
            Ok((s, notices)) => {
                self.similarity = Some(s);
                self.notice_once(notices);
            }
            Err(why) => self.notices.push(format!(
                "objects not shown learn nothing from the ones shown: no sentence embeddings ({why})"
            )),
        }
    }
}
