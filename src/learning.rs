//! The shell side of learning from demonstrations: the similarity of the room's objects
//! (sentence embeddings of "name (tags)" and of the head nouns, and of the receptacles'
//! names, with the default backend:
//! the local model when installed, else the lexical fallback; cached in the store when
//! there is one), which the core uses to generalise from the objects shown to the rest.

use crate::dialogue::semantic::cosine;
use crate::embed::{CachedEmbedder, EmbedSettings, Embedder, build_embedder};
use crate::learn::Similarity;
use crate::scene::Scene;
use crate::store::Store;
use whereto_core::scene::names_only::head_noun;

/// How an object is described for similarity: its name, and its tags.
pub fn description(scene: &Scene, o: usize) -> String {
    let obj = &scene.objects[o];
    let tags: Vec<&str> = obj
        .tags
        .iter()
        .map(String::as_str)
        .filter(|t| !matches!(*t, "plural" | "singular"))
        .collect();
    if tags.is_empty() {
        obj.name.clone()
    } else {
        format!("{} ({})", obj.name, tags.join(", "))
    }
}

/// The objects' similarity, or why there is none (no embedding backend could be built or
/// asked).
pub fn similarity(scene: &Scene, store: Option<&Store>) -> Result<(Similarity, String), String> {
    let resolved = EmbedSettings::default()
        .resolve()
        .map_err(|e| e.to_string())?;
    let (embedder, _) = build_embedder(&resolved).map_err(|e| e.to_string())?;
    let n = scene.n_objects();
    let m = scene.n_receptacles();
    let texts: Vec<String> = (0..n)
        .map(|o| description(scene, o))
        .chain((0..n).map(|o| head_noun(&scene.objects[o].name)))
        .chain(scene.receptacles.iter().map(|r| r.name.clone()))
        .collect();
    let refs: Vec<&str> = texts.iter().map(String::as_str).collect();
    let vectors = match store {
        Some(store) => CachedEmbedder::new(embedder.as_ref(), store).embed(&refs),
        None => embedder.embed(&refs),
    }
    .map_err(|e| e.to_string())?;
    let row = |a: usize| -> Vec<f32> { (0..n).map(|b| cosine(&vectors[a], &vectors[b])).collect() };
    let full: Vec<Vec<f32>> = (0..n).map(row).collect();
    let heads: Vec<Vec<f32>> = (0..n)
        .map(|a| {
            (0..n)
                .map(|b| cosine(&vectors[n + a], &vectors[n + b]))
                .collect()
        })
        .collect();
    let rec: Vec<Vec<f32>> = (0..n)
        .map(|a| {
            (0..m)
                .map(|r| cosine(&vectors[a], &vectors[2 * n + r]))
                .collect()
        })
        .collect();
    Similarity::new(full, heads)
        .and_then(|s| {
            if m > 0 {
                s.with_receptacles(rec)
            } else {
                Some(s)
            }
        })
        .map(|s| (s, embedder.model_id().to_string()))
        .ok_or_else(|| "the similarity table is not square".to_string())
}
