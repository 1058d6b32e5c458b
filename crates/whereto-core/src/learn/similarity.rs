//! How alike two objects' descriptions are: the cosines the shell's sentence embeddings
//! give, for the whole description and for its head noun.

/// Cosine similarity of the objects' descriptions, row-major N×N (from the shell's
/// sentence embeddings).
#[derive(Debug, Clone, PartialEq)]
pub struct Similarity {
    n: usize,
    cos: Vec<f32>,
    heads: Vec<f32>,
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
        })
    }

    pub fn get(&self, i: usize, j: usize) -> (f32, f32) {
        (self.cos[i * self.n + j], self.heads[i * self.n + j])
    }
}
