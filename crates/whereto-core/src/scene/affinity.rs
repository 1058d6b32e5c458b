//! Affinities σ between objects, stored sparse.

/// Symmetric sparse affinities: for every object the partners with σ ≠ 0, ascending.
/// Memory grows with N + pairs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Affinity {
    offsets: Vec<usize>,
    entries: Vec<(usize, f64)>,
}

impl Affinity {
    /// From unordered pairs (i, j, σ), i ≠ j, each pair once; zeros are dropped.
    pub fn from_pairs(n: usize, pairs: &[(usize, usize, f64)]) -> Affinity {
        let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        for &(i, j, v) in pairs {
            if v != 0.0 && i != j && i < n && j < n {
                rows[i].push((j, v));
                rows[j].push((i, v));
            }
        }
        let mut offsets = Vec::with_capacity(n + 1);
        let mut entries = Vec::with_capacity(2 * pairs.len());
        offsets.push(0);
        for mut r in rows {
            r.sort_by_key(|e| e.0);
            r.dedup_by_key(|e| e.0);
            entries.extend(r);
            offsets.push(entries.len());
        }
        Affinity { offsets, entries }
    }
    /// σᵢⱼ (0 when not given or out of range).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let row = self.row(i);
        row.binary_search_by_key(&j, |e| e.0)
            .map_or(0.0, |k| row[k].1)
    }
    /// Object i's partners (j, σᵢⱼ), ascending in j.
    pub fn row(&self, i: usize) -> &[(usize, f64)] {
        match (self.offsets.get(i), self.offsets.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.entries[a..b],
            _ => &[],
        }
    }
    /// Number of unordered pairs with σ ≠ 0.
    pub fn n_pairs(&self) -> usize {
        self.entries.len() / 2
    }
    /// Every unordered pair (i, j, σ) with i < j, in (i, j) order.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.offsets.len().saturating_sub(1)).flat_map(move |i| {
            self.row(i)
                .iter()
                .filter(move |e| e.0 > i)
                .map(move |&(j, v)| (i, j, v))
        })
    }
}
