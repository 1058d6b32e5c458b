//! Personal priors from a demonstration, following the paper's Task-1 estimation
//! ("spatial priors, receptacle accessibility scores, usage frequencies, and object
//! correlations were estimated from Task 1 placements", §4.3), blended with the
//! population's priors by shrinkage — the more the person has shown, the more personal
//! the prior:
//!
//! - **v\*** of a shown object: where it was put (the given position, else the middle of
//!   the receptacle's slots that fit it), `v* = (n·v_shown + κ_v·v_population) / (n + κ_v)`
//!   with n the number of demonstrations that put it in that receptacle (a later one
//!   that put it elsewhere replaces them) and κ_v = 0.5, when the population's spot is
//!   in that receptacle; otherwise (or with no population prior) the shown one.
//! - **commonsense c** of a shown object: where the person put it is, for them, where it
//!   belongs, `c' = (n·[r = shown] + κ_c·c) / (n + κ_c)` with κ_c = 0.5 (the reason: "this
//!   is where you put it"), so that what was shown is planned there.
//! - **σ** of two shown objects: co-location (the same receptacle: 1, the same surface
//!   within 0.6 m: 1, the same receptacle elsewhere: 0.7; apart: no evidence),
//!   `σ = (m·σ_shown + κ_σ·σ_population) / (m + κ_σ)` with κ_σ = 0.5.
//! - **σ** of an object not shown and a shown one: from the similarity of their
//!   descriptions ([`crate::scene::names_derived::sigma_from_cosine`]): the larger of that
//!   and the population's σ (a population repulsion, σ < 0, is kept).
//! - **α** of a receptacle and **usage** of a shown object, together ([`super::reach`]):
//!   where the person put the things they use most, and how often the things they put
//!   somewhere handy or out of reach seem to be used — f2's two priors, each shrunk
//!   toward the population's (κ_α = κ_u = 2); a usage the person stated is kept.
//!
//! Reasons travel with the learned values (an affinity's reason, an object's spatial
//! anchor), so explanations cite the demonstration when it decided.

use super::demo::Demonstration;
use super::demo::you_put;
use super::generalise::receptacle_point;
use super::similarity::Similarity;
use crate::explain::is_plural;
use crate::scene::names_derived::sigma_from_cosine;
use crate::scene::{Affinity, Scene};
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// Shrinkage strengths (the population prior counts as this many demonstrations).
pub const KAPPA_SPATIAL: f64 = 0.5;
pub const KAPPA_AFFINITY: f64 = 0.5;
pub use super::reach::{KAPPA_ACCESSIBILITY, KAPPA_USAGE};
/// A blended v* this close to where the person put the object is that spot (explanations
/// print distances to a tenth of a metre).
pub const SAME_SPOT: f64 = 0.05;
/// Two shown objects this close on one surface count as together.
pub const TOGETHER_DISTANCE: f64 = 0.6;
/// An unshown object gets σ with at most this many shown objects, the most similar.
pub const MAX_SIMILAR_PARTNERS: usize = 8;

/// What was learned, for reports and explanations.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Learned {
    /// The receptacle each object was shown in (`None`: not shown).
    pub shown: Vec<Option<usize>>,
    /// Where the demonstrations came from.
    pub sources: String,
    /// One line per kind of learned value.
    pub provenance: Vec<String>,
    /// What the coloured examples said about sorting by colour, when they could say
    /// anything ([`super::colour::ColourRule::learn`]).
    pub colour: Option<super::colour::ColourRule>,
}

impl Learned {
    pub fn objects_shown(&self) -> usize {
        self.shown.iter().flatten().count()
    }
}

/// The scene with the person's priors learned from `demos` (in order; later ones win per
/// object, and every one that put it where the winner did counts as evidence), and what
/// was learned.
pub fn personalize(
    base: &Scene,
    demos: &[Demonstration],
    similarity: Option<&Similarity>,
) -> (Scene, Learned) {
    personalize_with(base, demos, similarity, &BTreeMap::new())
}

