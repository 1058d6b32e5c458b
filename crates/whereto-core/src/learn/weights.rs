//! Weights from a demonstration: the w under which the person's arrangement is closest to
//! optimal. Each shown object's choice of receptacle is a draw from a softmax of R over
//! that object's alternatives, the other shown objects staying where they were put:
//!
//! P(rᵢ | w) = exp(β·Uᵢ(rᵢ)) / Σ_r exp(β·Uᵢ(r)),  Uᵢ(r) = Σₖ wₖ·gₖ(i, r)
//!
//! where gₖ(i, r) is construct k's contribution (as in R: f1, f2, f4 per object over N,
//! f3's pair penalties with the shown objects over N(N−1)/2) of putting i in r's best slot.
//! The weights maximise Σᵢ log P(rᵢ | w) + Σₖ log wₖ (a Dirichlet(2) prior: a construct
//! the demonstration says nothing about stays near the rest) over a 0.05 grid of the
//! simplex, with the temperature β = N/τ profiled over τ ∈ {0.02, 0.05, 0.1, 0.2}.
//! The weights reported are the posterior mean over the grid (a few ambiguous choices
//! leave them near balanced instead of at an extreme corner the evidence barely prefers).
//! Confidence: the posterior mass of the grid within 0.2 (L1) of those weights.
//!
//! The population priors are used here, not the ones learned from the same
//! demonstration (which would explain it by construction).

use super::demo::Demonstration;
use crate::constructs::{Weights, habitual_term, pair_penalty};
use crate::scene::Scene;

/// The inferred weights and how sure the inference is.
#[derive(Debug, Clone, PartialEq)]
pub struct Inferred {
    pub weights: Weights,
    /// Posterior mass near the weights, in [0, 1].
    pub confidence: f64,
    /// How many shown objects had a choice (more than one receptacle they fit).
    pub choices: usize,
}

const STEP: usize = 20;
/// At most this many shown objects enter the inference (the first by object order):
/// enough evidence, and a bounded cost at whole-home scale.
pub const MAX_CHOICES: usize = 150;
const TAUS: [f64; 4] = [0.02, 0.05, 0.1, 0.2];
/// β at each of [`TAUS`] as a whole multiple of β at the warmest (0.2 / τ), so that one
/// exponential serves all four: e^{β·x} at τ = 0.02, 0.05, 0.1 is e^{β₀·x} to the 10th,
/// 4th and 2nd power (`log_likelihoods`).
const POWERS: [i32; 4] = [10, 4, 2, 1];

/// The construct contributions g(i, r) for every shown object and receptacle it fits
/// (`None`: it fits no slot there), with the index of the receptacle it was shown in.
fn contributions(scene: &Scene, demo: &Demonstration) -> Vec<(usize, Vec<Option<[f64; 4]>>)> {
    let n = scene.n_objects();
    let nf = n as f64;
    let umax = scene.usage_max();
    let pair_coef = if n > 1 { 2.0 / (nf * (nf - 1.0)) } else { 0.0 };
    let merged = Demonstration::merge(std::slice::from_ref(demo));
    let shown = merged.receptacle_of(n);
    // The slot each shown object stands for: the one of its receptacle nearest its prior
    // (else the first that fits).
    let best_slot = |i: usize, r: usize| -> Option<usize> {
        let o = &scene.objects[i];
        scene.fits[i]
            .iter()
            .copied()
            .filter(|&s| scene.slots[s].receptacle == r)
            .max_by(|&a, &b| {
                o.spatial_term(&scene.slots[a].position)
                    .total_cmp(&o.spatial_term(&scene.slots[b].position))
            })
    };
    let stand: Vec<Option<usize>> = (0..n)
        .map(|i| shown[i].and_then(|r| best_slot(i, r)))
        .collect();
    merged
        .placements
        .iter()
        .filter(|p| stand[p.object].is_some())
        .take(MAX_CHOICES)
        .map(|p| {
            let i = p.object;
            let o = &scene.objects[i];
            let row = (0..scene.n_receptacles())
                .map(|r| {
                    let s = best_slot(i, r)?;
                    let pos = &scene.slots[s].position;
                    let f1 = o.spatial_term(pos) / nf;
                    let f2 = habitual_term(o.usage, umax, scene.receptacles[r].accessibility) / nf;
                    let f3 = -pair_coef
                        * scene
                            .partners(i)
                            .iter()
                            .filter_map(|&(j, sigma)| {
                                let t = stand[j]?;
                                Some(pair_penalty(sigma, (pos - scene.slots[t].position).norm()))
                            })
                            .sum::<f64>();
                    let f4 = scene.commonsense_score(i, r) / nf;
                    Some([f1, f2, f3, f4])
                })
                .collect();
            (p.receptacle, row)
        })
        .collect()
}

/// One shown object's choice: the contributions of its alternatives (the receptacles it
/// fits), the chosen one first.
struct Choice {
    alternatives: Vec<[f64; 4]>,
}

