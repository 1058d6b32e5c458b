//! What the person would do best to show next ([`whereto_core::learn::ask`]), from the
//! session's room as it plans it: the learned priors when there are demonstrations, the
//! room's own otherwise.

use super::Session;
use crate::learn::ask::Question;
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
        self.ensure_similarity(store);
        let shown = self.objects_shown();
        crate::learn::ask::questions(self.scene(), &shown, self.similarity.as_ref())
    }

    /// Whether some demonstration of the session shows each object.
    pub fn objects_shown(&self) -> Vec<bool> {
        crate::learn::Demonstration::merge(&self.demonstrations)
            .receptacle_of(self.scene().n_objects())
            .iter()
            .map(Option::is_some)
            .collect()
    }

    /// The similarity of the room's objects (by their population priors' descriptions),
    /// computed once per session (a notice when there is no embedding backend: then the
    /// objects not shown learn nothing from the ones shown).
    pub(super) fn ensure_similarity(&mut self, store: Option<&Store>) {
        if self.similarity.is_some() {
            return;
        }
        let population = self.population.as_ref().unwrap_or(self.situation.base());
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
