//! f2's two priors from a demonstration: the **accessibility α** of the receptacles and
//! the **usage u** of the shown objects, as the paper estimated "receptacle accessibility
//! scores, usage frequencies" from Task-1 placements (§4.3).
//!
//! f2 = 1 − (uᵢ/u_max − α_r)² is best when an object is as easy to reach as it is used, so
//! a placement says something about the two together: the kettle in the low cabinet says
//! either that the cabinet is handier than its height suggests, or that this person does
//! not use the kettle much. Which, the evidence cannot tell; both are shrunk toward the
//! population by how sure the population is of each. With x = u/u_max, the estimate is
//! the maximum a posteriori of
//!
//! `Σ_i (x_i − α_{r_i})² + κ_α·Σ_r (α_r − α⁰_r)² + κ_u·Σ_i (x_i − x⁰_i)²`
//!
//! over the receptacles r holding shown objects and the shown objects i whose usage is
//! free. Each object lies in one receptacle, so it has a closed form per receptacle:
//!
//! - `α_r = (Σ_fixed x⁰_i + c·Σ_free x⁰_i + κ_α·α⁰_r) / (n_fixed + c·n_free + κ_α)`, with
//!   c = κ_u/(1 + κ_u) (a free usage gives way, so it pulls α less);
//! - `x_i = (α_r + κ_u·x⁰_i) / (1 + κ_u)` for each free i.
//!
//! A usage is **fixed** when the person stated it (a fact, "I use the tea towel every
//! day", or a names-only room's `usage_per_week`): a placement does not overrule what the
//! person said. With every usage fixed (c = 1) α is the mean of x⁰ in r shrunk by κ_α.
//!
//! Each side learns only where the placements can tell: α when the shown objects' usages
//! differ by at least [`USAGE_RATIO`] (things used alike say nothing about reach), usage
//! when the receptacles they went to differ in α⁰ by at least [`REACH_SPREAD`]. A
//! names-only receptacle without a height has a placeholder α (the neutral 0.5,
//! [`Scene::accessibility_unknown`]): what was put there says nothing of its usage, and
//! it does not count toward that spread (its α is still learned from the usage).

use crate::scene::Scene;
use std::collections::BTreeMap;

/// The population's α counts as this many shown objects.
pub const KAPPA_ACCESSIBILITY: f64 = 2.0;
/// The population's usage counts as this many placements of the object.
pub const KAPPA_USAGE: f64 = 2.0;
/// α is learned when the most-used shown object is used at least this many times as
/// often as the least-used one.
pub const USAGE_RATIO: f64 = 1.5;
/// Usage is learned when the receptacles the shown objects went to differ in α by at
/// least this much.
pub const REACH_SPREAD: f64 = 0.25;

/// What the placements say about α and usage.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Reach {
    /// (receptacle, α) for every receptacle whose α was learned.
    pub accessibility: Vec<(usize, f64)>,
    /// (object, uses a week) for every shown object whose usage was learned.
    pub usage: Vec<(usize, f64)>,
    /// One line each for α and usage.
    pub provenance: Vec<String>,
}

