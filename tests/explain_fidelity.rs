//! Fidelity of explanations on the reference scenes: every number an explanation states
//! is recomputed here from the published formulas (`constructs::scores`), the runner-up
//! is checked by brute force, and the primary construct is the argmax of the
//! decomposition. Expectations are computed from the scene, so they hold for any valid
//! scene file.

use std::time::Duration;
use whereto::constructs::{Construct, Weights, scores};
use whereto::explain::{explain_all, explain_versus};
use whereto::planner::{Budget, Constraints, PlanOptions, PlannerKind, Problem, plan, solve_exact};
use whereto::scene::{REFERENCE_SCENES, Scene};
use whereto::scenes::load_scene as load;

const PROFILES: [[f64; 4]; 4] = [
    [0.37, 0.29, 0.17, 0.17],
    [0.25, 0.25, 0.25, 0.25],
    [0.34, 0.40, 0.18, 0.08],
    [0.26, 0.21, 0.30, 0.23],
];
const TOL: f64 = 1e-9;

fn argmax(v: &[f64; 4]) -> usize {
    (0..4).fold(0, |b, k| if v[k] > v[b] { k } else { b })
}

/// R of the arrangement with `object` moved to `slot`.
fn reward_moved(scene: &Scene, w: &Weights, x: &[usize], object: usize, slot: usize) -> f64 {
    let mut y = x.to_vec();
    y[object] = slot;
    scores(scene, &y).reward(w)
}

/// Check every explanation of an arrangement against a recomputation.
fn check_arrangement(scene: &Scene, w: &Weights, x: &[usize], optimal: bool, label: &str) {
    let c = Constraints::default();
    let fx = scores(scene, x).0;
    let r = scores(scene, x).reward(w);
    let ww = w.as_array();
    for ex in explain_all(scene, w, x, &c) {
        let i = ex.object;
        let id = &scene.objects[i].id;
        assert_eq!(ex.slot, x[i], "{label} {id}: slot");
        assert_eq!(
            ex.receptacle, scene.slots[x[i]].receptacle,
            "{label} {id}: receptacle"
        );
        let p = scene.slots[x[i]].position;
        assert_eq!(ex.position, [p.x, p.y, p.z], "{label} {id}: position");
        // Brute force: the best free slot (no cell taken by another object) in another
        // receptacle.
        let used: Vec<usize> = (0..x.len()).filter(|&j| j != i).map(|j| x[j]).collect();
        let free = |s: usize| used.iter().all(|&u| !scene.slots_overlap(u, s));
        let best = scene.fits[i]
            .iter()
            .copied()
            .filter(|s| free(*s) && scene.slots[*s].receptacle != ex.receptacle)
            .map(|s| reward_moved(scene, w, x, i, s))
            .fold(f64::NEG_INFINITY, f64::max);
        let Some(alt) = &ex.runner_up else {
            assert!(
                best == f64::NEG_INFINITY,
                "{label} {id}: no runner-up, but one exists"
            );
            assert_eq!(ex.contributions, [0.0; 4]);
            continue;
        };
        assert_ne!(
            alt.receptacle, ex.receptacle,
            "{label} {id}: runner-up in the same receptacle"
        );
        assert!(free(alt.slot), "{label} {id}: runner-up slot is taken");
        assert!(
            scene.fits[i].contains(&alt.slot),
            "{label} {id}: runner-up does not fit"
        );
        assert_eq!(alt.receptacle, scene.slots[alt.slot].receptacle);
        let q = scene.slots[alt.slot].position;
        assert_eq!(
            alt.position,
            [q.x, q.y, q.z],
            "{label} {id}: runner-up position"
        );
        let r_alt = reward_moved(scene, w, x, i, alt.slot);
        assert!(
            (r_alt - best).abs() < TOL,
            "{label} {id}: runner-up R {r_alt} but best is {best}"
        );
        // Contributions and margin from the published formulas.
        let mut y = x.to_vec();
        y[i] = alt.slot;
        let fy = scores(scene, &y).0;
        let expected: [f64; 4] = [0, 1, 2, 3].map(|k| ww[k] * (fx[k] - fy[k]));
        for (k, (got, want)) in ex.contributions.iter().zip(expected).enumerate() {
            assert!(
                (got - want).abs() < TOL,
                "{label} {id}: contribution {k}: {got} vs {want}"
            );
        }
        assert!(
            (ex.margin - (r - r_alt)).abs() < TOL,
            "{label} {id}: margin"
        );
        assert!((ex.margin - expected.iter().sum::<f64>()).abs() < TOL);
        // Primary = argmax of the decomposition (ties within TOL accepted).
        let top = argmax(&expected);
        assert!(
            (expected[ex.primary.index()] - expected[top]).abs() < TOL,
            "{label} {id}: primary {:?} but argmax is {:?}",
            ex.primary,
            Construct::ALL[top]
        );
        if let Some(s) = ex.secondary {
            assert_ne!(s, ex.primary);
            assert!(expected[s.index()] > 0.0);
        }
        if let Some(a) = ex.against {
            assert!(
                expected[a.index()] < 0.0,
                "{label} {id}: trade-off construct did not favour the alternative"
            );
        }
        if optimal {
            assert!(
                ex.margin >= -TOL,
                "{label} {id}: a single move improves the optimum by {}",
                -ex.margin
            );
        }
        assert!(
            !ex.text.is_empty() && !ex.text.contains('{'),
            "{label} {id}: text {:?}",
            ex.text
        );
        assert!(ex.text.contains(&scene.receptacles[ex.receptacle].name));
        // JSON form agrees with the struct.
        let j = ex.to_json(scene);
        assert_eq!(j["primary_construct"], ex.primary.key());
        assert_eq!(
            j["runner_up"]["receptacle"],
            scene.receptacles[alt.receptacle].id.as_str()
        );
        assert_eq!(j["runner_up"]["margin"].as_f64(), Some(ex.margin));
        assert_eq!(
            j["contributions"][ex.primary.key()].as_f64(),
            Some(ex.contributions[ex.primary.index()])
        );
    }
}

