//! Evidence: which template and which facts back an explanation, computed from the
//! scene's priors (usage, accessibility, affinities, commonsense notes and scores, the
//! spatial prior) for the placement X and the alternative X'.

use super::compare::Comparison;
use super::templates::templates;
use super::types::{Alternative, EPS, WEIGHT_TOLERANCE};
use crate::constructs::{Construct, pair_penalty};
use crate::scene::Scene;

/// Uses a week from which an object counts as used often (daily).
const FREQUENT_USE: f64 = 7.0;

/// Two objects closer than this (metres), or in the same receptacle, are "next to" each other.
pub const NEXT_TO_DISTANCE: f64 = 0.6;

/// The words of an explanation: the full text and the primary evidence phrase.
#[derive(Debug, Clone, Default)]
pub(crate) struct Words {
    pub text: String,
    pub evidence: String,
}

/// Everything the phrases need about one comparison.
struct Ctx<'a> {
    scene: &'a Scene,
    /// X and X'.
    x: &'a [usize],
    y: &'a [usize],
    object: usize,
    here: usize,
    alt: usize,
}

impl Ctx<'_> {
    fn rec_name(&self, r: usize) -> &str {
        &self.scene.receptacles[r].name
    }
    fn object_name(&self) -> &str {
        &self.scene.objects[self.object].name
    }
    /// The variables every template may use.
    fn base(&self) -> Vec<(&'static str, String)> {
        let many = is_plural(&self.scene.objects[self.object]);
        let pick = |one: &str, more: &str| {
            if many {
                more.to_string()
            } else {
                one.to_string()
            }
        };
        vec![
            ("it", pick("it", "they")),
            ("It", pick("It", "They")),
            ("it_obj", pick("it", "them")),
            ("it_is", pick("it is", "they are")),
            ("its", pick("its", "their")),
            ("is", pick("is", "are")),
            ("fits", pick("fits", "fit")),
            ("keeps", pick("keeps", "keep")),
            ("Object", capitalise(self.object_name())),
            ("object", self.object_name().to_string()),
            ("receptacle", self.rec_name(self.here).to_string()),
            (
                "folded",
                if self
                    .x
                    .get(self.object)
                    .and_then(|&s| self.scene.shape(self.object, s))
                    .is_some_and(|s| s.folded)
                {
                    " (folded)".to_string()
                } else {
                    String::new()
                },
            ),
            ("alternative", self.rec_name(self.alt).to_string()),
            (
                "in_receptacle",
                format!(
                    "{} the {}",
                    preposition(&self.scene.receptacles[self.here]),
                    self.rec_name(self.here)
                ),
            ),
            (
                "in_alternative",
                format!(
                    "{} the {}",
                    preposition(&self.scene.receptacles[self.alt]),
                    self.rec_name(self.alt)
                ),
            ),
        ]
    }
    fn fill(&self, key: &str, extra: &[(&'static str, String)]) -> String {
        let mut vars = self.base();
        vars.extend(extra.iter().cloned());
        let refs: Vec<(&str, &str)> = vars.iter().map(|(k, v)| (*k, v.as_str())).collect();
        templates().fill(key, &refs)
    }
    /// Was the commonsense of the object here or at the alternative read from the
    /// names' similarity alone? Then the phrases say "going by the names", not "most
    /// people" ([`Scene::commonsense_from_names`]).
    fn by_names(&self, receptacles: &[usize]) -> bool {
        receptacles.iter().any(|&r| {
            self.scene
                .commonsense_from_names
                .contains(&(self.object, r))
        })
    }
    /// The reason the scene gives for the object's commonsense score at `r` (a curated
    /// note, the person's example or rule), when it gives one.
    fn commonsense_note(&self, r: usize) -> Option<&String> {
        self.scene
            .commonsense_notes
            .get(&(self.object, r))
            .filter(|n| !n.is_empty())
    }
    /// The template `key` filled with `extra`, in the words of whose commonsense it is:
    /// `key.learned` when the object's scores blend the room's with the person's examples
    /// ([`Scene::commonsense_learned`]; the room's part is "what most people expect" or
    /// "the names"), `key.by_names` when [`Ctx::by_names`], else `key`.
    fn fill_commonsense(
        &self,
        key: &str,
        receptacles: &[usize],
        extra: &[(&'static str, String)],
    ) -> String {
        let by_names = self.by_names(receptacles);
        if self.scene.commonsense_learned.contains(&self.object) {
            let whose = if by_names {
                "commonsense.whose.names"
            } else {
                "commonsense.whose.people"
            };
            let mut vars = extra.to_vec();
            vars.push(("whose", templates().get(whose).to_string()));
            self.fill(&format!("{key}.learned"), &vars)
        } else if by_names {
            self.fill(&format!("{key}.by_names"), extra)
        } else {
            self.fill(key, extra)
        }
    }
    fn pos(&self, arrangement: &[usize], i: usize) -> nalgebra::Vector3<f64> {
        self.scene.slots[arrangement[i]].position
    }
}

/// "in" for what closes or holds (drawers, cupboards, bowls), "on" for surfaces and rails:
/// "in the drawers", "on the countertop", "in the fruit bowl".
pub fn preposition(r: &crate::scene::Receptacle) -> &'static str {
    use crate::scene::Access;
    let holds = r
        .tags
        .iter()
        .any(|t| matches!(t.as_str(), "bowl" | "container" | "basket" | "box"));
    match r.access {
        Access::Drawer | Access::Door => "in",
        _ if holds => "in",
        _ => "on",
    }
}

/// Does the object's name read as a plural ("apples", "reusable shopping bags") rather
/// than a singular ("bag of potatoes", "glasses case", "cutlery")? A `plural` or
/// `singular` tag in the scene decides; otherwise the head noun (before "of") is plural
/// when it ends in -s but not -ss, -us or -is.
pub fn is_plural(o: &crate::scene::Object) -> bool {
    if o.tags.iter().any(|t| t == "plural") {
        return true;
    }
    if o.tags.iter().any(|t| t == "singular") {
        return false;
    }
    let name = o.name.to_lowercase();
    let head = name.split(" of ").next().unwrap_or(&name);
    let last = head.split_whitespace().last().unwrap_or("");
    last.ends_with('s')
        && !(last.ends_with("ss") || last.ends_with("us") || last.ends_with("is"))
        && (PLURAL_ONLY.contains(&last)
            || !crate::learn::wordnet::wordnet().is_own_lemma_ending_in_s(last))
}

/// Nouns that end in s, have no singular, and take "they" ("the scissors are"): WordNet
/// has them as lemmas like "atlas", so only a list tells them apart.
const PLURAL_ONLY: &[&str] = &[
    "scissors",
    "pliers",
    "tongs",
    "tweezers",
    "shears",
    "binoculars",
    "trousers",
    "shorts",
    "jeans",
    "pants",
    "pyjamas",
    "pajamas",
    "leggings",
    "tights",
    "overalls",
    "dungarees",
    "glasses",
    "spectacles",
    "goggles",
    "sunglasses",
    "headphones",
    "earphones",
    "clothes",
    "oats",
    "scales",
];

/// "Surface cleaner bottle" from "surface cleaner bottle".
pub fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

/// The usage words for `per_week` uses a week.
pub fn usage_words(per_week: f64) -> String {
    let key = if per_week >= 14.0 {
        "usage.several_daily"
    } else if per_week >= 7.0 {
        "usage.daily"
    } else if per_week >= 2.0 {
        "usage.several_weekly"
    } else if per_week >= 0.9 {
        "usage.weekly"
    } else if per_week > 0.0 {
        "usage.rarely"
    } else {
        "usage.never"
    };
    templates().get(key).to_string()
}

/// Distances for display: one decimal, two when one decimal would hide the difference.
fn distances(a: f64, b: f64) -> (String, String) {
    let (x, y) = (format!("{a:.1}"), format!("{b:.1}"));
    if x != y {
        (x, y)
    } else {
        (format!("{a:.2}"), format!("{b:.2}"))
    }
}

/// Text of a "why here?" explanation.
pub(crate) fn placement_text(
    scene: &Scene,
    x: &[usize],
    object: usize,
    alt: Option<&Alternative>,
    cmp: &Comparison,
    pinned: bool,
    banned: &dyn Fn(usize) -> bool,
) -> Words {
    let here = scene.slots[x[object]].receptacle;
    let Some(alt) = alt else {
        let cx = Ctx {
            scene,
            x,
            y: x,
            object,
            here,
            alt: here,
        };
        let key = if pinned {
            "headline.pinned"
        } else {
            no_alternative_key(scene, x, object, banned)
        };
        return Words {
            text: cx.fill(key, &[]),
            evidence: String::new(),
        };
    };
    let cx = Ctx {
        scene,
        x,
        y: &cmp.moved,
        object,
        here,
        alt: alt.receptacle,
    };
    let c1 = cmp.contributions[cmp.primary.index()];
    let tie = cmp.contributions.iter().all(|c| c.abs() <= EPS);
    let evidence = if c1 > EPS {
        evidence_for(&cx, cmp.primary)
    } else {
        String::new()
    };
    let ev = [
        ("evidence", evidence.clone()),
        ("primary", cmp.primary.title().to_string()),
    ];
    let against = [(
        "against",
        cmp.against.map(Construct::title).unwrap_or("").to_string(),
    )];
    let text = if pinned {
        let mut t = cx.fill("headline.pinned", &[]);
        if cmp.margin < -EPS {
            push_sentence(&mut t, cx.fill("pinned.disagrees", &against));
        } else if !tie && c1 > EPS {
            push_sentence(&mut t, cx.fill("pinned.agrees", &ev));
        }
        t
    } else if tie {
        cx.fill("headline.tie", &[])
    } else if cmp.margin < -EPS {
        cx.fill("headline.worse", &against)
    } else {
        let mut t = headline(&cx, cmp, &ev);
        if let Some(c) = cmp.against {
            push_sentence(&mut t, tradeoff(&cx, c, cmp));
        }
        t
    };
    Words { text, evidence }
}

/// Why an object has no runner-up: it fits nowhere else, everywhere else is banned, or
/// every other place it fits is taken.
fn no_alternative_key(
    scene: &Scene,
    x: &[usize],
    object: usize,
    banned: &dyn Fn(usize) -> bool,
) -> &'static str {
    let here = scene.slots[x[object]].receptacle;
    let elsewhere: Vec<usize> = scene.fits[object]
        .iter()
        .map(|&s| scene.slots[s].receptacle)
        .filter(|&r| r != here)
        .collect();
    if elsewhere.is_empty() {
        "headline.only"
    } else if elsewhere.iter().all(|&r| banned(r)) {
        "headline.banned_elsewhere"
    } else {
        "headline.full"
    }
}

fn headline(cx: &Ctx<'_>, cmp: &Comparison, ev: &[(&'static str, String)]) -> String {
    match cmp.secondary {
        Some(s) => {
            let mut vars = ev.to_vec();
            vars.push(("secondary", s.title().to_string()));
            vars.push(("evidence2", evidence_for(cx, s)));
            cx.fill("headline.secondary", &vars)
        }
        None => cx.fill("headline", ev),
    }
}

