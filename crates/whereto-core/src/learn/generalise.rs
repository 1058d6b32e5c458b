//! What the objects the person has not shown learn from the ones they have, per object:
//! the priors of f1 and f4 conditioned on the demonstration, as the paper's commonsense
//! score is conditioned on the arrangement state and as TidyBot conditions its priors on
//! the person's examples (offline, by the similarity of the objects' descriptions rather
//! than by a summary an LLM wrote).
//!
//! For an object o not shown, each shown object j is evidence in proportion to
//! s(o, j) = [`sigma_from_cosine`] of their descriptions (0 for unrelated objects). Per
//! receptacle r, S_r = the largest s(o, j) over the shown objects j put in r; the
//! strength of the evidence is m = max_r S_r, the best receptacle r̂ its argmax, and
//! ĵ the shown object behind it.
//!
//! - **commonsense** (f4): `c'(o, r) = (m·S_r/m + κ_c·c(o, r)) / (m + κ_c)` with
//!   κ_c = 0.5: the population's score shrunk toward "where the similar things went".
//! - **v\*** (f1): `v*' = (m·v_ĵ + κ_v·v*) / (m + κ_v)` with κ_v = 0.5 (v_ĵ where ĵ was
//!   put); an object with no population prior takes v_ĵ.
//!
//! Below [`MIN_EVIDENCE`] nothing changes. Each changed value carries its reason ("like
//! the bananas, which you put there"), so explanations cite the demonstration.

use crate::scene::Scene;
use crate::scene::names_only::sigma_from_cosine;
use nalgebra::Vector3;

use super::similarity::Similarity;

/// Shrinkage of the commonsense score and of v* toward the similar shown objects.
pub const KAPPA_COMMONSENSE: f64 = 0.5;
pub const KAPPA_SPATIAL_SIMILAR: f64 = 0.5;
/// Weaker similarity than this is no evidence.
pub const MIN_EVIDENCE: f64 = 0.1;

/// Condition the f1 and f4 priors of the objects not shown (`shown[o] == None`) on the
/// similar shown ones; `points[j]`: where shown object j was put. Returns how many
/// objects changed.
pub fn condition_unshown(
    scene: &mut Scene,
    base: &Scene,
    shown: &[Option<usize>],
    points: &[Option<Vector3<f64>>],
    similarity: &Similarity,
) -> usize {
    let n = base.n_objects();
    let m_r = base.n_receptacles();
    let mut changed = 0;
    for o in (0..n).filter(|&o| shown[o].is_none()) {
        // S_r and the shown object behind it.
        let mut best: Vec<(f64, Option<usize>)> = vec![(0.0, None); m_r];
        for (j, r) in shown.iter().enumerate() {
            let Some(r) = *r else { continue };
            let (full, heads) = similarity.get(o, j);
            let s = sigma_from_cosine(full, heads);
            if s > best[r].0 {
                best[r] = (s, Some(j));
            }
        }
        let Some((r_hat, &(m, Some(j_hat)))) = best
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.0.total_cmp(&b.1.0))
        else {
            continue;
        };
        if m < MIN_EVIDENCE {
            continue;
        }
        changed += 1;
        let reason = format!("like the {}, which you put there", base.objects[j_hat].name);
        for (r, &(s_r, _)) in best.iter().enumerate() {
            let c = base.commonsense_score(o, r);
            let conditioned = (s_r + KAPPA_COMMONSENSE * c) / (m + KAPPA_COMMONSENSE);
            scene.set_commonsense(o, r, conditioned.clamp(0.0, 1.0));
            if r == r_hat {
                scene.commonsense_notes.insert((o, r), reason.clone());
            } else {
                scene.commonsense_notes.remove(&(o, r));
            }
        }
        if let Some(v) = points[j_hat] {
            let obj = &mut scene.objects[o];
            obj.spatial_prior = Some(match base.objects[o].spatial_prior {
                Some(pop) => (v * m + pop * KAPPA_SPATIAL_SIMILAR) / (m + KAPPA_SPATIAL_SIMILAR),
                None => v,
            });
            obj.spatial_anchor = Some(format!(
                "near the {}, where you put {}",
                base.objects[j_hat].name,
                if crate::explain::is_plural(&base.objects[j_hat]) {
                    "them"
                } else {
                    "it"
                }
            ));
        }
    }
    changed
}
