//! Does a complete feasible arrangement exist? Objects to slots, no two objects sharing a
//! cell — so an unsatisfiable scene is an error, never a hang.
//!
//! With one-cell slots only this is bipartite matching (exact, Kuhn's augmenting paths).
//! With blocks of several cells it is a packing problem: [`arrange`] first matches every
//! object to a distinct *anchor* cell (the first cell of a slot) — a relaxation, so a
//! failure proves that no arrangement exists — then, when some object needs a block,
//! searches the block objects' placements depth-first (the one-cell objects matched
//! exactly at every leaf) within a node limit. The answer is exact unless the limit is
//! reached, which is reported as such.

use super::geometry::Slot;

/// Find a slot for every object such that no slot is used twice, where object `i` may use
/// the slots in `candidates[i]`. Returns the slot per object, or the objects left unmatched
/// by a maximum matching (Kuhn's augmenting paths, O(N·E)).
pub fn perfect_matching(
    candidates: &[Vec<usize>],
    n_slots: usize,
) -> Result<Vec<usize>, Vec<usize>> {
    let n = candidates.len();
    let mut slot_owner: Vec<Option<usize>> = vec![None; n_slots];
    let mut unmatched = Vec::new();
    let mut seen = vec![0u32; n_slots];
    for i in 0..n {
        let stamp = i as u32 + 1;
        if !augment(i, candidates, &mut slot_owner, &mut seen, stamp) {
            unmatched.push(i);
        }
    }
    if !unmatched.is_empty() {
        return Err(unmatched);
    }
    Ok(assignment(&slot_owner, n))
}

fn assignment(owner: &[Option<usize>], n: usize) -> Vec<usize> {
    let mut out = vec![usize::MAX; n];
    for (s, o) in owner.iter().enumerate() {
        if let Some(i) = o {
            out[*i] = s;
        }
    }
    out
}

fn augment(
    i: usize,
    candidates: &[Vec<usize>],
    owner: &mut [Option<usize>],
    seen: &mut [u32],
    stamp: u32,
) -> bool {
    // The recursion depth is bounded by the number of objects (≤ 1000 by validation).
    for &s in &candidates[i] {
        if s >= owner.len() || seen[s] == stamp {
            continue;
        }
        seen[s] = stamp;
        let free = match owner[s] {
            None => true,
            Some(j) => augment(j, candidates, owner, seen, stamp),
        };
        if free {
            owner[s] = Some(i);
            return true;
        }
    }
    false
}

/// A maximum matching that first gives every object its first free candidate, then
/// augments for the rest: the same answer to "does a perfect matching exist?" as
/// [`perfect_matching`], without its quadratic chains when all objects share candidates.
pub fn fast_matching(candidates: &[Vec<usize>], n_slots: usize) -> Result<Vec<usize>, Vec<usize>> {
    let n = candidates.len();
    let mut owner: Vec<Option<usize>> = vec![None; n_slots];
    let mut done = vec![false; n];
    for i in 0..n {
        if let Some(&s) = candidates[i]
            .iter()
            .find(|&&s| s < n_slots && owner[s].is_none())
        {
            owner[s] = Some(i);
            done[i] = true;
        }
    }
    let mut seen = vec![0u32; n_slots];
    let mut unmatched = Vec::new();
    for i in (0..n).filter(|&i| !done[i]) {
        if !augment(i, candidates, &mut owner, &mut seen, i as u32 + 1) {
            unmatched.push(i);
        }
    }
    if !unmatched.is_empty() {
        return Err(unmatched);
    }
    Ok(assignment(&owner, n))
}

/// The answer of [`arrange`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Arranged {
    /// A complete feasible arrangement (slot per object).
    Found(Vec<usize>),
    /// Proven impossible; the objects that cannot all be given room.
    Impossible(Vec<usize>),
    /// The search reached its node limit without an answer.
    Undecided,
}

/// Default node limit of the block search.
pub const ARRANGE_NODES: u64 = 200_000;