/// Text of a "why not there?" explanation.
pub(crate) fn versus_text(
    scene: &Scene,
    x: &[usize],
    object: usize,
    alt: &Alternative,
    cmp: &Comparison,
    pinned: bool,
    banned: bool,
) -> Words {
    let here = scene.slots[x[object]].receptacle;
    let cx = Ctx {
        scene,
        x,
        y: &cmp.moved,
        object,
        here,
        alt: alt.receptacle,
    };
    let c1 = cmp.contributions[cmp.primary.index()];
    let tie = cmp.contributions.iter().all(|c| c.abs() <= EPS);
    let evidence = if c1 > EPS && cmp.margin >= -EPS {
        evidence_for(&cx, cmp.primary)
    } else {
        String::new()
    };
    let mut parts = Vec::new();
    if banned {
        parts.push(cx.fill("versus.banned", &[]));
    }
    if pinned {
        parts.push(cx.fill("headline.pinned", &[]));
    }
    let against = [(
        "against",
        cmp.against.map(Construct::title).unwrap_or("").to_string(),
    )];
    if tie {
        parts.push(cx.fill("versus.tie", &[]));
    } else if cmp.margin < -EPS {
        parts.push(cx.fill("versus.worse", &against));
    } else {
        let ev = [
            ("evidence", evidence.clone()),
            ("primary", cmp.primary.title().to_string()),
        ];
        parts.push(cx.fill("versus.headline", &ev));
        if let Some(c) = cmp.against {
            parts.push(tradeoff(&cx, c, cmp));
        }
    }
    if let Some(o) = alt.swap_with {
        let occupant = [("occupant", scene.objects[o].name.clone())];
        parts.push(cx.fill("versus.swap", &occupant));
    }
    Words {
        text: parts.join(" "),
        evidence,
    }
}

