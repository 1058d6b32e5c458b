//! What the objects the person has not shown learn from the ones they have, per object:
//! the priors of f1 and f4 conditioned on the demonstration, as the paper's commonsense
//! score is conditioned on the arrangement state and as TidyBot conditions its priors on
//! the person's examples (offline: by the similarity of the objects' descriptions and by
//! analogy, rather than by a summary an LLM wrote).
//!
//! For an object o not shown, two kinds of shown objects j are evidence:
//!
//! - **similar** ones: how alike the descriptions are (each cosine raised to the names'
//!   kinship in WordNet where that is higher, [`Similarity::with_wordnet`]), read
//!   against how alike o is to the room's objects on average: s(o, j) =
//!   [`evidence_of_likeness`]. Per receptacle r, S_r = the largest s(o, j) over the
//!   shown objects put in r, and m = max_r S_r; below [`MIN_EVIDENCE`] there is no
//!   similarity evidence. Only a shown object alike by σ ([`sigma_from_cosine`] ≥
//!   [`MIN_EVIDENCE`]) speaks for o as "like the …".
//! - **analogous** ones: a(o, j) = Σ_r p_o(r)·p_j(r), the chance that the population
//!   would put o and j in the same receptacle, with p the [`choice_profiles`] (a softmax
//!   of f1 + f2 + f4 under balanced weights), counted above chance: (a − 1/M)/(1 − 1/M),
//!   so that a room the population knows nothing about lends no analogies. T_r = the share of the analogy mass
//!   A = Σ_j a(o, j) that the person put in r. This is what carries a person's style:
//!   "what most people keep on the countertop, this person puts in a cupboard".
//!
//! - the person's **receptacles as prototypes**, when the shell gives the receptacles'
//!   name cosines: receptacle r is the sum of its name's embedding and those of the
//!   shown objects put in it; Q_r = a softmax over r of cos(o, prototype_r) at
//!   temperature 0.005 (a centroid is steadier than the single nearest example, and the
//!   name keeps "boots" off the sock drawer although boots are nearer socks than
//!   trainers). The cosines are the embeddings' own, or with the room's mean vector
//!   taken out where the person's examples show that they sort by kind
//!   ([`super::prototypes`]).
//!
//! - when the person's examples show that they sort by **colour** ([`ColourRule`]: how
//!   light or dark things are, or their colour, explains the examples better than what
//!   they are), the colour expert's P_colour is mixed into P_r below with weight π, the
//!   rule's posterior, and π joins the evidence e.
//!
//! The experts multiply, each with a floor so that none vetoes alone:
//! `P_r ∝ (c(o, r) + 0.05) · (0.1 + Q_r)^[m ≥ MIN] · (0.2 + T_r)^(κ_a·min(A, 1))` (without
//! receptacle cosines, `0.1 + S_r` stands for `0.1 + Q_r`), with κ_a = [`KAPPA_ANALOGY`]. The commonsense score becomes
//! `c'(o, r) = (1 − λ)·c(o, r) + λ·P_r / max P`, with λ = e / (e + κ_c), e = m + κ_a·min(A, 1)
//! and κ_c = [`KAPPA_COMMONSENSE`]: the more evidence, the more personal.
//!
//! **v\*** (f1) moves to where the shown object that speaks for the best receptacle r̂
//! was put (the most similar one there, else the most analogous one), so f1 and f4 agree.
//! Each changed value carries its reason ("like the bananas, which you put there"), so
//! explanations cite the demonstration.
//!
//! Measured on the development set (`tests/learning_dev.rs`), not tuned to any held-out
//! set; the constants are round numbers, chosen once.

use super::demo::{which_you_put_there, you_put};
use crate::constructs::habitual_term;
use crate::explain::is_plural;
use crate::scene::Scene;
use crate::scene::names_derived::sigma_from_cosine;
use nalgebra::Vector3;

use super::colour::ColourRule;
use super::prototypes::{FLOOR_PROTOTYPE, Prototypes};
use super::similarity::Similarity;