/// Find a complete arrangement of objects into `slots` (object `i` may take the slots in
/// `candidates[i]`, ascending) with no two objects sharing a cell, given `fixed` cells
/// already taken (`fixed[c]`; empty = none).
pub fn arrange(
    candidates: &[Vec<usize>],
    slots: &[Slot],
    n_cells: usize,
    fixed: &[bool],
    node_limit: u64,
) -> Arranged {
    let n = candidates.len();
    let taken = |c: usize| fixed.get(c).copied().unwrap_or(false);
    let free_slot = |s: usize, used: &[bool]| slots[s].cells.iter().all(|&c| !used[c]);
    let mut used: Vec<bool> = (0..n_cells).map(taken).collect();
    // Relaxation: distinct anchor cells among slots that are free now.
    let anchors = |used: &[bool], who: &dyn Fn(usize) -> bool| -> Vec<Vec<usize>> {
        (0..n)
            .map(|i| {
                if !who(i) {
                    return Vec::new();
                }
                let mut a: Vec<usize> = candidates[i]
                    .iter()
                    .filter(|&&s| free_slot(s, used))
                    .map(|&s| slots[s].cells[0])
                    .collect();
                a.dedup();
                a
            })
            .collect()
    };
    let everyone = |_: usize| true;
    let relaxed = anchors(&used, &everyone);
    let matched = match fast_matching(&relaxed, n_cells) {
        Ok(m) => m,
        Err(un) => return Arranged::Impossible(un),
    };
    let is_block = |i: usize| candidates[i].iter().any(|&s| slots[s].cells.len() > 1);
    let mut blocks: Vec<usize> = (0..n).filter(|&i| is_block(i)).collect();
    // One-cell slot of an object by its cell.
    let single_slot = |i: usize, cell: usize| {
        candidates[i]
            .iter()
            .copied()
            .find(|&s| slots[s].cells.len() == 1 && slots[s].cells[0] == cell)
    };
    if blocks.is_empty() {
        let out: Option<Vec<usize>> = (0..n).map(|i| single_slot(i, matched[i])).collect();
        return match out {
            Some(v) => Arranged::Found(v),
            None => Arranged::Undecided, // unreachable: one-cell slots map 1:1 to cells
        };
    }
    blocks.sort_by_key(|&i| (candidates[i].len(), i));
    let mut search = BlockSearch {
        candidates,
        slots,
        n_cells,
        blocks: &blocks,
        chosen: vec![usize::MAX; n],
        nodes: 0,
        limit: node_limit,
        hit_limit: false,
    };
    match search.dfs(0, &mut used) {
        Some(arr) => Arranged::Found(arr),
        None if search.hit_limit => Arranged::Undecided,
        None => Arranged::Impossible(blocks),
    }
}

struct BlockSearch<'a> {
    candidates: &'a [Vec<usize>],
    slots: &'a [Slot],
    n_cells: usize,
    blocks: &'a [usize],
    chosen: Vec<usize>,
    nodes: u64,
    limit: u64,
    hit_limit: bool,
}

