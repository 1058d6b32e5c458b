//! Which cells are taken, and so which slots are free. A slot is free when none of its
//! cells is taken; `blocked[s]` counts the taken cells slot `s` covers, so the test is
//! O(1) and occupying a slot costs O(cells × slots per cell) — O(1) for one-cell slots.

use crate::scene::Scene;

pub(crate) const NOBODY: u32 = u32::MAX;

/// Slot ↔ cell incidence, in compressed rows.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    pub n_cells: usize,
    slot_off: Vec<u32>,
    slot_cells: Vec<u32>,
    cell_off: Vec<u32>,
    cell_slots: Vec<u32>,
    /// Per slot: (surface key, origin, span) for O(1) overlap counts.
    rect: Vec<(u32, [u16; 2], [u16; 2])>,
    /// Every slot is a single cell (and every cell one slot).
    pub single: bool,
}

impl Layout {
    pub fn new(scene: &Scene) -> Layout {
        let n_cells = scene.cells.len();
        let mut slot_off = Vec::with_capacity(scene.slots.len() + 1);
        let mut slot_cells = Vec::new();
        let mut per_cell: Vec<Vec<u32>> = vec![Vec::new(); n_cells];
        slot_off.push(0);
        for (s, slot) in scene.slots.iter().enumerate() {
            for &c in &slot.cells {
                slot_cells.push(c as u32);
                per_cell[c].push(s as u32);
            }
            slot_off.push(slot_cells.len() as u32);
        }
        let mut cell_off = Vec::with_capacity(n_cells + 1);
        let mut cell_slots = Vec::new();
        cell_off.push(0);
        for v in per_cell {
            cell_slots.extend(v);
            cell_off.push(cell_slots.len() as u32);
        }
        // A surface key: receptacle × 64 + surface (surfaces per receptacle are few).
        let rect = scene
            .slots
            .iter()
            .map(|s| {
                (
                    (s.receptacle * 1024 + s.surface) as u32,
                    [s.origin[0] as u16, s.origin[1] as u16],
                    [s.span[0] as u16, s.span[1] as u16],
                )
            })
            .collect();
        Layout {
            n_cells,
            single: scene.slots.iter().all(|s| s.cells.len() == 1),
            slot_off,
            slot_cells,
            cell_off,
            cell_slots,
            rect,
        }
    }

    #[inline]
    pub fn cells(&self, s: usize) -> &[u32] {
        &self.slot_cells[self.slot_off[s] as usize..self.slot_off[s + 1] as usize]
    }

    #[inline]
    pub fn slots_of_cell(&self, c: usize) -> &[u32] {
        &self.cell_slots[self.cell_off[c] as usize..self.cell_off[c + 1] as usize]
    }

    /// Number of cells slots `a` and `b` share.
    #[inline]
    pub fn overlap(&self, a: usize, b: usize) -> u32 {
        if a == b {
            return self.cells(a).len() as u32;
        }
        if self.single {
            return 0;
        }
        let (ka, oa, sa) = self.rect[a];
        let (kb, ob, sb) = self.rect[b];
        if ka != kb {
            return 0;
        }
        let mut area = 1u32;
        for k in 0..2 {
            let lo = oa[k].max(ob[k]) as i32;
            let hi = (oa[k] + sa[k]).min(ob[k] + sb[k]) as i32;
            if hi <= lo {
                return 0;
            }
            area *= (hi - lo) as u32;
        }
        area
    }
}

/// Taken cells (with their object) and, per slot, how many of its cells are taken.
#[derive(Debug, Clone)]
pub(crate) struct Occupancy {
    owner: Vec<u32>,
    blocked: Vec<u32>,
}

impl Occupancy {
    pub fn new(layout: &Layout, n_slots: usize) -> Occupancy {
        Occupancy {
            owner: vec![NOBODY; layout.n_cells],
            blocked: vec![0; n_slots],
        }
    }

    /// Occupancy of a (partial) arrangement (`usize::MAX` = unplaced).
    pub fn of(layout: &Layout, n_slots: usize, slot_of: &[usize]) -> Occupancy {
        let mut o = Occupancy::new(layout, n_slots);
        for (i, &s) in slot_of.iter().enumerate() {
            if s != usize::MAX {
                o.occupy(layout, s, i);
            }
        }
        o
    }

    #[inline]
    pub fn is_free(&self, s: usize) -> bool {
        self.blocked[s] == 0
    }

    /// Is slot `t` free once the object now in slot `own` has left it?
    #[inline]
    pub fn free_without(&self, layout: &Layout, t: usize, own: usize) -> bool {
        let b = self.blocked[t];
        b == 0 || b == layout.overlap(t, own)
    }

    /// The object in cell `c`, if any.
    #[inline]
    pub fn owner(&self, c: usize) -> Option<usize> {
        let o = self.owner[c];
        (o != NOBODY).then_some(o as usize)
    }

    pub fn occupy(&mut self, layout: &Layout, s: usize, object: usize) {
        for &c in layout.cells(s) {
            self.owner[c as usize] = object as u32;
            for &t in layout.slots_of_cell(c as usize) {
                self.blocked[t as usize] += 1;
            }
        }
    }

    pub fn release(&mut self, layout: &Layout, s: usize) {
        for &c in layout.cells(s) {
            self.owner[c as usize] = NOBODY;
            for &t in layout.slots_of_cell(c as usize) {
                self.blocked[t as usize] -= 1;
            }
        }
    }

    /// Taken cells as flags (for [`crate::scene::matching::arrange`]).
    pub fn taken_cells(&self) -> Vec<bool> {
        self.owner.iter().map(|&o| o != NOBODY).collect()
    }
}