/// Shrinkage of the commonsense score and of v* toward the similar shown objects.
pub const KAPPA_COMMONSENSE: f64 = 0.5;
/// Weaker similarity evidence than this is none ([`evidence_of_likeness`]), and a
/// weaker σ does not make two objects alike enough to say so.
pub const MIN_EVIDENCE: f64 = 0.1;
/// The weight of the analogy evidence (where the person put the shown objects the
/// population would put where it puts this one), at full analogy mass.
pub const KAPPA_ANALOGY: f64 = 1.0;
/// Floors of the experts (see [`condition_unshown`]).
pub const FLOOR_COMMONSENSE: f64 = 0.05;
pub const FLOOR_SIMILAR: f64 = 0.1;
pub const FLOOR_ANALOGY: f64 = 0.2;
/// Temperature of the population's choice profiles (utilities f1 + f2 + f4 in [0, 3]).
pub const TEMPERATURE: f64 = 0.25;

/// The middle of the receptacle's slots that fit the object (`None`: it fits nowhere
/// there).
pub fn receptacle_point(scene: &Scene, object: usize, receptacle: usize) -> Option<Vector3<f64>> {
    let pts: Vec<&Vector3<f64>> = scene.fits[object]
        .iter()
        .filter(|&&s| scene.slots[s].receptacle == receptacle)
        .map(|&s| &scene.slots[s].position)
        .collect();
    if pts.is_empty() {
        return None;
    }
    Some(pts.iter().copied().sum::<Vector3<f64>>() / pts.len() as f64)
}

/// The population's choice profile of every object: a softmax over the receptacles of
/// its separable utility with balanced weights, f1 (at the receptacle's best slot) + f2 +
/// f4, at temperature [`TEMPERATURE`]; an object that fits nowhere in r has 0 there.
pub fn choice_profiles(base: &Scene) -> Vec<Vec<f64>> {
    let m_r = base.n_receptacles();
    let umax = base.usage_max();
    (0..base.n_objects())
        .map(|o| {
            let obj = &base.objects[o];
            let u: Vec<Option<f64>> = (0..m_r)
                .map(|r| {
                    let f1 = base.fits[o]
                        .iter()
                        .filter(|&&s| base.slots[s].receptacle == r)
                        .map(|&s| obj.spatial_term(&base.slots[s].position))
                        .fold(None, |acc: Option<f64>, x| {
                            Some(acc.map_or(x, |a| a.max(x)))
                        })?;
                    let f2 = if umax > 0.0 {
                        habitual_term(obj.usage, umax, base.receptacles[r].accessibility)
                    } else {
                        1.0
                    };
                    Some(f1 + f2 + base.commonsense_score(o, r))
                })
                .collect();
            let top = u
                .iter()
                .flatten()
                .cloned()
                .fold(f64::NEG_INFINITY, f64::max);
            let e: Vec<f64> = u
                .iter()
                .map(|x| x.map_or(0.0, |x| ((x - top) / TEMPERATURE).exp()))
                .collect();
            let z: f64 = e.iter().sum();
            e.iter()
                .map(|x| if z > 0.0 { x / z } else { 0.0 })
                .collect()
        })
        .collect()
}

/// How much a shown object's likeness `c` to o says about where o goes: how far it
/// stands above o's `typical` likeness to the room's objects, on
/// [`sigma_from_cosine`]'s scale (0.40 of likeness from nothing to all), in [0, 1].
/// Read against the room rather than against a fixed cosine, because MiniLM's cosines
/// of short names are low throughout: quinoa is at 0.36 to the pasta and 0.24 to the
/// crisps, which is as plain a sign as the examples give, and below σ's 0.35 that counted
/// as nothing.
pub fn evidence_of_likeness(c: f64, typical: f64) -> f64 {
    crate::scene::names_derived::likeness_above(c, typical)
}

/// "like the frying pan, which you put there" (`said`: "which you said goes there"), and
/// what kind of thing the two both are when WordNet's kinship is what made them alike
/// (": both are kinds of pan").
pub fn like(
    base: &Scene,
    similarity: Option<&Similarity>,
    o: usize,
    j: usize,
    said: bool,
) -> String {
    let name = &base.objects[j].name;
    let which = which_you_put_there(said, is_plural(&base.objects[j]));
    match similarity.and_then(|s| s.kind_shared(o, j)) {
        Some(kind) => format!("like the {name}, {which}: both are kinds of {kind}"),
        None => format!("like the {name}, {which}"),
    }
}

