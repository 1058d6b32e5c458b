//! Hill-climbing polish of a complete arrangement. Neighbourhoods: a single move (one
//! object to a free allowed slot), a swap (two objects exchange slots), a pair move (two
//! related objects, σ ≠ 0, to two free slots together) and an ejection (an object takes an
//! occupied slot, its occupant moves to a free one). The best improving change is applied
//! until none improves R. Used on MCTS incumbents; reported separately so its effect is
//! visible.
//!
//! Every change is priced incrementally (O(partners) per candidate, see
//! [`crate::constructs::Incremental`]); "free" means no cell of the target is taken by
//! another object. At scale the move and swap scans are pruned by bounds: a candidate
//! slot is looked at only while its unary term could still beat the best change found
//! (the pair terms of an object can change R by at most c·Σ|σ|), and, where slots tie on
//! their unary terms (a names-only room), while that term less the least the object's
//! partners can cost in the slot's receptacle could (`Evaluator::pair_floor`; for swaps,
//! `swap_bound`). The deadline is checked inside every loop.

use super::occupancy::Occupancy;
use super::problem::Problem;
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
    /// Single moves and swaps: O(N·S + N²) per sweep (pruned at scale).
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

struct Ctx<'p, 'a> {
    p: &'p Problem<'a>,
    deadline: Option<Instant>,
    /// Bound on how much the pair terms of object i can change R: c·Σⱼ|σᵢⱼ|.
    pair_bound: Vec<f64>,
    /// Prune scans with bounds (large problems).
    prune: bool,
    /// The swap scan's bound (`swap_bound`), in a full polish of a large problem.
    swaps: Option<super::swap_bound::SwapBound>,
    /// The least gain a sweep's change must make per object it moves (`EPS`, or a
    /// replan's threshold for moving things that were already somewhere: `settle`).
    min_gain: f64,
}

impl<'p, 'a> Ctx<'p, 'a> {
    /// The context of a polish of `p`: bounds and pruning for large problems.
    fn new(p: &'p Problem<'a>, deadline: Option<Instant>, min_gain: f64) -> Ctx<'p, 'a> {
        let large = Level::affordable(p) == Level::Light;
        Ctx {
            p,
            deadline,
            pair_bound: (0..p.n())
                .map(|i| {
                    p.eval.pair_coef * p.eval.partners(i).iter().map(|x| x.1.abs()).sum::<f64>()
                })
                .collect(),
            prune: large,
            swaps: (large && p.pair_floors).then(|| super::swap_bound::SwapBound::new(p)),
            min_gain: min_gain.max(EPS),
        }
    }

