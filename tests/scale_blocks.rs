//! Room for big things: an object may take a block of adjacent cells of one surface.
//! Every planned arrangement is re-checked here from the raw geometry — no two objects
//! share a cell, every footprint lies inside its surface, clearances hold — independently
//! of the planner's own bookkeeping; satisfiability stays exact with blocks; and the
//! explanation "the only place it fits" is true in the physical sense.

use std::time::Duration;
use whereto::constructs::Weights;
use whereto::explain::explain_all;
use whereto::planner::{
    Budget, Constraints, PlanError, PlanOptions, PlannerKind, Problem, plan, replan,
};
use whereto::scene::{Scene, from_json_str, from_scene_file, synthetic::synthetic_with};

const E: f64 = 1e-9;

/// The physical check: for every object, its footprint (turned and folded as the plan
/// says; a folded shape must be the object's own `folded` size) centred at its planned
/// position lies inside its surface's rectangle, at the surface height, under the
/// clearance; no two footprints on one surface overlap; no cell is used twice.
fn assert_physically_feasible(scene: &Scene, arrangement: &[usize], label: &str) {
    assert_eq!(arrangement.len(), scene.n_objects(), "{label}");
    let mut rects: Vec<(usize, usize, [f64; 4])> = Vec::new();
    let mut cells = std::collections::BTreeSet::new();
    for (i, &s) in arrangement.iter().enumerate() {
        let o = &scene.objects[i];
        let slot = &scene.slots[s];
        let surface = &scene.receptacles[slot.receptacle].surfaces[slot.surface];
        let shape = scene
            .shape(i, s)
            .unwrap_or_else(|| panic!("{label}: {} does not fit slot {s} either way", o.id));
        let rotated = shape.rotated;
        let expected = if shape.folded { o.folded } else { Some(o.size) };
        assert_eq!(Some(shape.size), expected, "{label}: {}'s shape", o.id);
        let [w, d, h] = shape.size;
        let (fx, fy) = if rotated { (d, w) } else { (w, d) };
        let (x, y) = (slot.position.x, slot.position.y);
        let (cx, cy) = (surface.center.x, surface.center.y);
        let (ex, ey) = (surface.extent[0] / 2.0, surface.extent[1] / 2.0);
        assert!(
            x - fx / 2.0 >= cx - ex - E
                && x + fx / 2.0 <= cx + ex + E
                && y - fy / 2.0 >= cy - ey - E
                && y + fy / 2.0 <= cy + ey + E,
            "{label}: {} sticks out of its surface",
            o.id
        );
        assert!((slot.position.z - surface.center.z).abs() < E, "{label}");
        if let Some(c) = surface.clearance {
            assert!(h <= c + E, "{label}: {} is too tall", o.id);
        }
        for &c in &slot.cells {
            assert!(cells.insert(c), "{label}: cell {c} used twice");
        }
        rects.push((
            slot.receptacle,
            slot.surface,
            [x - fx / 2.0, x + fx / 2.0, y - fy / 2.0, y + fy / 2.0],
        ));
    }
    for a in 0..rects.len() {
        for b in a + 1..rects.len() {
            let (ra, sa, p) = rects[a];
            let (rb, sb, q) = rects[b];
            if ra == rb && sa == sb {
                let overlap_x = p[1].min(q[1]) - p[0].max(q[0]);
                let overlap_y = p[3].min(q[3]) - p[2].max(q[2]);
                assert!(
                    overlap_x <= E || overlap_y <= E,
                    "{label}: {} and {} overlap",
                    scene.objects[a].id,
                    scene.objects[b].id
                );
            }
        }
    }
    scene
        .check_arrangement(arrangement)
        .unwrap_or_else(|e| panic!("{label}: {e}"));
}

fn run_all(scene: &Scene, weights: Weights, constraints: Constraints, label: &str) {
    let p = Problem::new(scene, weights, constraints).expect("satisfiable");
    let mut previous: Option<Vec<usize>> = None;
    for kind in [PlannerKind::Mcts, PlannerKind::Greedy, PlannerKind::Exact] {
        // The exact solver gets only the time budget (without one it searches to the end).
        let budgets: &[Budget] = match kind {
            PlannerKind::Exact => &[Budget::time(Duration::from_millis(40))],
            _ => &[
                Budget::iterations(300),
                Budget::time(Duration::from_millis(40)),
            ],
        };
        for &budget in budgets {
            let opts = || PlanOptions {
                kind,
                seed: 3,
                budget,
                progress: None,
            };
            let pl = plan(&p, opts());
            assert_physically_feasible(scene, &pl.arrangement, &format!("{label} {kind:?}"));
            if let Some(prev) = &previous {
                let re = replan(&p.with_weights(Weights::uniform()), opts(), prev);
                assert_physically_feasible(scene, &re.arrangement, &format!("{label} replan"));
            }
            previous = Some(pl.arrangement);
        }
    }
}

#[test]
fn the_throw_pillow_fits_the_side_table_top_as_a_block() {
    let l = whereto::scenes::load_scene("living_room").expect("living room");
    let pillow = l.object_index("throw_pillow").expect("pillow");
    let side = l.receptacle_index("side_table").expect("side table");
    let on_side: Vec<usize> = l.fits[pillow]
        .iter()
        .copied()
        .filter(|&s| l.slots[s].receptacle == side)
        .collect();
    assert_eq!(
        on_side.len(),
        1,
        "one place on the side table: its whole top"
    );
    let slot = &l.slots[on_side[0]];
    assert_eq!(slot.span, [2, 1]);
    assert_eq!(slot.cells.len(), 2);
    assert!((slot.cell[0] - 0.45).abs() < E && (slot.cell[1] - 0.45).abs() < E);
    assert_eq!(l.rotated(pillow, on_side[0]), Some(false));
    // A fruit bowl is not a flat surface: nothing spans its cells.
    let k = whereto::scenes::load_scene("kitchen").expect("kitchen");
    let bowl = k.receptacle_index("bowl_on_kitchen_island").expect("bowl");
    assert!(
        k.slots
            .iter()
            .filter(|s| s.receptacle == bowl)
            .all(|s| s.cells.len() == 1)
    );
}

