//! Criterion benchmarks of the planners (`cargo bench`). `whereto bench` reports the
//! same quantities as quality/time ratios in one run.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use whereto::constructs::{Incremental, Weights};
use whereto::planner::bound::relax;
use whereto::planner::mcts::{Actions, Rollout};
use whereto::planner::{Budget, Constraints, MctsConfig, Problem, greedy, mcts, solve_exact};
use whereto::scene::{from_scene_file, synthetic::synthetic};
use whereto::scenes::load_scene as load;

fn reference(c: &mut Criterion) {
    for id in ["kitchen", "living_room"] {
        let scene = load(id).expect("reference scene");
        let w = Weights::new([0.34, 0.40, 0.18, 0.08]).expect("weights");
        let p = Problem::new(&scene, w, Constraints::default()).expect("satisfiable");
        c.bench_function(&format!("{id}/mcts-default"), |b| {
            b.iter(|| black_box(mcts(&p, &MctsConfig::default(), None).reward))
        });
        c.bench_function(&format!("{id}/exact"), |b| {
            b.iter(|| black_box(solve_exact(&p, None).reward))
        });
        c.bench_function(&format!("{id}/greedy"), |b| {
            b.iter(|| black_box(greedy(&p).reward))
        });
    }
}

fn throughput(c: &mut Criterion) {
    let scene = from_scene_file(synthetic(10, 9, 1), "synthetic").expect("synthetic");
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("satisfiable");
    let mut g = c.benchmark_group("n10-10k-iterations");
    g.throughput(criterion::Throughput::Elements(10_000));
    for (name, rollout, actions) in [
        ("uct-random", Rollout::Random, Actions::Slot),
        (
            "default-rollout",
            Rollout::EpsilonGreedy(0.5),
            Actions::Receptacle,
        ),
    ] {
        let cfg = MctsConfig {
            budget: Budget::iterations(10_000),
            rollout,
            actions,
            polish: false,
            ..MctsConfig::default()
        };
        g.bench_function(name, |b| b.iter(|| black_box(mcts(&p, &cfg, None).reward)));
    }
    g.finish();
}

/// Whole-home scale (N = 1,000, M = 200): building the problem, greedy, the bound, one
/// MCTS iteration, and an incremental ΔR against a full evaluation of R.
fn scale(c: &mut Criterion) {
    let scene = from_scene_file(synthetic(1000, 200, 1), "synthetic").expect("synthetic");
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("satisfiable");
    let mut g = c.benchmark_group("n1000-m200");
    g.sample_size(10);
    g.bench_function("problem-new", |b| {
        b.iter(|| {
            black_box(
                Problem::new(&scene, Weights::uniform(), Constraints::default())
                    .expect("satisfiable")
                    .n(),
            )
        })
    });
    // Each run on a fresh copy (no shortlist or bound cached from the last), made outside
    // the timing.
    let fresh = || p.with_weights(p.weights);
    g.bench_function("greedy", |b| {
        b.iter_batched(
            fresh,
            |f| black_box(greedy(&f).reward),
            BatchSize::LargeInput,
        )
    });
    g.bench_function("bound", |b| {
        b.iter_batched(
            fresh,
            |f| black_box(relax(&f, None).map(|r| r.bound)),
            BatchSize::LargeInput,
        )
    });
    let cfg = MctsConfig {
        budget: Budget::iterations(1),
        ..MctsConfig::default()
    };
    g.bench_function("mcts-1-iteration", |b| {
        b.iter_batched(
            fresh,
            |f| black_box(mcts(&f, &cfg, None).reward),
            BatchSize::LargeInput,
        )
    });
    let x = greedy(&p).arrangement;
    let inc = Incremental::new(&p.eval, &x);
    let moves: Vec<(usize, usize)> = (0..1000)
        .map(|k| (k, p.candidates[k][(k * 7919) % p.candidates[k].len()]))
        .collect();
    g.throughput(criterion::Throughput::Elements(moves.len() as u64));
    g.bench_function("delta-move-x1000", |b| {
        b.iter(|| {
            black_box(
                moves
                    .iter()
                    .map(|&(i, t)| inc.delta_move(i, t))
                    .sum::<f64>(),
            )
        })
    });
    g.bench_function("full-reward-x1000", |b| {
        b.iter(|| black_box((0..1000).map(|_| p.eval.reward(&x)).sum::<f64>()))
    });
    g.finish();
}

