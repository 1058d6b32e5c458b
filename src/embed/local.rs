//! The embedded default backend: all-MiniLM-L6-v2 in-process (WordPiece + a 6-layer,
//! 384-d BERT + mean pooling + L2 normalisation), from a model directory holding
//! `config.json`, `tokenizer.json` and `model.safetensors`.

use super::bert::{Bert, BertConfig};
use super::embedder::Embedder;
use super::error::EmbedError;
use super::tokenizer::WordPiece;
use super::vector::l2_normalize;
use sha2::{Digest, Sha256};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The model whereto embeds with by default.
pub const MODEL_NAME: &str = "all-MiniLM-L6-v2";
/// The environment variable naming a model directory (overrides the default location).
pub const MODEL_DIR_ENV: &str = "WHERETO_EMBED_MODEL";
/// sentence-transformers' `max_seq_length` for this model, used when the directory has
/// no `sentence_bert_config.json`.
pub const DEFAULT_MAX_SEQ_LENGTH: usize = 256;
/// The files a model directory must hold.
pub const MODEL_FILES: [&str; 3] = ["config.json", "tokenizer.json", "model.safetensors"];

/// Texts per forward pass (bounds the activations' memory for long lists).
const BATCH: usize = 32;
const MAX_JSON_BYTES: u64 = 32 << 20;

/// `$XDG_DATA_HOME/whereto/models/all-MiniLM-L6-v2` (the platform data directory
/// elsewhere), or `None` on a platform without one.
pub fn default_model_dir() -> Option<PathBuf> {
    dirs::data_dir().map(|d| d.join("whereto").join("models").join(MODEL_NAME))
}

/// The model directory: `WHERETO_EMBED_MODEL` if set (and not blank), else the default.
pub fn model_dir(env: &dyn Fn(&str) -> Option<String>) -> Option<PathBuf> {
    env(MODEL_DIR_ENV)
        .filter(|v| !v.trim().is_empty())
        .map(PathBuf::from)
        .or_else(default_model_dir)
}

/// all-MiniLM-L6-v2 (or another BERT sentence encoder of the same shape) in-process.
#[derive(Debug, Clone)]
pub struct LocalEmbedder {
    tokenizer: WordPiece,
    bert: Bert,
    max_seq_length: usize,
    id: String,
    dir: PathBuf,
}

impl LocalEmbedder {
    /// Load the model in `dir`. A missing directory or file is
    /// [`EmbedError::NotInstalled`]; a damaged or foreign file is an error naming it (and
    /// the tensor, for the weights).
    pub fn load(dir: &Path) -> Result<Self, EmbedError> {
        let missing: Vec<&str> = MODEL_FILES
            .iter()
            .copied()
            .filter(|f| !dir.join(f).is_file())
            .collect();
        if !dir.is_dir() {
            return Err(EmbedError::NotInstalled {
                dir: dir.to_path_buf(),
                detail: "the directory does not exist".into(),
            });
        }
        if !missing.is_empty() {
            return Err(EmbedError::NotInstalled {
                dir: dir.to_path_buf(),
                detail: format!("missing {}", missing.join(", ")),
            });
        }
        let config_path = dir.join("config.json");
        let config_text = read_text(&config_path)?;
        let config = BertConfig::from_json(&config_text, &config_path)?;
        let tok_path = dir.join("tokenizer.json");
        let tok_text = read_text(&tok_path)?;
        let tokenizer = WordPiece::from_json(&tok_text, &tok_path)?;
        if tokenizer.max_id() as usize >= config.vocab_size {
            return Err(EmbedError::bad_file(
                &tok_path,
                format!(
                    "token id {} is outside the model's vocabulary of {} (config.json): the files do not belong together",
                    tokenizer.max_id(),
                    config.vocab_size
                ),
            ));
        }
        let mut max_seq_length = DEFAULT_MAX_SEQ_LENGTH;
        let st_path = dir.join("sentence_bert_config.json");
        if st_path.is_file() {
            let v: serde_json::Value = serde_json::from_str(&read_text(&st_path)?)
                .map_err(|e| EmbedError::bad_file(&st_path, format!("not valid JSON ({e})")))?;
            if let Some(n) = v.get("max_seq_length").and_then(serde_json::Value::as_u64) {
                max_seq_length = (n as usize).max(2);
            }
        }
        let max_seq_length = max_seq_length.min(config.max_position_embeddings);
        let weights = dir.join("model.safetensors");
        let id = model_id(&config_text, &tok_text, &weights, max_seq_length)?;
        let bert = Bert::load(config, &weights)?;
        Ok(LocalEmbedder {
            tokenizer,
            bert,
            max_seq_length,
            id,
            dir: dir.to_path_buf(),
        })
    }

