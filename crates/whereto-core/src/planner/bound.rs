//! An upper bound on R over the feasible set, so a plan's quality can be certified by a
//! gap (bound − R) / bound, not only compared with the best plan known.
//!
//! 1. **Pairs, split and bounded per object.** Each pair's penalty is split evenly between
//!    its two objects, and object i's half at slot s is bounded below by the penalty at
//!    the most favourable distance any other placement could have: the nearest slot that
//!    shares no cell with s for σ > 0 (the penalty grows with distance), the farthest for
//!    σ < 0. So R(X) ≤ w₃ + Σᵢ v(i, sᵢ) with v(i, s) = U(i, s) − ½·c·Σⱼ pen_min(σᵢⱼ, s).
//! 2. **Capacity, relaxed with prices.** For any cell prices λ ≥ 0,
//!    Σᵢ v(i, sᵢ) ≤ Σ_c λ_c + Σᵢ max_s [v(i, s) − λ(cells of s)], because a feasible X
//!    uses every cell at most once (Lagrangian relaxation of "one object per cell").
//!    Good prices come from an ε-scaling auction (Bertsekas) on the assignment of objects
//!    to slots, made square with zero-value dummy bidders; with one-cell slots its prices
//!    make the bound equal the assignment optimum of Σ v to within (N + dummies)·ε.
//!
//! The bound is valid for whatever prices the auction has reached when its deadline
//! comes (λ = 0 is the plain per-object maximum). The auction's final assignment, when
//! complete, is also a feasible arrangement — a good start for the planners.

use super::problem::{Problem, TopK};
use crate::constructs::pair_penalty;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;
use std::time::Instant;

pub use super::relaxation::Relaxation;

/// Largest bids per bidder per phase before a phase is given up: one-cell slots always
/// settle; with blocks the auction is a heuristic that may cycle.
const BIDS_PER_BIDDER: usize = 400;
const BIDS_PER_BIDDER_BLOCKS: usize = 30;
/// Slots per object the auction looks at before it scans them all.
const LIST: usize = 24;

struct Values<'p, 'a> {
    p: &'p Problem<'a>,
    half_coef: f64,
    /// Σ σ⁺ and Σ |σ⁻| per object.
    pos: Vec<f64>,
    neg: Vec<f64>,
    /// Per slot: near/(1 + near) and 1/(1 + far).
    g_near: Vec<f64>,
    h_far: Vec<f64>,
    /// Per object its `LIST` best slots by v (best first) and the best v not listed.
    list_off: Vec<u32>,
    list: Vec<(f64, u32)>,
    cut: Vec<f64>,
}

impl Values<'_, '_> {
    #[inline]
    fn v(&self, i: usize, s: usize) -> f64 {
        self.p.eval.unary(i, s)
            - self.half_coef * (self.pos[i] * self.g_near[s] + self.neg[i] * self.h_far[s])
    }

    #[inline]
    fn list(&self, i: usize) -> &[(f64, u32)] {
        &self.list[self.list_off[i] as usize..self.list_off[i + 1] as usize]
    }
}

fn past(deadline: Option<Instant>) -> bool {
    deadline.is_some_and(|d| Instant::now() >= d)
}

