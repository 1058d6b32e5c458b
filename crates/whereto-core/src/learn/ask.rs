//! What to show next: the objects whose place the learned priors are least sure of,
//! each weighted by how much of the rest of the room it is like — density-weighted
//! uncertainty sampling (Settles & Craven, "An analysis of active learning strategies
//! for sequence labeling tasks", 2008). An object the priors cannot place but that is
//! like nothing else teaches whereto about itself only; one that is like half the room
//! teaches it about half the room.
//!
//! For an object not shown yet, among the receptacles it fits:
//! - **margin** = c(best) − c(runner-up) of its commonsense score (after learning, when
//!   there are demonstrations: the score the planner uses), 1 when only one receptacle
//!   fits;
//! - **reach** = its mean likeness ([`Similarity::likeness`], below 0 read as 0) to the
//!   other objects not shown yet, 1 when there is no similarity table;
//! - **value** = (1 − margin) · reach.
//!
//! Measured on the development set (`docs/learning.md`): the least sure object first
//! (without the reach) does worse than showing objects at random on the personal
//! arrangements; weighted by its reach it does better on both the personas and the
//! sorting rooms.

use super::Similarity;
use crate::scene::Scene;

/// An object worth showing, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Question {
    pub object: usize,
    /// The receptacle the priors favour for it.
    pub best: usize,
    /// The one they favour next (`None`: it fits only one).
    pub runner_up: Option<usize>,
    /// Every receptacle the priors score as high as `best` (itself first, then in scene
    /// order): a toss-up between three shelves is not one between two.
    pub level: Vec<usize>,
    /// How far the priors prefer `best` to `runner_up`, in [0, 1].
    pub margin: f64,
    /// How like the other objects not shown yet it is, on average, in [0, 1].
    pub reach: f64,
    /// (1 − margin) · reach: what showing it should teach.
    pub value: f64,
}

/// The objects not `shown` (indexed by object; a shorter slice counts the rest as not
/// shown) that fit somewhere, most worth showing first (ties: scene order).
pub fn questions(scene: &Scene, shown: &[bool], similarity: Option<&Similarity>) -> Vec<Question> {
    let n = scene.n_objects();
    let is_shown = |o: usize| shown.get(o).copied().unwrap_or(false);
    let open: Vec<usize> = (0..n).filter(|&o| !is_shown(o)).collect();
    let mut out: Vec<Question> = open
        .iter()
        .filter_map(|&o| {
            let mut ranked: Vec<(usize, f64)> = (0..scene.n_receptacles())
                .filter(|&r| scene.fits_in(o, r))
                .map(|r| (r, finite01(scene.commonsense_score(o, r))))
                .collect();
            ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            let &(best, top) = ranked.first()?;
            let runner_up = ranked.get(1).copied();
            let level = ranked
                .iter()
                .take_while(|(_, c)| top - c <= LEVEL)
                .map(|(r, _)| *r)
                .collect();
            let margin = runner_up.map_or(1.0, |(_, next)| (top - next).clamp(0.0, 1.0));
            let reach = match similarity {
                Some(sim) => {
                    let others: Vec<f64> = open
                        .iter()
                        .filter(|&&j| j != o)
                        .map(|&j| finite01(sim.likeness(o, j)))
                        .collect();
                    if others.is_empty() {
                        0.0
                    } else {
                        others.iter().sum::<f64>() / others.len() as f64
                    }
                }
                None => 1.0,
            };
            Some(Question {
                object: o,
                best,
                runner_up: runner_up.map(|(r, _)| r),
                level,
                margin,
                reach,
                value: (1.0 - margin) * reach,
            })
        })
        .collect();
    out.sort_by(|a, b| b.value.total_cmp(&a.value).then(a.object.cmp(&b.object)));
    out
}

/// Scores this close to the best count as level with it.
const LEVEL: f64 = 1e-9;

