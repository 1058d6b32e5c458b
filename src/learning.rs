//! The shell side of learning from demonstrations: the similarity of the room's objects
//! (sentence embeddings of "name (tags)" and of the head nouns, and of the receptacles'
//! names, with the default backend, each raised to the names' kinship in WordNet where
//! that is higher:
//! the local model when installed, else the lexical fallback; cached in the store when
//! there is one), which the core uses to generalise from the objects shown to the rest.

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

/// The objects' similarity and the embedding backend's notices (the lexical fallback's,
/// when the model is not installed), or why there is none (no embedding backend could be
/// built or asked).
pub fn similarity(
    scene: &Scene,
    store: Option<&Store>,
) -> Result<(Similarity, Vec<String>), String> {
    let resolved = EmbedSettings::default()
        .resolve()
        .map_err(|e| e.to_string())?;
    let (embedder, notices) = build_embedder(&resolved).map_err(|e| e.to_string())?;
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
        None => crate::vectors_kept::embed(embedder.as_ref(), &refs),
    }
    .map_err(|e| e.to_string())?;
    // Unit vectors once, then dot products over each table's upper triangle: at
    // whole-home scale (N = 1000) these tables are millions of cosines.
    let dim = vectors.first().map_or(0, Vec::len);
    let units: Vec<Vec<f32>> = vectors.iter().map(|v| unit(v, dim)).collect();
    let table = |offset: usize| -> Vec<Vec<f32>> {
        let mut t = vec![vec![0.0f32; n]; n];
        for a in 0..n {
            t[a][a] = dot(&units[offset + a], &units[offset + a]);
            for b in a + 1..n {
                let c = dot(&units[offset + a], &units[offset + b]);
                t[a][b] = c;
                t[b][a] = c;
            }
        }
        t
    };
    let (full, heads) = (table(0), table(n));
    let receptacle_names: Vec<&str> = scene.receptacles.iter().map(|r| r.name.as_str()).collect();
    let groups = whereto_core::scene::place_names::PlaceGroups::of(&receptacle_names);
    let rec: Vec<Vec<f32>> = (0..n)
        .map(|a| {
            let mut row: Vec<f32> = (0..m).map(|r| dot(&units[a], &units[2 * n + r])).collect();
            groups.pool(&mut row);
            row
        })
        .collect();
    let names: Vec<&str> = scene.objects.iter().map(|o| o.name.as_str()).collect();
    Similarity::new(full, heads)
        .and_then(|s| {
            if m > 0 {
                s.with_receptacles(rec)
            } else {
                Some(s)
            }
        })
        .map(|mut s| {
            s.with_wordnet(&names);
            (s, notices)
        })
        .ok_or_else(|| "the similarity table is not square".to_string())
}

/// `v` scaled to length 1 (all zeros when it is zero, empty or not `dim` long, as
/// [`whereto_core::dialogue::semantic::cosine`] treats such vectors).
fn unit(v: &[f32], dim: usize) -> Vec<f32> {
    let norm = v.iter().map(|x| x * x).sum::<f32>().sqrt();
    if v.len() != dim || v.is_empty() || norm <= 0.0 || !norm.is_finite() {
        return vec![0.0; dim];
    }
    v.iter().map(|x| x / norm).collect()
}

fn dot(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use whereto_core::dialogue::semantic::cosine;

    #[test]
    fn unit_dot_is_the_cosine() {
        let (a, b) = (vec![1.0f32, 2.0, 3.0], vec![-2.0f32, 0.5, 4.0]);
        let c = dot(&unit(&a, 3), &unit(&b, 3));
        assert!((c - cosine(&a, &b)).abs() < 1e-6);
        assert_eq!(dot(&unit(&[0.0, 0.0, 0.0], 3), &unit(&b, 3)), 0.0);
        assert_eq!(
            unit(&[1.0, 2.0], 3),
            vec![0.0; 3],
            "a vector of another length"
        );
    }
}