/// [`personalize`], with `stated[i]` the usage (uses a week) the person stated for object
/// i, which a placement does not overrule (the usage of `base` stays the room's: the
/// person's facts are applied on top of the learned scene, as before).
pub fn personalize_with(
    base: &Scene,
    demos: &[Demonstration],
    similarity: Option<&Similarity>,
    stated: &BTreeMap<usize, f64>,
) -> (Scene, Learned) {
    let n = base.n_objects();
    let merged = Demonstration::merge(demos);
    let shown = merged.receptacle_of(n);
    // Which shown objects the person said go there rather than put there.
    let mut said = vec![false; n];
    for p in merged.placements.iter().filter(|p| p.object < n) {
        said[p.object] = p.said;
    }
    // How many demonstrations put each object where the last one that placed it did: a
    // later placement elsewhere replaces an earlier one (the thing was moved), so the
    // earlier is no evidence for where it is now.
    let mut times = vec![0usize; n];
    for d in demos {
        for p in &d.placements {
            if p.object < n && shown[p.object] == Some(p.receptacle) {
                times[p.object] += 1;
            }
        }
    }
    let mut scene = base.clone();
    let mut provenance = Vec::new();
    let mut unfit = Vec::new();

    // v*: where each shown object was put.
    let mut points: Vec<Option<Vector3<f64>>> = vec![None; n];
    for p in &merged.placements {
        let point = p
            .position
            .or_else(|| receptacle_point(base, p.object, p.receptacle));
        let Some(point) = point else {
            unfit.push(base.objects[p.object].name.clone());
            continue;
        };
        points[p.object] = Some(point);
        let k = times[p.object] as f64;
        let o = &mut scene.objects[p.object];
        // Shrunk toward the population's spot only within the receptacle it was put in:
        // which receptacle is f4's question (its commonsense, shrunk above), and a blend
        // of spots in two receptacles is a point in neither.
        let v = match base.objects[p.object].spatial_prior {
            Some(pop)
                if base.receptacle_nearest(pop, 0..base.slots.len()) == Some(p.receptacle) =>
            {
                (point * k + pop * KAPPA_SPATIAL) / (k + KAPPA_SPATIAL)
            }
            Some(_) | None => point,
        };
        o.spatial_prior = Some(v);
        let (it, its) = pronouns(&base.objects[p.object]);
        let put = you_put(p.said, it, is_plural(&base.objects[p.object]));
        // Explanations measure from v*: call it where the person put the thing only
        // when it is (to the centimetres shown), else say what the blend is.
        o.spatial_anchor = Some(if (v - point).norm() < SAME_SPOT {
            format!("spot where {put}")
        } else {
            format!("spot between where {put} and {its} usual one")
        });
    }
    if !unfit.is_empty() {
        provenance.push(format!(
            "ignored for v*: {} (shown where {} not fit)",
            unfit.join(", "),
            if unfit.len() == 1 {
                "it does"
            } else {
                "they do"
            }
        ));
    }
    provenance.push(format!(
        "v*: where {} shown object(s) were put, shrunk to the population prior with kappa {KAPPA_SPATIAL}",
        points.iter().flatten().count()
    ));

    // f4 of the shown objects: where the person put a thing is, for them, where it
    // belongs, shrunk toward the room's score as every prior is:
    // c' = (n·[r = shown] + κ_c·c) / (n + κ_c).
    let kappa_c = super::generalise::KAPPA_COMMONSENSE;
    for p in &merged.placements {
        let k = times[p.object].max(1) as f64;
        for r in 0..base.n_receptacles() {
            let mine = if r == p.receptacle { 1.0 } else { 0.0 };
            let c = base.commonsense_score(p.object, r);
            scene.set_commonsense(p.object, r, (k * mine + kappa_c * c) / (k + kappa_c));
        }
        let (it, _) = pronouns(&base.objects[p.object]);
        let put = you_put(p.said, it, is_plural(&base.objects[p.object]));
        scene
            .commonsense_notes
            .insert((p.object, p.receptacle), format!("this is where {put}"));
        scene.commonsense_learned.insert(p.object);
    }
    provenance.push(format!(
        "commonsense of {} shown object(s): shrunk toward where each was put, kappa {kappa_c}",
        merged.placements.len()
    ));

    // σ: co-location of shown pairs, similarity of unshown to shown.
    let mut sigma: BTreeMap<(usize, usize), f64> =
        base.affinity.pairs().map(|(i, j, s)| ((i, j), s)).collect();
    let mut reasons = base.affinity_reasons.clone();
    let shown_ids: Vec<usize> = (0..n).filter(|&i| shown[i].is_some()).collect();
    for (a, &i) in shown_ids.iter().enumerate() {
        for &j in &shown_ids[a + 1..] {
            let (ri, rj) = (shown[i], shown[j]);
            let together = match (points[i], points[j]) {
                _ if ri != rj => None,
                (Some(pi), Some(pj)) if (pi - pj).norm() <= TOGETHER_DISTANCE => Some(1.0),
                _ => Some(0.7),
            };
            let Some(s_shown) = together else {
                continue;
            };
            let m = times[i].min(times[j]).max(1) as f64;
            let pop = sigma.get(&(i, j)).copied().unwrap_or(0.0);
            let s = (m * s_shown + KAPPA_AFFINITY * pop) / (m + KAPPA_AFFINITY);
            sigma.insert((i, j), s);
            let together = if said[i] || said[j] {
                "you keep them together"
            } else {
                "you put them together"
            };
            reasons.insert((i, j), together.into());
        }
    }
    let mut similar = 0;
    if let Some(sim) = similarity {
        for i in (0..n).filter(|&i| shown[i].is_none()) {
            // Its nearest shown objects only: a whole home of like names would otherwise
            // tie every unshown object to hundreds of shown ones.
            let mut near: Vec<(usize, f64)> = shown_ids
                .iter()
                .map(|&j| {
                    let (full, heads) = sim.get(i, j);
                    (j, sigma_from_cosine(full, heads))
                })
                .filter(|&(_, s)| s > 0.0)
                .collect();
            near.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            near.truncate(MAX_SIMILAR_PARTNERS);
            for (j, s) in near {
                let key = (i.min(j), i.max(j));
                let pop = sigma.get(&key).copied().unwrap_or(0.0);
                if pop >= 0.0 && s > pop {
                    sigma.insert(key, s);
                    reasons.insert(key, super::generalise::like(base, Some(sim), i, j, said[j]));
                    similar += 1;
                }
            }
        }
    }
    let pairs: Vec<(usize, usize, f64)> = sigma
        .into_iter()
        .filter(|(_, s)| *s != 0.0)
        .map(|((i, j), s)| (i, j, s))
        .collect();
    scene.affinity = Affinity::from_pairs(n, &pairs);
    scene.affinity_reasons = reasons;
    provenance.push(format!(
        "sigma: co-location of the shown objects (together 1, same receptacle 0.7), kappa {KAPPA_AFFINITY}; {similar} pair(s) of an unshown object and a similar shown one raised above the room's own sigma (similarity of their descriptions; the {MAX_SIMILAR_PARTNERS} most similar per object at most)"
    ));

    // f1 and f4 of the objects not shown, conditioned on the similar shown ones.
    let (changed, colour) =
        super::generalise::condition_unshown(&mut scene, base, &shown, &said, &points, similarity);
    provenance.push(format!(
        "commonsense of {changed} object(s) not shown: blended toward where the shown objects most like them went (likeness read against the room's, the receptacles as prototypes, analogies), kappa {}; v* moved to the spot of the shown object that speaks for the best receptacle",
        super::generalise::KAPPA_COMMONSENSE
    ));
    if let Some(rule) = &colour {
        provenance.push(rule.describe());
    }

    // α and usage (f2's priors): where the most-used things went, and how often the
    // things put somewhere handy or out of reach seem to be used.
    let mut stated_usage = stated.clone();
    for &i in &base.usage_stated {
        stated_usage.entry(i).or_insert(base.objects[i].usage);
    }
    let reach = super::reach::learn_reach(base, &shown, &stated_usage);
    for &(r, alpha) in &reach.accessibility {
        scene.receptacles[r].accessibility = alpha;
    }
    for &(i, u) in &reach.usage {
        // `u` is finite and >= 0 (a convex blend of valid values), so this cannot fail.
        if scene.set_usage(i, u).is_ok() {
            scene.usage_learned.insert(i);
        }
    }
    provenance.extend(reach.provenance);
    (
        scene,
        Learned {
            shown,
            sources: merged.source,
            provenance,
            colour,
        },
    )
}

