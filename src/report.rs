//! Machine-readable reports (`--json` contracts) and plain-text tables, computed from a
//! session and its plan. Scripts and robots read these: keys and meanings are stable.

use crate::planner::{PlanStats, Step};
use crate::scene::{AccessibilitySource, Scene};
use crate::session::{PlanOutcome, Session, WeightsOrigin};
use serde_json::{Value, json};

fn v3(v: &nalgebra::Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

/// `planner` block of `plan --json`.
pub fn planner_json(stats: &PlanStats) -> Value {
    let mut v = json!({
        "name": stats.planner.name(),
        "seed": stats.seed,
        "iterations": stats.iterations,
        "elapsed_ms": stats.elapsed.as_secs_f64() * 1000.0,
        "nodes": stats.nodes,
    });
    if let Some(c) = stats.certified {
        v["certified_optimal"] = json!(c);
    }
    if let Some(e) = stats.extraction {
        v["extraction"] = json!(e);
    }
    if let Some(p) = stats.polish {
        v["polish"] = json!({"moves": p.moves, "gain": p.gain});
    }
    if let Some(s) = &stats.settled {
        // A replan that kept things where they were (`planner::settle`).
        v["settled"] = json!({"kept": s.kept(), "given_up": s.given_up,
                              "tolerance": crate::planner::SETTLE_TOLERANCE});
    }
    v
}

/// `planner` block with the certified bound: `bound` (an upper bound on R over every
/// feasible arrangement) and `gap` ((bound − R) / bound), when the planner computed one.
fn planner_json_with_bound(stats: &PlanStats, reward: f64) -> Value {
    let mut v = planner_json(stats);
    if let (Some(b), Some(g)) = (stats.bound, stats.gap(reward)) {
        v["bound"] = json!(b);
        v["gap"] = json!(g);
    }
    v
}

/// How the object is put down in slot `s`: its footprint's orientation, whether it is
/// folded (soft goods that fit there only folded), the footprint along the surface's x
/// and y, and the cells of the surface grid it takes.
fn pose_json(scene: &Scene, object: usize, s: usize) -> Value {
    let slot = &scene.slots[s];
    let shape = scene.shape(object, s);
    let rotated = shape.is_some_and(|s| s.rotated);
    let [w, d, _] = shape.map_or(scene.objects[object].size, |s| s.size);
    let footprint = if rotated { [d, w] } else { [w, d] };
    let cells: Vec<[usize; 2]> = slot.cells.iter().map(|&c| scene.cells[c].index).collect();
    json!({
        "rotated": rotated,
        "yaw_deg": if rotated { 90 } else { 0 },
        "folded": shape.is_some_and(|s| s.folded),
        "footprint": footprint,
        "cells": cells,
    })
}

/// The trajectory π* as JSON steps.
pub fn trajectory_json(scene: &Scene, steps: &[Step]) -> Value {
    Value::Array(
        steps
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let mut v = json!({
                    "step": k + 1,
                    "object": scene.objects[s.object].id,
                    "from": s.from.map(|r| scene.receptacles[r].id.clone()),
                    "to": scene.receptacles[s.to].id,
                    "position": v3(&scene.slots[s.to_slot].position),
                });
                if s.temporary {
                    v["temporary"] = json!(true);
                }
                if s.held {
                    v["held"] = json!(true);
                }
                v
            })
            .collect(),
    )
}

