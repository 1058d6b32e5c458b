//! `whereto bench`'s timing of explanations: every placement of a plan explained, and its
//! runner-ups found by the bounded search (`explain::runner_up`) beside reading every
//! slot, in the same run (used by the synthetic rows and the whole home as names).

use crate::constructs::Weights;
use crate::planner::Constraints;
use crate::scene::Scene;
use serde_json::{Value, json};
use std::time::Instant;

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

/// Explaining every placement of `arrangement`, and its runner-ups alone, found by the
/// bounded search (`explain::runner_up`) and by reading every slot: both times, their
/// ratio, and whether the two agree on every object.
pub fn explain_row(scene: &Scene, weights: Weights, arrangement: &[usize]) -> Value {
    use crate::explain::{best_alternative, best_alternative_every_slot, explain_all};
    let none = Constraints::default();
    let t = Instant::now();
    let all = explain_all(scene, &weights, arrangement, &none);
    let all_ms = ms(t.elapsed());
    let objects = 0..scene.n_objects();
    let t = Instant::now();
    let bounded: Vec<_> = objects
        .clone()
        .map(|i| best_alternative(scene, &weights, arrangement, i, &none))
        .collect();
    let bounded_ms = ms(t.elapsed());
    let t = Instant::now();
    let every: Vec<_> = objects
        .map(|i| best_alternative_every_slot(scene, &weights, arrangement, i, &none))
        .collect();
    let every_ms = ms(t.elapsed());
    std::hint::black_box(all.len());
    json!({
        "explain_all_ms": all_ms,
        "runner_ups_ms": bounded_ms,
        "runner_ups_every_slot_ms": every_ms,
        "every_slot_over_bounded": every_ms / bounded_ms.max(1e-9),
        "agree": bounded == every,
    })
}