/// α and usage from `shown[i]` (the receptacle object i was shown in); `stated[i]`: the
/// person's own usage of object i (uses a week), which is kept and counts as known.
pub fn learn_reach(base: &Scene, shown: &[Option<usize>], stated: &BTreeMap<usize, f64>) -> Reach {
    let n = base.n_objects();
    let usage: Vec<f64> = (0..n)
        .map(|i| stated.get(&i).copied().unwrap_or(base.objects[i].usage))
        .collect();
    let umax = usage.iter().cloned().fold(0.0, f64::max);
    let shown_ids: Vec<(usize, usize)> = (0..n)
        .filter_map(|i| Some((i, shown.get(i).copied().flatten()?)))
        .filter(|&(_, r)| r < base.n_receptacles())
        .collect();
    let mut out = Reach::default();
    if umax <= 0.0 || shown_ids.len() < 2 {
        out.provenance
            .push("alpha and usage: unchanged (fewer than two objects shown)".into());
        return out;
    }
    let spread = |xs: &mut dyn Iterator<Item = f64>| {
        xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
    };
    let (u_lo, u_hi) = spread(&mut shown_ids.iter().map(|&(i, _)| usage[i]));
    // A placeholder α (a names-only receptacle without a height) says nothing of usage.
    let known = |r: usize| !base.accessibility_unknown.contains(&r);
    let (a_lo, a_hi) = spread(
        &mut shown_ids
            .iter()
            .filter(|&&(_, r)| known(r))
            .map(|&(_, r)| base.receptacles[r].accessibility),
    );
    let learn_alpha = u_lo * USAGE_RATIO < u_hi;
    let learn_usage = a_hi - a_lo >= REACH_SPREAD;
    // Object i, shown in r, learns its usage.
    let free = |i: usize, r: usize| learn_usage && known(r) && !stated.contains_key(&i);
    let c = KAPPA_USAGE / (1.0 + KAPPA_USAGE);
    let mut per: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for &(i, r) in &shown_ids {
        per.entry(r).or_default().push(i);
    }
    let mut kept = Vec::new();
    for (&r, objects) in &per {
        let a0 = base.receptacles[r].accessibility;
        let alpha = if learn_alpha {
            let (mut num, mut den) = (KAPPA_ACCESSIBILITY * a0, KAPPA_ACCESSIBILITY);
            for &i in objects {
                let w = if free(i, r) { c } else { 1.0 };
                num += w * usage[i] / umax;
                den += w;
            }
            let alpha = (num / den).clamp(0.0, 1.0);
            out.accessibility.push((r, alpha));
            alpha
        } else {
            a0
        };
        for &i in objects {
            if free(i, r) {
                let x = (alpha + KAPPA_USAGE * usage[i] / umax) / (1.0 + KAPPA_USAGE);
                out.usage.push((i, (x * umax).max(0.0)));
            } else if learn_usage && stated.contains_key(&i) {
                kept.push(base.objects[i].name.clone());
            }
        }
    }
    out.provenance.push(if learn_alpha {
        format!(
            "alpha: of {} receptacle(s), from the usage of what was put there, kappa {KAPPA_ACCESSIBILITY}",
            out.accessibility.len()
        )
    } else {
        format!(
            "alpha: unchanged (the shown objects' usages differ by less than {USAGE_RATIO}x)"
        )
    });
    out.provenance.push(if learn_usage {
        let mut line = format!(
            "usage: of {} shown object(s), from how easy to reach the place each was put is, kappa {KAPPA_USAGE}",
            out.usage.len()
        );
        if !kept.is_empty() {
            line.push_str(&format!("; kept as stated: {}", kept.join(", ")));
        }
        line
    } else {
        format!(
            "usage: unchanged (the places the shown objects were put differ in reach by less than {REACH_SPREAD})"
        )
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kitchen() -> Scene {
        crate::scene::loaded_reference("kitchen")
    }

    fn ix(scene: &Scene, object: &str, receptacle: &str) -> (usize, usize) {
        (
            scene.object_index(object).expect("an object"),
            scene.receptacle_index(receptacle).expect("a receptacle"),
        )
    }

    /// `shown` with each (object, receptacle) of `pairs` shown.
    fn shown_as(scene: &Scene, pairs: &[(usize, usize)]) -> Vec<Option<usize>> {
        let mut shown = vec![None; scene.n_objects()];
        for &(o, r) in pairs {
            shown[o] = Some(r);
        }
        shown
    }

    #[test]
    fn the_kettle_in_the_low_cabinet_is_used_less_and_the_cabinet_is_handier() {
        let base = kitchen();
        let (kettle, low) = ix(&base, "electric_kettle", "lower_cabinet");
        let (bags, counter) = ix(&base, "reusable_shopping_bags", "countertop");
        let shown = shown_as(&base, &[(kettle, low), (bags, counter)]);
        let reach = learn_reach(&base, &shown, &BTreeMap::new());
        let u = |i: usize| reach.usage.iter().find(|x| x.0 == i).map(|x| x.1);
        let a = |r: usize| reach.accessibility.iter().find(|x| x.0 == r).map(|x| x.1);
        let (u_kettle, u_bags) = (u(kettle).expect("learned"), u(bags).expect("learned"));
        assert!(u_kettle < base.objects[kettle].usage, "{u_kettle}");
        assert!(u_bags > base.objects[bags].usage, "{u_bags}");
        let a_low = a(low).expect("learned");
        assert!(a_low > base.receptacles[low].accessibility, "{a_low}");
        // The closed form is the minimum: nudging any learned value costs more.
        let umax = base.usage_max();
        let cost = |xk: f64, xb: f64, al: f64, ac: f64| {
            let x0k = base.objects[kettle].usage / umax;
            let x0b = base.objects[bags].usage / umax;
            let (a0l, a0c) = (
                base.receptacles[low].accessibility,
                base.receptacles[counter].accessibility,
            );
            (xk - al).powi(2)
                + (xb - ac).powi(2)
                + KAPPA_ACCESSIBILITY * ((al - a0l).powi(2) + (ac - a0c).powi(2))
                + KAPPA_USAGE * ((xk - x0k).powi(2) + (xb - x0b).powi(2))
        };
        let best = [
            u_kettle / umax,
            u_bags / umax,
            a_low,
            a(counter).expect("learned"),
        ];
        let at = |v: [f64; 4]| cost(v[0], v[1], v[2], v[3]);
        for k in 0..4 {
            for d in [-0.01, 0.01] {
                let mut v = best;
                v[k] += d;
                assert!(at(v) > at(best), "coordinate {k} by {d}");
            }
        }
    }

    #[test]
    fn a_placeholder_reach_says_nothing_of_usage() {
        // The low cabinet's α marked a placeholder (as a names-only receptacle without a
        // height): the kettle put there keeps its usage; the bags and the cleaner, put in
        // places of known and different reach, learn theirs.
        let mut base = kitchen();
        let (kettle, low) = ix(&base, "electric_kettle", "lower_cabinet");
        let (bags, counter) = ix(&base, "reusable_shopping_bags", "countertop");
        let (cleaner, upper) = ix(&base, "surface_cleaner_bottle", "upper_cupboards");
        base.accessibility_unknown.insert(low);
        let shown = shown_as(&base, &[(kettle, low), (bags, counter), (cleaner, upper)]);
        let reach = learn_reach(&base, &shown, &BTreeMap::new());
        let learned: Vec<usize> = reach.usage.iter().map(|x| x.0).collect();
        assert_eq!(learned, [bags, cleaner], "{reach:?}");
        // α, the other way round, is learned for the placeholder too.
        assert!(reach.accessibility.iter().any(|x| x.0 == low), "{reach:?}");
        // With only the placeholder and one known place, the reach does not spread.
        let shown = shown_as(&base, &[(kettle, low), (bags, counter)]);
        assert!(
            learn_reach(&base, &shown, &BTreeMap::new())
                .usage
                .is_empty()
        );
    }

    #[test]
    fn a_stated_usage_is_kept_and_things_used_alike_say_nothing_about_reach() {
        let base = kitchen();
        let (kettle, low) = ix(&base, "electric_kettle", "lower_cabinet");
        let (cutlery, counter) = ix(&base, "cutlery", "countertop");
        let mut shown = shown_as(&base, &[(kettle, low), (cutlery, counter)]);
        // Kettle and cutlery are both used 21 times a week: α is not learned.
        let reach = learn_reach(&base, &shown, &BTreeMap::new());
        assert!(reach.accessibility.is_empty(), "{reach:?}");
        assert_eq!(reach.usage.len(), 2);
        // The person said how often they use the kettle: kept, and said so.
        let stated = BTreeMap::from([(kettle, 21.0)]);
        let reach = learn_reach(&base, &shown, &stated);
        assert!(reach.usage.iter().all(|&(i, _)| i != kettle), "{reach:?}");
        assert!(
            reach.provenance[1].ends_with("kept as stated: electric kettle"),
            "{:?}",
            reach.provenance
        );
        // Places alike in reach say nothing about usage.
        let (_, island) = ix(&base, "cutlery", "kitchen_island");
        shown[kettle] = Some(island);
        let reach = learn_reach(&base, &shown, &BTreeMap::new());
        assert!(reach.usage.is_empty() && reach.accessibility.is_empty());
        assert!(reach.provenance[1].starts_with("usage: unchanged"));
    }
}
