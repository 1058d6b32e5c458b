//! Seeded synthetic scenes for benchmarks and property tests (N objects, M receptacles).
//! Objects fall into categories of five; same-category objects attract, a few category
//! pairs (within groups of twelve categories) repel, and each category has a couple of
//! preferred receptacles — so the reward has structure to find, like a real room. Every
//! object has a bounded number of partners, so affinities grow with N, not N², and the
//! commonsense table is written as rows: the file of the largest scene the generator
//! accepts (1,000 objects, 500 receptacles) stays well under the loader's size limit.

use super::model::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;

/// Millimetre / 0.001 resolution: plenty for priors and sizes, and short in JSON.
fn r3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// Build a synthetic scene file with `n` objects and `m` receptacles (deterministic in `seed`).
pub fn synthetic(n: usize, m: usize, seed: u64) -> SceneFile {
    synthetic_with(n, m, seed, 0.0)
}

/// [`synthetic`] where a fraction `big` of the objects (every k-th one) is larger than a
/// cell (35–58 cm long), so that it needs a block of two adjacent cells.
pub fn synthetic_with(n: usize, m: usize, seed: u64, big: f64) -> SceneFile {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n_cat = (n / 5).max(1);
    let cat: Vec<usize> = (0..n).map(|i| i % n_cat).collect();
    // Enough room: about 1.6 N cells of 0.3 m spread over the receptacles.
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
                    center: [
                        r3(rng.random_range(0.3..5.7)),
                        r3(rng.random_range(0.3..4.7)),
                        z,
                    ],
                    extent: [r3(0.3 * cells_each as f64), 0.3],
                    clearance: None,
                    slots: Some([cells_each.min(64), 1]),
                    spanning: None,
                }],
                tags: vec![],
            }
        })
        .collect();
    let every = if big > 0.0 && cells_each >= 2 {
        (1.0 / big).round().max(1.0) as usize
    } else {
        0
    };
    let objects: Vec<ObjectFile> = (0..n)
        .map(|i| {
            let long = if every > 0 && i % every == every - 1 {
                rng.random_range(0.35..0.58)
            } else {
                rng.random_range(0.05..0.28)
            };
            ObjectFile {
                id: format!("o{i:03}"),
                name: None,
                size: [
                    r3(long),
                    r3(rng.random_range(0.05..0.28)),
                    r3(rng.random_range(0.03..0.3)),
                ],
                folded: None,
                usage: [0.25, 1.0, 3.0, 7.0, 14.0][rng.random_range(0..5)],
                spatial_prior: Some([
                    r3(rng.random_range(0.0..6.0)),
                    r3(rng.random_range(0.0..5.0)),
                    r3(rng.random_range(0.0..2.0)),
                ]),
                spatial_anchor: None,
                tags: vec![format!("category{}", cat[i])],
            }
        })
        .collect();
    // Categories interact only within their group of twelve (all of them below 65
    // objects), which bounds every object's partners.
    let mut affinities = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (cat[i], cat[j]);
            let v = if a == b {
                rng.random_range(0.5..0.9)
            } else if a / 12 == b / 12 && (a % 12 + b % 12) % 7 == 3 {
                -rng.random_range(0.3..0.8)
            } else {
                continue;
            };
            affinities.push(AffinityFile {
                a: objects[i].id.clone(),
                b: objects[j].id.clone(),
                value: r3(v),
                reason: None,
            });
        }
    }
    let preferred: Vec<[usize; 2]> = (0..n_cat)
        .map(|_| [rng.random_range(0..m), rng.random_range(0..m)])
        .collect();
    let mut rows = BTreeMap::new();
    for i in 0..n {
        let row: Vec<f64> = (0..m)
            .map(|j| {
                r3(if preferred[cat[i]].contains(&j) {
                    rng.random_range(0.7..1.0)
                } else {
                    rng.random_range(0.0..0.5)
                })
            })
            .collect();
        rows.insert(objects[i].id.clone(), row);
    }
    let mut provenance = BTreeMap::new();
    provenance.insert(
        "generator".to_string(),
        serde_json::json!({"kind": "synthetic", "n": n, "m": m, "seed": seed, "big": big}),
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
        commonsense: Vec::new(),
        commonsense_rows: Some(rows),
        initial: None,
        provenance,
    }
}
