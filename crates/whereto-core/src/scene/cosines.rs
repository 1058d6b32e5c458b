//! How a names-only room's priors follow from how alike names are: the documented
//! mappings from the sentence embeddings' cosines (and WordNet's kinship) to σ and to the
//! commonsense score, and the one rule that says when WordNet, not the embeddings,
//! decided that two names are alike.

/// Affinity σ of two objects from the cosine of their names: below 0.35 nothing, above
/// that rising linearly to 1 at 0.75; the head nouns count too ("dark purple shirt" and
/// "yellow shirt" share "shirt", at 0.9 of its weight).
pub fn sigma_from_cosine(full: f32, heads: f32) -> f64 {
    let c = f64::from(full.max(0.9 * heads));
    ((c - 0.35) / 0.40).clamp(0.0, 1.0)
}

/// An embedding cosine `c` of two names raised to their kinship `k` in WordNet: the
/// larger, so that the more knowing source counts (the mean, 0.8/0.2 blends, a
/// noisy-or and a 0.1·k tie-break were measured and dropped: `docs/learning.md`).
pub fn with_kinship(c: f32, k: f32) -> f32 {
    c.max(k)
}

/// Did the names' kinship in WordNet, `k`, decide how alike two objects are, rather than
/// their embeddings? It did when it is at least both cosines as [`sigma_from_cosine`]
/// counts them: the whole names', and the head nouns' at 0.9. The one rule behind every
/// "kinds of pan" an explanation or an affinity's reason claims.
pub fn kin_decides(k: f32, full: f32, heads: f32) -> bool {
    k >= full && k >= 0.9 * heads
}

/// Commonsense of an object on a receptacle from the cosine of their names (typically
/// 0.1–0.5 for MiniLM): 0.5 at the object's mean over the room's receptacles, ±0.15 of
/// cosine moving it ±0.5, clamped to [0.05, 0.95].
pub fn commonsense_from_cosines(cos: &[f32]) -> Vec<f64> {
    let mean = cos.iter().map(|&c| f64::from(c)).sum::<f64>() / cos.len().max(1) as f64;
    cos.iter()
        .map(|&c| (0.5 + (f64::from(c) - mean) / 0.3).clamp(0.05, 0.95))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigma_rises_from_0_35_to_0_75_and_the_head_counts_at_0_9() {
        assert_eq!(sigma_from_cosine(0.35, 0.0), 0.0);
        assert!((sigma_from_cosine(0.55, 0.0) - 0.5).abs() < 1e-6);
        assert_eq!(sigma_from_cosine(0.9, 0.0), 1.0);
        // "dark purple shirt" ~ "yellow shirt": the heads are the same word.
        assert!((sigma_from_cosine(0.2, 1.0) - 1.0).abs() < 1e-6);
        assert!((sigma_from_cosine(0.2, 0.5) - 0.25).abs() < 1e-6);
    }

    #[test]
    fn wordnet_decides_only_where_it_is_at_least_both_cosines() {
        // "wok" ~ "frying pan": MiniLM 0.18, WordNet 0.65.
        assert!(kin_decides(0.65, 0.18, 0.18));
        // Two shirts: the same head noun (0.9 · 1.0) says more than the kinship.
        assert!(!kin_decides(0.65, 0.18, 1.0));
        // The whole names are nearer than WordNet finds them.
        assert!(!kin_decides(0.5, 0.6, 0.1));
        assert!(kin_decides(0.5, 0.5, 0.0), "a tie goes to the kinship");
    }

    #[test]
    fn commonsense_centres_each_object_on_its_mean_cosine() {
        let c = commonsense_from_cosines(&[0.2, 0.35, 0.5]);
        assert!((c[1] - 0.5).abs() < 1e-6);
        assert!(
            (c[0] - 0.05).abs() < 1e-6 && (c[2] - 0.95).abs() < 1e-6,
            "{c:?}"
        );
        assert!(commonsense_from_cosines(&[]).is_empty());
    }
}