/// Learning at whole-home scale: N = 1,000, M = 200, half the objects shown (where the
/// greedy plan puts them), and the worst case for the similarity: every pair of names
/// alike (cosine 0.8, as MiniLM finds "o123 (category4)" and "o456 (category1)").
/// Personalising, inferring the weights, and one MCTS iteration on the learned scene
/// beside `n1000-m200/mcts-1-iteration` on the population's.
fn learning(c: &mut Criterion) {
    use whereto::learn::{Demonstration, Similarity, infer, personalize};
    let scene = from_scene_file(synthetic(1000, 200, 1), "synthetic").expect("synthetic");
    let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).expect("satisfiable");
    let x = greedy(&p).arrangement;
    let placements: Vec<serde_json::Value> = (0..500)
        .map(|o| {
            serde_json::json!({"object": scene.objects[o].id,
                "receptacle": scene.receptacles[scene.slots[x[o]].receptacle].id})
        })
        .collect();
    let text = serde_json::json!({ "placements": placements }).to_string();
    let demo = Demonstration::parse(&text, &scene, "bench").expect("a demonstration");
    let n = scene.n_objects();
    let alike: Vec<Vec<f32>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.8 }).collect())
        .collect();
    // With the receptacles' name cosines, as the shell always gives them, so that the
    // receptacles' prototypes (and the choice of their geometry) are measured too.
    let m = scene.n_receptacles();
    let named: Vec<Vec<f32>> = (0..n)
        .map(|i| (0..m).map(|r| 0.2 + 0.1 * ((i + r) % 3) as f32).collect())
        .collect();
    let sim = Similarity::new(alike.clone(), alike)
        .and_then(|s| s.with_receptacles(named))
        .expect("square");
    let mut g = c.benchmark_group("learn-n1000-m200-500-shown");
    g.sample_size(10);
    // The names' kinship in WordNet: 1,000 household names (40 kinds, numbered).
    let kinds = [
        "wok",
        "frying pan",
        "toaster",
        "coffee maker",
        "kettle",
        "spoon",
        "fork",
        "plate",
        "mug",
        "jar of jam",
        "spice jar",
        "apples",
        "bananas",
        "cheese",
        "milk",
        "bread",
        "shirt",
        "socks",
        "jeans",
        "sweater",
        "sandals",
        "boots",
        "hat",
        "scarf",
        "novel",
        "atlas",
        "magazine",
        "pencil",
        "marker",
        "stapler",
        "hammer",
        "pliers",
        "screwdriver",
        "towel",
        "shampoo",
        "soap",
        "toy car",
        "doll",
        "candle",
        "blanket",
    ];
    let names: Vec<String> = (0..n)
        .map(|i| format!("{} {}", kinds[i % kinds.len()], i / kinds.len()))
        .collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    // The table is parsed once per process, on the first names-only room or learning.
    let table = include_str!("../scenes/wordnet_nouns.tsv");
    g.bench_function("wordnet-parse", |b| {
        b.iter(|| black_box(whereto::learn::wordnet::WordNet::parse(black_box(table)).len()))
    });
    // The worst case: 1,000 distinct lemmas (every 25th of the table), each sense
    // weighed against every other lemma's.
    let lemmas: Vec<&str> = table
        .lines()
        .filter_map(|l| l.strip_prefix("L\t")?.split('\t').next())
        .step_by(25)
        .take(n)
        .collect();
    assert_eq!(lemmas.len(), n, "the table has {n} lemmas to spare");
    for (id, names) in [
        ("wordnet-kinship", &refs),
        ("wordnet-kinship-distinct", &lemmas),
    ] {
        g.bench_function(id, |b| {
            b.iter_batched(
                || sim.clone(),
                |mut s| black_box(s.with_wordnet(names)),
                BatchSize::LargeInput,
            )
        });
    }
    let demos = [demo];
    g.bench_function("personalize", |b| {
        b.iter(|| black_box(personalize(&scene, &demos, Some(&sim)).1.objects_shown()))
    });
    g.bench_function("infer-weights", |b| {
        b.iter(|| black_box(infer(&scene, &demos[0]).map(|i| i.confidence)))
    });
    let (learned, _) = personalize(&scene, &demos, Some(&sim));
    // `demo next`: which of the 500 objects not shown to ask about (a margin each over
    // 200 receptacles, a reach each over the other 499).
    let shown: Vec<bool> = (0..n).map(|o| o < 500).collect();
    g.bench_function("ask-next", |b| {
        b.iter(|| black_box(whereto::learn::ask::questions(&learned, &shown, Some(&sim)).len()))
    });
    let lp =
        Problem::new(&learned, Weights::uniform(), Constraints::default()).expect("satisfiable");
    let cfg = MctsConfig {
        budget: Budget::iterations(1),
        ..MctsConfig::default()
    };
    g.bench_function("mcts-1-iteration-learned", |b| {
        b.iter_batched(
            || lp.with_weights(lp.weights),
            |f| black_box(mcts(&f, &cfg, None).reward),
            BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = reference, throughput, scale, learning
}
criterion_main!(benches);