    fn past(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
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
    polish_at_least(p, arrangement, level, EPS, deadline)
}

/// Polish with the neighbourhoods of `level`, where a sweep's change is made only when it
/// gains more than `min_gain` for each object it moves.
pub(crate) fn polish_at_least(
    p: &Problem,
    arrangement: &mut [usize],
    level: Level,
    min_gain: f64,
    deadline: Option<Instant>,
) -> PolishStats {
    let cx = Ctx::new(p, deadline, min_gain);
    let mut occupied = Occupancy::of(p.layout(), p.eval.n_slots, arrangement);
    let before = p.eval.reward(arrangement);
    let mut moves = 0u32;
    // Neighbourhoods from cheap to costly; each sweep applies every improving change as it
    // finds it, and a costlier one runs only when the cheaper ones found nothing.
    while !cx.past() && moves < 100_000 {
        if sweep(&cx, arrangement, &mut occupied, &mut moves, best_move) {
            continue;
        }
        if sweep(&cx, arrangement, &mut occupied, &mut moves, best_swap) {
            continue;
        }
        if level == Level::Light {
            break;
        }
        if sweep(
            &cx,
            arrangement,
            &mut occupied,
            &mut moves,
            |cx, arr, occ, i, best| {
                for &(j, _) in cx.p.eval.partners(i) {
                    if j > i {
                        pair_moves(cx.p, arr, occ, i, j, best);
                    }
                }
            },
        ) {
            continue;
        }
        if sweep(&cx, arrangement, &mut occupied, &mut moves, ejections) {
            continue;
        }
        // Re-seat the objects of each receptacle exactly.
        let mut gained = false;
        for r in 0..p.scene.n_receptacles() {
            if cx.past() {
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

/// Polish only around `focus`: each focused object's best move, and its best swap with an
/// object holding one of its shortlisted slots; the objects a change touches join the
/// focus (at most 32 changes per focused object). For arrangements that differ from a
/// local optimum in a few objects.
pub(crate) fn polish_focus(
    p: &Problem,
    arrangement: &mut [usize],
    focus: Vec<usize>,
    deadline: Option<Instant>,
) -> PolishStats {
    let cx = Ctx::new(p, deadline, EPS);
    let n = arrangement.len();
    let mut occupied = Occupancy::of(p.layout(), p.eval.n_slots, arrangement);
    // The gain is the sum of the changes' own prices, each exact to rounding: R twice
    // would cost more than the polish itself at scale, where it runs every iteration.
    let mut gain = 0.0;
    let mut queued = vec![false; n];
    let mut queue = Vec::with_capacity(focus.len());
    for i in focus {
        if i < n && !std::mem::replace(&mut queued[i], true) {
            queue.push(i);
        }
    }
    let limit = 32 * queue.len() as u32 + 32;
    let mut moves = 0u32;
    while let Some(i) = queue.pop() {
        queued[i] = false;
        if cx.past() || moves >= limit {
            break;
        }
        let mut best: Best = (EPS, None);
        best_move(&cx, arrangement, &mut occupied, i, &mut best);
        // Swaps with the objects holding i's best slots (its shortlist).
        let mut holders: Vec<usize> = Vec::with_capacity(super::problem::SHORTLIST);
        for &t in p.shortlist().of(i) {
            if let Some(j) = occupied.owner(p.layout().cells(t as usize)[0] as usize)
                && j != i
                && arrangement[j] == t as usize
                && !holders.contains(&j)
            {
                holders.push(j);
            }
        }
        for j in holders {
            consider_swap(&cx, arrangement, i, j, &mut best);
        }
        if let Some(change) = best.1 {
            apply(p, arrangement, &mut occupied, change);
            if let Some(b) = &cx.swaps {
                b.moved(p, &change.objects());
            }
            gain += best.0;
            moves += 1;
            for t in change.objects() {
                if !std::mem::replace(&mut queued[t], true) {
                    queue.push(t);
                }
            }
        }
    }
    PolishStats { moves, gain }
}

impl Change {
    /// The objects the change moves (one twice for a single move).
    fn objects(self) -> [usize; 2] {
        match self {
            Change::Move(a, _) => [a, a],
            Change::Swap(a, b) | Change::Pair(a, _, b, _) | Change::Eject(a, _, b, _) => [a, b],
        }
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

/// Is slot t free for the objects being moved (`arr[k] == UNPLACED` for them, their
/// cells released in `occ`), and not overlapping `other` (a slot chosen in the same move)?
#[inline]
fn open(p: &Problem, occ: &Occupancy, t: usize, other: usize) -> bool {
    occ.is_free(t) && (other == UNPLACED || p.layout().overlap(t, other) == 0)
}

/// Move related objects i and j together to two free slots of one receptacle.
fn pair_moves(
    p: &Problem,
    arr: &mut [usize],
    occupied: &mut Occupancy,
    i: usize,
    j: usize,
    best: &mut (f64, Option<Change>),
) {
    let (si, sj) = (arr[i], arr[j]);
    arr[i] = UNPLACED;
    arr[j] = UNPLACED;
    occupied.release(p.layout(), si);
    occupied.release(p.layout(), sj);
    let old = p.eval.gain(i, si, arr) + p.eval.gain(j, sj, arr) - p.eval.pair(i, si, j, sj);
    for &ti in &p.candidates[i] {
        if !occupied.is_free(ti) {
            continue;
        }
        let gi = p.eval.gain(i, ti, arr);
        let rec = p.eval.slot_receptacle[ti];
        for &tj in &p.candidates[j] {
            // Related objects move together: both into the same receptacle.
            if p.eval.slot_receptacle[tj] != rec
                || tj == ti
                || !open(p, occupied, tj, ti)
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
    occupied.occupy(p.layout(), si, i);
    occupied.occupy(p.layout(), sj, j);
}

/// Object i takes the slot of object j, which moves to a free slot.
fn ejections(
    cx: &Ctx,
    arr: &mut [usize],
    occupied: &mut Occupancy,
    i: usize,
    best: &mut (f64, Option<Change>),
) {
    let p = cx.p;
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
        occupied.release(p.layout(), si);
        occupied.release(p.layout(), sj);
        let old = p.eval.gain(i, si, arr) + p.eval.gain(j, sj, arr) - p.eval.pair(i, si, j, sj);
        let gi = p.eval.gain(i, sj, arr);
        for &tj in &p.candidates[j] {
            if tj == sj || !open(p, occupied, tj, sj) {
                continue;
            }
            let d = gi + p.eval.gain(j, tj, arr) - p.eval.pair(i, sj, j, tj) - old;
            if d > best.0 {
                *best = (d, Some(Change::Eject(i, sj, j, tj)));
            }
        }
        arr[i] = si;
        arr[j] = sj;
        occupied.occupy(p.layout(), si, i);
        occupied.occupy(p.layout(), sj, j);
    }
}

fn swap_delta(cx: &Ctx, arr: &mut [usize], i: usize, j: usize) -> f64 {
    let p = cx.p;
    let (si, sj) = (arr[i], arr[j]);
    // What i and j add to R where they are: at scale from the gains the swap bound keeps
    // (each counts the pair of i and j, so it is added back once).
    let old = match &cx.swaps {
        Some(b) => b.here(p, arr, i) + b.here(p, arr, j) + p.eval.pair(i, si, j, sj),
        None => two_gains(p, arr, (i, si), (j, sj)),
    };
    two_gains(p, arr, (i, sj), (j, si)) - old
}

/// What objects i and j add to R at slots tᵢ and tⱼ, everything else where it is in
/// `arr` (which is left as it was): i's gain with neither placed, then j's with i at tᵢ.
fn two_gains(
    p: &Problem,
    arr: &mut [usize],
    (i, ti): (usize, usize),
    (j, tj): (usize, usize),
) -> f64 {
    let (si, sj) = (arr[i], arr[j]);
    arr[i] = UNPLACED;
    arr[j] = UNPLACED;
    let gi = p.eval.gain(i, ti, arr);
    arr[i] = ti;
    let gj = p.eval.gain(j, tj, arr);
    arr[i] = si;
    arr[j] = sj;
    gi + gj
}

/// If swapping objects i and j is allowed and beats `best`, make it the best (with the
/// bound-based pruning of large problems).
fn consider_swap(cx: &Ctx, arr: &mut [usize], i: usize, j: usize, best: &mut Best) {
    let p = cx.p;
    let (si, sj) = (arr[i], arr[j]);
    if !(p.allowed(i, sj) && p.allowed(j, si)) {
        return;
    }
    if cx.prune {
        let e = &p.eval;
        let du = e.unary(i, sj) + e.unary(j, si) - e.unary(i, si) - e.unary(j, sj);
        if du + cx.pair_bound[i] + cx.pair_bound[j] <= best.0 {
            return;
        }
        if let Some(b) = &cx.swaps
            && b.swap_gain_at_most(p, arr, i, j) <= best.0
        {
            return;
        }
    }
    let d = swap_delta(cx, arr, i, j);
    if d > best.0 {
        *best = (d, Some(Change::Swap(i, j)));
    }
}

/// Two objects exchange slots (the cells they use together stay the same).
fn best_swap(cx: &Ctx, arr: &mut [usize], _occ: &mut Occupancy, i: usize, best: &mut Best) {
    for j in i + 1..arr.len() {
        consider_swap(cx, arr, i, j, best);
    }
}

/// Largest number of seatings tried when re-seating one receptacle exhaustively.
const RESEAT_LIMIT: usize = 20_000;

/// Re-assign the objects currently in receptacle `r` among its slots (those they occupy plus
/// the free ones) optimally, everything else fixed. Returns whether R improved.
fn reseat_receptacle(p: &Problem, arr: &mut [usize], occupied: &mut Occupancy, r: usize) -> bool {
    let objs: Vec<usize> = (0..arr.len())
        .filter(|&i| p.eval.slot_receptacle[arr[i]] == r)
        .collect();
    if objs.len() < 2 {
        return false;
    }
    let current: Vec<usize> = objs.iter().map(|&i| arr[i]).collect();
    for &i in &objs {
        occupied.release(p.layout(), arr[i]);
        arr[i] = UNPLACED;
    }
    let slots: Vec<usize> = (0..p.eval.n_slots)
        .filter(|&s| p.eval.slot_receptacle[s] == r && occupied.is_free(s))
        .collect();
    let mut count = 1usize;
    for k in 0..objs.len() {
        count = count.saturating_mul(slots.len().saturating_sub(k));
    }
    if count > RESEAT_LIMIT {
        for (k, &i) in objs.iter().enumerate() {
            arr[i] = current[k];
            occupied.occupy(p.layout(), current[k], i);
        }
        return false;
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
        occupied.occupy(p.layout(), final_slots[k], i);
    }
    improved
}

#[allow(clippy::too_many_arguments)]
fn seat(
    p: &Problem,
    arr: &mut [usize],
    occupied: &mut Occupancy,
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
        if !occupied.is_free(s) || !p.allowed(i, s) {
            continue;
        }
        let g = p.eval.gain(i, s, arr);
        arr[i] = s;
        occupied.occupy(p.layout(), s, i);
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
        occupied.release(p.layout(), s);
        arr[i] = UNPLACED;
    }
}

/// Compound move: one object to another receptacle, then both receptacles re-seated
/// exactly. Applies the first change that improves R; returns whether one did.
fn relocate_and_reseat(
    p: &Problem,
    arr: &mut [usize],
    occupied: &mut Occupancy,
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
            occupied.release(p.layout(), s);
            let target = p.candidates[i]
                .iter()
                .copied()
                .filter(|&t| occupied.is_free(t) && p.eval.slot_receptacle[t] == r)
                .max_by(|&a, &b| p.eval.gain(i, a, arr).total_cmp(&p.eval.gain(i, b, arr)));
            let Some(t) = target else {
                arr[i] = s;
                occupied.occupy(p.layout(), s, i);
                continue;
            };
            occupied.occupy(p.layout(), t, i);
            arr[i] = t;
            reseat_receptacle(p, arr, occupied, r);
            reseat_receptacle(p, arr, occupied, from);
            if p.eval.reward(arr) > base + EPS {
                return true;
            }
            // Undo: restore the snapshot.
            for &s in arr.iter() {
                occupied.release(p.layout(), s);
            }
            arr.copy_from_slice(&snapshot);
            for (k, &s) in arr.iter().enumerate() {
                occupied.occupy(p.layout(), s, k);
            }
        }
    }
    false
}

type Best = (f64, Option<Change>);

/// For each object, find its best change in one neighbourhood and apply it at once if it
/// improves R. Returns whether anything improved.
fn sweep(
    cx: &Ctx,
    arr: &mut [usize],
    occupied: &mut Occupancy,
    moves: &mut u32,
    find: impl Fn(&Ctx, &mut [usize], &mut Occupancy, usize, &mut Best),
) -> bool {
    let mut improved = false;
    if let Some(b) = &cx.swaps {
        b.clear();
    }
    for i in 0..arr.len() {
        if cx.past() {
            break;
        }
        let mut best: Best = (cx.min_gain, None);
        find(cx, arr, occupied, i, &mut best);
        // A change that moves two objects must gain the least gain for each.
        let enough = |c: Change| match c {
            Change::Move(..) => true,
            _ => cx.min_gain <= EPS || best.0 > 2.0 * cx.min_gain,
        };
        if let Some(change) = best.1.filter(|&c| enough(c)) {
            apply(cx.p, arr, occupied, change);
            if let Some(b) = &cx.swaps {
                b.moved(cx.p, &change.objects());
            }
            *moves += 1;
            improved = true;
        }
    }
    improved
}

fn best_move(cx: &Ctx, arr: &mut [usize], occupied: &mut Occupancy, i: usize, best: &mut Best) {
    let p = cx.p;
    let layout = p.layout();
    let s = arr[i];
    arr[i] = UNPLACED;
    let here = p.eval.gain(i, s, arr);
    let consider = |t: usize, best: &mut Best| {
        if t != s && occupied.free_without(layout, t, s) {
            let d = p.eval.gain(i, t, arr) - here;
            if d > best.0 {
                *best = (d, Some(Change::Move(i, t)));
            }
        }
    };
    if cx.prune {
        // Best unary first; gain(t) ≤ unary(t) (pairs only cost): stop when the unary
        // term alone cannot beat the best change found. A slot is also passed over when
        // its unary term less the least its partners can cost anywhere in its receptacle
        // cannot beat it: in a names-only room every slot of a receptacle has the same
        // unary term, and only that floor tells them apart (`Evaluator::pair_floor`).
        let short = p.shortlist();
        let bar = |best: &Best| here + best.0;
        let mut floors = crate::constructs::Floors::new(i, p.scene.n_receptacles());
        let mut could = |t: usize, best: &Best| {
            if !p.pair_floors {
                return true;
            }
            let r = p.eval.slot_receptacle[t];
            p.eval.unary(i, t) - floors.get(&p.eval, r, arr) > bar(best)
        };
        let mut stopped = false;
        for &t in short.of(i) {
            if p.eval.unary(i, t as usize) <= bar(best) {
                stopped = true;
                break;
            }
            if could(t as usize, best) {
                consider(t as usize, best);
            }
        }
        if !stopped && short.cut[i] > bar(best) {
            for &t in &p.candidates[i] {
                if p.eval.unary(i, t) > bar(best) && could(t, best) {
                    consider(t, best);
                }
            }
        }
    } else {
        for &t in &p.candidates[i] {
            consider(t, best);
        }
    }
    arr[i] = s;
}

fn apply(p: &Problem, arr: &mut [usize], occupied: &mut Occupancy, change: Change) {
    let layout = p.layout();
    match change {
        Change::Move(i, t) => {
            occupied.release(layout, arr[i]);
            occupied.occupy(layout, t, i);
            arr[i] = t;
        }
        Change::Swap(i, j) => {
            occupied.release(layout, arr[i]);
            occupied.release(layout, arr[j]);
            arr.swap(i, j);
            occupied.occupy(layout, arr[i], i);
            occupied.occupy(layout, arr[j], j);
        }
        Change::Pair(i, ti, j, tj) | Change::Eject(i, ti, j, tj) => {
            occupied.release(layout, arr[i]);
            occupied.release(layout, arr[j]);
            occupied.occupy(layout, ti, i);
            occupied.occupy(layout, tj, j);
            arr[i] = ti;
            arr[j] = tj;
        }
    }
}

#[cfg(test)]
#[path = "polish_tests.rs"]
mod tests;
