//! Vectors kept in the database for the commands that load a names-only room without a
//! store of their own (`scene show`, `plan --profile`): the second command reads them
//! back instead of asking the embedder again; with no database nothing is created, and
//! a damaged database is left as it was. Against a local wiremock embeddings server.

mod common;

use serde_json::{Value, json};
use std::path::Path;
use wiremock::matchers::{method, path};
use wiremock::{Mock, MockServer, Request, Respond, ResponseTemplate};

/// Any input gets a vector made from its bytes, so every name has one.
struct ByBytes;

impl Respond for ByBytes {
    fn respond(&self, request: &Request) -> ResponseTemplate {
        let body: Value = serde_json::from_slice(&request.body).unwrap_or(Value::Null);
        let inputs = body["input"].as_array().cloned().unwrap_or_default();
        let data: Vec<Value> = inputs
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let mut v = [0.1f32; 6];
                for (k, b) in t.as_str().unwrap_or("").bytes().enumerate() {
                    v[k % 6] += f32::from(b % 17) / 17.0;
                }
                json!({"object": "embedding", "index": i, "embedding": v})
            })
            .collect();
        ResponseTemplate::new(200)
            .set_body_json(json!({"object": "list", "model": "kept-embed", "data": data}))
    }
}

/// A local embeddings server that answers every input ([`ByBytes`]).
fn embeddings_server() -> (tokio::runtime::Runtime, MockServer) {
    let (rt, server) = common::llm::server();
    rt.block_on(
        Mock::given(method("POST"))
            .and(path("/v1/embeddings"))
            .respond_with(ByBytes)
            .mount(&server),
    );
    (rt, server)
}

fn scene(dir: &Path) -> std::path::PathBuf {
    let file = dir.join("laundry.json");
    let text = json!({
        "id": "laundry", "name": "Laundry corner",
        "receptacles": ["basket", "drawer", {"name": "top shelf", "height_m": 1.8}],
        "objects": ["yellow shirt", "dark purple shirt", {"name": "socks", "usage_per_week": 7}],
    });
    std::fs::write(&file, text.to_string()).unwrap();
    file
}

fn show(home: &Path, db: &Path, file: &Path, server: &MockServer) -> std::process::Output {
    assert_cmd::cargo::cargo_bin_cmd!("whereto")
        .env("XDG_DATA_HOME", home.join("data"))
        .env("XDG_CONFIG_HOME", home.join("config"))
        .env("WHERETO_DB", db)
        .env("OPENAI_API_KEY", "sk-kept")
        .env("OPENAI_BASE_URL", format!("{}/v1", server.uri()))
        .env_remove("WHERETO_CONFIG")
        .env_remove("WHERETO_EMBED_MODEL")
        .env("WHERETO_EMBED", "openai")
        .args(["scene", "show", "--json"])
        .arg(file)
        .output()
        .unwrap()
}

fn asked(rt: &tokio::runtime::Runtime, server: &MockServer) -> usize {
    rt.block_on(server.received_requests())
        .map_or(0, |r| r.len())
}

#[test]
fn a_second_scene_load_reads_the_kept_vectors_and_no_database_is_created_for_it() {
    let (rt, server) = embeddings_server();
    let home = tempfile::tempdir().unwrap();
    let file = scene(home.path());
    let db = home.path().join("whereto.db");

    // No database: every load asks the server, and none is created.
    let first = show(home.path(), &db, &file, &server);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let second = show(home.path(), &db, &file, &server);
    assert!(second.status.success());
    assert!(!db.exists(), "a read-only command created {}", db.display());
    let without = asked(&rt, &server);
    assert!(without >= 2, "asked {without} times for two loads");
    assert_eq!(first.stdout, second.stdout);

    // A database exists: the first load keeps its vectors, the next asks nothing.
    drop(whereto::store::Store::open(&db).unwrap());
    let keeping = show(home.path(), &db, &file, &server);
    assert!(keeping.status.success());
    let after_keeping = asked(&rt, &server);
    assert!(after_keeping > without, "the keeping load asked nothing");
    let kept = whereto::store::Store::open(&db)
        .unwrap()
        .embed_cache_len()
        .unwrap();
    assert!(kept >= 6, "only {kept} vectors kept for six names");
    let reading = show(home.path(), &db, &file, &server);
    assert!(reading.status.success());
    assert_eq!(
        asked(&rt, &server),
        after_keeping,
        "the kept vectors were not read"
    );
    assert_eq!(
        reading.stdout, first.stdout,
        "kept vectors gave another scene"
    );
}

#[test]
fn a_damaged_database_is_left_as_it_was_and_the_scene_still_loads() {
    let (_rt, server) = embeddings_server();
    let home = tempfile::tempdir().unwrap();
    let file = scene(home.path());
    let db = home.path().join("whereto.db");
    let garbage = b"this is not a SQLite database, and it is the person's file".repeat(40);
    std::fs::write(&db, &garbage).unwrap();
    let out = show(home.path(), &db, &file, &server);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["objects"].as_array().map(Vec::len), Some(3));
    assert_eq!(
        std::fs::read(&db).unwrap(),
        garbage,
        "the damaged file was changed"
    );
}
