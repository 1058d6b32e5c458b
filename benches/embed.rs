//! Criterion benchmarks of the local embedder (`cargo bench --bench embed`): loading the
//! model, embedding every object and receptacle name of the reference kitchen from cold
//! (load + all names), one chat line warm, and one short name warm. Needs
//! all-MiniLM-L6-v2 (`WHERETO_EMBED_MODEL` or the default model directory); without it
//! it says so and measures only the lexical fallback.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::io::Write;
use whereto::embed::{Embedder, LexicalEmbedder, LocalEmbedder, model_dir};

fn kitchen_names() -> Vec<String> {
    let scene = whereto::scenes::load_scene("kitchen").expect("reference scene");
    scene
        .objects
        .iter()
        .map(|o| o.name.clone())
        .chain(scene.receptacles.iter().map(|r| r.name.clone()))
        .collect()
}

const CHAT_LINE: &str = "keep the kettle on the island, I use it every morning";

fn embed(c: &mut Criterion) {
    let names = kitchen_names();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let dir = model_dir(&|k| std::env::var(k).ok());
    let installed = dir.as_ref().is_some_and(|d| {
        whereto::embed::local::MODEL_FILES
            .iter()
            .all(|f| d.join(f).is_file())
    });
    let lexical = LexicalEmbedder::new();
    c.bench_function("lexical/kitchen-names", |b| {
        b.iter(|| black_box(lexical.embed(&refs).expect("lexical")))
    });
    let (true, Some(dir)) = (installed, dir) else {
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED: the local-model benchmarks: all-MiniLM-L6-v2 is not installed; run `whereto model install` or set WHERETO_EMBED_MODEL"
        );
        return;
    };
    let mut g = c.benchmark_group("local");
    g.sample_size(10);
    g.bench_function("load", |b| {
        b.iter(|| black_box(LocalEmbedder::load(&dir).expect("loads")))
    });
    g.bench_function(format!("cold/kitchen-{}-names", refs.len()), |b| {
        b.iter(|| {
            let m = LocalEmbedder::load(&dir).expect("loads");
            black_box(m.embed(&refs).expect("embeds"))
        })
    });
    g.finish();
    let m = LocalEmbedder::load(&dir).expect("loads");
    let mut g = c.benchmark_group("local-warm");
    g.bench_function("chat-line", |b| {
        b.iter(|| black_box(m.embed(&[CHAT_LINE]).expect("embeds")))
    });
    g.bench_function("one-name", |b| {
        b.iter(|| black_box(m.embed(&["electric kettle"]).expect("embeds")))
    });
    g.bench_function(format!("kitchen-{}-names", refs.len()), |b| {
        b.iter(|| black_box(m.embed(&refs).expect("embeds")))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = embed
}
criterion_main!(benches);