/// `plan --json` (the contract in issue 2, plus extras).
pub fn plan_json(session: &Session, outcome: &PlanOutcome) -> Value {
    let scene = session.scene();
    let plan = &outcome.plan;
    let placements: Vec<Value> = plan
        .arrangement
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            let slot = &scene.slots[s];
            let mut v = json!({
                "object": scene.objects[i].id,
                "receptacle": scene.receptacles[slot.receptacle].id,
                "object_name": scene.objects[i].name,
                "receptacle_name": scene.receptacles[slot.receptacle].name,
                "position": v3(&slot.position),
                "surface": slot.surface,
                "slot": s,
            });
            if let Value::Object(pose) = pose_json(scene, i, s) {
                for (k, x) in pose {
                    v[k.as_str()] = x;
                }
            }
            if let Some(e) = outcome.explanations.get(i) {
                let ej = e.to_json(scene);
                for key in [
                    "explanation",
                    "primary_construct",
                    "secondary_construct",
                    "against_construct",
                    "pinned",
                    "runner_up",
                    "contributions",
                ] {
                    v[key] = ej[key].clone();
                }
            }
            v
        })
        .collect();
    let c = session.constraints();
    let mut v = json!({
        "scene": scene.id,
        "user": session.user,
        "weights": session.weights().to_json(),
        "weights_source": session.weights_origin.key(),
        "placements": placements,
        "scores": plan.scores.to_json(),
        "reward": plan.reward,
        "trajectory": trajectory_json(scene, &outcome.trajectory),
        "planner": planner_json_with_bound(&plan.stats, plan.reward),
        "priors": {"commonsense": session.priors_source},
        "constraints": {
            "pins": c.pins.iter().map(|&(o, r)| json!({"object": scene.objects[o].id, "receptacle": scene.receptacles[r].id})).collect::<Vec<_>>(),
            "bans": c.bans.iter().map(|&(o, r)| json!({"object": scene.objects[o].id, "receptacle": scene.receptacles[r].id})).collect::<Vec<_>>(),
        },
        "notices": session.notices,
        "demonstration": demonstration_json(session),
    });
    if let WeightsOrigin::Demonstration { confidence } = session.weights_origin {
        v["weights_confidence"] = json!(confidence);
    }
    v
}

/// What the coloured examples said: `{"by": "lightness"|"colour", "posterior",
/// "lightness", "colour", "coloured_examples", "named_receptacles"}` (`posterior`: that
/// the person sorts by colour at all; `by`: the likelier of the two;
/// `named_receptacles`: receptacles named for a shade, "whites basket", which count as
/// examples too).
pub fn colour_rule_json(rule: &crate::learn::colour::ColourRule) -> Value {
    json!({
        "by": if rule.by_lightness() { "lightness" } else { "colour" },
        "posterior": rule.strength(),
        "lightness": rule.posterior[0],
        "colour": rule.posterior[1],
        "coloured_examples": rule.coloured_examples(),
        "named_receptacles": rule.named_receptacles(),
    })
}

/// `demonstration` of `plan --json`: how many distinct objects the person's
/// demonstrations show and where they came from (joined with " + "), `rules`, the
/// person's rules as the LLM read them (only when an LLM read them), and `colour_rule`
/// (only when the coloured examples could say anything, [`colour_rule_json`]); `null`
/// without any demonstration.
fn demonstration_json(session: &Session) -> Value {
    if session.demonstrations.is_empty() {
        return Value::Null;
    }
    let merged = crate::learn::Demonstration::merge(&session.demonstrations);
    let mut v = json!({"objects": merged.placements.len(), "source": merged.source});
    if let Some(rules) = &session.rules {
        v["rules"] = json!(rules);
    }
    if let Some(rule) = session.learned.as_ref().and_then(|l| l.colour.as_ref()) {
        v["colour_rule"] = colour_rule_json(rule);
    }
    v
}

