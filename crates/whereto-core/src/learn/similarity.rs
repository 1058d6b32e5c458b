//! How alike two objects' descriptions are: the cosines the shell's sentence embeddings
//! give, for the whole description and for its head noun, each raised to the names'
//! kinship in WordNet where that is higher ([`Similarity::with_wordnet`]); and, when the
//! shell gives them, the cosines of each object's description and each receptacle's name.

/// Cosine similarity of the objects' descriptions, row-major N×N (from the shell's
/// sentence embeddings).
#[derive(Debug, Clone, PartialEq)]
pub struct Similarity {
    n: usize,
    cos: Vec<f32>,
    heads: Vec<f32>,
    /// Object × receptacle cosines, row-major N×M (empty: not given).
    receptacles: Vec<f32>,
    m: usize,
    /// The names' kinship in WordNet, when [`Similarity::with_wordnet`] raised the
    /// cosines to it.
    kin: Option<super::wordnet::Kinship>,
}

impl Similarity {
    /// `full[i][j]`: the descriptions' cosine; `heads[i][j]`: the head nouns'.
    pub fn new(full: Vec<Vec<f32>>, heads: Vec<Vec<f32>>) -> Option<Similarity> {
        let n = full.len();
        if heads.len() != n || full.iter().chain(&heads).any(|r| r.len() != n) {
            return None;
        }
        Some(Similarity {
            n,
            cos: full.into_iter().flatten().collect(),
            heads: heads.into_iter().flatten().collect(),
            receptacles: Vec::new(),
            m: 0,
            kin: None,
        })
    }

    /// With `rec[i][r]`: the cosine of object i's description and receptacle r's name
    /// (`None` when the table is not N×M for some M ≥ 1).
    pub fn with_receptacles(mut self, rec: Vec<Vec<f32>>) -> Option<Similarity> {
        let m = rec.first().map_or(0, Vec::len);
        if rec.len() != self.n || m == 0 || rec.iter().any(|r| r.len() != m) {
            return None;
        }
        self.receptacles = rec.into_iter().flatten().collect();
        self.m = m;
        Some(self)
    }

    /// Each pair's cosines raised to the kinship of the objects' names in WordNet's noun
    /// hierarchy ([`super::wordnet`]) where both names are nouns it has and the kinship is
    /// higher: two sources of what things are, the more knowing one counting ("wok" and
    /// "frying pan": MiniLM 0.18, WordNet 0.65). `names` must be the N objects' names in
    /// order (else nothing changes). Returns how many of the names WordNet read.
    pub fn with_wordnet(&mut self, names: &[&str]) -> usize {
        if names.len() != self.n {
            return 0;
        }
        let kin = super::wordnet::Kinship::of(names);
        for a in 0..self.n {
            for b in a + 1..self.n {
                let Some(k) = kin.get(a, b) else { continue };
                for t in [&mut self.cos, &mut self.heads] {
                    for (i, j) in [(a, b), (b, a)] {
                        let c = &mut t[i * self.n + j];
                        *c = crate::scene::names_derived::with_kinship(*c, k as f32);
                    }
                }
            }
        }
        let read = kin.read();
        self.kin = Some(kin);
        read
    }

    /// What kind of thing objects i and j both are ("pan"), when their kinship in
    /// WordNet is what makes them alike ([`crate::scene::names_derived::kin_decides`]).
    pub fn kind_shared(&self, i: usize, j: usize) -> Option<String> {
        let kin = self.kin.as_ref()?;
        let k = kin.get(i, j)? as f32;
        let (full, heads) = (*self.cos.get(i * self.n + j)?, self.heads[i * self.n + j]);
        crate::scene::names_derived::kin_decides(k, full, heads).then(|| kin.shared(i, j))?
    }

    /// Were the receptacles' name cosines given ([`Similarity::with_receptacles`])?
    pub fn has_receptacles(&self) -> bool {
        self.m > 0
    }

    /// The cosine of object i's description and receptacle r's name, when given.
    pub fn receptacle(&self, i: usize, r: usize) -> Option<f32> {
        (r < self.m && i < self.n).then(|| self.receptacles[i * self.m + r])
    }

    pub fn get(&self, i: usize, j: usize) -> (f32, f32) {
        (self.cos[i * self.n + j], self.heads[i * self.n + j])
    }

    /// How alike objects i and j are ([`crate::scene::names_derived::likeness`]).
    pub fn likeness(&self, i: usize, j: usize) -> f64 {
        let (full, heads) = self.get(i, j);
        crate::scene::names_derived::likeness(full, heads)
    }

    /// How alike object i is to the room's other objects on average: the level its
    /// likeness to any one of them is read against (0 in a room of one).
    pub fn typical(&self, i: usize) -> f64 {
        if self.n < 2 || i >= self.n {
            return 0.0;
        }
        let sum: f64 = (0..self.n)
            .filter(|&j| j != i)
            .map(|j| self.likeness(i, j))
            .sum();
        sum / (self.n - 1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wordnet_raises_the_cosines_and_says_why_where_it_decided() {
        let low = |c: f32| -> Vec<Vec<f32>> {
            (0..3)
                .map(|i| (0..3).map(|j| if i == j { 1.0 } else { c }).collect())
                .collect()
        };
        let mut s = Similarity::new(low(0.1), low(0.1)).expect("square");
        assert_eq!(s.with_wordnet(&["wok", "frying pan", "hoodie"]), 2);
        let (full, heads) = s.get(0, 1);
        assert!(full > 0.6 && heads > 0.6, "{full} {heads}");
        assert_eq!(s.kind_shared(0, 1).as_deref(), Some("pan"));
        assert_eq!(s.kind_shared(1, 0).as_deref(), Some("pan"));
        // WordNet lacks the hoodie: its cosines stay, and no kind is claimed.
        assert_eq!(s.get(0, 2), (0.1, 0.1));
        assert_eq!(s.kind_shared(0, 2), None);
        // Where the embeddings already find the two nearer, they decided, not WordNet.
        let mut t = Similarity::new(low(0.9), low(0.9)).expect("square");
        t.with_wordnet(&["wok", "frying pan", "hoodie"]);
        assert_eq!(t.get(0, 1), (0.9, 0.9));
        assert_eq!(t.kind_shared(0, 1), None);
        // Names that are not the N objects change nothing.
        let mut u = Similarity::new(low(0.1), low(0.1)).expect("square");
        assert_eq!(u.with_wordnet(&["wok"]), 0);
        assert_eq!(u.get(0, 1), (0.1, 0.1));
    }
}