fn push_sentence(text: &mut String, sentence: String) {
    if !sentence.is_empty() {
        text.push(' ');
        text.push_str(&sentence);
    }
}

/// The evidence phrase for a construct that favours X over X'.
fn evidence_for(cx: &Ctx<'_>, c: Construct) -> String {
    match c {
        Construct::Spatial => spatial_evidence(cx),
        Construct::Habitual => habitual_evidence(cx),
        Construct::Semantic => semantic_evidence(cx),
        Construct::Commonsense => commonsense_evidence(cx),
    }
}

/// The trade-off sentence for a construct that favours X' over X. It says the construct
/// "mattered less to you" only when its weight really is lower than the primary's;
/// otherwise the difference it made was smaller.
fn tradeoff(cx: &Ctx<'_>, c: Construct, cmp: &Comparison) -> String {
    let w = cmp.weights;
    let key = if w[c.index()] < w[cmp.primary.index()] - WEIGHT_TOLERANCE {
        "but.weight"
    } else {
        "but.difference"
    };
    let against = [
        ("against", c.title().to_string()),
        ("but", templates().get(key).to_string()),
    ];
    match c {
        Construct::Spatial => cx.fill("tradeoff.spatial", &against),
        Construct::Habitual => {
            let r = &cx.scene.receptacles;
            let key = if r[cx.alt].accessibility > r[cx.here].accessibility {
                "tradeoff.habitual.handier"
            } else {
                "tradeoff.habitual.away"
            };
            cx.fill(key, &against)
        }
        Construct::Semantic => match strongest_partner(cx, false) {
            Some((j, sigma)) => {
                let key = if sigma > 0.0 {
                    "tradeoff.semantic.nearer"
                } else {
                    "tradeoff.semantic.further"
                };
                let mut vars = against.to_vec();
                vars.push(("partner", cx.scene.objects[j].name.clone()));
                cx.fill(key, &vars)
            }
            None => cx.fill("tradeoff.semantic.general", &against),
        },
        // The alternative's score has a reason of its own (the person's example, their
        // rule, a curated note): say that, not what most people would expect.
        Construct::Commonsense => match cx.commonsense_note(cx.alt) {
            Some(note) => {
                let mut vars = against.to_vec();
                vars.push(("note", note.clone()));
                cx.fill("tradeoff.commonsense.note", &vars)
            }
            None => cx.fill_commonsense("tradeoff.commonsense", &[cx.here, cx.alt], &against),
        },
    }
}

