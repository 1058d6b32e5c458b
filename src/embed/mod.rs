//! Sentence embeddings: one [`Embedder`] trait and several backends.
//!
//! - [`LocalEmbedder`] (the default): all-MiniLM-L6-v2 in-process, written directly on
//!   nalgebra, with weights read by `safetensors` and a WordPiece tokenizer driven by
//!   the model's `tokenizer.json`. Installed by `whereto model install`
//!   ([`install`]) into `$XDG_DATA_HOME/whereto/models/all-MiniLM-L6-v2/`, or found in
//!   the directory named by `WHERETO_EMBED_MODEL`.
//! - [`OpenAiEmbedder`]: `POST {base}/embeddings` of any OpenAI-compatible server
//!   (OpenAI, Ollama, llama.cpp `--embedding`), with the chat client's configuration.
//! - [`LexicalEmbedder`]: no model at all — token overlap with light stemming, stop
//!   words and a small synonym table, hashed into a sparse vector.
//!
//! Every backend returns L2-normalised vectors (so [`cosine`] is a dot product; the
//! lexical backend returns the zero vector for a text with no words). [`CachedEmbedder`]
//! keeps vectors by ([`Embedder::model_id`], text), e.g. in the SQLite store.
//! [`build_embedder`] picks the backend (`--embed`, `WHERETO_EMBED`, config key `embed`).

pub mod bert;
pub mod cache;
mod error;
mod http;
pub mod install;
mod kernel;
pub mod lexical;
pub mod local;
pub mod openai;
pub mod select;
pub mod tokenizer;
mod unicode_tables;

pub use cache::{CacheStats, CachedEmbedder, EmbedCache, MemoryEmbedCache};
pub use error::EmbedError;
pub use lexical::LexicalEmbedder;
pub use local::{LocalEmbedder, MODEL_DIR_ENV, MODEL_NAME, default_model_dir, model_dir};
pub use openai::OpenAiEmbedder;
pub use select::{EmbedChoice, EmbedSettings, ResolvedEmbed, SharedEmbedder, build_embedder};

/// Something that turns texts into sentence embeddings.
pub trait Embedder {
    /// One L2-normalised vector per text, in order. All vectors of one backend have the
    /// same dimension.
    fn embed(&self, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError>;

    /// The backend's identity, used as a cache key: changes whenever the vectors would
    /// (e.g. `local:all-MiniLM-L6-v2:<digest>`, `openai:<base URL>:<model>`, `lexical:v1:512`).
    fn model_id(&self) -> &str;

    /// The vector length, when known before the first call.
    fn dimension(&self) -> Option<usize> {
        None
    }

    /// One text.
    fn embed_one(&self, text: &str) -> Result<Vec<f32>, EmbedError> {
        self.embed(&[text])?
            .pop()
            .ok_or_else(|| EmbedError::Config("the backend returned no vector".into()))
    }
}

impl<E: Embedder + ?Sized> Embedder for Box<E> {
    fn embed(&self, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
        (**self).embed(texts)
    }
    fn model_id(&self) -> &str {
        (**self).model_id()
    }
    fn dimension(&self) -> Option<usize> {
        (**self).dimension()
    }
}

impl<E: Embedder + ?Sized> Embedder for &E {
    fn embed(&self, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
        (**self).embed(texts)
    }
    fn model_id(&self) -> &str {
        (**self).model_id()
    }
    fn dimension(&self) -> Option<usize> {
        (**self).dimension()
    }
}

/// Cosine similarity of two vectors (0 when either is zero or the lengths differ).
pub fn cosine(a: &[f32], b: &[f32]) -> f32 {
    if a.len() != b.len() {
        return 0.0;
    }
    let (mut dot, mut na, mut nb) = (0.0f64, 0.0f64, 0.0f64);
    for (&x, &y) in a.iter().zip(b) {
        dot += x as f64 * y as f64;
        na += x as f64 * x as f64;
        nb += y as f64 * y as f64;
    }
    if na == 0.0 || nb == 0.0 {
        return 0.0;
    }
    (dot / (na.sqrt() * nb.sqrt())) as f32
}

/// Scale `v` to unit length in place (a zero vector stays zero).
pub fn l2_normalize(v: &mut [f32]) {
    let norm = v.iter().map(|&x| x as f64 * x as f64).sum::<f64>().sqrt();
    // sentence-transformers divides by max(norm, 1e-12).
    if norm > 0.0 {
        let inv = 1.0 / norm.max(1e-12);
        for x in v.iter_mut() {
            *x = (*x as f64 * inv) as f32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cosine_and_normalisation() {
        let mut v = vec![3.0, 4.0];
        l2_normalize(&mut v);
        assert!((v[0] - 0.6).abs() < 1e-7 && (v[1] - 0.8).abs() < 1e-7);
        let mut z = vec![0.0; 3];
        l2_normalize(&mut z);
        assert_eq!(z, vec![0.0; 3]);
        assert!((cosine(&[1.0, 0.0], &[1.0, 1.0]) - std::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6);
        assert_eq!(cosine(&[1.0], &[1.0, 2.0]), 0.0);
        assert_eq!(cosine(&[0.0, 0.0], &[1.0, 2.0]), 0.0);
    }
}
