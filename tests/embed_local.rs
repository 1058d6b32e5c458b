//! The real all-MiniLM-L6-v2 (installed by `.ci/minilm.sh`, or by `whereto model
//! install`), located through `WHERETO_EMBED_MODEL` or the default model directory.
//! Without it every test prints `SKIPPED: …` to stderr and returns.
//!
//! - the ten vectors of `tests/fixtures/minilm_reference.json` (an independent NumPy
//!   forward pass) to 1e-4 per component and cosine ≥ 0.9999;
//! - the tokenizer against the Hugging Face `tokenizers` library
//!   (`tests/fixtures/minilm_tokens.json`);
//! - the similarities of the sentence-transformers README, and orderings whereto relies on;
//! - stability across calls and batch compositions to 1e-5;
//! - `whereto model install --hub-url` (a local mock hub serving the real files) and
//!   `model status --verify`.

mod embed_common;

use assert_cmd::cargo::cargo_bin_cmd;
use embed_common::real_model;
use serde_json::Value;
use std::path::Path;
use std::sync::OnceLock;
use whereto::embed::{Embedder, LocalEmbedder, cosine};

fn model(test: &str) -> Option<&'static LocalEmbedder> {
    static MODEL: OnceLock<Option<LocalEmbedder>> = OnceLock::new();
    let dir = real_model(test)?;
    MODEL
        .get_or_init(|| {
            let t = std::time::Instant::now();
            let m = LocalEmbedder::load(&dir)
                .unwrap_or_else(|e| panic!("the model in {} does not load: {e}", dir.display()));
            eprintln!(
                "loaded {} from {} in {:.2?}",
                m.model_id(),
                dir.display(),
                t.elapsed()
            );
            Some(m)
        })
        .as_ref()
}

fn fixture(name: &str) -> Value {
    let text = std::fs::read_to_string(Path::new("tests/fixtures").join(name)).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn sim(m: &LocalEmbedder, a: &str, b: &str) -> f32 {
    let v = m.embed(&[a, b]).unwrap();
    cosine(&v[0], &v[1])
}

#[test]
fn matches_the_reference_vectors() {
    let Some(m) = model("matches_the_reference_vectors") else {
        return;
    };
    let fx = fixture("minilm_reference.json");
    let vectors = fx["vectors"].as_object().unwrap();
    let texts: Vec<&str> = vectors.keys().map(String::as_str).collect();
    assert_eq!(texts.len(), 10);
    let got = m.embed(&texts).unwrap();
    let (mut max_diff, mut min_cos) = (0.0f32, 1.0f32);
    for (text, v) in texts.iter().zip(&got) {
        let want: Vec<f32> = vectors[*text]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() as f32)
            .collect();
        assert_eq!(v.len(), want.len(), "{text}");
        let diff = v
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        let c = cosine(v, &want);
        assert!(diff <= 1e-4, "{text:?}: max abs diff {diff:e}");
        assert!(c >= 0.9999, "{text:?}: cosine {c}");
        max_diff = max_diff.max(diff);
        min_cos = min_cos.min(c);
    }
    eprintln!("reference fixture: max abs diff {max_diff:.2e}, min cosine {min_cos:.7}");
}

#[test]
fn tokenizer_matches_hugging_face_tokenizers() {
    let Some(m) = model("tokenizer_matches_hugging_face_tokenizers") else {
        return;
    };
    let fx = fixture("minilm_tokens.json");
    let cases = fx["ids"].as_object().unwrap();
    for (text, ids) in cases {
        let want: Vec<u32> = ids
            .as_array()
            .unwrap()
            .iter()
            .map(|i| i.as_u64().unwrap() as u32)
            .collect();
        let got = m.tokenizer().encode(text, usize::MAX);
        assert_eq!(got, want, "{text:?}: {:?}", m.tokenizer().tokens(text));
    }
    // Truncation as sentence-transformers: 256 tokens including [CLS] and [SEP].
    let long = "kettle ".repeat(400);
    let ids = m.token_ids(&long);
    assert_eq!(ids.len(), 256);
    assert_eq!((ids[0], ids[255]), (101, 102));
}

#[test]
fn sentence_transformers_readme_similarities() {
    let Some(m) = model("sentence_transformers_readme_similarities") else {
        return;
    };
    let v = m
        .embed(&[
            "The weather is lovely today.",
            "It's so sunny outside!",
            "He drove to the stadium.",
        ])
        .unwrap();
    for ((a, b), want) in [((0, 1), 0.6660), ((0, 2), 0.1046), ((1, 2), 0.1411)] {
        let got = cosine(&v[a], &v[b]);
        assert!(
            (got - want).abs() < 5e-4,
            "sim({a},{b}) = {got:.4}, README says {want}"
        );
    }
}

