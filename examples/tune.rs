use std::time::Instant;
use whereto::constructs::Weights;
use whereto::planner::*;
use whereto::scene::{from_scene_file, synthetic::synthetic};
fn main() {
    let args: Vec<usize> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let (n, m) = (args[0], args[1]);
    for seed in 0..3u64 {
        let scene = from_scene_file(synthetic(n, m, seed), "s").unwrap();
        let p = Problem::new(&scene, Weights::uniform(), Constraints::default()).unwrap();
        let t = Instant::now();
        let ex = solve_exact(&p, Some(std::time::Duration::from_secs(20)), None);
        println!("seed {seed} slots {} exact {:.6} cert {:?} nodes {} in {:?}", scene.slots.len(), ex.reward, ex.stats.certified, ex.stats.nodes, t.elapsed());
        for it in [1000u64, 4000, 20000, 100000] {
            for (name, ro, norm) in [("rand", mcts::Rollout::Random, false), ("rand+n", mcts::Rollout::Random, true), ("eps.5+n", mcts::Rollout::EpsilonGreedy(0.5), true), ("eps.2+n", mcts::Rollout::EpsilonGreedy(0.2), true)] {
                let cfg = MctsConfig { seed: 7, budget: Budget::iterations(it), rollout: ro, normalise_q: norm, ..MctsConfig::default() };
                let t = Instant::now();
                let r = mcts(&p, &cfg, None);
                let el = t.elapsed();
                println!("  it {it:>6} {name:>8}: R {:.6} gap {:.2e} {:?} ({:.0} it/s) {}", r.reward, ex.reward - r.reward, el, it as f64 / el.as_secs_f64(), r.stats.extraction.unwrap());
            }
        }
    }
}