#[test]
fn explanations_match_the_decomposition_on_reference_plans() {
    for (name, _) in REFERENCE_SCENES {
        let scene = load(name).expect("reference scene loads");
        for profile in PROFILES {
            let w = Weights::new(profile).unwrap();
            let problem = Problem::new(&scene, w, Constraints::default()).unwrap();
            let exact = solve_exact(&problem, Some(Duration::from_secs(30)));
            let certified = exact.stats.certified == Some(true);
            let mcts = plan(
                &problem,
                PlanOptions {
                    kind: PlannerKind::Mcts,
                    seed: 7,
                    budget: Budget::iterations(4000),
                    progress: None,
                },
            );
            let mcts_optimal = certified && mcts.reward >= exact.reward - 1e-12;
            eprintln!(
                "{name} {profile:?}: exact certified {certified}, mcts optimal {mcts_optimal}"
            );
            check_arrangement(
                &scene,
                &w,
                &mcts.arrangement,
                mcts_optimal,
                &format!("{name} {profile:?} mcts"),
            );
            check_arrangement(
                &scene,
                &w,
                &exact.arrangement,
                certified,
                &format!("{name} {profile:?} exact"),
            );
        }
    }
}

#[test]
fn versus_matches_the_decomposition_for_every_receptacle() {
    for (name, _) in REFERENCE_SCENES {
        let scene = load(name).unwrap();
        let w = Weights::new(PROFILES[0]).unwrap();
        let problem = Problem::new(&scene, w, Constraints::default()).unwrap();
        let x = plan(
            &problem,
            PlanOptions {
                kind: PlannerKind::Greedy,
                seed: 1,
                budget: Budget::iterations(1),
                progress: None,
            },
        )
        .arrangement;
        let fx = scores(&scene, &x).0;
        for i in 0..scene.n_objects() {
            for r in 0..scene.n_receptacles() {
                let fits_there = scene.fits[i]
                    .iter()
                    .any(|&s| scene.slots[s].receptacle == r);
                match explain_versus(&scene, &w, &x, i, r, &Constraints::default()) {
                    Ok(ex) => {
                        let alt = ex.runner_up.clone().expect("versus has an alternative");
                        assert_eq!(alt.receptacle, r);
                        let mut y = x.clone();
                        if let Some(o) = alt.swap_with {
                            assert_eq!(x[o], alt.slot, "swap partner occupies the slot");
                            y[o] = x[i];
                        } else {
                            assert!(!x.contains(&alt.slot) || x[i] == alt.slot);
                        }
                        y[i] = alt.slot;
                        let fy = scores(&scene, &y).0;
                        let wa = w.as_array();
                        for k in 0..4 {
                            assert!((ex.contributions[k] - wa[k] * (fx[k] - fy[k])).abs() < TOL);
                        }
                        assert!(fits_there);
                    }
                    Err(e) => {
                        let here = scene.slots[x[i]].receptacle == r;
                        assert!(
                            here || !fits_there || e.to_string().contains("no room"),
                            "{e}"
                        );
                    }
                }
            }
        }
        // Out-of-range input is an error, not a panic.
        assert!(
            explain_versus(
                &scene,
                &w,
                &x,
                scene.n_objects(),
                0,
                &Constraints::default()
            )
            .is_err()
        );
        assert!(
            explain_versus(
                &scene,
                &w,
                &x,
                0,
                scene.n_receptacles(),
                &Constraints::default()
            )
            .is_err()
        );
        assert!(explain_versus(&scene, &w, &x[1..], 0, 0, &Constraints::default()).is_err());
    }
}