#[test]
fn similarity_orderings() {
    let Some(m) = model("similarity_orderings") else {
        return;
    };
    let cases = [
        (("apple", "banana"), ("apple", "sofa")),
        (
            ("within reach", "easy to grab"),
            ("within reach", "what guests expect"),
        ),
        (("electric kettle", "teapot"), ("electric kettle", "sofa")),
        (
            ("kitchen countertop", "counter"),
            ("kitchen countertop", "bookshelf"),
        ),
        (
            ("put the cleaning stuff away", "surface cleaner bottle"),
            ("put the cleaning stuff away", "banana"),
        ),
        (("mug", "cup"), ("mug", "pillow")),
        (
            ("keep it tidy", "neat and organised"),
            ("keep it tidy", "easy to grab"),
        ),
        (
            ("I use it every morning", "daily habit"),
            ("I use it every morning", "fragile glass"),
        ),
    ];
    for ((a, b), (c, d)) in cases {
        let (near, far) = (sim(m, a, b), sim(m, c, d));
        eprintln!("{a} ~ {b}: {near:.4}   {c} ~ {d}: {far:.4}");
        assert!(
            near > far,
            "{a}~{b} ({near:.4}) should exceed {c}~{d} ({far:.4})"
        );
    }
}

#[test]
fn stable_across_calls_and_batches() {
    let Some(m) = model("stable_across_calls_and_batches") else {
        return;
    };
    let texts = [
        "apple",
        "the mug goes on the shelf next to the kettle",
        "sofa",
        "within reach",
    ];
    let a = m.embed(&texts).unwrap();
    let b = m.embed(&texts).unwrap();
    let mut c: Vec<Vec<f32>> = texts.iter().map(|t| m.embed_one(t).unwrap()).collect();
    let reversed: Vec<&str> = texts.iter().rev().copied().collect();
    let mut d = m.embed(&reversed).unwrap();
    d.reverse();
    for other in [&b, &c, &d] {
        for (x, y) in a.iter().zip(other.iter()) {
            let diff = x
                .iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0f32, f32::max);
            assert!(diff < 1e-5, "differs by {diff:e}");
        }
    }
    c.clear();
    let many: Vec<String> = (0..40).map(|i| format!("object number {i}")).collect();
    let refs: Vec<&str> = many.iter().map(String::as_str).collect();
    let all = m.embed(&refs).unwrap();
    let one = m.embed_one(refs[37]).unwrap();
    let diff = all[37]
        .iter()
        .zip(&one)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0f32, f32::max);
    assert!(
        diff < 1e-5,
        "a batch of 40 (two forward passes) differs by {diff:e}"
    );
}

#[test]
fn install_from_a_mock_hub_and_verify() {
    let Some(dir) = real_model("install_from_a_mock_hub_and_verify") else {
        return;
    };
    use wiremock::matchers::{method, path};
    use wiremock::{Mock, MockServer, ResponseTemplate};
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let server = rt.block_on(MockServer::start());
    rt.block_on(async {
        for name in whereto::embed::local::MODEL_FILES {
            let bytes = std::fs::read(dir.join(name)).unwrap();
            Mock::given(method("GET"))
                .and(path(format!(
                    "/sentence-transformers/all-MiniLM-L6-v2/resolve/main/{name}"
                )))
                .respond_with(ResponseTemplate::new(200).set_body_bytes(bytes))
                .expect(1)
                .mount(&server)
                .await;
        }
    });
    let home = tempfile::tempdir().unwrap();
    let target = home.path().join("hub-model");
    let cmd = || {
        let mut c = cargo_bin_cmd!("whereto");
        c.env("XDG_DATA_HOME", home.path().join("data"))
            .env("XDG_CONFIG_HOME", home.path().join("config"))
            .env("WHERETO_DB", home.path().join("whereto.db"))
            .env("WHERETO_EMBED_MODEL", &target)
            .env_remove("WHERETO_EMBED")
            .env_remove("WHERETO_CONFIG");
        c
    };
    let out = cmd()
        .args(["model", "install", "--hub-url", &server.uri()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Installed and verified: a second install downloads nothing (the mock hub expects
    // each file once).
    let again = cmd()
        .args(["model", "install", "--hub-url", &server.uri()])
        .output()
        .unwrap();
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stdout).contains("already installed and verified"));
    let out = cmd()
        .args(["model", "status", "--verify", "--json"])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["verification"], "verified", "{v}");
    assert_eq!(v["backend"]["used"], "local");
    assert!(
        v["backend"]["model_id"]
            .as_str()
            .unwrap()
            .starts_with("local:all-MiniLM-L6-v2:")
    );
    let out = cmd()
        .args(["model", "similarity", "apple", "banana", "sofa", "--json"])
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = v["similarities"].as_array().unwrap();
    assert!(s[0]["cosine"].as_f64() > s[1]["cosine"].as_f64(), "{v}");
    assert!(
        String::from_utf8_lossy(&out.stderr).is_empty(),
        "no fallback notice"
    );
}
