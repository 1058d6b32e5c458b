//! Greedy baseline: repeatedly make the single placement (any unplaced object, any free
//! allowed slot) with the largest immediate gain in R, never one that would leave the
//! remaining objects without room.

use super::{Plan, PlanStats, PlannerKind, Problem};
use std::time::Instant;

const UNPLACED: usize = usize::MAX;

/// The best free slot for object `i` (by immediate gain) that keeps the rest completable.
pub(crate) fn best_completable_slot(
    p: &Problem,
    i: usize,
    slot_of: &[usize],
    occupied: &[bool],
) -> Option<usize> {
    let mut options: Vec<(f64, usize)> = p.candidates[i]
        .iter()
        .filter(|&&s| !occupied[s])
        .map(|&s| (p.eval.gain(i, s, slot_of), s))
        .collect();
    options.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let mut slot_of = slot_of.to_vec();
    let mut occupied = occupied.to_vec();
    for (_, s) in options {
        slot_of[i] = s;
        occupied[s] = true;
        if p.completable(&slot_of, &occupied) {
            return Some(s);
        }
        occupied[s] = false;
    }
    None
}

/// Run the greedy baseline.
pub fn greedy(p: &Problem) -> Plan {
    let start = Instant::now();
    let n = p.n();
    let mut slot_of = vec![UNPLACED; n];
    let mut occupied = vec![false; p.eval.n_slots];
    let mut order = Vec::with_capacity(n);
    let mut evaluated = 0u64;
    for _ in 0..n {
        let mut options: Vec<(f64, usize, usize)> = Vec::new();
        for i in (0..n).filter(|&i| slot_of[i] == UNPLACED) {
            for &s in p.candidates[i].iter().filter(|&&s| !occupied[s]) {
                options.push((p.eval.gain(i, s, &slot_of), i, s));
            }
        }
        evaluated += options.len() as u64;
        options.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut placed = false;
        for (_, i, s) in options {
            slot_of[i] = s;
            occupied[s] = true;
            if p.completable(&slot_of, &occupied) {
                order.push(i);
                placed = true;
                break;
            }
            slot_of[i] = UNPLACED;
            occupied[s] = false;
        }
        assert!(
            placed,
            "Problem::new guarantees a complete arrangement exists"
        );
    }
    let stats = PlanStats {
        planner: PlannerKind::Greedy,
        seed: None,
        iterations: evaluated,
        elapsed: start.elapsed(),
        certified: None,
        extraction: None,
        nodes: n as u64,
        polish: None,
    };
    Plan::new(p, slot_of, order, stats)
}
