//! Re-weighting: construct synonyms, more/less, intensifiers, zeroing and numbers.

use super::{NotUnderstood, Parsed, refuse_with};
use crate::constructs::Construct;
use crate::dialogue::intent::{Direction, Intent, WeightChange, check_consistent};

pub(super) const SYNONYMS: &[(Construct, &[&[&str]])] = &[
    (
        Construct::Spatial,
        &[
            &["spatial"],
            &["space"],
            &["layout"],
            &["fit"],
            &["fits"],
            &["practical"],
            &["practicality"],
            &["natural", "spot"],
            &["natural", "spots"],
            &["where", "it", "fits"],
            &["where", "they", "fit"],
            &["where", "things", "fit"],
            &["position"],
            &["positions"],
            &["location"],
            &["locations"],
            &["distance"],
            &["distances"],
            &["s"],
        ],
    ),
    (
        Construct::Habitual,
        &[
            &["habitual"],
            &["habit"],
            &["habits"],
            &["convenience"],
            &["convenient"],
            &["handy"],
            &["handiness"],
            &["routine"],
            &["routines"],
            &["reach"],
            &["reachable"],
            &["easy", "to", "grab"],
            &["accessible"],
            &["accessibility"],
            &["use", "often"],
            &["usage"],
            &["h"],
        ],
    ),
    (
        Construct::Semantic,
        &[
            &["semantic"],
            &["semantics"],
            &["coherence"],
            &["group"],
            &["grouping"],
            &["grouped"],
            &["together"],
            &["related"],
            &["similar"],
            &["categories"],
            &["category"],
            &["belong", "together"],
            &["like", "with", "like"],
            &["se"],
        ],
    ),
    (
        Construct::Commonsense,
        &[
            &["commonsense"],
            &["common", "sense"],
            &["other", "people"],
            &["people"],
            &["expect"],
            &["expected"],
            &["expects"],
            &["expectations"],
            &["normal"],
            &["usual"],
            &["conventional"],
            &["convention"],
            &["conventions"],
            &["typical"],
            &["what", "most", "people"],
            &["appropriate"],
            &["appropriateness"],
            &["everyone"],
            &["others"],
            &["c"],
        ],
    ),
];

pub(super) const ZERO: &[&[&str]] = &[
    &["do", "not", "care", "at", "all"],
    &["do", "not", "care"],
    &["does", "not", "matter"],
    &["do", "not", "matter"],
    &["not", "matter"],
    &["ignore"],
    &["irrelevant"],
    &["forget", "about"],
    &["not", "important"],
    &["not", "at", "all"],
    &["no", "weight"],
];

pub(super) const LESS: &[&[&str]] = &[
    &["do", "not", "care", "much"],
    &["do", "not", "care", "so", "much"],
    &["do", "not", "care", "too", "much"],
    &["do", "not", "care", "as", "much"],
    &["not", "so", "much"],
    &["not", "as", "much"],
    &["not", "that", "important"],
    &["not", "so", "important"],
    &["not", "very", "important"],
    &["care", "less"],
    &["less"],
    &["lower"],
    &["decrease"],
    &["reduce"],
    &["deprioritise"],
    &["deprioritize"],
    &["down"],
];

pub(super) const MORE: &[&[&str]] = &[
    &["more"],
    &["higher"],
    &["increase"],
    &["raise"],
    &["boost"],
    &["prioritise"],
    &["prioritize"],
    &["focus", "on"],
    &["emphasise"],
    &["emphasize"],
    &["most"],
    &["important"],
    &["care"],
    &["up"],
];

pub(super) const STRONG: &[&str] = &[
    "much",
    "lot",
    "lots",
    "far",
    "way",
    "really",
    "significantly",
    "hugely",
    "greatly",
    "considerably",
    "very",
];
pub(super) const WEAK: &[&str] = &[
    "bit",
    "slightly",
    "little",
    "somewhat",
    "tad",
    "marginally",
    "touch",
];

/// Mark the first match of each pattern as consumed; whether any matched.
pub(super) fn consume(w: &[&str], used: &mut [bool], patterns: &[&[&str]]) -> bool {
    let mut any = false;
    for p in patterns {
        if p.len() > w.len() {
            continue;
        }
        for i in 0..=w.len() - p.len() {
            if w[i..i + p.len()] == **p && !used[i..i + p.len()].iter().any(|&u| u) {
                used[i..i + p.len()].iter_mut().for_each(|u| *u = true);
                any = true;
            }
        }
    }
    any
}

/// Constructs named in a clause (single-letter codes only as whole clauses' subjects).
pub(super) fn constructs(w: &[&str], used: &mut [bool]) -> Vec<Construct> {
    let mut out = Vec::new();
    for (c, pats) in SYNONYMS {
        let pats: Vec<&[&str]> = pats
            .iter()
            .copied()
            .filter(|p| p.len() > 1 || p[0].len() > 2)
            .collect();
        if consume(w, used, &pats) && !out.contains(c) {
            out.push(*c);
        }
    }
    out
}