/// `x` in [0, 1] (0 when it is not a number).
fn finite01(x: f64) -> f64 {
    if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kitchen, every object sure of its first fitting receptacle but for the
    /// `(object, c(first), c(second))` given, over the first two receptacles it fits.
    fn kitchen(rows: &[(usize, f64, f64)]) -> (Scene, Vec<[usize; 2]>) {
        let mut scene = crate::scene::loaded_reference("kitchen");
        let fitting: Vec<[usize; 2]> = (0..scene.n_objects())
            .map(|o| {
                let f: Vec<usize> = (0..scene.n_receptacles())
                    .filter(|&r| scene.fits_in(o, r))
                    .collect();
                assert!(f.len() >= 2, "object {o} fits two receptacles");
                [f[0], f[1]]
            })
            .collect();
        for (o, &[first, second]) in fitting.iter().enumerate() {
            let (a, b) = rows
                .iter()
                .find(|r| r.0 == o)
                .map_or((1.0, 0.0), |r| (r.1, r.2));
            for r in 0..scene.n_receptacles() {
                scene.set_commonsense(o, r, 0.0);
            }
            scene.set_commonsense(o, first, a);
            scene.set_commonsense(o, second, b);
        }
        (scene, fitting)
    }

    /// Cosines: 1 on the diagonal, the `pairs` given, 0 elsewhere.
    fn table(n: usize, pairs: &[(usize, usize, f32)]) -> Similarity {
        let mut t = vec![vec![0.0f32; n]; n];
        for (i, row) in t.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        for &(a, b, c) in pairs {
            t[a][b] = c;
            t[b][a] = c;
        }
        Similarity::new(t.clone(), t).expect("square")
    }

    #[test]
    fn the_least_sure_object_that_is_like_the_rest_comes_first() {
        // Object 0 is a toss-up but like nothing; object 1 nearly one, and like objects
        // 2 and 3, which are sure.
        let (scene, fitting) = kitchen(&[(0, 0.5, 0.5), (1, 0.55, 0.45)]);
        let n = scene.n_objects();
        let sim = table(n, &[(1, 2, 0.9), (1, 3, 0.9)]);
        let q = questions(&scene, &[], Some(&sim));
        assert_eq!(q.len(), n);
        assert_eq!(q[0].object, 1, "{q:?}");
        let first = &q[0];
        assert_eq!(
            (first.best, first.runner_up),
            (fitting[1][0], Some(fitting[1][1]))
        );
        assert_eq!(first.level, vec![fitting[1][0]], "not level: {first:?}");
        assert_eq!(q[1].level, fitting[0].to_vec(), "a toss-up: {q:?}");
        assert!((first.margin - 0.1).abs() < 1e-9, "{first:?}");
        assert!(
            (first.reach - 1.8 / (n - 1) as f64).abs() < 1e-6,
            "{first:?}"
        );
        assert!(q[1].value < first.value && q[1].object == 0, "{q:?}");
        // The sure ones teach nothing, whatever they are like.
        assert!(
            q[2..].iter().all(|q| q.value == 0.0 && q.margin == 1.0),
            "{q:?}"
        );
        // Without a similarity table, the least sure object comes first.
        let bare = questions(&scene, &[], None);
        assert_eq!(bare[0].object, 0, "{bare:?}");
        assert_eq!(bare[0].reach, 1.0);
    }

    #[test]
    fn shown_objects_are_not_asked_and_the_rest_reach_only_the_unshown() {
        let (scene, _) = kitchen(&[(0, 0.5, 0.5), (1, 0.5, 0.5)]);
        let n = scene.n_objects();
        let sim = table(n, &[(0, 1, 0.9), (0, 2, 0.6)]);
        let mut shown = vec![false; n];
        shown[2] = true;
        let q = questions(&scene, &shown, Some(&sim));
        assert_eq!(q.len(), n - 1);
        assert!(q.iter().all(|q| q.object != 2));
        // Object 2 is shown: object 0 reaches object 1 only.
        assert_eq!(q[0].object, 0, "{q:?}");
        assert!((q[0].reach - 0.9 / (n - 2) as f64).abs() < 1e-6, "{q:?}");
        // Everything shown: nothing to ask.
        assert!(questions(&scene, &vec![true; n], Some(&sim)).is_empty());
    }

    #[test]
    fn scores_that_are_not_numbers_do_not_break_the_order() {
        let (mut scene, fitting) = kitchen(&[(0, 0.5, 0.5)]);
        scene.set_commonsense(0, fitting[0][0], f64::NAN);
        let q = questions(&scene, &[], None);
        assert_eq!(q.len(), scene.n_objects());
        assert!(
            q.iter()
                .all(|q| q.value.is_finite() && (0.0..=1.0).contains(&q.margin))
        );
    }
}
