//! Shared helpers of the `tests/embed_*.rs` suites: a tiny BERT model written on the
//! fly (random weights, a 30-word vocabulary) so loading, validation and installing can
//! be tested without the real 87 MiB model, and the real model's location.
#![allow(dead_code)]

use safetensors::tensor::{Dtype, TensorView};
use sha2::{Digest, Sha256};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use whereto::embed::install::FilePin;

pub const HIDDEN: usize = 8;
pub const INTERMEDIATE: usize = 16;
pub const MAX_POS: usize = 16;

pub const VOCAB: &[&str] = &[
    "[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", "apple", "banana", "sofa", "kettle", "the", "on",
    "counter", "##s", "mug", "shelf", "a", "b", "c", "!", ",", "put", "away", "cup", "bowl",
    "table", "chair", "lamp", "book", "pan", "pot",
];

pub fn config_json() -> String {
    serde_json::json!({
        "architectures": ["BertModel"], "model_type": "bert", "hidden_act": "gelu",
        "vocab_size": VOCAB.len(), "hidden_size": HIDDEN, "num_hidden_layers": 2,
        "num_attention_heads": 2, "intermediate_size": INTERMEDIATE,
        "max_position_embeddings": MAX_POS, "type_vocab_size": 2, "layer_norm_eps": 1e-12,
        "position_embedding_type": "absolute"
    })
    .to_string()
}

pub fn tokenizer_json() -> String {
    let vocab: serde_json::Map<String, serde_json::Value> = VOCAB
        .iter()
        .enumerate()
        .map(|(i, t)| (t.to_string(), i.into()))
        .collect();
    serde_json::json!({
        "version": "1.0",
        "added_tokens": [{"id": 4, "content": "[MASK]", "special": true}],
        "normalizer": {"type": "BertNormalizer", "clean_text": true, "handle_chinese_chars": true,
            "strip_accents": null, "lowercase": true},
        "pre_tokenizer": {"type": "BertPreTokenizer"},
        "model": {"type": "WordPiece", "unk_token": "[UNK]", "continuing_subword_prefix": "##",
            "max_input_chars_per_word": 100, "vocab": vocab}
    })
    .to_string()
}

/// Every tensor of the tiny model: (name, shape).
pub fn tensor_shapes() -> Vec<(String, Vec<usize>)> {
    let (h, i) = (HIDDEN, INTERMEDIATE);
    let mut t = vec![
        (
            "embeddings.word_embeddings.weight".to_string(),
            vec![VOCAB.len(), h],
        ),
        (
            "embeddings.position_embeddings.weight".into(),
            vec![MAX_POS, h],
        ),
        ("embeddings.token_type_embeddings.weight".into(), vec![2, h]),
        ("embeddings.LayerNorm.weight".into(), vec![h]),
        ("embeddings.LayerNorm.bias".into(), vec![h]),
    ];
    for l in 0..2 {
        let p = format!("encoder.layer.{l}");
        for (n, s) in [
            ("attention.self.query", vec![h, h]),
            ("attention.self.key", vec![h, h]),
            ("attention.self.value", vec![h, h]),
            ("attention.output.dense", vec![h, h]),
            ("intermediate.dense", vec![i, h]),
            ("output.dense", vec![h, i]),
        ] {
            t.push((format!("{p}.{n}.weight"), s.clone()));
            t.push((format!("{p}.{n}.bias"), vec![s[0]]));
        }
        for n in ["attention.output.LayerNorm", "output.LayerNorm"] {
            t.push((format!("{p}.{n}.weight"), vec![h]));
            t.push((format!("{p}.{n}.bias"), vec![h]));
        }
    }
    t
}

/// Deterministic pseudo-random values in [-0.5, 0.5).
fn values(seed: u64, n: usize) -> Vec<f32> {
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..n)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 40) as f32 / (1u64 << 24) as f32 - 0.5
        })
        .collect()
}

/// What becomes of one tensor: its name, shape and dtype, or `None` to leave it out.
pub type Edited = Option<(String, Vec<usize>, Dtype)>;
/// A change to the tensors of the tiny model (given each name and shape).
pub type Edit = dyn Fn(&str, Vec<usize>) -> Edited;

/// The safetensors bytes of the tiny model; `edit` may change a tensor's name, shape,
/// dtype or drop it (return `None`).
pub fn safetensors_bytes(edit: &Edit) -> Vec<u8> {
    let mut data: Vec<(String, Vec<usize>, Dtype, Vec<u8>)> = Vec::new();
    for (k, (name, shape)) in tensor_shapes().into_iter().enumerate() {
        let Some((name, shape, dtype)) = edit(&name, shape) else {
            continue;
        };
        let n: usize = shape.iter().product();
        let mut v = values(k as u64 + 1, n);
        if name.ends_with("LayerNorm.weight") {
            v.iter_mut().for_each(|x| *x += 1.0);
        }
        let bytes: Vec<u8> = match dtype {
            Dtype::F64 => v.iter().flat_map(|x| (*x as f64).to_le_bytes()).collect(),
            _ => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
        };
        data.push((name, shape, dtype, bytes));
    }
    let views: HashMap<String, TensorView<'_>> = data
        .iter()
        .map(|(n, s, d, b)| (n.clone(), TensorView::new(*d, s.clone(), b).unwrap()))
        .collect();
    safetensors::serialize(&views, None).unwrap()
}

pub fn unchanged(name: &str, shape: Vec<usize>) -> Edited {
    Some((name.to_string(), shape, Dtype::F32))
}

/// Write the tiny model into `dir` (created), returning its file pins.
pub fn write_tiny_model(dir: &Path) -> Vec<FilePin> {
    write_model(dir, &safetensors_bytes(&unchanged))
}

pub fn write_model(dir: &Path, weights: &[u8]) -> Vec<FilePin> {
    std::fs::create_dir_all(dir).unwrap();
    let files: [(&str, Vec<u8>); 3] = [
        ("config.json", config_json().into_bytes()),
        ("tokenizer.json", tokenizer_json().into_bytes()),
        ("model.safetensors", weights.to_vec()),
    ];
    files
        .iter()
        .map(|(name, bytes)| {
            std::fs::write(dir.join(name), bytes).unwrap();
            pin(name, bytes)
        })
        .collect()
}

pub fn pin(name: &str, bytes: &[u8]) -> FilePin {
    FilePin {
        name: name.to_string(),
        bytes: bytes.len() as u64,
        sha256: Sha256::digest(bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect(),
    }
}

/// The real model directory (WHERETO_EMBED_MODEL, else the default location) if it has
/// the three files; otherwise prints `SKIPPED: …` to stderr and returns `None`.
pub fn real_model(test: &str) -> Option<PathBuf> {
    let dir = std::env::var_os("WHERETO_EMBED_MODEL")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(whereto::embed::default_model_dir);
    match dir {
        Some(d)
            if whereto::embed::local::MODEL_FILES
                .iter()
                .all(|f| d.join(f).is_file()) =>
        {
            Some(d)
        }
        other => {
            let place = other.map_or("no data directory".into(), |d| {
                format!("looked in {}", d.display())
            });
            // Straight to the process's stderr, past the test harness's capture, so the
            // skip shows in the output even though the test then passes.
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED: {test}: all-MiniLM-L6-v2 is not installed ({place}); run `bash .ci/minilm.sh` and export WHERETO_EMBED_MODEL"
            );
            None
        }
    }
}
