//! Hill-climbing polish of a complete arrangement. Neighbourhoods: a single move (one
//! object to a free allowed slot), a swap (two objects exchange slots), a pair move (two
//! related objects, σ ≠ 0, to two free slots together) and an ejection (an object takes an
//! occupied slot, its occupant moves to a free one). The best improving change is applied
//! until none improves R. Used on MCTS incumbents; reported separately so its effect is
//! visible.

use super::Problem;
use std::time::Instant;

const UNPLACED: usize = usize::MAX;
const EPS: f64 = 1e-12;

/// Outcome of a polish.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PolishStats {
    pub moves: u32,
    pub gain: f64,
}

/// Polish `arrangement` in place; returns how many moves/swaps were applied and the gain.
pub fn polish(p: &Problem, arrangement: &mut [usize]) -> PolishStats {
    polish_with(p, arrangement, Level::Full, None)
}

/// Which neighbourhoods a polish uses (each level adds to the previous one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// Single moves and swaps: O(N·S + N²) per sweep.
    Light,
    /// + pair moves, ejections (O(N²·S)) and exact re-seating within receptacles.
    Medium,
    /// + relocate-and-reseat compound moves.
    Full,
}

impl Level {
    /// The level a problem of this size can afford for frequent polishing: the quadratic
    /// neighbourhoods only while N·S is small (the reference scenes are ~400).
    pub fn affordable(p: &Problem) -> Level {
        if p.n() * p.eval.n_slots <= 2_000 {
            Level::Medium
        } else {
            Level::Light
        }
    }
}

/// Polish with the neighbourhoods of `level`. Stops early (keeping every improvement
/// made so far) at `deadline`.
pub fn polish_with(
    p: &Problem,
    arrangement: &mut [usize],
    level: Level,
    deadline: Option<Instant>,
) -> PolishStats {
    let past = || deadline.is_some_and(|d| Instant::now() >= d);
    let mut occupied = vec![false; p.eval.n_slots];
    for &s in arrangement.iter() {
        occupied[s] = true;
    }
    let before = p.eval.reward(arrangement);
    let mut moves = 0u32;
    // Neighbourhoods from cheap to costly; each sweep applies every improving change as it
    // finds it, and a costlier one runs only when the cheaper ones found nothing.
    while !past() && moves < 100_000 {
        if sweep(p, arrangement, &mut occupied, &past, &mut moves, best_move) {
            continue;
        }
        if sweep(
            p,
            arrangement,
            &mut occupied,
            &past,
            &mut moves,
            |p, arr, _occ, i, best| {
                for j in i + 1..arr.len() {
                    let (si, sj) = (arr[i], arr[j]);
                    if p.allowed(i, sj) && p.allowed(j, si) {
                        let d = swap_delta(p, arr, i, j);
                        if d > best.0 {
                            *best = (d, Some(Change::Swap(i, j)));
                        }
                    }
                }
            },
        ) {
            continue;
        }
        if level == Level::Light {
            break;
        }
        if sweep(
            p,
            arrangement,
            &mut occupied,
            &past,
            &mut moves,
            |p, arr, occ, i, best| {
                for &j in &p.eval.partners[i] {
                    if j > i {
                        pair_moves(p, arr, occ, i, j, best);
                    }
                }
            },
        ) {
            continue;
        }
        if sweep(p, arrangement, &mut occupied, &past, &mut moves, ejections) {
            continue;
        }
        // Re-seat the objects of each receptacle exactly.
        let mut gained = false;
        for r in 0..p.scene.n_receptacles() {
            if past() {
                break;
            }
            if reseat_receptacle(p, arrangement, &mut occupied, r) {
                gained = true;
            }
        }
        if gained
            || (level == Level::Full
                && relocate_and_reseat(p, arrangement, &mut occupied, deadline))
        {
            moves += 1;
            continue;
        }
        break;
    }
    PolishStats {
        moves,
        gain: p.eval.reward(arrangement) - before,
    }
}

#[derive(Debug, Clone, Copy)]
enum Change {
    Move(usize, usize),
    Swap(usize, usize),
    /// (i → slot, j → slot), both to free slots.
    Pair(usize, usize, usize, usize),
    /// i takes j's slot, j goes to a free slot.
    Eject(usize, usize, usize, usize),
}

