//! Monte Carlo Tree Search as in the paper: UCB1 selection with c = 1/√2, horizon T = N,
//! rollouts to a complete arrangement scored by R, the final action at each node chosen
//! by mean reward.
//!
//! The hot loop allocates nothing: the tree is two flat arenas (nodes, edges), the
//! partial arrangement is a slot-per-object array plus a cell occupancy, and R is
//! accumulated incrementally from [`crate::constructs::Evaluator::gain`].
//!
//! At scale (N·S > 2,000) an iteration stays cheap and useful: the search starts from
//! the better of the relaxation's assignment ([`super::bound`]) and a warm start (a
//! replan's previous plan), each polished (the problem's feasible arrangement only when
//! there is neither); a rollout's greedy
//! choice is the incumbent's slot when it is free — so a rollout evaluates the tree's
//! decisions in the context of the best completion known — and otherwise the best of
//! the object's shortlist by look-ahead gain minus the relaxation's slot price (so
//! objects take the places the assignment relaxation gives them rather than one
//! another's; all allowed slots when the shortlist is taken); and the random share of
//! choices shrinks to a few per rollout.

use super::occupancy::Occupancy;
use super::polish::Level;
use super::problem::Problem;
use super::types::{Budget, DEFAULT_ITERATIONS, Plan, PlanStats, PlannerKind, Progress};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};

const NONE: u32 = u32::MAX;
const UNPLACED: usize = usize::MAX;
/// Largest tree (edges, 24 bytes each): past it the tree stops growing and the search
/// goes on from its leaves, so memory stays bounded however long it runs.
const MAX_EDGES: usize = 1 << 20;

/// How rollouts pick the placements below the tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rollout {
    /// Uniformly random among the free allowed slots.
    Random,
    /// The slot with the best immediate gain in R with probability 1 − ε, else random.
    EpsilonGreedy(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MctsConfig {
    pub seed: u64,
    pub budget: Budget,
    /// UCB exploration constant (the paper: 1/√2).
    pub c: f64,
    pub rollout: Rollout,
    /// Rescale Q to [0, 1] over the node's children (their mean rewards) before applying UCB.
    pub normalise_q: bool,
    /// Hill-climb the best rollouts and the extracted arrangement (see `polish`).
    pub polish: bool,
    /// Tree actions: one edge per free slot, or one per receptacle (its best free slot).
    pub actions: Actions,
}

/// Granularity of the tree's actions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Actions {
    /// Every free allowed slot is an action.
    Slot,
    /// Every receptacle with a free allowed slot is an action; the slot is the one with the
    /// best immediate gain (the polish revisits slot choices).
    Receptacle,
}

