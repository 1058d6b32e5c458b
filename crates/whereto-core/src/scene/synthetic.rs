//! Seeded synthetic scenes for benchmarks and property tests (N objects, M receptacles).
//! Objects fall into categories; same-category objects attract, a few category pairs
//! repel, and each category has a couple of preferred receptacles — so the reward has
//! structure to find, like a real room.

use super::model::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;

/// Build a synthetic scene file with `n` objects and `m` receptacles (deterministic in `seed`).
pub fn synthetic(n: usize, m: usize, seed: u64) -> SceneFile {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n_cat = (n / 5).clamp(1, 12);
    let cat: Vec<usize> = (0..n).map(|i| i % n_cat).collect();
    // Enough room: about 1.6 N slots of 0.3 m cells spread over the receptacles.
    let cells_each = ((1.6 * n as f64) / m as f64).ceil().max(1.0) as usize;
    let receptacles: Vec<ReceptacleFile> = (0..m)
        .map(|j| {
            let z = [0.1, 0.45, 0.75, 0.9, 0.9, 1.1, 1.5, 1.8][rng.random_range(0..8)];
            let access =
                [Access::Open, Access::Open, Access::Drawer, Access::Door][rng.random_range(0..4)];
            ReceptacleFile {
                id: format!("r{j:03}"),
                name: None,
                access: Some(access),
                accessibility: None,
                surfaces: vec![SurfaceFile {
                    name: None,
                    center: [rng.random_range(0.3..5.7), rng.random_range(0.3..4.7), z],
                    extent: [0.3 * cells_each as f64, 0.3],
                    clearance: None,
                    slots: None,
                }],
                tags: vec![],
            }
        })
        .collect();
    let objects: Vec<ObjectFile> = (0..n)
        .map(|i| ObjectFile {
            id: format!("o{i:03}"),
            name: None,
            size: [
                rng.random_range(0.05..0.28),
                rng.random_range(0.05..0.28),
                rng.random_range(0.03..0.3),
            ],
            usage: [0.25, 1.0, 3.0, 7.0, 14.0][rng.random_range(0..5)],
            spatial_prior: [
                rng.random_range(0.0..6.0),
                rng.random_range(0.0..5.0),
                rng.random_range(0.0..2.0),
            ],
            spatial_anchor: None,
            tags: vec![format!("category{}", cat[i])],
        })
        .collect();
    let mut affinities = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let v = if cat[i] == cat[j] {
                rng.random_range(0.5..0.9)
            } else if (cat[i] + cat[j]) % 7 == 3 {
                -rng.random_range(0.3..0.8)
            } else {
                continue;
            };
            affinities.push(AffinityFile {
                a: objects[i].id.clone(),
                b: objects[j].id.clone(),
                value: v,
                reason: None,
            });
        }
    }
    let preferred: Vec<[usize; 2]> = (0..n_cat)
        .map(|_| [rng.random_range(0..m), rng.random_range(0..m)])
        .collect();
    let mut commonsense = Vec::with_capacity(n * m);
    for i in 0..n {
        for (j, rec) in receptacles.iter().enumerate() {
            let base: f64 = if preferred[cat[i]].contains(&j) {
                rng.random_range(0.7..1.0)
            } else {
                rng.random_range(0.0..0.5)
            };
            commonsense.push(CommonsenseFile {
                object: objects[i].id.clone(),
                receptacle: rec.id.clone(),
                score: base,
                note: None,
            });
        }
    }
    let mut provenance = BTreeMap::new();
    provenance.insert(
        "generator".to_string(),
        serde_json::json!({"kind": "synthetic", "n": n, "m": m, "seed": seed}),
    );
    SceneFile {
        id: format!("synthetic_n{n}_m{m}_s{seed}"),
        name: Some(format!("synthetic N={n} M={m}")),
        description: None,
        reach: None,
        slot_pitch: None,
        objects,
        receptacles,
        affinities,
        commonsense,
        initial: None,
        provenance,
    }
}