/// The receptacle of the fitting slot nearest to the object's spatial prior.
fn natural_receptacle(scene: &Scene, object: usize) -> Option<usize> {
    let prior = scene.objects[object].spatial_prior?;
    scene.receptacle_nearest(prior, scene.fits[object].iter().copied())
}

fn spatial_evidence(cx: &Ctx<'_>) -> String {
    let o = &cx.scene.objects[cx.object];
    let anchor = o.spatial_anchor.clone().filter(|a| !a.is_empty());
    if natural_receptacle(cx.scene, cx.object) == Some(cx.here) {
        return match anchor {
            Some(a) => cx.fill("evidence.spatial.natural_anchor", &[("anchor", a)]),
            None => cx.fill("evidence.spatial.natural", &[]),
        };
    }
    let Some(prior) = o.spatial_prior else {
        return String::new();
    };
    let d = (cx.pos(cx.x, cx.object) - prior).norm();
    let d_alt = (cx.pos(cx.y, cx.object) - prior).norm();
    let (d, d_alt) = distances(d, d_alt);
    let mut vars = vec![("distance", d), ("distance_alt", d_alt)];
    match anchor {
        Some(a) => {
            vars.push(("anchor", a));
            cx.fill("evidence.spatial.closer_anchor", &vars)
        }
        None => cx.fill("evidence.spatial.closer", &vars),
    }
}

fn habitual_evidence(cx: &Ctx<'_>) -> String {
    let r = &cx.scene.receptacles;
    let (a_here, a_alt) = (r[cx.here].accessibility, r[cx.alt].accessibility);
    let words = usage_words(cx.scene.objects[cx.object].usage);
    // A usage learned from the demonstration says so: it is an estimate, not the
    // person's word.
    let words = if cx.scene.usage_learned.contains(&cx.object) {
        cx.fill("usage.learned", &[("usage", words)])
    } else {
        words
    };
    let usage = [("usage", words)];
    if a_here > a_alt {
        let best = r.iter().map(|r| r.accessibility).fold(0.0, f64::max);
        let key = if a_here >= best - 1e-12 {
            "evidence.habitual.easiest"
        } else {
            "evidence.habitual.easier"
        };
        cx.fill(key, &usage)
    } else if cx.scene.objects[cx.object].usage >= FREQUENT_USE {
        // "Less often than your most-used things" would read oddly for a daily item:
        // say what the habitual term weighs, that other things are used more often.
        cx.fill("evidence.habitual.away_frequent", &usage)
    } else {
        cx.fill("evidence.habitual.away", &usage)
    }
}