/// "it"/"its", or "them"/"their" for a plural object, for the reasons written here.
fn pronouns(o: &crate::scene::Object) -> (&'static str, &'static str) {
    if crate::explain::is_plural(o) {
        ("them", "their")
    } else {
        ("it", "its")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{from_scene_file, synthetic::synthetic};

    #[test]
    fn the_spot_where_you_put_it_is_named_so_only_when_v_star_is_that_spot() {
        let base = crate::scene::loaded_reference("kitchen");
        let kettle = base.object_index("electric_kettle").expect("kettle");
        let cutlery = base.object_index("cutlery").expect("cutlery");
        let drawers = base.receptacle_index("drawers").expect("drawers");
        let low = base.receptacle_index("lower_cabinet").expect("low");
        let demo = |room: &Scene, point: Vector3<f64>| {
            let text = format!(
                r#"{{"placements": [
                    {{"object": "cutlery", "receptacle": "drawers", "position": [{}, {}, {}]}},
                    {{"object": "electric_kettle", "receptacle": "lower_cabinet"}}]}}"#,
                point.x, point.y, point.z
            );
            Demonstration::parse(&text, room, "t").expect("parses")
        };
        let anchor = |s: &Scene, i: usize| s.objects[i].spatial_anchor.clone().unwrap_or_default();
        // The cutlery shown at a point of the drawers where most people use it too: v* is
        // that point. The kettle in the low cabinet, where most people use it on the
        // countertop: v* is where it was put, not a point between the two receptacles.
        let point = receptacle_point(&base, cutlery, drawers).expect("fits");
        let mut room = base.clone();
        room.objects[cutlery].spatial_prior = Some(point);
        let (scene, _) = personalize(&room, &[demo(&room, point)], None);
        assert_eq!(anchor(&scene, cutlery), "spot where you put it");
        assert_eq!(anchor(&scene, kettle), "spot where you put it");
        let shown = receptacle_point(&room, kettle, low).expect("fits");
        let v = scene.objects[kettle].spatial_prior.expect("a v*");
        assert!((v - shown).norm() < 1e-9, "{v:?} vs {shown:?}");
        // Where most people use the cutlery is at the far end of the same drawers: within
        // one receptacle, v* is shrunk toward it, and says so.
        let far = room
            .slots
            .iter()
            .filter(|s| s.receptacle == drawers)
            .map(|s| s.position)
            .max_by(|a, b| (a - point).norm().total_cmp(&(b - point).norm()))
            .expect("slots");
        assert!((far - point).norm() > 3.0 * SAME_SPOT);
        room.objects[cutlery].spatial_prior = Some(far);
        let (scene, _) = personalize(&room, &[demo(&room, point)], None);
        assert_eq!(
            anchor(&scene, cutlery),
            "spot between where you put it and its usual one"
        );
        let v = scene.objects[cutlery].spatial_prior.expect("a v*");
        assert!((v - point).norm() >= SAME_SPOT);
    }

    #[test]
    fn a_demonstration_that_moved_a_thing_is_no_evidence_for_where_it_was() {
        let base = crate::scene::loaded_reference("kitchen");
        let kettle = base.object_index("electric_kettle").expect("kettle");
        let counter = base.receptacle_index("countertop").expect("countertop");
        let demo = |r: &str| {
            let text = format!(
                r#"{{"placements": [{{"object": "electric_kettle", "receptacle": "{r}"}}]}}"#
            );
            Demonstration::parse(&text, &base, "t").expect("parses")
        };
        let c = base.commonsense_score(kettle, counter);
        let k = super::super::generalise::KAPPA_COMMONSENSE;
        let learned = |demos: &[Demonstration]| {
            personalize(&base, demos, None)
                .0
                .commonsense_score(kettle, counter)
        };
        // Shown in the low cabinet, then on the countertop: the later wins, as one
        // demonstration of where it is now, not two.
        let moved = learned(&[demo("lower_cabinet"), demo("countertop")]);
        assert!((moved - (1.0 + k * c) / (1.0 + k)).abs() < 1e-9, "{moved}");
        assert_eq!(moved, learned(&[demo("countertop")]));
        // Shown on the countertop twice: two demonstrations of it.
        let twice = learned(&[demo("countertop"), demo("countertop")]);
        assert!((twice - (2.0 + k * c) / (2.0 + k)).abs() < 1e-9, "{twice}");
    }

    #[test]
    fn an_unshown_object_is_tied_to_its_nearest_shown_objects_only() {
        // 20 of 30 objects shown, every pair of names alike: each unshown object gets σ
        // with at most MAX_SIMILAR_PARTNERS shown ones, the most similar.
        let base = from_scene_file(synthetic(30, 6, 1), "t").expect("a synthetic scene");
        let n = base.n_objects();
        let placements: Vec<String> = (0..20)
            .filter_map(|o| {
                let r = (0..base.n_receptacles()).find(|&r| base.fits_in(o, r))?;
                Some(format!(
                    r#"{{"object": "{}", "receptacle": "{}"}}"#,
                    base.objects[o].id, base.receptacles[r].id
                ))
            })
            .collect();
        let text = format!(r#"{{"placements": [{}]}}"#, placements.join(","));
        let demo = Demonstration::parse(&text, &base, "t").expect("parses");
        let cos: Vec<Vec<f32>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        if i == j {
                            1.0
                        } else {
                            0.7 + 0.01 * (j % 7) as f32
                        }
                    })
                    .collect()
            })
            .collect();
        let sim = Similarity::new(cos.clone(), cos).expect("square");
        let (scene, learned) = personalize(&base, &[demo], Some(&sim));
        let shown = &learned.shown;
        assert!(learned.objects_shown() > MAX_SIMILAR_PARTNERS);
        for i in (0..n).filter(|&i| shown[i].is_none()) {
            let like: Vec<usize> = (0..n)
                .filter(|&j| shown[j].is_some())
                .filter(|&j| {
                    scene
                        .affinity_reasons
                        .get(&(i.min(j), i.max(j)))
                        .is_some_and(|r| r.starts_with("like the"))
                })
                .collect();
            assert!(like.len() <= MAX_SIMILAR_PARTNERS, "object {i}: {like:?}");
            assert!(!like.is_empty(), "object {i} has similar shown objects");
            // The most similar shown objects (j % 7 == 6) come first.
            assert!(like.iter().any(|&j| j % 7 == 6), "object {i}: {like:?}");
        }
    }
}
