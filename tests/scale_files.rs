//! Whole-home scale files: a 1,000-object synthetic scene is written by the CLI and read
//! back by the loader, well under the size limit; the largest scene the generator
//! accepts fits under the limit too; affinities are stored sparse.

use std::process::Command;
use whereto::scene::{
    MAX_FILE_BYTES, MAX_OBJECTS, MAX_RECEPTACLES, from_json_bytes, from_scene_file,
    synthetic::synthetic,
};

/// What `scene synthetic` writes (pretty JSON and a newline).
fn written_size(n: usize, m: usize) -> usize {
    let file = synthetic(n, m, 1);
    serde_json::to_string_pretty(&file)
        .expect("serialise")
        .len()
        + 1
}

#[test]
fn the_limit_and_the_generator_agree() {
    // The largest scene the generator accepts is still readable.
    let max = written_size(MAX_OBJECTS, MAX_RECEPTACLES);
    assert!(
        (max as u64) < MAX_FILE_BYTES,
        "a {MAX_OBJECTS}×{MAX_RECEPTACLES} synthetic scene is {max} bytes, over the {MAX_FILE_BYTES}-byte limit"
    );
    // 1,000 objects and 200 receptacles: well under (less than a third of) the limit.
    let typical = written_size(1000, 200);
    assert!(
        (typical as u64) < MAX_FILE_BYTES / 3,
        "{typical} bytes for 1000 × 200"
    );
}

#[test]
fn affinities_grow_with_objects_not_their_square() {
    let small = from_scene_file(synthetic(100, 20, 1), "s").expect("valid");
    let large = from_scene_file(synthetic(1000, 200, 1), "s").expect("valid");
    let per_object = |s: &whereto::scene::Scene| s.affinity.n_pairs() as f64 / s.n_objects() as f64;
    assert!(per_object(&large) < 10.0, "{}", per_object(&large));
    assert!(per_object(&large) < 1.5 * per_object(&small));
    // Sparse storage answers like a dense matrix: symmetric, zero when absent.
    for (i, j, v) in large.affinity.pairs().take(500) {
        assert_eq!(large.sigma(i, j), v);
        assert_eq!(large.sigma(j, i), v);
        assert!(large.partners(i).iter().any(|&(k, x)| k == j && x == v));
    }
    assert_eq!(large.sigma(0, 0), 0.0);
}

#[test]
fn scene_synthetic_writes_a_thousand_objects_the_loader_reads() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("home.json");
    let out = Command::new(env!("CARGO_BIN_EXE_whereto"))
        .args([
            "--db",
            dir.path().join("w.db").to_str().expect("utf-8 path"),
            "scene",
            "synthetic",
            "--objects",
            "1000",
            "--receptacles",
            "200",
        ])
        .output()
        .expect("run whereto");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(&path, &out.stdout).expect("write the scene");
    let size = std::fs::metadata(&path).expect("metadata").len();
    assert!(size < MAX_FILE_BYTES / 3, "{size} bytes");
    // Through the shell's bounded reader, exactly as `plan --scene FILE` reads it.
    let scene = whereto::scenes::scene_file(&path).expect("the loader accepts it");
    assert_eq!(scene.n_objects(), 1000);
    assert_eq!(scene.n_receptacles(), 200);
    // The compact commonsense table becomes the per-pair list in the kept file, so a
    // re-written scene (`priors --write`) replaces every score.
    assert_eq!(scene.file.commonsense.len(), 1000 * 200);
    assert!(scene.file.commonsense_rows.is_none());
    let again = serde_json::to_vec(&scene.file).expect("serialise");
    let reread = from_json_bytes(&again, "again").expect("the kept file is valid");
    assert_eq!(reread.commonsense, scene.commonsense);
}

#[test]
fn commonsense_rows_are_validated() {
    let mut file = synthetic(6, 3, 2);
    let rows = file.commonsense_rows.as_mut().expect("rows");
    rows.insert("o000".into(), vec![0.5, 0.5]);
    let err = from_scene_file(file, "t.json").expect_err("a short row is rejected");
    assert!(
        err.to_string().contains("one score per receptacle"),
        "{err}"
    );
    let mut file = synthetic(6, 3, 2);
    file.commonsense
        .push(whereto::scene::model::CommonsenseFile {
            object: "o001".into(),
            receptacle: "r000".into(),
            score: 0.5,
            note: None,
        });
    let err = from_scene_file(file, "t.json").expect_err("a pair given twice is rejected");
    assert!(err.to_string().contains("duplicate commonsense"), "{err}");
}
