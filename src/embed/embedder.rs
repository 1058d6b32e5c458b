//! The [`Embedder`] trait every backend implements.

use super::error::EmbedError;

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

/// A box, a shared pointer or a reference to a backend is that backend.
macro_rules! forward_embedder {
    ($($ptr:ty),*) => {$(
        impl<E: Embedder + ?Sized> Embedder for $ptr {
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
    )*};
}

forward_embedder!(Box<E>, std::sync::Arc<E>, &E);

/// How far vectors from this backend can be trusted (see `dialogue::semantic`).
pub fn vector_kind(e: &dyn Embedder) -> whereto_core::dialogue::VectorKind {
    use whereto_core::dialogue::VectorKind;
    if e.model_id().starts_with("lexical") {
        VectorKind::Lexical
    } else {
        VectorKind::Model
    }
}