/// A number in the clause: Some(Ok(value in [0,1])) or an out-of-range refusal.
pub(super) fn number(w: &[&str]) -> Option<Result<f64, NotUnderstood>> {
    let mut found = Vec::new();
    for (k, t) in w.iter().enumerate() {
        let (digits, pct) = match t.strip_suffix('%') {
            Some(d) => (d, true),
            None => (*t, matches!(w.get(k + 1), Some(&("percent" | "%")))),
        };
        let v = match digits {
            "zero" => Some(0.0),
            d => d.parse::<f64>().ok().filter(|v| v.is_finite()),
        };
        if let Some(v) = v {
            found.push(if pct { v / 100.0 } else { v });
        }
    }
    match found.as_slice() {
        [] => None,
        [v] if (0.0..=1.0).contains(v) => Some(Ok(*v)),
        [v] => Some(Err(refuse_with(
            format!("weights go from 0 to 1 (or 0% to 100%); {v} is out of range"),
            &["make spatial 0.5", "set convenience to 40%"],
        ))),
        _ => Some(Err(refuse_with(
            "give one number for one construct at a time, e.g. 'make spatial 0.5'",
            &["make spatial 0.5"],
        ))),
    }
}

pub(super) fn clauses<'a, 'b>(w: &'b [&'a str]) -> Vec<&'b [&'a str]> {
    w.split(|t| matches!(*t, "," | "and" | "but" | "while" | "whereas" | "plus"))
        .filter(|c| !c.is_empty())
        .collect()
}

pub(super) fn weights(w: &[&str]) -> Option<Parsed> {
    let mut all_used = vec![false; w.len()];
    let named = constructs(w, &mut all_used);
    if named.is_empty() {
        if let Some(r) = single_letter_set(w) {
            return Some(r);
        }
        let mut used = vec![false; w.len()];
        let directed = [ZERO, LESS, MORE].iter().any(|p| consume(w, &mut used, p));
        return directed.then(|| {
            Err(refuse_with(
                "more or less of what? Name a construct: layout, convenience, grouping or what other people expect",
                &["convenience matters more to me", "a bit less about layout"],
            ))
        });
    }
    if let Some(n) = number(w) {
        return Some(match (n, named.as_slice()) {
            (Err(e), _) => Err(e),
            (Ok(value), [construct]) => Ok(Intent::SetWeight {
                construct: *construct,
                value,
            }),
            (Ok(_), _) => Err(refuse_with(
                "give one number for one construct at a time, e.g. 'make spatial 0.5'",
                &["make spatial 0.5"],
            )),
        });
    }
    let mut changes = Vec::new();
    for c in clauses(w) {
        match clause(c) {
            Ok(Some(ch)) => changes.push(ch),
            Ok(None) => {}
            Err(e) => return Some(Err(e)),
        }
    }
    if changes.is_empty() {
        return None;
    }
    Some(
        check_consistent(&changes)
            .map(|()| Intent::Reweight(changes))
            .map_err(|reason| refuse_with(reason, &["convenience matters more to me"])),
    )
}

/// "s 0.5", "h = 0.3": single-letter construct codes with a number.
pub(super) fn single_letter_set(w: &[&str]) -> Option<Parsed> {
    let codes: Vec<Construct> = w
        .iter()
        .filter_map(|t| match *t {
            "s" => Some(Construct::Spatial),
            "h" => Some(Construct::Habitual),
            "se" => Some(Construct::Semantic),
            "c" => Some(Construct::Commonsense),
            _ => None,
        })
        .collect();
    let [construct] = codes.as_slice() else {
        return None;
    };
    let n = number(w)?;
    Some(n.map(|value| Intent::SetWeight {
        construct: *construct,
        value,
    }))
}

pub(super) fn clause(c: &[&str]) -> Result<Option<WeightChange>, NotUnderstood> {
    let mut used = vec![false; c.len()];
    let named = constructs(c, &mut used);
    let all = consume(
        c,
        &mut used,
        &[&["do", "not", "care", "at", "all"], &["not", "at", "all"]],
    );
    let less = consume(c, &mut used, LESS);
    let zero = consume(c, &mut used, ZERO) || all;
    let more = consume(c, &mut used, MORE);
    let construct = match named.as_slice() {
        [] if zero || less || more => {
            return Err(refuse_with(
                "more or less of what? Name a construct: layout, convenience, grouping or what other people expect",
                &["convenience matters more to me", "a bit less about layout"],
            ));
        }
        [] => return Ok(None),
        [c] => *c,
        _ => {
            return Err(refuse_with(
                format!(
                    "that names {} at once; change one at a time, e.g. 'convenience matters more, layout less'",
                    named
                        .iter()
                        .map(|c| c.title())
                        .collect::<Vec<_>>()
                        .join(" and ")
                ),
                &["convenience matters more and layout less"],
            ));
        }
    };
    if more && (less || zero) {
        return Err(refuse_with(
            format!("that says both more and less about {}", construct.title()),
            &["convenience matters more to me", "a bit less about layout"],
        ));
    }
    let direction = if zero || less {
        Direction::Less
    } else if more {
        Direction::More
    } else {
        return Err(refuse_with(
            format!("should {} matter more or less?", construct.title()),
            &["convenience matters more to me", "a bit less about layout"],
        ));
    };
    let strength = intensity(c, &used);
    Ok(Some(WeightChange {
        construct,
        direction,
        strength,
        zero,
    }))
}

pub(super) fn intensity(c: &[&str], used: &[bool]) -> f64 {
    let free = |k: usize| !used[k];
    if c.iter()
        .enumerate()
        .any(|(k, t)| free(k) && STRONG.contains(t))
    {
        2.0
    } else if c
        .iter()
        .enumerate()
        .any(|(k, t)| free(k) && WEAK.contains(t))
    {
        0.5
    } else {
        1.0
    }
}