fn choices_of(data: &[(usize, Vec<Option<[f64; 4]>>)]) -> Vec<Choice> {
    data.iter()
        .filter_map(|(chosen, row)| {
            let gc = (*row.get(*chosen)?)?;
            let rest = row
                .iter()
                .enumerate()
                .filter(|&(r, _)| r != *chosen)
                .filter_map(|(_, g)| *g);
            Some(Choice {
                alternatives: std::iter::once(gc).chain(rest).collect(),
            })
        })
        .collect()
}

/// The log-likelihood of the choices under `w`, at each temperature β = n/τ of [`TAUS`];
/// `buf` is scratch space.
fn log_likelihoods(choices: &[Choice], w: &[f64; 4], n: f64, buf: &mut Vec<f64>) -> [f64; 4] {
    let mut ll = [0.0; 4];
    for c in choices {
        buf.clear();
        buf.extend(
            c.alternatives
                .iter()
                .map(|g| (0..4).map(|k| w[k] * g[k]).sum::<f64>()),
        );
        let top = buf.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        // One exponential per alternative, at the warmest temperature; the colder ones
        // are its powers.
        let beta0 = n / TAUS[3];
        let mut z = [0.0; 4];
        for u in buf.iter() {
            let x = (beta0 * (u - top)).exp();
            for (zt, p) in z.iter_mut().zip(POWERS) {
                *zt += x.powi(p);
            }
        }
        for (t, tau) in TAUS.iter().enumerate() {
            let beta = n / tau;
            ll[t] += beta * (buf[0] - top) - z[t].ln();
        }
    }
    ll
}

/// The weights a demonstration implies (`None` when no shown object had a choice).
pub fn infer(scene: &Scene, demo: &Demonstration) -> Option<Inferred> {
    let data = contributions(scene, demo);
    let choices = data
        .iter()
        .filter(|(_, row)| row.iter().flatten().count() > 1)
        .count();
    if choices == 0 {
        return None;
    }
    let n = scene.n_objects() as f64;
    let choices_data = choices_of(&data);
    let mut buf = Vec::new();
    let mut grid: Vec<([f64; 4], f64)> = Vec::new();
    for a in 0..=STEP {
        for b in 0..=STEP - a {
            for c in 0..=STEP - a - b {
                let d = STEP - a - b - c;
                let w = [a, b, c, d].map(|x| x as f64 / STEP as f64);
                let prior: f64 = w.iter().map(|x| x.max(1e-3).ln()).sum();
                let ll = log_likelihoods(&choices_data, &w, n, &mut buf)
                    .into_iter()
                    .fold(f64::NEG_INFINITY, f64::max);
                grid.push((w, ll + prior));
            }
        }
    }
    let top = grid.iter().map(|g| g.1).fold(f64::NEG_INFINITY, f64::max);
    let total: f64 = grid.iter().map(|(_, l)| (l - top).exp()).sum();
    let mut best = [0.0; 4];
    for (w, l) in &grid {
        let p = (l - top).exp() / total;
        for k in 0..4 {
            best[k] += p * w[k];
        }
    }
    let near: f64 = grid
        .iter()
        .filter(|(w, _)| (0..4).map(|k| (w[k] - best[k]).abs()).sum::<f64>() <= 0.2 + 1e-9)
        .map(|(_, l)| (l - top).exp())
        .sum();
    Some(Inferred {
        weights: Weights::new(best).ok()?,
        confidence: (near / total).clamp(0.0, 1.0),
        choices,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_temperature_is_a_power_of_the_warmest() {
        for (tau, p) in TAUS.iter().zip(POWERS) {
            assert!((TAUS[3] / tau - f64::from(p)).abs() < 1e-9, "{tau} {p}");
        }
    }

    fn kitchen() -> Scene {
        crate::scene::loaded_reference("kitchen")
    }

    #[test]
    fn one_choice_leaves_the_weights_near_balanced() {
        // One ambiguous choice barely moves the posterior: its mean stays near balanced,
        // where a maximum would sit at a corner of the simplex.
        let scene = kitchen();
        let demo = Demonstration::parse(
            r#"{"placements": [{"object": "bananas", "receptacle": "drawers"}]}"#,
            &scene,
            "t",
        )
        .expect("parses");
        let got = infer(&scene, &demo).expect("a choice");
        let w = got.weights.as_array();
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-9);
        assert!(w.iter().all(|x| (x - 0.25).abs() < 0.15), "{w:?}");
        assert!((0.0..=1.0).contains(&got.confidence));
        assert_eq!(got.choices, 1);
    }

    #[test]
    fn no_placement_infers_nothing() {
        let scene = kitchen();
        let demo = Demonstration::parse(r#"{"placements": []}"#, &scene, "t").expect("parses");
        assert!(infer(&scene, &demo).is_none());
    }
}