/// Nearest slot sharing no cell with s, per slot (a sweep over slots sorted by x), and an
/// upper bound on the farthest: the farthest corner of the box around all slots. On a
/// deadline the rest get the trivially valid 0 (nearest).
fn near_far(p: &Problem, deadline: Option<Instant>) -> (Vec<f64>, Vec<f64>) {
    let e = &p.eval;
    let layout = p.layout();
    let n_slots = e.n_slots;
    let mut near = vec![0.0; n_slots];
    let mut far = vec![f64::INFINITY; n_slots];
    if n_slots == 0 {
        return (near, far);
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for q in &e.pos {
        for k in 0..3 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    let mut by_x: Vec<usize> = (0..n_slots).collect();
    by_x.sort_by(|&a, &b| e.pos[a][0].total_cmp(&e.pos[b][0]).then(a.cmp(&b)));
    for (r, &s) in by_x.iter().enumerate() {
        if r % 64 == 0 && past(deadline) {
            break;
        }
        let x = e.pos[s][0];
        let mut best = f64::INFINITY;
        let mut scan = |t: usize| -> bool {
            let dx = e.pos[t][0] - x;
            if dx * dx >= best * best {
                return false;
            }
            if layout.overlap(s, t) == 0 {
                best = best.min(e.dist(s, t));
            }
            true
        };
        for &t in by_x[r + 1..].iter() {
            if !scan(t) {
                break;
            }
        }
        for &t in by_x[..r].iter().rev() {
            if !scan(t) {
                break;
            }
        }
        near[s] = if best.is_finite() { best } else { 0.0 };
        let q = &e.pos[s];
        far[s] = (0..3)
            .map(|k| (q[k] - lo[k]).abs().max((hi[k] - q[k]).abs()).powi(2))
            .sum::<f64>()
            .sqrt();
    }
    (near, far)
}

/// Compute the bound (and prices) within `deadline`; `None` when the deadline leaves no
/// time even for the bound without prices.
pub fn relax(p: &Problem, deadline: Option<Instant>) -> Option<Relaxation> {
    let start = Instant::now();
    let e = &p.eval;
    let n = p.n();
    let n_slots = e.n_slots;
    let layout = p.layout();
    let mut g_near = vec![0.0; n_slots];
    let mut h_far = vec![0.0; n_slots];
    if (0..n).any(|i| e.degree(i) > 0) {
        let (near, far) = near_far(p, deadline);
        for s in 0..n_slots {
            g_near[s] = pair_penalty(1.0, near[s]);
            // 1/(1 + far): 0 for an unknown (infinite) farthest distance.
            h_far[s] = if far[s].is_finite() {
                pair_penalty(-1.0, far[s])
            } else {
                0.0
            };
        }
    }
    let pos: Vec<f64> = (0..n)
        .map(|i| e.partners(i).iter().map(|x| x.1.max(0.0)).sum())
        .collect();
    let neg: Vec<f64> = (0..n)
        .map(|i| e.partners(i).iter().map(|x| (-x.1).max(0.0)).sum())
        .collect();
    let mut vals = Values {
        p,
        half_coef: 0.5 * e.pair_coef,
        pos,
        neg,
        g_near,
        h_far,
        list_off: Vec::with_capacity(n + 1),
        list: Vec::with_capacity(n * LIST),
        cut: Vec::with_capacity(n),
    };
    let mut top = TopK::new(LIST);
    vals.list_off.push(0);
    for i in 0..n {
        if i % 64 == 63 && past(deadline) {
            return None;
        }
        top.clear();
        for &s in &p.candidates[i] {
            top.offer(vals.v(i, s), s as u32);
        }
        vals.cut.push(top.cut);
        let sorted = top.sorted().to_vec();
        vals.list.extend(sorted);
        vals.list_off.push(vals.list.len() as u32);
    }
    let zero = vec![0.0; layout.n_cells];
    let (bound_unpriced, _) = dual_value(&vals, &zero);
    let mut auction = Auction::new(&vals);
    let mut best = (bound_unpriced, zero);
    let mut converged = false;
    let mut phases = 0;
    // The best complete assignment of any finished phase, by true R.
    let mut assignment: Option<(f64, Vec<usize>)> = None;
    if !past(deadline) {
        // ε from a quarter of the typical spread of values down to where the bound is
        // within 10⁻⁴ of R (the slack is at most bidders·ε).
        let spread = (0..n)
            .map(|i| {
                let l = vals.list(i);
                match (l.first(), l.last()) {
                    (Some(a), Some(b)) => a.0 - b.0,
                    _ => 0.0,
                }
            })
            .fold(0.0, f64::max)
            .max(1e-12);
        let bidders = (n + auction.dummies) as f64;
        let eps_min = (1e-4 * bound_unpriced.abs().max(1e-9) / bidders).max(1e-15);
        let mut eps = (spread / 4.0).max(eps_min);
        loop {
            phases += 1;
            let done = auction.phase(eps, deadline);
            let shifted = shifted(&auction.price);
            let (ub, _) = dual_value(&vals, &shifted);
            if ub < best.0 {
                best = (ub, shifted);
            }
            if !done {
                break;
            }
            if let Some(a) = auction.assignment()
                && p.is_feasible(&a)
            {
                let r = e.reward(&a);
                if assignment.as_ref().is_none_or(|(b, _)| r > *b) {
                    assignment = Some((r, a));
                }
            }
            if eps <= eps_min {
                converged = true;
                break;
            }
            eps = (eps / 8.0).max(eps_min);
        }
    }
    if !best.0.is_finite() {
        return None;
    }
    let prices = (0..n_slots)
        .map(|s| layout.cells(s).iter().map(|&c| best.1[c as usize]).sum())
        .collect();
    Some(Relaxation {
        bound: best.0,
        bound_unpriced,
        prices,
        assignment: assignment.map(|a| a.1),
        converged,
        phases,
        elapsed: start.elapsed(),
    })
}

/// λ − min λ, clamped at 0 (see the module comment: the square problem's dual, shifted,
/// is a dual of the original one).
fn shifted(price: &[f64]) -> Vec<f64> {
    let lo = price.iter().copied().fold(f64::INFINITY, f64::min);
    let lo = if lo.is_finite() { lo } else { 0.0 };
    price.iter().map(|&x| (x - lo).max(0.0)).collect()
}

/// w₃ + Σ_c λ_c + Σᵢ max_s [v(i, s) − λ(s)], and each object's maximising slot.
fn dual_value(vals: &Values, price: &[f64]) -> (f64, Vec<usize>) {
    let p = vals.p;
    let layout = p.layout();
    let cost = |s: usize| -> f64 {
        if layout.single {
            price[layout.cells(s)[0] as usize]
        } else {
            layout.cells(s).iter().map(|&c| price[c as usize]).sum()
        }
    };
    let mut total = p.eval.base + price.iter().sum::<f64>();
    let mut arg = Vec::with_capacity(p.n());
    for i in 0..p.n() {
        // The listed slots decide when their best beats every unlisted v (costs ≥ 0).
        let mut best = f64::NEG_INFINITY;
        let mut at = usize::MAX;
        for &(v, s) in vals.list(i) {
            let r = v - cost(s as usize);
            if r > best {
                best = r;
                at = s as usize;
            }
        }
        if best < vals.cut[i] {
            for &s in &p.candidates[i] {
                let r = vals.v(i, s) - cost(s);
                if r > best {
                    best = r;
                    at = s;
                }
            }
        }
        total += best;
        arg.push(at);
    }
    (total, arg)
}

const FREE: u32 = u32::MAX;

/// Forward auction over cells; bidders are the objects (on their allowed slots) and
/// `dummies` zero-value bidders (on single cells) that make the problem square.
struct Auction<'v, 'p, 'a> {
    vals: &'v Values<'p, 'a>,
    dummies: usize,
    price: Vec<f64>,
    /// Cell → bidder (object i < N, dummy N + d), or FREE.
    owner: Vec<u32>,
    /// Object → slot (usize::MAX: unassigned); dummy → cell.
    held: Vec<usize>,
    /// Per object the slots it looks at first (rebuilt from a full scan when they cannot
    /// decide) and an upper bound on the reduced value v − price of every other slot —
    /// valid from then on because prices only rise.
    watch: Vec<Vec<u32>>,
    watch_cut: Vec<f64>,
    top: TopK,
    /// Lazy min-heap of (price, cell) for the dummies (prices only rise: an entry whose
    /// price is no longer the cell's is stale).
    cheap: BinaryHeap<Reverse<(Price, u32)>>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Price(f64);
impl Eq for Price {}
impl PartialOrd for Price {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Price {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl<'v, 'p, 'a> Auction<'v, 'p, 'a> {
    fn new(vals: &'v Values<'p, 'a>) -> Self {
        let n_cells = vals.p.layout().n_cells;
        let n = vals.p.n();
        let dummies = n_cells.saturating_sub(n);
        Auction {
            vals,
            dummies,
            price: vec![0.0; n_cells],
            owner: vec![FREE; n_cells],
            held: vec![usize::MAX; n + dummies],
            watch: (0..n)
                .map(|i| vals.list(i).iter().map(|x| x.1).collect())
                .collect(),
            watch_cut: vals.cut.clone(),
            top: TopK::new(LIST),
            cheap: (0..n_cells as u32)
                .map(|c| Reverse((Price(0.0), c)))
                .collect(),
        }
    }

    fn cells(&self, s: usize) -> &[u32] {
        self.vals.p.layout().cells(s)
    }

    fn release(&mut self, bidder: usize) {
        let n = self.vals.p.n();
        let h = std::mem::replace(&mut self.held[bidder], usize::MAX);
        if h == usize::MAX {
            return;
        }
        if bidder < n {
            for k in 0..self.cells(h).len() {
                let c = self.cells(h)[k] as usize;
                if self.owner[c] == bidder as u32 {
                    self.owner[c] = FREE;
                }
            }
        } else if self.owner[h] == bidder as u32 {
            self.owner[h] = FREE;
        }
    }

    /// One ε-phase: every bidder assigned again (prices kept). False when the deadline
    /// or the bid limit stopped it.
    fn phase(&mut self, eps: f64, deadline: Option<Instant>) -> bool {
        let n = self.vals.p.n();
        let total = n + self.dummies;
        self.owner.iter_mut().for_each(|o| *o = FREE);
        self.held.iter_mut().for_each(|h| *h = usize::MAX);
        let mut queue: Vec<usize> = (0..total).rev().collect();
        let per = if self.vals.p.layout().single {
            BIDS_PER_BIDDER
        } else {
            BIDS_PER_BIDDER_BLOCKS
        };
        let limit = per * total.max(1);
        let mut bids = 0usize;
        while let Some(b) = queue.pop() {
            if self.held[b] != usize::MAX {
                continue;
            }
            bids += 1;
            if bids > limit || (bids.is_multiple_of(256) && past(deadline)) {
                return false;
            }
            let evicted = if b < n {
                self.bid_object(b, eps)
            } else {
                self.bid_dummy(b, eps)
            };
            queue.extend(evicted);
        }
        true
    }

    fn raise(&mut self, c: usize, by: f64) {
        self.price[c] += by;
        if self.dummies > 0 {
            self.cheap.push(Reverse((Price(self.price[c]), c as u32)));
        }
    }

    fn bid_object(&mut self, i: usize, eps: f64) -> Vec<usize> {
        let layout = self.vals.p.layout();
        let price = &self.price;
        let cost = |s: usize| -> f64 {
            if layout.single {
                price[layout.cells(s)[0] as usize]
            } else {
                layout.cells(s).iter().map(|&c| price[c as usize]).sum()
            }
        };
        let (mut b1, mut b2, mut at) = (f64::NEG_INFINITY, f64::NEG_INFINITY, usize::MAX);
        for &s in &self.watch[i] {
            let v = self.vals.v(i, s as usize) - cost(s as usize);
            if v > b1 {
                b2 = b1;
                b1 = v;
                at = s as usize;
            } else if v > b2 {
                b2 = v;
            }
        }
        if b2 < self.watch_cut[i] {
            // The watched slots cannot decide: scan all, and watch the best of them now.
            self.top.clear();
            for &s in &self.vals.p.candidates[i] {
                self.top.offer(self.vals.v(i, s) - cost(s), s as u32);
            }
            let cut = self.top.cut;
            self.watch_cut[i] = cut;
            let best = self.top.sorted();
            b1 = best.first().map_or(f64::NEG_INFINITY, |x| x.0);
            b2 = best.get(1).map_or(cut, |x| x.0);
            at = best.first().map_or(usize::MAX, |x| x.1 as usize);
            self.watch[i].clear();
            self.watch[i].extend(best.iter().map(|x| x.1));
        }
        if at == usize::MAX {
            return Vec::new();
        }
        let incr = if b2.is_finite() { b1 - b2 } else { 0.0 } + eps;
        let cells: Vec<usize> = self.cells(at).iter().map(|&c| c as usize).collect();
        let share = incr / cells.len() as f64;
        let mut evicted = Vec::new();
        for &c in &cells {
            self.raise(c, share);
            let o = self.owner[c];
            if o != FREE && o as usize != i && !evicted.contains(&(o as usize)) {
                evicted.push(o as usize);
            }
        }
        for &o in &evicted {
            self.release(o);
        }
        for &c in &cells {
            self.owner[c] = i as u32;
        }
        self.held[i] = at;
        evicted
    }

    /// The cheapest cell by a valid heap entry (stale entries are dropped).
    fn pop_cheapest(&mut self) -> Option<(f64, usize)> {
        while let Some(Reverse((Price(p), c))) = self.cheap.pop() {
            if p == self.price[c as usize] {
                return Some((p, c as usize));
            }
        }
        None
    }

    fn bid_dummy(&mut self, d: usize, eps: f64) -> Vec<usize> {
        // A dummy values every cell at 0: it takes the cheapest.
        let Some((p1, at)) = self.pop_cheapest() else {
            return Vec::new();
        };
        let second = self.pop_cheapest();
        if let Some((p2, c2)) = second {
            self.cheap.push(Reverse((Price(p2), c2 as u32)));
        }
        let incr = second.map_or(0.0, |(p2, _)| p2 - p1) + eps;
        self.raise(at, incr);
        let o = self.owner[at];
        let mut evicted = Vec::new();
        if o != FREE {
            evicted.push(o as usize);
            self.release(o as usize);
        }
        self.owner[at] = d as u32;
        self.held[d] = at;
        evicted
    }

    /// The objects' slots when every object holds one.
    fn assignment(&self) -> Option<Vec<usize>> {
        let n = self.vals.p.n();
        let a: Vec<usize> = self.held[..n].to_vec();
        a.iter().all(|&s| s != usize::MAX).then_some(a)
    }
}

impl Problem<'_> {
    /// The relaxation (bound and prices) within `deadline`: the one computed before when
    /// it finished, otherwise computed now (the better bound is kept). `None` when the
    /// deadline leaves no time for any bound.
    pub(crate) fn relaxation(&self, deadline: Option<Instant>) -> Option<Arc<Relaxation>> {
        let known = self.relaxation_if_known();
        if known.as_ref().is_some_and(|r| r.converged) {
            return known;
        }
        let fresh = relax(self, deadline).map(Arc::new);
        let best = match (known, fresh) {
            (Some(a), Some(b)) => Some(if b.converged || b.bound < a.bound {
                b
            } else {
                a
            }),
            (a, b) => b.or(a),
        };
        if let (Ok(mut slot), Some(b)) = (self.relaxation.lock(), &best) {
            *slot = Some(b.clone());
        }
        best
    }
}