/// The partner object whose pair term changed most in favour of X (`favour_x`) or of
/// X', with its affinity; None when no pair of the object changed that way.
fn strongest_partner(cx: &Ctx<'_>, favour_x: bool) -> Option<(usize, f64)> {
    let i = cx.object;
    let mut best: Option<(usize, f64, f64)> = None;
    for j in 0..cx.scene.n_objects() {
        let sigma = cx.scene.sigma(i, j);
        if j == i || sigma == 0.0 {
            continue;
        }
        let here = pair_penalty(sigma, (cx.pos(cx.x, i) - cx.pos(cx.x, j)).norm());
        let alt = pair_penalty(sigma, (cx.pos(cx.y, i) - cx.pos(cx.y, j)).norm());
        let gain = if favour_x { alt - here } else { here - alt };
        if gain > EPS && best.is_none_or(|(_, _, g)| gain > g) {
            best = Some((j, sigma, gain));
        }
    }
    best.map(|(j, s, _)| (j, s))
}

fn semantic_evidence(cx: &Ctx<'_>) -> String {
    let Some((j, sigma)) = strongest_partner(cx, true) else {
        return cx.fill("evidence.semantic.general", &[]);
    };
    let scene = cx.scene;
    let reason = scene
        .affinity_reasons
        .get(&(cx.object.min(j), cx.object.max(j)))
        .filter(|r| !r.is_empty())
        .cloned();
    let stem = if sigma < 0.0 {
        "evidence.semantic.away"
    } else {
        let same = scene.slots[cx.x[j]].receptacle == cx.here;
        let d = (cx.pos(cx.x, cx.object) - cx.pos(cx.x, j)).norm();
        if same || d <= NEXT_TO_DISTANCE {
            "evidence.semantic.next_to"
        } else {
            "evidence.semantic.nearer"
        }
    };
    let mut vars = vec![("partner", scene.objects[j].name.clone())];
    match reason {
        Some(r) => {
            vars.push(("reason", r));
            cx.fill(&format!("{stem}_reason"), &vars)
        }
        None => cx.fill(stem, &vars),
    }
}

fn commonsense_evidence(cx: &Ctx<'_>) -> String {
    let scene = cx.scene;
    if let Some(note) = cx.commonsense_note(cx.here) {
        return cx.fill("evidence.commonsense.note", &[("note", note.clone())]);
    }
    let best = scene.fits[cx.object]
        .iter()
        .map(|&s| scene.commonsense_score(cx.object, scene.slots[s].receptacle))
        .fold(0.0, f64::max);
    if scene.commonsense_score(cx.object, cx.here) >= best - 1e-12 {
        cx.fill_commonsense("evidence.commonsense.expected", &[cx.here], &[])
    } else {
        cx.fill_commonsense("evidence.commonsense.more_usual", &[cx.here, cx.alt], &[])
    }
}

#[cfg(test)]
mod tests {
    use super::is_plural;

    #[test]
    fn plural_by_the_words_and_by_wordnet() {
        let scene = crate::scene::reference("kitchen")
            .expect("a reference scene")
            .expect("valid");
        let named = |name: &str| {
            let mut o = scene.objects[0].clone();
            o.name = name.to_string();
            o.tags.clear();
            o
        };
        for (name, plural) in [
            ("apples", true),
            ("reusable shopping bags", true),
            ("bag of potatoes", false),
            ("legos", true),
            // Nouns whose s is their own (WordNet has no singular of them).
            ("atlas", false),
            ("world atlas", false),
            ("lens", false),
            ("canvas", false),
            // Plural with no singular: they take "they" all the same.
            ("scissors", true),
            ("kitchen scissors", true),
            ("pliers", true),
            ("jeans", true),
            ("glass", false),
            ("cactus", false),
        ] {
            assert_eq!(is_plural(&named(name)), plural, "{name}");
        }
    }
}
