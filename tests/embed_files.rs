//! The local backend on a tiny BERT written on the fly: it loads and embeds, batches
//! agree with single texts, and damaged or foreign files are clear errors naming the
//! file (and tensor) — never a panic. Runs everywhere (no real model needed).

mod embed_common;

use embed_common::*;
use safetensors::tensor::Dtype;
use whereto::embed::{EmbedError, Embedder, LocalEmbedder, cosine};

fn load_err(dir: &std::path::Path) -> String {
    match LocalEmbedder::load(dir) {
        Ok(_) => panic!("{} loaded", dir.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn tiny_model_embeds_unit_vectors_and_batches_agree() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_model(dir.path());
    let m = LocalEmbedder::load(dir.path()).unwrap();
    assert_eq!(m.dimension(), Some(HIDDEN));
    assert!(m.model_id().starts_with("local:bert:"), "{}", m.model_id());
    let texts = [
        "apple",
        "the mug on the shelf",
        "",
        "kettles!",
        "put the cup, the bowl and the pan away on the counter table chair lamp book pot",
    ];
    let batch = m.embed(&texts).unwrap();
    assert_eq!(batch.len(), texts.len());
    for (t, v) in texts.iter().zip(&batch) {
        let norm: f32 = v.iter().map(|x| x * x).sum::<f32>().sqrt();
        assert!((norm - 1.0).abs() < 1e-5, "{t:?}: norm {norm}");
        let single = m.embed(&[t]).unwrap().remove(0);
        let diff = single
            .iter()
            .zip(v)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(diff < 1e-5, "{t:?}: batch and single differ by {diff}");
    }
    // The longest text is truncated to the 16 positions of this model, not a panic.
    assert_eq!(m.token_ids(texts[4]).len(), MAX_POS);
    assert_eq!(m.token_ids("kettles"), vec![2, 8, 12, 3]);
    // Deterministic.
    assert_eq!(m.embed(&texts).unwrap(), batch);
    assert!(cosine(&batch[0], &batch[0]) > 0.9999);
}

#[test]
fn a_bert_prefix_is_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let plain = tempfile::tempdir().unwrap();
    write_tiny_model(plain.path());
    let bytes = safetensors_bytes(&|n, s| Some((format!("bert.{n}"), s, Dtype::F32)));
    write_model(dir.path(), &bytes);
    let a = LocalEmbedder::load(dir.path()).unwrap();
    let b = LocalEmbedder::load(plain.path()).unwrap();
    assert_eq!(
        a.embed(&["apple sofa"]).unwrap(),
        b.embed(&["apple sofa"]).unwrap()
    );
}

#[test]
fn missing_files_say_how_to_install() {
    let dir = tempfile::tempdir().unwrap();
    let e = LocalEmbedder::load(&dir.path().join("absent")).unwrap_err();
    assert!(matches!(e, EmbedError::NotInstalled { .. }));
    assert!(e.to_string().contains("whereto model install"), "{e}");
    write_tiny_model(dir.path());
    std::fs::remove_file(dir.path().join("tokenizer.json")).unwrap();
    let msg = load_err(dir.path());
    assert!(msg.contains("missing tokenizer.json"), "{msg}");
}

#[test]
fn damaged_or_foreign_tensors_are_named() {
    let cases: Vec<(&str, Box<Edit>, &str)> = vec![
        (
            "missing",
            Box::new(|n: &str, s| {
                (n != "encoder.layer.1.output.dense.weight").then(|| (n.to_string(), s, Dtype::F32))
            }),
            "tensor encoder.layer.1.output.dense.weight: missing",
        ),
        (
            "shape",
            Box::new(|n: &str, s: Vec<usize>| {
                let s = if n == "encoder.layer.0.attention.self.key.weight" {
                    vec![s[0], s[1] / 2]
                } else {
                    s
                };
                Some((n.to_string(), s, Dtype::F32))
            }),
            "tensor encoder.layer.0.attention.self.key.weight: shape [8, 4], expected [8, 8]",
        ),
        (
            "dtype",
            Box::new(|n: &str, s| {
                let d = if n == "embeddings.LayerNorm.bias" {
                    Dtype::F64
                } else {
                    Dtype::F32
                };
                Some((n.to_string(), s, d))
            }),
            "tensor embeddings.LayerNorm.bias: dtype F64, expected F32",
        ),
    ];
    for (name, edit, want) in cases {
        let dir = tempfile::tempdir().unwrap();
        write_model(dir.path(), &safetensors_bytes(&*edit));
        let msg = load_err(dir.path());
        assert!(msg.contains(want), "{name}: {msg}");
        assert!(msg.contains("model.safetensors"), "{name}: {msg}");
    }
}

#[test]
fn truncated_garbage_and_non_finite_weights_are_errors() {
    let good = safetensors_bytes(&unchanged);
    let mut nan = good.clone();
    let n = nan.len();
    nan[n - 4..].copy_from_slice(&f32::NAN.to_le_bytes());
    for (name, bytes, want) in [
        (
            "truncated",
            good[..good.len() / 2].to_vec(),
            "not a valid safetensors file",
        ),
        ("garbage", b"this is not a model".to_vec(), "safetensors"),
        ("empty", Vec::new(), "too short"),
        ("nan", nan, "NaN or infinity"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        write_model(dir.path(), &bytes);
        let msg = load_err(dir.path());
        assert!(msg.contains(want), "{name}: {msg}");
    }
}

#[test]
fn config_and_tokenizer_that_do_not_fit_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_model(dir.path());
    let cfg = config_json().replace("\"hidden_size\":8", "\"hidden_size\":16");
    std::fs::write(dir.path().join("config.json"), cfg).unwrap();
    let msg = load_err(dir.path());
    assert!(msg.contains("expected [30, 16]"), "{msg}");

    write_tiny_model(dir.path());
    let cfg = config_json().replace("\"vocab_size\":30", "\"vocab_size\":10");
    std::fs::write(dir.path().join("config.json"), cfg).unwrap();
    let msg = load_err(dir.path());
    assert!(msg.contains("do not belong together"), "{msg}");

    write_tiny_model(dir.path());
    std::fs::write(
        dir.path().join("tokenizer.json"),
        "{\"model\": {\"type\": \"BPE\"}}",
    )
    .unwrap();
    let msg = load_err(dir.path());
    assert!(
        msg.contains("tokenizer.json") && msg.contains("not WordPiece"),
        "{msg}"
    );

    write_tiny_model(dir.path());
    std::fs::write(dir.path().join("config.json"), "{\"model_type\": \"gpt2\"}").unwrap();
    let msg = load_err(dir.path());
    assert!(msg.contains("config.json") && msg.contains("gpt2"), "{msg}");
}

#[test]
fn a_shared_model_is_loaded_once_until_its_files_change() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_model(dir.path());
    let a = LocalEmbedder::shared(dir.path()).unwrap();
    let b = LocalEmbedder::shared(dir.path()).unwrap();
    assert!(std::sync::Arc::ptr_eq(&a, &b), "the same files load once");
    let before = a.embed(&["apple sofa"]).unwrap();
    // Other weights of another length: the next call reads them, not the copy it holds.
    let bytes = safetensors_bytes(&|n, s| Some((format!("bert.{n}"), s, Dtype::F32)));
    write_model(dir.path(), &bytes);
    let c = LocalEmbedder::shared(dir.path()).unwrap();
    assert!(!std::sync::Arc::ptr_eq(&a, &c), "changed files load afresh");
    assert_eq!(
        c.embed(&["apple sofa"]).unwrap(),
        before,
        "same values, renamed tensors"
    );
    assert_ne!(c.model_id(), "", "{}", c.model_id());
    // A damaged file is an error every time, never the copy loaded before.
    std::fs::write(dir.path().join("model.safetensors"), b"not weights").unwrap();
    assert!(LocalEmbedder::shared(dir.path()).is_err());
    assert!(LocalEmbedder::shared(dir.path()).is_err());
    // Another directory is its own model.
    let other = tempfile::tempdir().unwrap();
    write_tiny_model(other.path());
    let d = LocalEmbedder::shared(other.path()).unwrap();
    assert_eq!(d.dir(), other.path());
}