impl Default for MctsConfig {
    fn default() -> Self {
        MctsConfig {
            seed: 7,
            budget: Budget::iterations(DEFAULT_ITERATIONS),
            c: std::f64::consts::FRAC_1_SQRT_2,
            rollout: Rollout::EpsilonGreedy(0.5),
            normalise_q: true,
            polish: true,
            actions: Actions::Receptacle,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Node {
    first: u32,
    len: u32,
    untried: u32,
    visits: u32,
}

#[derive(Debug, Clone, Copy)]
struct Edge {
    slot: u32,
    child: u32,
    visits: u32,
    total: f64,
}

struct Search<'p, 'a> {
    p: &'p Problem<'a>,
    cfg: MctsConfig,
    rng: ChaCha8Rng,
    nodes: Vec<Node>,
    edges: Vec<Edge>,
    slot_of: Vec<usize>,
    occ: Occupancy,
    path: Vec<(u32, u32)>,
    free: Vec<usize>,
    seen_receptacle: Vec<bool>,
    /// Each object's best slot by its unary term alone (for rollout lookahead).
    preferred: Vec<usize>,
    best: f64,
    best_arrangement: Vec<usize>,
    /// End of the time budget, if any (incumbent polishing stops there too).
    deadline: Option<Instant>,
    polish_level: Level,
    /// Polish the best rollout of every root branch (small problems) or only new global bests.
    branch_polish: bool,
    /// Best raw rollout reward seen below each root edge.
    branch_best: Vec<f64>,
    scratch: Vec<usize>,
    /// Large-problem mode (see the module comment).
    scale: bool,
    /// Probability of a random rollout choice.
    eps: f64,
    /// Slot prices from the relaxation (scale mode; empty = none).
    prices: Vec<f64>,
}

/// Run MCTS. Always returns a complete feasible arrangement.
pub fn mcts(p: &Problem, cfg: &MctsConfig, progress: Option<&mut dyn FnMut(Progress)>) -> Plan {
    mcts_from(p, cfg, progress, None)
}

/// MCTS that also starts from `warm` (e.g. the previous plan of a replan) when it is a
/// feasible arrangement of `p`: the result is never worse than `warm`.
pub fn mcts_from(
    p: &Problem,
    cfg: &MctsConfig,
    mut progress: Option<&mut dyn FnMut(Progress)>,
    warm: Option<&[usize]>,
) -> Plan {
    let start = Instant::now();
    let n = p.n();
    let max_time = cfg.budget.time;
    // Time plan: the search until 90% of a time budget, extraction and the final polish
    // until 97%; at scale the relaxation within the first 60% and the polish of the
    // start within 75%.
    let at = |f: f64| max_time.map(|t| start + t.mul_f64(f));
    let affordable = Level::affordable(p);
    let scale = affordable == Level::Light;
    let mut bound = None;
    let mut prices = Vec::new();
    let mut seeds: Vec<Vec<usize>> = Vec::new();
    if let Some(w) = warm
        && p.is_feasible(w)
    {
        seeds.push(w.to_vec());
    }
    if scale {
        if let Some(relax) = p.relaxation(at(0.6)) {
            bound = Some(relax.bound);
            prices.clone_from(&relax.prices);
            if let Some(a) = &relax.assignment {
                seeds.push(a.clone());
            }
        }
        // The problem's feasible arrangement is a start of no quality, there for when
        // nothing else is: polishing it costs seconds at this size, and it ended below
        // the relaxation's assignment polished (0.892165 against 0.892295 on the whole
        // home of `whereto bench` with the local model).
        if seeds.is_empty() {
            seeds.push(p.feasible().to_vec());
        }
    } else {
        // Small problems: the bound costs next to nothing (its prices are not used).
        bound = p.relaxation(at(0.05)).map(|r| r.bound);
    }
    // At scale the shortlists (O(Σ|allowed slots|)) come next; with too little time left
    // for them the plan is the best start, unpolished.
    let search_deadline = at(0.9);
    let starved = scale
        && search_deadline.is_some_and(|d| {
            let work: usize = p.candidates.iter().map(Vec::len).sum();
            Instant::now() + Duration::from_nanos(8 * work as u64) > d
        });
    let eps = match cfg.rollout {
        Rollout::Random => 1.0,
        Rollout::EpsilonGreedy(e) if scale => e.min(4.0 / n.max(1) as f64),
        Rollout::EpsilonGreedy(e) => e,
    };
    let mut s = Search {
        p,
        cfg: *cfg,
        rng: ChaCha8Rng::seed_from_u64(cfg.seed),
        nodes: Vec::with_capacity(1024),
        edges: Vec::with_capacity(16 * 1024),
        slot_of: vec![UNPLACED; n],
        occ: Occupancy::new(p.layout(), p.eval.n_slots),
        path: Vec::with_capacity(n),
        free: Vec::with_capacity(p.eval.n_slots),
        seen_receptacle: Vec::new(),
        preferred: (0..n)
            .map(|i| {
                let v = |s: &usize| p.eval.unary(i, *s) - prices.get(*s).unwrap_or(&0.0);
                let best = |it: &mut dyn Iterator<Item = usize>| {
                    it.max_by(|a, b| v(a).total_cmp(&v(b))).unwrap_or(0)
                };
                if starved {
                    p.feasible()[i]
                } else if scale {
                    best(&mut p.shortlist().of(i).iter().map(|&s| s as usize))
                } else {
                    best(&mut p.candidates[i].iter().copied())
                }
            })
            .collect(),
        best: f64::NEG_INFINITY,
        best_arrangement: Vec::new(),
        deadline: search_deadline,
        polish_level: affordable,
        branch_polish: affordable == Level::Medium,
        branch_best: Vec::new(),
        scratch: Vec::new(),
        scale,
        eps,
        prices,
    };
    // Seeds: each polished (sharing the time up to 75% of the budget); the best is the
    // first incumbent.
    let k = seeds.len().max(1) as f64;
    for (idx, mut seed) in seeds.into_iter().enumerate() {
        let mut value = p.eval.reward(&seed);
        if cfg.polish && !starved {
            let share = max_time.map(|t| start + t.mul_f64(0.75 * (idx + 1) as f64 / k));
            value += super::polish::polish_with(p, &mut seed, s.polish_level, share).gain;
        }
        if value > s.best {
            s.best = value;
            s.best_arrangement = seed;
        }
    }
    s.nodes.push(Node {
        first: NONE,
        len: 0,
        untried: 0,
        visits: 0,
    });
    let max_iter = cfg.budget.iterations.unwrap_or(u64::MAX);
    let unbounded = cfg.budget.iterations.is_none() && max_time.is_none();
    let mut iterations = 0u64;
    let mut last_report = Duration::ZERO;
    let check_every = if scale { 1 } else { 16 };
    while iterations < max_iter && !starved {
        if scale && s.deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        s.iterate();
        iterations += 1;
        if iterations.is_multiple_of(check_every) {
            let elapsed = start.elapsed();
            if s.deadline.is_some_and(|d| Instant::now() >= d) {
                break;
            }
            if let Some(cb) = progress.as_deref_mut()
                && elapsed - last_report >= Duration::from_millis(50)
            {
                last_report = elapsed;
                let f_iter = match cfg.budget.iterations {
                    Some(m) => iterations as f64 / m as f64,
                    None => 0.0,
                };
                let f_time =
                    max_time.map_or(0.0, |t| elapsed.as_secs_f64() / t.as_secs_f64().max(1e-9));
                cb(Progress {
                    iterations,
                    elapsed,
                    best_reward: s.best,
                    fraction: f_iter.max(f_time).min(1.0),
                });
            }
        }
        if unbounded {
            break; // no budget at all: one iteration
        }
    }
    let final_deadline = at(0.97);
    let (walked, order) = if starved {
        (p.feasible().to_vec(), p.order.clone())
    } else {
        s.extract(final_deadline)
    };
    let walked_reward = p.eval.reward(&walked);
    let (mut arrangement, extraction) =
        if !s.best_arrangement.is_empty() && s.best > walked_reward + 1e-12 {
            (s.best_arrangement.clone(), "best-rollout")
        } else {
            (walked, "mean-reward")
        };
    let final_level = match affordable {
        Level::Medium => Level::Full,
        _ if n * p.eval.n_slots <= 20_000 => Level::Medium,
        _ => Level::Light,
    };
    let polished = (cfg.polish && !starved)
        .then(|| super::polish::polish_with(p, &mut arrangement, final_level, final_deadline));
    let stats = PlanStats {
        planner: PlannerKind::Mcts,
        seed: Some(cfg.seed),
        iterations,
        elapsed: start.elapsed(),
        certified: None,
        extraction: Some(extraction),
        nodes: s.nodes.len() as u64,
        polish: polished,
        settled: None,
        bound,
    };
    let order = if extraction == "mean-reward" {
        order
    } else {
        p.order.clone()
    };
    Plan::new(p, arrangement, order, stats)
}

impl Search<'_, '_> {
    fn place(&mut self, i: usize, slot: usize) -> f64 {
        let g = self.p.eval.gain(i, slot, &self.slot_of);
        self.slot_of[i] = slot;
        self.occ.occupy(self.p.layout(), slot, i);
        g
    }

    fn reset(&mut self, depth: usize) {
        for d in 0..depth {
            let i = self.p.order[d];
            let s = self.slot_of[i];
            if s != UNPLACED {
                self.occ.release(self.p.layout(), s);
                self.slot_of[i] = UNPLACED;
            }
        }
    }

    fn expand(&mut self, node: usize, i: usize) {
        let first = self.edges.len() as u32;
        // Untried actions are tried best-immediate-gain first (deterministic order).
        self.free.clear();
        for &s in &self.p.candidates[i] {
            if self.occ.is_free(s) {
                self.free.push(s);
            }
        }
        let eval = &self.p.eval;
        let slot_of = &self.slot_of;
        let mut scored: Vec<(f64, usize)> = self
            .free
            .iter()
            .map(|&s| (eval.gain(i, s, slot_of), s))
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        if self.cfg.actions == Actions::Receptacle {
            // Keep the first (best) slot of each receptacle.
            let rec = &self.p.eval.slot_receptacle;
            let mut seen = std::mem::take(&mut self.seen_receptacle);
            seen.clear();
            seen.resize(self.p.scene.n_receptacles(), false);
            scored.retain(|&(_, s)| !std::mem::replace(&mut seen[rec[s]], true));
            self.seen_receptacle = seen;
        }
        for (_, s) in scored {
            self.edges.push(Edge {
                slot: s as u32,
                child: NONE,
                visits: 0,
                total: 0.0,
            });
        }
        let nd = &mut self.nodes[node];
        nd.first = first;
        nd.len = self.edges.len() as u32 - first;
        nd.untried = 0;
    }

    fn select(&self, node: usize) -> u32 {
        let nd = self.nodes[node];
        let ln_n = (nd.visits.max(1) as f64).ln();
        let edges = &self.edges[nd.first as usize..(nd.first + nd.len) as usize];
        // Q is rescaled to [0, 1] over this node's children (their mean rewards), so the
        // exploration constant c = 1/√2 acts on the spread that matters at this node.
        let (lo, hi) = if self.cfg.normalise_q {
            edges
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| {
                    let q = e.total / e.visits as f64;
                    (lo.min(q), hi.max(q))
                })
        } else {
            (0.0, 1.0)
        };
        let span = if hi - lo > 1e-12 { hi - lo } else { 1.0 };
        let mut best = nd.first;
        let mut best_v = f64::NEG_INFINITY;
        for (k, ed) in edges.iter().enumerate() {
            let q = (ed.total / ed.visits as f64 - lo) / span;
            let v = q + self.cfg.c * (ln_n / ed.visits as f64).sqrt();
            if v > best_v {
                best_v = v;
                best = nd.first + k as u32;
            }
        }
        best
    }

    /// Complete the arrangement below `depth`; returns the total gain or None at a dead end.
    fn rollout(&mut self, depth: usize) -> Option<f64> {
        let mut g = 0.0;
        for d in depth..self.p.n() {
            let i = self.p.order[d];
            let s = self.rollout_choice(i)?;
            g += self.place(i, s);
        }
        Some(g)
    }

    /// Immediate gain of i at s, minus the pair penalties it would incur with its unplaced
    /// partners if they ended up at their own best (unary) slots — so greedy rollouts
    /// anticipate the objects still to come instead of being purely myopic.
    #[inline]
    fn lookahead_gain(&self, i: usize, s: usize) -> f64 {
        let e = &self.p.eval;
        let mut g = e.unary(i, s);
        for &(j, sigma) in e.partners(i) {
            let t = self.slot_of[j];
            g -= if t != UNPLACED {
                e.pair_sigma(sigma, s, t)
            } else {
                e.pair_sigma(sigma, s, self.preferred[j])
            };
        }
        g
    }

    fn rollout_choice(&mut self, i: usize) -> Option<usize> {
        let cands = &self.p.candidates[i];
        let greedy = match self.cfg.rollout {
            Rollout::Random => false,
            Rollout::EpsilonGreedy(_) => self.rng.random::<f64>() >= self.eps,
        };
        if greedy {
            if self.scale {
                // The incumbent's slot when it is still free: the rollout evaluates the
                // tree's decisions in the context of the best completion known.
                if let Some(&s) = self.best_arrangement.get(i)
                    && self.occ.is_free(s)
                {
                    return Some(s);
                }
                return self.shortlist_choice(i);
            }
            let mut best = None;
            let mut best_g = f64::NEG_INFINITY;
            for &s in cands {
                if self.occ.is_free(s) {
                    let g = self.lookahead_gain(i, s);
                    if g > best_g {
                        best_g = g;
                        best = Some(s);
                    }
                }
            }
            return best;
        }
        for _ in 0..8 {
            let s = cands[self.rng.random_range(0..cands.len())];
            if self.occ.is_free(s) {
                return Some(s);
            }
        }
        let free = cands.iter().filter(|&&s| self.occ.is_free(s)).count();
        if free == 0 {
            return None;
        }
        let k = self.rng.random_range(0..free);
        cands
            .iter()
            .copied()
            .filter(|&s| self.occ.is_free(s))
            .nth(k)
    }

    /// Scale mode: the best free slot of the shortlist by look-ahead gain minus the slot's
    /// price; every allowed slot when the shortlist is full.
    fn shortlist_choice(&self, i: usize) -> Option<usize> {
        let price = |s: usize| self.prices.get(s).copied().unwrap_or(0.0);
        let mut best = None;
        let mut best_g = f64::NEG_INFINITY;
        for &s in self.p.shortlist().of(i) {
            let s = s as usize;
            if self.occ.is_free(s) {
                let g = self.lookahead_gain(i, s) - price(s);
                if g > best_g {
                    best_g = g;
                    best = Some(s);
                }
            }
        }
        if best.is_some() {
            return best;
        }
        for &s in &self.p.candidates[i] {
            if self.occ.is_free(s) {
                let g = self.lookahead_gain(i, s) - price(s);
                if g > best_g {
                    best_g = g;
                    best = Some(s);
                }
            }
        }
        best
    }

    fn iterate(&mut self) {
        let n = self.p.n();
        let mut node = 0usize;
        let mut depth = 0usize;
        let mut gain = 0.0;
        self.path.clear();
        let reward = loop {
            if depth == n {
                break Some(self.p.eval.base + gain);
            }
            let i = self.p.order[depth];
            if self.nodes[node].first == NONE {
                if self.edges.len() + self.p.candidates[i].len() > MAX_EDGES {
                    break self.rollout(depth).map(|g| self.p.eval.base + gain + g);
                }
                self.expand(node, i);
            }
            let nd = self.nodes[node];
            if nd.len == 0 {
                break None;
            }
            let (e, fresh) = if nd.untried < nd.len {
                self.nodes[node].untried += 1;
                (nd.first + nd.untried, true)
            } else {
                (self.select(node), false)
            };
            self.path.push((node as u32, e));
            let slot = self.edges[e as usize].slot as usize;
            gain += self.place(i, slot);
            depth += 1;
            if fresh {
                break self.rollout(depth).map(|g| self.p.eval.base + gain + g);
            }
            let child = self.edges[e as usize].child;
            node = if child == NONE {
                let idx = self.nodes.len() as u32;
                self.nodes.push(Node {
                    first: NONE,
                    len: 0,
                    untried: 0,
                    visits: 0,
                });
                self.edges[e as usize].child = idx;
                idx as usize
            } else {
                child as usize
            };
        };
        let r = match reward {
            Some(r) => {
                // Incumbents are kept per first decision (root edge), so every basin the
                // tree explores gets its best rollout polished — not only the global best.
                // On large problems (where a polish costs more than many iterations) only
                // the global best is polished: all rollouts share one "branch".
                let root_edge = if self.branch_polish {
                    self.path.first().map_or(0, |&(_, e)| e as usize)
                } else {
                    0
                };
                let threshold = if self.branch_polish {
                    self.branch_best
                        .get(root_edge)
                        .copied()
                        .unwrap_or(f64::NEG_INFINITY)
                } else {
                    self.best
                };
                if self.branch_best.len() <= root_edge {
                    self.branch_best.resize(root_edge + 1, f64::NEG_INFINITY);
                }
                if self.scale && self.cfg.polish && r > self.best - 0.01 * self.best.abs() {
                    // Scale mode: a rollout near the incumbent differs from it in a few
                    // objects; repair around those (an iterated local search step).
                    self.focused_polish(r);
                } else if r > threshold + 1e-12 {
                    self.branch_best[root_edge] = r;
                    self.scratch.clone_from(&self.slot_of);
                    let mut value = r;
                    if self.cfg.polish && !self.past() {
                        value += super::polish::polish_with(
                            self.p,
                            &mut self.scratch,
                            self.polish_level,
                            self.deadline,
                        )
                        .gain;
                    }
                    if value > self.best + 1e-12 {
                        self.best = value;
                        std::mem::swap(&mut self.best_arrangement, &mut self.scratch);
                    }
                }
                r
            }
            None => 0.0,
        };
        for &(nd, e) in &self.path {
            self.nodes[nd as usize].visits += 1;
            let ed = &mut self.edges[e as usize];
            ed.visits += 1;
            ed.total += r;
        }
        self.reset(n);
    }

    /// Polish the current rollout around the objects where it differs from the
    /// incumbent; adopt it when it beats the incumbent.
    fn focused_polish(&mut self, r: f64) {
        if self.past() || self.best_arrangement.is_empty() {
            return;
        }
        let focus: Vec<usize> = (0..self.slot_of.len())
            .filter(|&i| self.slot_of[i] != self.best_arrangement[i])
            .collect();
        self.scratch.clone_from(&self.slot_of);
        let value =
            r + super::polish::polish_focus(self.p, &mut self.scratch, focus, self.deadline).gain;
        if value > self.best + 1e-12 {
            self.best = value;
            std::mem::swap(&mut self.best_arrangement, &mut self.scratch);
        }
    }

    fn past(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Walk the tree by mean reward; below the tree, complete greedily (keeping the rest
    /// completable; after `deadline`, with a feasible completion). Returns the arrangement
    /// and the placement order.
    fn extract(&mut self, deadline: Option<Instant>) -> (Vec<usize>, Vec<usize>) {
        let n = self.p.n();
        self.reset(n);
        let mut b = super::greedy::Builder::new(self.p);
        let mut node = Some(0usize);
        for d in 0..n {
            if deadline.is_some_and(|t| Instant::now() >= t) {
                b.finish_with_witness();
                break;
            }
            let i = self.p.order[d];
            let mut chosen = None;
            if let Some(nd) = node.map(|k| self.nodes[k])
                && nd.first != NONE
            {
                let mut best_mean = f64::NEG_INFINITY;
                for e in nd.first..nd.first + nd.len {
                    let ed = self.edges[e as usize];
                    if ed.visits > 0 && ed.total / ed.visits as f64 > best_mean {
                        best_mean = ed.total / ed.visits as f64;
                        chosen = Some(e);
                    }
                }
            }
            match chosen {
                Some(e) if b.try_place(i, self.edges[e as usize].slot as usize) => {
                    let ed = self.edges[e as usize];
                    node = (ed.child != NONE).then_some(ed.child as usize);
                }
                _ => {
                    node = None;
                    b.place_best(i);
                }
            }
        }
        (b.slot_of, self.p.order.clone())
    }
}