/// Move related objects i and j together to two free slots of one receptacle.
fn pair_moves(
    p: &Problem,
    arr: &mut [usize],
    occupied: &[bool],
    i: usize,
    j: usize,
    best: &mut (f64, Option<Change>),
) {
    let (si, sj) = (arr[i], arr[j]);
    arr[i] = UNPLACED;
    arr[j] = UNPLACED;
    let old = p.eval.gain(i, si, arr) + p.eval.gain(j, sj, arr) - p.eval.pair(i, si, j, sj);
    for &ti in &p.candidates[i] {
        if occupied[ti] && ti != si && ti != sj {
            continue;
        }
        let gi = p.eval.gain(i, ti, arr);
        let rec = p.eval.slot_receptacle[ti];
        for &tj in &p.candidates[j] {
            // Related objects move together: both into the same receptacle.
            if p.eval.slot_receptacle[tj] != rec
                || tj == ti
                || (occupied[tj] && tj != si && tj != sj)
                || (ti == si && tj == sj)
            {
                continue;
            }
            let d = gi + p.eval.gain(j, tj, arr) - p.eval.pair(i, ti, j, tj) - old;
            if d > best.0 {
                *best = (d, Some(Change::Pair(i, ti, j, tj)));
            }
        }
    }
    arr[i] = si;
    arr[j] = sj;
}

/// Object i takes the slot of object j, which moves to a free slot.
fn ejections(
    p: &Problem,
    arr: &mut [usize],
    occupied: &[bool],
    i: usize,
    best: &mut (f64, Option<Change>),
) {
    let si = arr[i];
    for j in 0..arr.len() {
        if j == i {
            continue;
        }
        let sj = arr[j];
        if !p.allowed(i, sj) {
            continue;
        }
        arr[i] = UNPLACED;
        arr[j] = UNPLACED;
        let old = p.eval.gain(i, si, arr) + p.eval.gain(j, sj, arr) - p.eval.pair(i, si, j, sj);
        let gi = p.eval.gain(i, sj, arr);
        for &tj in &p.candidates[j] {
            if occupied[tj] && tj != si {
                continue;
            }
            if tj == sj {
                continue;
            }
            let d = gi + p.eval.gain(j, tj, arr) - p.eval.pair(i, sj, j, tj) - old;
            if d > best.0 {
                *best = (d, Some(Change::Eject(i, sj, j, tj)));
            }
        }
        arr[i] = si;
        arr[j] = sj;
    }
}

fn swap_delta(p: &Problem, arr: &mut [usize], i: usize, j: usize) -> f64 {
    let (si, sj) = (arr[i], arr[j]);
    arr[i] = UNPLACED;
    arr[j] = UNPLACED;
    let old_i = p.eval.gain(i, si, arr);
    let new_i = p.eval.gain(i, sj, arr);
    arr[i] = si;
    let old_j = p.eval.gain(j, sj, arr);
    arr[i] = sj;
    let new_j = p.eval.gain(j, si, arr);
    arr[i] = si;
    arr[j] = sj;
    (new_i + new_j) - (old_i + old_j)
}

/// Largest number of seatings tried when re-seating one receptacle exhaustively.
const RESEAT_LIMIT: usize = 20_000;

/// Re-assign the objects currently in receptacle `r` among its slots (those they occupy plus
/// the free ones) optimally, everything else fixed. Returns whether R improved.
fn reseat_receptacle(p: &Problem, arr: &mut [usize], occupied: &mut [bool], r: usize) -> bool {
    let objs: Vec<usize> = (0..arr.len())
        .filter(|&i| p.eval.slot_receptacle[arr[i]] == r)
        .collect();
    if objs.len() < 2 {
        return false;
    }
    let slots: Vec<usize> = (0..p.eval.n_slots)
        .filter(|&s| {
            p.eval.slot_receptacle[s] == r && (!occupied[s] || objs.iter().any(|&i| arr[i] == s))
        })
        .collect();
    let mut count = 1usize;
    for k in 0..objs.len() {
        count = count.saturating_mul(slots.len() - k);
    }
    if count > RESEAT_LIMIT {
        return false;
    }
    let current: Vec<usize> = objs.iter().map(|&i| arr[i]).collect();
    for &i in &objs {
        occupied[arr[i]] = false;
        arr[i] = UNPLACED;
    }
    let mut best = (f64::NEG_INFINITY, current.clone());
    let mut chosen = Vec::with_capacity(objs.len());
    seat(
        p,
        arr,
        occupied,
        &objs,
        &slots,
        0,
        0.0,
        &mut chosen,
        &mut best,
    );
    // Compare against the current seating, evaluated the same way.
    let mut cur_value = 0.0;
    for (k, &i) in objs.iter().enumerate() {
        cur_value += p.eval.gain(i, current[k], arr);
        arr[i] = current[k];
    }
    for &i in &objs {
        arr[i] = UNPLACED;
    }
    let improved = best.0 > cur_value + EPS;
    let final_slots = if improved { best.1 } else { current };
    for (k, &i) in objs.iter().enumerate() {
        arr[i] = final_slots[k];
        occupied[final_slots[k]] = true;
    }
    improved
}