#[test]
fn only_place_it_fits_is_physically_true() {
    for id in ["kitchen", "living_room"] {
        let scene = whereto::scenes::load_scene(id).expect("reference scene");
        let w = Weights::uniform();
        let p = Problem::new(&scene, w, Constraints::default()).expect("satisfiable");
        let pl = plan(
            &p,
            PlanOptions {
                kind: PlannerKind::Mcts,
                seed: 7,
                budget: Budget::iterations(2000),
                progress: None,
            },
        );
        assert_physically_feasible(&scene, &pl.arrangement, id);
        for ex in explain_all(&scene, &w, &pl.arrangement, &Constraints::default()) {
            let recs: std::collections::BTreeSet<usize> = scene.fits[ex.object]
                .iter()
                .map(|&s| scene.slots[s].receptacle)
                .collect();
            if ex.text.contains("only place") {
                assert_eq!(recs.len(), 1, "{id}: {}", ex.text);
            }
            if let Some(alt) = &ex.runner_up {
                // The runner-up is a physically free place: no cell taken by another.
                for (j, &s) in pl.arrangement.iter().enumerate() {
                    if j != ex.object {
                        assert!(!scene.slots_overlap(s, alt.slot), "{id}: {}", ex.text);
                    }
                }
            }
        }
    }
}

#[test]
fn every_planner_packs_blocks_feasibly() {
    let l = whereto::scenes::load_scene("living_room").expect("living room");
    for w in [[0.25; 4], [0.1, 0.1, 0.1, 0.7], [0.7, 0.1, 0.1, 0.1]] {
        run_all(
            &l,
            Weights::new(w).expect("valid"),
            Constraints::default(),
            "living room",
        );
    }
    // Pin the pillow to the side table: it must take the whole top.
    let pillow = l.object_index("throw_pillow").expect("pillow");
    let side = l.receptacle_index("side_table").expect("side table");
    let pins = Constraints {
        pins: vec![(pillow, side)],
        bans: vec![],
    };
    run_all(&l, Weights::uniform(), pins, "living room, pillow pinned");
    for seed in [1, 2, 3] {
        let s = from_scene_file(synthetic_with(36, 6, seed, 0.25), "synthetic").expect("valid");
        assert!(s.slots.iter().any(|x| x.cells.len() > 1));
        run_all(
            &s,
            Weights::uniform(),
            Constraints::default(),
            "synthetic with blocks",
        );
    }
}

/// One 3 × 1 strip (three 0.2 m cells) and a single-cell stool; `objects` as JSON.
fn strip(objects: &str, commonsense: &str) -> String {
    format!(
        r#"{{"id": "strip", "objects": [{objects}],
        "receptacles": [
          {{"id": "shelf", "accessibility": 1, "surfaces": [{{"center": [0, 0, 1], "extent": [0.6, 0.2], "slots": [3, 1]}}]}},
          {{"id": "stool", "accessibility": 1, "surfaces": [{{"center": [2, 0, 0.5], "extent": [0.2, 0.2], "slots": [1, 1]}}]}}],
        "commonsense": [{commonsense}]}}"#
    )
}

fn cs(ids: &[&str]) -> String {
    ids.iter()
        .flat_map(|o| {
            ["shelf", "stool"]
                .map(|r| format!(r#"{{"object": "{o}", "receptacle": "{r}", "score": 0.5}}"#))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn obj(id: &str, w: f64) -> String {
    format!(r#"{{"id": "{id}", "size": [{w}, 0.15, 0.1], "usage": 1, "spatial_prior": [0, 0, 1]}}"#)
}

#[test]
fn satisfiability_is_exact_with_blocks() {
    // Two 0.35 m boards need two cells each of the three on the shelf: they cannot both
    // go there, though each alone fits and their first cells differ.
    let two = strip(
        &[obj("a", 0.35), obj("b", 0.35)].join(", "),
        &cs(&["a", "b"]),
    );
    let err = from_json_str(&two, "strip.json").expect_err("no room for both boards");
    assert!(err.to_string().contains("no arrangement"), "{err}");
    // One board and two small boxes: the board must take an end block, a box the stool.
    let fits = strip(
        &[obj("a", 0.35), obj("b", 0.1), obj("c", 0.1)].join(", "),
        &cs(&["a", "b", "c"]),
    );
    let scene = from_json_str(&fits, "strip.json").expect("satisfiable");
    run_all(&scene, Weights::uniform(), Constraints::default(), "strip");
    // Banning the small boxes from the stool leaves no room: a clear error, not a hang.
    let stool = scene.receptacle_index("stool").expect("stool");
    let bans = Constraints {
        pins: vec![],
        bans: vec![(1, stool), (2, stool)],
    };
    let err = Problem::new(&scene, Weights::uniform(), bans).expect_err("unsatisfiable");
    assert!(matches!(err, PlanError::Unsatisfiable { .. }), "{err}");
    assert!(err.to_string().contains("cannot all be placed"), "{err}");
}
