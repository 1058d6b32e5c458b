//! Criterion benchmarks of the planners (`cargo bench`). `whereto bench` reports the
//! same quantities as quality/time ratios in one run.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use whereto::constructs::Weights;
use whereto::input::load_scene as load;
use whereto::planner::mcts::{Actions, Rollout};
use whereto::planner::{Budget, Constraints, MctsConfig, Problem, greedy, mcts, solve_exact};
use whereto::scene::{from_scene_file, synthetic::synthetic};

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

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(3));
    targets = reference, throughput
}
criterion_main!(benches);