#[allow(clippy::too_many_arguments)]
fn seat(
    p: &Problem,
    arr: &mut [usize],
    occupied: &mut [bool],
    objs: &[usize],
    slots: &[usize],
    k: usize,
    value: f64,
    chosen: &mut Vec<usize>,
    best: &mut (f64, Vec<usize>),
) {
    if k == objs.len() {
        if value > best.0 {
            best.0 = value;
            best.1.clone_from(chosen);
        }
        return;
    }
    let i = objs[k];
    for &s in slots {
        if occupied[s] || !p.allowed(i, s) {
            continue;
        }
        let g = p.eval.gain(i, s, arr);
        arr[i] = s;
        occupied[s] = true;
        chosen.push(s);
        seat(
            p,
            arr,
            occupied,
            objs,
            slots,
            k + 1,
            value + g,
            chosen,
            best,
        );
        chosen.pop();
        occupied[s] = false;
        arr[i] = UNPLACED;
    }
}

/// Compound move: one object to another receptacle, then both receptacles re-seated
/// exactly. Applies the first change that improves R; returns whether one did.
fn relocate_and_reseat(
    p: &Problem,
    arr: &mut [usize],
    occupied: &mut [bool],
    deadline: Option<Instant>,
) -> bool {
    let n = arr.len();
    let base = p.eval.reward(arr);
    let snapshot = arr.to_vec();
    for i in 0..n {
        if deadline.is_some_and(|d| Instant::now() >= d) {
            return false;
        }
        let from = p.eval.slot_receptacle[arr[i]];
        for r in 0..p.scene.n_receptacles() {
            if r == from {
                continue;
            }
            let s = arr[i];
            arr[i] = UNPLACED;
            let target = p.candidates[i]
                .iter()
                .copied()
                .filter(|&t| !occupied[t] && p.eval.slot_receptacle[t] == r)
                .max_by(|&a, &b| p.eval.gain(i, a, arr).total_cmp(&p.eval.gain(i, b, arr)));
            arr[i] = s;
            let Some(t) = target else { continue };
            occupied[s] = false;
            occupied[t] = true;
            arr[i] = t;
            reseat_receptacle(p, arr, occupied, r);
            reseat_receptacle(p, arr, occupied, from);
            if p.eval.reward(arr) > base + EPS {
                return true;
            }
            // Undo: restore the snapshot.
            for k in 0..n {
                occupied[arr[k]] = false;
            }
            arr.copy_from_slice(&snapshot);
            for k in 0..n {
                occupied[arr[k]] = true;
            }
        }
    }
    false
}

type Best = (f64, Option<Change>);

/// For each object, find its best change in one neighbourhood and apply it at once if it
/// improves R. Returns whether anything improved.
fn sweep(
    p: &Problem,
    arr: &mut [usize],
    occupied: &mut [bool],
    past: &dyn Fn() -> bool,
    moves: &mut u32,
    find: impl Fn(&Problem, &mut [usize], &[bool], usize, &mut Best),
) -> bool {
    let mut improved = false;
    for i in 0..arr.len() {
        if past() {
            break;
        }
        let mut best: Best = (EPS, None);
        find(p, arr, occupied, i, &mut best);
        if let Some(change) = best.1 {
            apply(arr, occupied, change);
            *moves += 1;
            improved = true;
        }
    }
    improved
}

fn best_move(p: &Problem, arr: &mut [usize], occupied: &[bool], i: usize, best: &mut Best) {
    let s = arr[i];
    arr[i] = UNPLACED;
    let here = p.eval.gain(i, s, arr);
    for &t in &p.candidates[i] {
        if !occupied[t] {
            let d = p.eval.gain(i, t, arr) - here;
            if d > best.0 {
                *best = (d, Some(Change::Move(i, t)));
            }
        }
    }
    arr[i] = s;
}

fn apply(arr: &mut [usize], occupied: &mut [bool], change: Change) {
    match change {
        Change::Move(i, t) => {
            occupied[arr[i]] = false;
            occupied[t] = true;
            arr[i] = t;
        }
        Change::Swap(i, j) => arr.swap(i, j),
        Change::Pair(i, ti, j, tj) | Change::Eject(i, ti, j, tj) => {
            occupied[arr[i]] = false;
            occupied[arr[j]] = false;
            occupied[ti] = true;
            occupied[tj] = true;
            arr[i] = ti;
            arr[j] = tj;
        }
    }
}