    /// [`LocalEmbedder::load`], once per process for a directory whose files have not
    /// changed: the parts of one command that embed (a names-only room, what a
    /// demonstration teaches, the conversation) share one copy of the weights instead of
    /// reading and converting 87 MiB each. Only the latest model is kept; a changed file
    /// (length or modification time) or another directory loads afresh, and a failed
    /// load is not remembered.
    pub fn shared(dir: &Path) -> Result<Arc<LocalEmbedder>, EmbedError> {
        static LATEST: Mutex<Option<Loaded>> = Mutex::new(None);
        let stamps = stamps(dir);
        let mut latest = LATEST
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some((d, s, model)) = latest.as_ref()
            && d == dir
            && *s == stamps
            && stamps[..MODEL_FILES.len()].iter().all(Option::is_some)
        {
            return Ok(Arc::clone(model));
        }
        let model = Arc::new(LocalEmbedder::load(dir)?);
        *latest = Some((dir.to_path_buf(), stamps, Arc::clone(&model)));
        Ok(model)
    }

    /// Where the model was loaded from.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The token ids the model sees for `text` (with `[CLS]`/`[SEP]`, truncated).
    pub fn token_ids(&self, text: &str) -> Vec<u32> {
        self.tokenizer.encode(text, self.max_seq_length)
    }

    /// The tokenizer.
    pub fn tokenizer(&self) -> &WordPiece {
        &self.tokenizer
    }

    /// Longest input, in tokens including `[CLS]` and `[SEP]`.
    pub fn max_seq_length(&self) -> usize {
        self.max_seq_length
    }
}

impl Embedder for LocalEmbedder {
    fn embed(&self, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
        let mut out = Vec::with_capacity(texts.len());
        for chunk in texts.chunks(BATCH) {
            let ids: Vec<Vec<u32>> = chunk.iter().map(|t| self.token_ids(t)).collect();
            for mut v in self.bert.pooled(&ids) {
                l2_normalize(&mut v);
                out.push(v);
            }
        }
        Ok(out)
    }

    fn model_id(&self) -> &str {
        &self.id
    }

    fn dimension(&self) -> Option<usize> {
        Some(self.bert.config().hidden_size)
    }
}

/// The model [`LocalEmbedder::shared`] holds: its directory, its files' stamps, itself.
type Loaded = (PathBuf, Vec<FileStamp>, Arc<LocalEmbedder>);

/// A model file's length and modification time (`None`: missing or unreadable).
type FileStamp = Option<(u64, std::time::SystemTime)>;

/// The stamps of the files a load reads, in a fixed order: [`MODEL_FILES`], then the
/// optional `sentence_bert_config.json`.
fn stamps(dir: &Path) -> Vec<FileStamp> {
    MODEL_FILES
        .iter()
        .copied()
        .chain(["sentence_bert_config.json"])
        .map(|f| {
            let m = std::fs::metadata(dir.join(f)).ok()?;
            Some((m.len(), m.modified().ok()?))
        })
        .collect()
}

fn read_text(path: &Path) -> Result<String, EmbedError> {
    let f = std::fs::File::open(path).map_err(|e| EmbedError::io(path, e))?;
    let mut s = String::new();
    f.take(MAX_JSON_BYTES + 1)
        .read_to_string(&mut s)
        .map_err(|e| EmbedError::bad_file(path, format!("cannot read it as UTF-8 text ({e})")))?;
    if s.len() as u64 > MAX_JSON_BYTES {
        return Err(EmbedError::bad_file(
            path,
            "too large for a model JSON file",
        ));
    }
    Ok(s)
}

/// `local:<model>:<16 hex>`: a digest of the config, the tokenizer, the weights file's
/// tensor index and its length (what changes when the model changes; the weights
/// themselves are not hashed on every load — `whereto model status --verify` does).
fn model_id(
    config: &str,
    tokenizer: &str,
    weights: &Path,
    max_seq_length: usize,
) -> Result<String, EmbedError> {
    let mut f = std::fs::File::open(weights).map_err(|e| EmbedError::io(weights, e))?;
    let len = f.metadata().map_err(|e| EmbedError::io(weights, e))?.len();
    let mut n = [0u8; 8];
    f.read_exact(&mut n)
        .map_err(|_| EmbedError::bad_file(weights, "too short for a safetensors file"))?;
    let header_len = u64::from_le_bytes(n);
    if header_len > (100 << 20) || header_len + 8 > len {
        return Err(EmbedError::bad_file(
            weights,
            "not a valid safetensors file (bad header length)",
        ));
    }
    let mut header = vec![0u8; header_len as usize];
    f.read_exact(&mut header)
        .map_err(|e| EmbedError::io(weights, e))?;
    let mut h = Sha256::new();
    for part in [config.as_bytes(), tokenizer.as_bytes(), &header] {
        h.update((part.len() as u64).to_le_bytes());
        h.update(part);
    }
    h.update(len.to_le_bytes());
    h.update((max_seq_length as u64).to_le_bytes());
    let hex: String = h.finalize()[..8]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let name = if config.contains("MiniLM-L6") {
        MODEL_NAME
    } else {
        "bert"
    };
    Ok(format!("local:{name}:{hex}"))
}