/// `scene show --json`: the scene exactly as the planner uses it, every prior included.
/// A scene derived from names (`provenance.values`, see `scene::names_only`) shows where
/// each derived value came from beside it: `provenance` on every object and receptacle,
/// `source` on every commonsense pair.
pub fn scene_json(scene: &Scene) -> Value {
    let n = scene.n_objects();
    let values = scene.provenance.get("values");
    let of = |kind: &str, id: &str| values.and_then(|v| v.get(kind)).and_then(|v| v.get(id));
    let objects: Vec<Value> = scene
        .objects
        .iter()
        .map(|o| {
            let mut v = json!({
                "id": o.id, "name": o.name, "size": o.size, "folded": o.folded, "usage": o.usage,
                "spatial_prior": o.spatial_prior.as_ref().map(v3), "spatial_anchor": o.spatial_anchor, "tags": o.tags,
            });
            if let Some(p) = of("objects", &o.id) {
                v["provenance"] = p.clone();
            }
            v
        })
        .collect();
    let receptacles: Vec<Value> = scene
        .receptacles
        .iter()
        .map(|r| {
            let mut v = json!({
                "id": r.id, "name": r.name, "accessibility": r.accessibility,
                "accessibility_source": match r.accessibility_source { AccessibilitySource::Given => "given", AccessibilitySource::Derived => "derived:reach-zone" },
                "access": r.access, "tags": r.tags,
                "surfaces": r.surfaces.iter().map(|s| json!({
                    "name": s.name, "center": v3(&s.center), "extent": s.extent, "clearance": s.clearance, "slots": s.grid,
                })).collect::<Vec<_>>(),
            });
            if let Some(p) = of("receptacles", &r.id) {
                v["provenance"] = p.clone();
            }
            v
        })
        .collect();
    let mut affinities = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let v = scene.sigma(i, j);
            if v != 0.0 {
                affinities.push(json!({
                    "a": scene.objects[i].id, "b": scene.objects[j].id, "value": v,
                    "reason": scene.affinity_reasons.get(&(i, j)),
                }));
            }
        }
    }
    let mut commonsense = Vec::with_capacity(n * scene.n_receptacles());
    for i in 0..n {
        for j in 0..scene.n_receptacles() {
            let (o, r) = (&scene.objects[i].id, &scene.receptacles[j].id);
            let mut v = json!({
                "object": o, "receptacle": r,
                "score": scene.commonsense_score(i, j), "note": scene.commonsense_notes.get(&(i, j)),
            });
            if let Some(p) = of("commonsense", o).and_then(|per| per.get(r)) {
                v["source"] = p.clone();
            }
            commonsense.push(v);
        }
    }
    let slots: Vec<Value> = scene
        .slots
        .iter()
        .map(|s| json!({"receptacle": scene.receptacles[s.receptacle].id, "surface": s.surface, "position": v3(&s.position), "cell": s.cell}))
        .collect();
    json!({
        "id": scene.id, "name": scene.name, "source": scene.source,
        "objects": objects, "receptacles": receptacles, "affinities": affinities, "commonsense": commonsense,
        "slots": slots,
        "initial": scene.initial.as_ref().map(|init| init.iter().enumerate().map(|(i, &r)| (scene.objects[i].id.clone(), json!(scene.receptacles[r].id))).collect::<serde_json::Map<_, _>>()),
        "usage_max": scene.usage_max(),
        // The per-value provenance is shown beside each value, not twice.
        "provenance": scene.provenance.iter().filter(|(k, _)| k.as_str() != "values").collect::<std::collections::BTreeMap<_, _>>(),
    })
}

/// Object accuracy and Jaccard similarity (paper §4.2) of a receptacle assignment against
/// a ground truth (object index → receptacle index, for the objects the truth names).
pub fn agreement(plan: &[usize], truth: &[(usize, usize)]) -> (f64, f64) {
    if truth.is_empty() {
        return (0.0, 0.0);
    }
    let hits = truth.iter().filter(|&&(o, r)| plan[o] == r).count();
    let accuracy = hits as f64 / truth.len() as f64;
    // Sets of (object, receptacle) pairs over the objects the truth covers.
    let union = 2 * truth.len() - hits;
    (accuracy, hits as f64 / union as f64)
}

#[cfg(test)]
mod tests {
    #[test]
    fn agreement_counts() {
        let plan = vec![0, 1, 2, 2];
        let truth = vec![(0, 0), (1, 2), (2, 2), (3, 0)];
        let (acc, jac) = super::agreement(&plan, &truth);
        assert!((acc - 0.5).abs() < 1e-12);
        // |∩| = 2, |∪| = 4 + 4 − 2 = 6
        assert!((jac - 2.0 / 6.0).abs() < 1e-12);
    }
}