impl BlockSearch<'_> {
    fn free(&self, s: usize, used: &[bool]) -> bool {
        self.slots[s].cells.iter().all(|&c| !used[c])
    }

    /// The one-cell objects (and, relaxed to anchors, the block objects from `k` on)
    /// matched to distinct free cells: the cell per object (`usize::MAX` for the block
    /// objects already placed), or `None` when no such matching exists.
    fn rest(&self, k: usize, used: &[bool]) -> Option<Vec<usize>> {
        let n = self.candidates.len();
        let mut pending = vec![true; n];
        for &i in &self.blocks[..k] {
            pending[i] = false;
        }
        let who: Vec<usize> = (0..n).filter(|&i| pending[i]).collect();
        let cands: Vec<Vec<usize>> = who
            .iter()
            .map(|&i| {
                let mut a: Vec<usize> = self.candidates[i]
                    .iter()
                    .filter(|&&s| self.free(s, used))
                    .map(|&s| self.slots[s].cells[0])
                    .collect();
                a.dedup();
                a
            })
            .collect();
        let m = fast_matching(&cands, self.n_cells).ok()?;
        let mut out = vec![usize::MAX; n];
        for (k, &i) in who.iter().enumerate() {
            out[i] = m[k];
        }
        Some(out)
    }

    fn dfs(&mut self, k: usize, used: &mut Vec<bool>) -> Option<Vec<usize>> {
        self.nodes += 1;
        if self.nodes > self.limit {
            self.hit_limit = true;
            return None;
        }
        let m = self.rest(k, used)?;
        if k == self.blocks.len() {
            // Only one-cell objects are left: the matching is exact.
            let n = self.candidates.len();
            let mut out = self.chosen.clone();
            for i in 0..n {
                if out[i] == usize::MAX {
                    out[i] = self.candidates[i].iter().copied().find(|&s| {
                        self.slots[s].cells.len() == 1 && self.slots[s].cells[0] == m[i]
                    })?;
                }
            }
            return Some(out);
        }
        let i = self.blocks[k];
        for idx in 0..self.candidates[i].len() {
            let s = self.candidates[i][idx];
            if !self.free(s, used) {
                continue;
            }
            for &c in &self.slots[s].cells {
                used[c] = true;
            }
            self.chosen[i] = s;
            let found = self.dfs(k + 1, used);
            for &c in &self.slots[s].cells {
                used[c] = false;
            }
            self.chosen[i] = usize::MAX;
            if found.is_some() {
                return found;
            }
            if self.hit_limit {
                return None;
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn finds_matching_that_needs_augmenting() {
        // object 0 can use 0 or 1, object 1 only 0.
        let m = perfect_matching(&[vec![0, 1], vec![0]], 2).unwrap();
        assert_eq!(m, vec![1, 0]);
        assert!(fast_matching(&[vec![0, 1], vec![0]], 2).is_ok());
    }

    #[test]
    fn reports_unmatched_objects() {
        let err = perfect_matching(&[vec![0], vec![0], vec![1]], 2).unwrap_err();
        assert_eq!(err, vec![1]);
        assert!(fast_matching(&[vec![0], vec![0], vec![1]], 2).is_err());
    }

    /// A 3×1 surface: cells 0, 1, 2; one-cell slots 0–2, blocks [0, 1] = 3, [1, 2] = 4.
    fn strip() -> Vec<Slot> {
        let cell = |ix: usize, span: usize| Slot {
            receptacle: 0,
            surface: 0,
            position: Vector3::new(ix as f64 + span as f64 / 2.0, 0.0, 0.0),
            cell: [span as f64, 1.0],
            origin: [ix, 0],
            span: [span, 1],
            cells: (ix..ix + span).collect(),
        };
        vec![cell(0, 1), cell(1, 1), cell(2, 1), cell(0, 2), cell(1, 2)]
    }

    #[test]
    fn blocks_are_packed_exactly() {
        let slots = strip();
        // A big object (blocks 3 or 4) and a small one that fits only cell 1 or 2.
        let found = arrange(&[vec![3, 4], vec![1, 2]], &slots, 3, &[], 100);
        assert_eq!(found, Arranged::Found(vec![3, 2]));
        // Two big objects cannot share three cells, although their anchors differ.
        let two = arrange(&[vec![3, 4], vec![3, 4]], &slots, 3, &[], 100);
        assert!(matches!(two, Arranged::Impossible(_)), "{two:?}");
        // Three small ones and a big one: impossible by counting anchors.
        let four = arrange(
            &[vec![0, 1, 2], vec![0, 1, 2], vec![0, 1, 2], vec![3, 4]],
            &slots,
            3,
            &[],
            100,
        );
        assert!(matches!(four, Arranged::Impossible(_)));
        // A taken middle cell leaves no room for the block.
        let fixed = [false, true, false];
        assert!(matches!(
            arrange(&[vec![3, 4]], &slots, 3, &fixed, 100),
            Arranged::Impossible(_)
        ));
        // The node limit is reported, not mistaken for impossibility.
        assert_eq!(
            arrange(&[vec![3, 4], vec![3, 4]], &slots, 3, &[], 1),
            Arranged::Undecided
        );
    }
}
