//! `whereto bench`'s whole home given as names: 1,000 things (25 colours × 40 kinds of
//! thing, "red mug" … "mint drum") in 40 receptacles (twenty named for what they hold,
//! twenty "storage box 1" … "storage box 20", which only their examples could tell
//! apart), embedded with the lexical fallback so that the row is the same on every
//! machine. A cell for every object in every receptacle would be 40,000 cells, so each
//! holds 125 (`scene::names_layout`).
//!
//! In such a room every slot of a receptacle has the same unary term, and the planners'
//! scans used to price every slot's pairs. The row times greedy and MCTS (the default
//! 2,000 iterations) with the pruning by `Evaluator::pair_floor` and without it
//! (`Problem::without_pair_floors`), checks that both give the same plan, and explains
//! every placement (`bench_explain::explain_row`).

use crate::constructs::Weights;
use crate::planner::mcts::{MctsConfig, mcts};
use crate::planner::{Budget, Constraints, Plan, Problem, greedy};
use serde_json::{Value, json};
use std::time::Instant;

const COLOURS: [&str; 25] = [
    "red", "blue", "green", "black", "white", "grey", "pink", "brown", "yellow", "orange",
    "purple", "navy", "beige", "gold", "silver", "teal", "cream", "olive", "maroon", "tan",
    "ivory", "coral", "lilac", "amber", "mint",
];

const THINGS: [&str; 40] = [
    "mug", "plate", "towel", "shirt", "sock", "book", "pen", "cup", "bowl", "lamp", "box", "bag",
    "hat", "scarf", "glove", "spoon", "fork", "knife", "jar", "tin", "bottle", "brush", "comb",
    "candle", "vase", "pillow", "blanket", "basket", "folder", "ruler", "stapler", "notebook",
    "torch", "cable", "charger", "toy", "puzzle", "ball", "kite", "drum",
];

const NAMED: [&str; 20] = [
    "kitchen drawer",
    "top shelf",
    "bottom shelf",
    "wardrobe",
    "toy box",
    "bookshelf",
    "garage rack",
    "bathroom cabinet",
    "fridge",
    "pantry",
    "desk drawer",
    "laundry basket",
    "shoe rack",
    "coat hooks",
    "tool chest",
    "medicine cabinet",
    "spice rack",
    "sideboard",
    "linen cupboard",
    "under the bed",
];

/// The room, as a names-only scene file.
pub fn room() -> Value {
    let objects: Vec<String> = COLOURS
        .iter()
        .flat_map(|c| THINGS.iter().map(move |t| format!("{c} {t}")))
        .collect();
    let receptacles: Vec<String> = NAMED
        .iter()
        .map(|r| r.to_string())
        .chain((1..=20).map(|k| format!("storage box {k}")))
        .collect();
    json!({"id": "whole_home", "name": "Whole home", "receptacles": receptacles, "objects": objects})
}

fn timed(f: impl FnOnce() -> Plan) -> (Plan, f64) {
    let t = Instant::now();
    let plan = f();
    (plan, t.elapsed().as_secs_f64() * 1000.0)
}

/// The row: see the module's notes. `quick` leaves out MCTS without the floors.
pub fn row(quick: bool) -> Value {
    let t = Instant::now();
    let scene = match crate::scenes::scene_with_embedder(
        &room(),
        "whole home (bench)",
        &crate::embed::LexicalEmbedder,
    ) {
        Ok(s) => s,
        Err(e) => return json!({"error": e.to_string()}),
    };
    let scene_ms = t.elapsed().as_secs_f64() * 1000.0;
    let weights = Weights::uniform();
    let Ok(p) = Problem::new(&scene, weights, Constraints::default()) else {
        return json!({"error": "the bench's whole home is unsatisfiable"});
    };
    let bare = p.without_pair_floors();
    let (g, greedy_ms) = timed(|| greedy(&p.with_weights(weights)));
    let (g0, greedy0_ms) = timed(|| greedy(&bare.with_weights(weights)));
    let cfg = MctsConfig {
        seed: 1,
        budget: Budget::iterations(crate::planner::DEFAULT_ITERATIONS),
        ..MctsConfig::default()
    };
    let (m, mcts_ms) = timed(|| mcts(&p.with_weights(weights), &cfg, None));
    let without = (!quick).then(|| timed(|| mcts(&bare.with_weights(weights), &cfg, None)));
    json!({
        "n": scene.n_objects(), "receptacles": scene.n_receptacles(),
        "slots": scene.slots.len(), "pairs": scene.affinity.n_pairs(),
        "scene_ms": scene_ms,
        "greedy": {"ms": greedy_ms, "reward": g.reward, "without_floors_ms": greedy0_ms,
                   "without_over_with": greedy0_ms / greedy_ms.max(1e-9),
                   "same_plan": g.arrangement == g0.arrangement},
        "mcts": {"ms": mcts_ms, "reward": m.reward, "iterations": m.stats.iterations,
                 "without_floors_ms": without.as_ref().map(|w| w.1),
                 "without_over_with": without.as_ref().map(|w| w.1 / mcts_ms.max(1e-9)),
                 "same_plan": without.as_ref().map(|w| w.0.arrangement == m.arrangement)},
        "explain": crate::bench_explain::explain_row(&scene, weights, &g.arrangement),
    })
}

/// The row as text.
pub fn render(r: &Value) -> String {
    let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    if let Some(e) = r["error"].as_str() {
        return format!("\nWhole home as names: {e}\n");
    }
    let mut s = String::new();
    s += "\nA whole home given as names (lexical embeddings), with the planners' pair floors and without\n";
    s += &format!(
        "  N {}  M {}  slots {}  pairs {}  scene derived in {:.0} ms\n",
        r["n"],
        r["receptacles"],
        r["slots"],
        r["pairs"],
        f(&r["scene_ms"])
    );
    s += &format!(
        "  greedy  {:>8.0} ms  without floors {:>8.0} ms  ({:.1}×)  same plan: {}\n",
        f(&r["greedy"]["ms"]),
        f(&r["greedy"]["without_floors_ms"]),
        f(&r["greedy"]["without_over_with"]),
        r["greedy"]["same_plan"]
    );
    s += &format!(
        "  MCTS    {:>8.0} ms  without floors {:>8.0} ms  ({:.1}×)  same plan: {}  ({} iterations, R {:.5})\n",
        f(&r["mcts"]["ms"]),
        f(&r["mcts"]["without_floors_ms"]),
        f(&r["mcts"]["without_over_with"]),
        r["mcts"]["same_plan"],
        r["mcts"]["iterations"],
        f(&r["mcts"]["reward"])
    );
    let e = &r["explain"];
    s += &format!(
        "  explain every placement {:>6.0} ms; runner-ups {:.0} ms, reading every slot {:.0} ms ({:.1}×), agree: {}\n",
        f(&e["explain_all_ms"]),
        f(&e["runner_ups_ms"]),
        f(&e["runner_ups_every_slot_ms"]),
        f(&e["every_slot_over_bounded"]),
        e["agree"]
    );
    s
}
