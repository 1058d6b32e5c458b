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
mod embedder;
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
mod vector;

pub use cache::{CacheStats, CachedEmbedder, EmbedCache, MemoryEmbedCache};
pub use embedder::{Embedder, vector_kind};
pub use error::EmbedError;
pub use lexical::LexicalEmbedder;
pub use local::{LocalEmbedder, MODEL_DIR_ENV, MODEL_NAME, default_model_dir, model_dir};
pub use openai::OpenAiEmbedder;
pub use select::{EmbedChoice, EmbedSettings, ResolvedEmbed, SharedEmbedder, build_embedder};
pub use vector::{cosine, l2_normalize};