/// How an analogy's reason puts `a`, the chance that the population would keep the two
/// objects in one receptacle (their choice profiles' overlap): "most people" from one
/// half, "many" from a quarter, else "some". When those profiles rest on the names alone
/// (a names-only room without votes), that is what it says: "go together" from one half,
/// else "may go together".
pub fn analogy_reason(a: f64, by_names: bool) -> &'static str {
    match (by_names, a) {
        (true, a) if a >= 0.5 => "going by the names, the two go together",
        (true, _) => "going by the names, the two may go together",
        (false, a) if a >= 0.5 => "most people keep the two together",
        (false, a) if a >= 0.25 => "many people keep the two together",
        (false, _) => "some people keep the two together",
    }
}

/// Condition the f1 and f4 priors of the objects not shown (`shown[o] == None`) on the
/// shown ones; `points[j]`: where shown object j was put; `said[j]`: the person said it
/// goes there rather than putting it there (for the explanations' words). Returns how
/// many objects changed, and the colour rule when the examples had one to weigh.
pub fn condition_unshown(
    scene: &mut Scene,
    base: &Scene,
    shown: &[Option<usize>],
    said: &[bool],
    points: &[Option<Vector3<f64>>],
    similarity: Option<&Similarity>,
) -> (usize, Option<ColourRule>) {
    let n = base.n_objects();
    let m_r = base.n_receptacles();
    let profiles = choice_profiles(base);
    let prototypes = similarity.and_then(|sim| Prototypes::new(sim, shown, m_r));
    let names: Vec<&str> = base.objects.iter().map(|x| x.name.as_str()).collect();
    let receptacles: Vec<&str> = base.receptacles.iter().map(|r| r.name.as_str()).collect();
    let by_colour = ColourRule::learn(&names, &receptacles, shown, m_r, similarity);
    let told = |j: usize| said.get(j).copied().unwrap_or(false);
    let named_put = |j: usize| {
        let name = format!("the {}", base.objects[j].name);
        you_put(told(j), &name, is_plural(&base.objects[j]))
    };
    let mut changed = 0;
    for o in (0..n).filter(|&o| shown[o].is_none()) {
        // Per receptacle: the evidence of the likest shown object put there (S_r, read
        // against o's typical likeness); the most similar one by σ, which alone may speak
        // for o ("like the …": a claim that the two are alike); and the analogy mass of
        // the shown objects put there (A_r: how much each would share o's place in the
        // population's eyes), with the best analogy there and its chance a.
        let mut best: Vec<f64> = vec![0.0; m_r];
        let mut alike: Vec<(f64, Option<usize>)> = vec![(0.0, None); m_r];
        let mut analog: Vec<(f64, Option<usize>, f64)> = vec![(0.0, None, 0.0); m_r];
        let typical = similarity.map_or(0.0, |sim| sim.typical(o));
        for (j, r) in shown.iter().enumerate() {
            let Some(r) = *r else { continue };
            if let Some(sim) = similarity {
                best[r] = best[r].max(evidence_of_likeness(sim.likeness(o, j), typical));
                let (full, heads) = sim.get(o, j);
                let s = sigma_from_cosine(full, heads);
                if s > alike[r].0 {
                    alike[r] = (s, Some(j));
                }
            }
            // Above chance only: with flat profiles (no population knowledge) a is 1/M.
            let chance = 1.0 / m_r as f64;
            let a: f64 = profiles[o]
                .iter()
                .zip(&profiles[j])
                .map(|(p, q)| p * q)
                .sum();
            let excess = if m_r > 1 {
                ((a - chance) / (1.0 - chance)).max(0.0)
            } else {
                0.0
            };
            analog[r].0 += excess;
            // Above chance, the larger a is the larger excess.
            if excess > 0.0 && a > analog[r].2 {
                analog[r].1 = Some(j);
                analog[r].2 = a;
            }
        }
        let m = best.iter().cloned().fold(0.0, f64::max);
        let s_evidence = if m >= MIN_EVIDENCE { 1.0 } else { 0.0 };
        let a_total: f64 = analog.iter().map(|a| a.0).sum();
        let colour = by_colour
            .as_ref()
            .and_then(|rule| Some((rule, rule.predict(names[o])?)));
        if s_evidence == 0.0 && a_total < MIN_EVIDENCE && colour.is_none() {
            continue;
        }
        // A product of experts: the population's score, the similar shown objects and the
        // analogous ones, each with a floor so that no one expert alone can veto.
        let a_strength = a_total.min(1.0);
        let similar: Vec<f64> = match (&prototypes, similarity) {
            (Some(p), Some(sim)) => p
                .predict(sim, o)
                .into_iter()
                .map(|x| FLOOR_PROTOTYPE + x)
                .collect(),
            _ => best.iter().map(|b| FLOOR_SIMILAR + b).collect(),
        };
        let post: Vec<f64> = (0..m_r)
            .map(|r| {
                let c = base.commonsense_score(o, r);
                let t = if a_total > 0.0 {
                    analog[r].0 / a_total
                } else {
                    0.0
                };
                (c + FLOOR_COMMONSENSE)
                    * similar[r].powf(s_evidence)
                    * (FLOOR_ANALOGY + t).powf(KAPPA_ANALOGY * a_strength)
            })
            .collect();
        let (post, colour_strength) = match &colour {
            Some((rule, (p, _))) => (rule.mix(&post, p), rule.strength()),
            None => (post, 0.0),
        };
        let top = post.iter().cloned().fold(0.0, f64::max);
        if top <= 0.0 {
            continue;
        }
        // Blend into the commonsense score by the strength of the evidence.
        let e = s_evidence * m + KAPPA_ANALOGY * a_strength + colour_strength;
        let lambda = e / (e + KAPPA_COMMONSENSE);
        let row: Vec<f64> = (0..m_r)
            .map(|r| {
                let c = base.commonsense_score(o, r);
                ((1.0 - lambda) * c + lambda * post[r] / top).clamp(0.0, 1.0)
            })
            .collect();
        let Some(r_hat) = (0..m_r).max_by(|&a, &b| row[a].total_cmp(&row[b])) else {
            continue;
        };
        changed += 1;
        for (r, &c) in row.iter().enumerate() {
            scene.set_commonsense(o, r, c);
            scene.commonsense_notes.remove(&(o, r));
        }
        scene.commonsense_learned.insert(o);
        // The shown object that speaks for r̂: the one nearest in colour when the person
        // sorts by colour and the colour points to r̂, else the most similar one, else the
        // best analogy.
        let (s_hat, j_sim) = alike[r_hat];
        let by_shade = colour
            .as_ref()
            .filter(|(rule, (p, _))| rule.strength() > 0.5 && p.iter().all(|&x| x <= p[r_hat]))
            .and_then(|(rule, (_, nearest))| Some((rule, nearest[r_hat]?)));
        let speaker = match (by_shade, j_sim.filter(|_| s_hat >= MIN_EVIDENCE)) {
            (Some((rule, j)), _) => Some((
                j,
                format!(
                    "like the {}, {}: you sort by {}",
                    base.objects[j].name,
                    which_you_put_there(told(j), is_plural(&base.objects[j])),
                    rule.sorted_by()
                ),
            )),
            (None, Some(j)) => Some((j, like(base, similarity, o, j, told(j)))),
            (None, None) => analog[r_hat].1.map(|j| {
                let a = analog[r_hat].2;
                let by_names = base.commonsense_from_names.contains(&(o, r_hat));
                (
                    j,
                    format!("where {}; {}", named_put(j), analogy_reason(a, by_names)),
                )
            }),
        };
        if let Some((j, reason)) = speaker {
            scene.commonsense_notes.insert((o, r_hat), reason);
            if let Some(v) = points[j] {
                let obj = &mut scene.objects[o];
                obj.spatial_prior = Some(v);
                obj.spatial_anchor = Some(format!("spot where {}", named_put(j)));
            }
        }
    }
    (changed, by_colour)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_analogy_says_how_many_people_keep_the_two_together() {
        assert_eq!(
            analogy_reason(0.5, false),
            "most people keep the two together"
        );
        assert_eq!(
            analogy_reason(0.38, false),
            "many people keep the two together"
        );
        assert_eq!(
            analogy_reason(0.13, false),
            "some people keep the two together"
        );
        assert_eq!(
            analogy_reason(0.9, true),
            "going by the names, the two go together"
        );
        assert_eq!(
            analogy_reason(0.3, true),
            "going by the names, the two may go together"
        );
    }
    use crate::learn::{Demonstration, personalize};

    fn kitchen() -> Scene {
        crate::scene::loaded_reference("kitchen")
    }

    /// A demonstration of the kitchen: the bananas in the drawers.
    fn bananas_in_the_drawers(base: &Scene) -> Demonstration {
        Demonstration::parse(
            r#"{"placements": [{"object": "bananas", "receptacle": "drawers"}]}"#,
            base,
            "t",
        )
        .expect("parses")
    }

    fn idx(scene: &Scene, id: &str) -> (usize, usize) {
        let o = scene.object_index(id);
        let r = scene.receptacles.iter().position(|r| r.id == id);
        (o.unwrap_or(usize::MAX), r.unwrap_or(usize::MAX))
    }

    /// The kitchen's apples and bananas (objects) and its drawers (a receptacle).
    fn apples_bananas_drawers(base: &Scene) -> (usize, usize, usize) {
        let (apples, _) = idx(base, "apples");
        let (bananas, _) = idx(base, "bananas");
        let (_, drawers) = idx(base, "drawers");
        (apples, bananas, drawers)
    }

    /// A similarity in which only `a` and `b` are alike.
    fn only_alike(n: usize, a: usize, b: usize, cos: f32) -> Similarity {
        alike_among(n, a, b, cos, 0.0)
    }

    /// Every pair at `rest` but a and b, at `cos`.
    fn alike_among(n: usize, a: usize, b: usize, cos: f32, rest: f32) -> Similarity {
        let mut m = vec![vec![rest; n]; n];
        for (i, row) in m.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        m[a][b] = cos;
        m[b][a] = cos;
        Similarity::new(m.clone(), m).expect("square")
    }

    fn best(scene: &Scene, o: usize) -> usize {
        (0..scene.n_receptacles())
            .max_by(|&a, &b| {
                scene
                    .commonsense_score(o, a)
                    .total_cmp(&scene.commonsense_score(o, b))
            })
            .expect("receptacles")
    }

    #[test]
    fn an_unshown_object_follows_a_very_similar_shown_one() {
        let base = kitchen();
        let (apples, bananas, drawers) = apples_bananas_drawers(&base);
        let demo = bananas_in_the_drawers(&base);
        let sim = only_alike(base.n_objects(), apples, bananas, 0.95);
        let (scene, _) = personalize(&base, &[demo], Some(&sim));
        assert_ne!(
            best(&base, apples),
            drawers,
            "the population has apples elsewhere"
        );
        assert_eq!(best(&scene, apples), drawers);
        assert_eq!(
            scene
                .commonsense_notes
                .get(&(apples, drawers))
                .map(String::as_str),
            Some("like the bananas, which you put there")
        );
        let v = scene.objects[apples].spatial_prior.expect("a v*");
        let shown = scene.objects[bananas].spatial_prior.expect("a v*");
        assert!((v - receptacle_point(&base, bananas, drawers).expect("fits")).norm() < 1e-9);
        assert!((shown - v).norm() < 1.0, "near where the bananas went");
        assert!(
            (0..base.n_receptacles())
                .all(|r| (0.0..=1.0).contains(&scene.commonsense_score(apples, r)))
        );
    }

    #[test]
    fn a_low_likeness_counts_against_how_alike_the_room_is() {
        // Every pair at 0.15 but apples and bananas at 0.32: below σ's 0.35, so the two
        // are not alike enough to be called so, yet the bananas stand well above what
        // the apples are to anything else: evidence for where the apples go (MiniLM's
        // quinoa is at 0.36 to the pasta and 0.24 to the crisps).
        let base = kitchen();
        let (apples, bananas, drawers) = apples_bananas_drawers(&base);
        let n = base.n_objects();
        let room_at = |pair: f32| alike_among(n, apples, bananas, pair, 0.15);
        let sim = room_at(0.32);
        let typical = (0.15 * (n - 2) as f64 + 0.32) / (n - 1) as f64;
        assert!((sim.typical(apples) - typical).abs() < 1e-6);
        let demo = bananas_in_the_drawers(&base);
        let (scene, _) = personalize(&base, std::slice::from_ref(&demo), Some(&sim));
        // The analogy alone (the bananas no nearer than anything else) moves the
        // apples' score too; the likeness moves it further.
        let (by_analogy, _) = personalize(&base, &[demo], Some(&room_at(0.15)));
        assert!(scene.commonsense_learned.contains(&apples));
        let (before, analogy, both) = (
            base.commonsense_score(apples, drawers),
            by_analogy.commonsense_score(apples, drawers),
            scene.commonsense_score(apples, drawers),
        );
        assert!(
            both > analogy + 0.05 && analogy >= before,
            "{before} → {analogy} → {both}"
        );
        // Not alike enough to say so: no "like the bananas".
        let note = scene.commonsense_notes.get(&(apples, drawers));
        assert!(!note.is_some_and(|n| n.starts_with("like")), "{note:?}");
        // Read against the room: the same 0.32 where everything is at 0.32 says nothing.
        assert_eq!(evidence_of_likeness(0.32, 0.32), 0.0);
        assert!((evidence_of_likeness(0.32, 0.12) - 0.5).abs() < 1e-9);
        assert_eq!(evidence_of_likeness(0.95, 0.0), 1.0);
    }

    #[test]
    fn a_shown_object_belongs_where_it_was_put_shrunk_toward_the_room() {
        // The bananas shown in the drawers: for them the drawers are where they belong,
        // (n·1 + κ_c·c)/(n + κ_c), and every other place keeps κ_c/(n + κ_c) of its
        // score; the reason is the person's.
        let base = kitchen();
        let (bananas, _) = idx(&base, "bananas");
        let (_, drawers) = idx(&base, "drawers");
        let demo = bananas_in_the_drawers(&base);
        let sim = only_alike(base.n_objects(), 0, 1, 0.0);
        let (scene, _) = personalize(&base, &[demo], Some(&sim));
        let k = KAPPA_COMMONSENSE;
        for r in 0..base.n_receptacles() {
            let c = base.commonsense_score(bananas, r);
            let mine = if r == drawers { 1.0 } else { 0.0 };
            let want = (mine + k * c) / (1.0 + k);
            assert!(
                (scene.commonsense_score(bananas, r) - want).abs() < 1e-12,
                "{r}"
            );
        }
        assert_eq!(best(&scene, bananas), drawers);
        assert_eq!(
            scene
                .commonsense_notes
                .get(&(bananas, drawers))
                .map(String::as_str),
            Some("this is where you put them")
        );
        assert!(scene.commonsense_learned.contains(&bananas));
    }

    #[test]
    fn choice_profiles_are_distributions_over_where_an_object_fits() {
        let base = kitchen();
        for (o, p) in choice_profiles(&base).iter().enumerate() {
            let sum: f64 = p.iter().sum();
            assert!((sum - 1.0).abs() < 1e-9, "object {o}: {sum}");
            for (r, &x) in p.iter().enumerate() {
                let fits = base.fits_in(o, r);
                assert!(fits || x == 0.0, "object {o} does not fit {r}");
            }
        }
    }

    #[test]
    fn with_flat_population_profiles_analogy_says_nothing() {
        // A names-only room without vectors or votes: no v*, neutral reach, commonsense
        // 0.5, every object fits everywhere. No similarity and no analogy above chance,
        // so the unshown objects keep their scores, however the person sorted the rest.
        use crate::dialogue::{Embeddings, VectorKind};
        use crate::scene::{names_derived, names_only};
        let v = serde_json::json!({"id": "shed", "receptacles": ["bench", "rack", "bin"],
            "objects": ["saw", "rope", "bucket", "gloves", "hose"]});
        let parsed = names_only::parse(&v, "t").expect("a names-only room");
        let derived =
            names_derived::derive_with(&parsed, &Embeddings::new(VectorKind::None), false);
        let file = names_derived::to_scene_file(&parsed, &derived, "t").expect("a scene file");
        let base = crate::scene::from_scene_file(file, "t").expect("a scene");
        let (n, m) = (base.n_objects(), base.n_receptacles());
        let shown: Vec<Option<usize>> = (0..n).map(|o| (o < 2).then_some(o + 1)).collect();
        let sim = only_alike(n, 0, 1, 0.0);
        let mut scene = base.clone();
        condition_unshown(&mut scene, &base, &shown, &[], &vec![None; n], Some(&sim));
        for o in 2..n {
            for r in 0..m {
                assert_eq!(scene.commonsense_score(o, r), base.commonsense_score(o, r));
                assert!(
                    (scene.commonsense_score(o, r) - 0.5).abs() < 1e-12,
                    "{o} {r}"
                );
            }
            assert_eq!(scene.objects[o].spatial_prior, None);
        }
    }
}
