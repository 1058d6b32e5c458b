//! The person's rules, as an LLM read them from a demonstration (TidyBot's
//! summarisation idea): the shell asks the LLM for the rules in a sentence or two and,
//! for each object the person did not show, the receptacle r̂ those rules put it in.
//! This module conditions the commonsense score (f4) of those objects on r̂; it is pure,
//! and trusts only ids the caller has checked (anything out of range is skipped).
//!
//! **The shrinkage.** The rule counts as [`KAPPA_RULES`] observations of "o goes in r̂"
//! against the prior's one: with c the object's commonsense row as it stands after
//! [`super::personal::personalize`] (the population's, already conditioned on the
//! similar shown objects),
//!
//! `c'(o, r̂) = (c(o, r̂) + κ_r) / (1 + κ_r)` and `c'(o, r) = c(o, r) / (1 + κ_r)` for
//! r ≠ r̂,
//!
//! a convex blend of the row toward the one-hot row of r̂ with λ = κ_r / (1 + κ_r). It
//! stays in [0, 1], keeps the order of the other receptacles, and with κ_r = 1 puts r̂ on
//! top (c'(o, r̂) ≥ ½ ≥ c'(o, r), equal only when the prior was certain against the
//! rule: c(o, r̂) = 0 and c(o, r) = 1). It is one expert among four: the rule moves f4
//! only, and the planner still weighs it against f1–f3 with the person's weights.
//!
//! The pair (o, r̂) gets the note "your rule: …" — the clause of the rules that names
//! r̂, else the rules, cut to [`MAX_NOTE_CHARS`] — so explanations cite the rule. Objects
//! the person showed are never touched (what they did outranks any reading of it).

use crate::scene::Scene;

/// How many observations of "o goes in r̂" the LLM's reading of the rules counts as,
/// against the prior's one.
pub const KAPPA_RULES: f64 = 1.0;
/// Longest rule quoted in a commonsense note (characters, before the `your rule: `
/// prefix).
pub const MAX_NOTE_CHARS: usize = 80;

/// The row `c` shrunk toward the one-hot row of `r_hat` with strength `kappa` (see the
/// module documentation). `kappa` below 0 or not finite counts as 0 (nothing changes).
pub fn shrink_toward(c: &[f64], r_hat: usize, kappa: f64) -> Vec<f64> {
    let k = if kappa.is_finite() {
        kappa.max(0.0)
    } else {
        0.0
    };
    c.iter()
        .enumerate()
        .map(|(r, &x)| {
            let hit = if r == r_hat { 1.0 } else { 0.0 };
            ((x + k * hit) / (1.0 + k)).clamp(0.0, 1.0)
        })
        .collect()
}

/// Cut `text` to at most `max` characters at a word boundary, with `…` when cut.
fn cut_words(text: &str, max: usize) -> String {
    let text = text.trim();
    if text.chars().count() <= max {
        return text.to_string();
    }
    let head: String = text.chars().take(max).collect();
    let at = head
        .rfind(char::is_whitespace)
        .filter(|&k| k > max / 2)
        .unwrap_or(head.len());
    format!("{}…", head[..at].trim_end_matches([',', ';', ':', ' ']))
}

/// How a receptacle may be named in the rules: its name, and its last word ("shelf"
/// for "top shelf") when that has three letters or more and no other receptacle of the
/// room ends in it.
pub fn receptacle_aliases(scene: &Scene, r: usize) -> Vec<String> {
    let last_word = |name: &str| name.split_whitespace().last().unwrap_or("").to_lowercase();
    let Some(rec) = scene.receptacles.get(r) else {
        return Vec::new();
    };
    let name = rec.name.trim().to_lowercase();
    let last = last_word(&name);
    let mut out = vec![name.clone()];
    let shared = scene
        .receptacles
        .iter()
        .enumerate()
        .any(|(k, other)| k != r && last_word(&other.name) == last);
    if last != name && last.chars().count() >= 3 && !shared {
        out.push(last);
    }
    out.retain(|a| !a.is_empty());
    out
}

/// The note for a pair conditioned on the rules: `your rule: <clause>`, the clause the
/// sentence of `rules` that names the receptacle by one of `aliases` (lower-case; see
/// [`receptacle_aliases`]), else all of `rules`; the first letter lower-cased (unless
/// the word is an acronym), the final stop dropped, cut to [`MAX_NOTE_CHARS`] at a word
/// boundary.
pub fn rule_note(rules: &str, aliases: &[String]) -> String {
    let names_it = |s: &str| {
        let l = s.to_lowercase();
        aliases
            .iter()
            .any(|a| !a.is_empty() && l.contains(a.as_str()))
    };
    let sentences: Vec<&str> = rules
        .split(['.', ';', '!', '?', '\n'])
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    let mut clause = sentences
        .iter()
        .find(|s| names_it(s))
        .map(|s| s.to_string())
        .unwrap_or_else(|| rules.trim().trim_end_matches(['.', '!']).to_string());
    // A long sentence that lists several places: the comma clause that names this one.
    if clause.chars().count() > MAX_NOTE_CHARS
        && let Some(part) = clause.split(',').map(str::trim).find(|s| names_it(s))
    {
        clause = part.to_string();
    }
    let mut chars = clause.chars();
    let lowered = match (chars.next(), chars.next()) {
        (Some(a), Some(b)) if !b.is_uppercase() => {
            let mut s: String = a.to_lowercase().collect();
            s.push(b);
            s.extend(chars);
            s
        }
        _ => clause.clone(),
    };
    format!("your rule: {}", cut_words(&lowered, MAX_NOTE_CHARS))
}

/// Condition the commonsense of the objects not shown (`shown[o] == None`) on the
/// receptacles the rules imply, `implied` = (object, r̂) pairs (the first pair of an
/// object wins). Pairs naming a shown object, an index out of range or a receptacle
/// the object does not fit in are skipped. Returns the objects conditioned, in order.
pub fn condition_on_rules(
    scene: &mut Scene,
    shown: &[Option<usize>],
    implied: &[(usize, usize)],
    rules: &str,
) -> Vec<usize> {
    let (n, m) = (scene.n_objects(), scene.n_receptacles());
    let mut done = Vec::new();
    for &(o, r_hat) in implied {
        if o >= n || r_hat >= m || done.contains(&o) {
            continue;
        }
        // Shown objects keep what the person did; an object not in `shown` was not shown.
        if shown.get(o).copied().flatten().is_some() || !scene.fits_in(o, r_hat) {
            continue;
        }
        let row: Vec<f64> = (0..m).map(|r| scene.commonsense_score(o, r)).collect();
        for (r, c) in shrink_toward(&row, r_hat, KAPPA_RULES)
            .into_iter()
            .enumerate()
        {
            scene.set_commonsense(o, r, c);
        }
        let note = rule_note(rules, &receptacle_aliases(scene, r_hat));
        scene.commonsense_notes.insert((o, r_hat), note);
        done.push(o);
    }
    done
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::from_json_str;

    /// Three objects, three receptacles; nothing but the shirt fits in the small box.
    fn scene() -> Scene {
        let text = r#"{"id": "laundry",
            "objects": [
              {"id": "yellow_shirt", "name": "yellow shirt", "size": [0.1, 0.1, 0.1], "usage": 1},
              {"id": "dark_purple_shirt", "name": "dark purple shirt", "size": [0.1, 0.1, 0.1], "usage": 1},
              {"id": "teddy", "name": "teddy bear", "size": [0.4, 0.4, 0.4], "usage": 1}],
            "receptacles": [
              {"id": "drawer", "name": "drawer", "accessibility": 0.8, "surfaces": [{"center": [0, 0, 0.5], "extent": [0.6, 0.6]}]},
              {"id": "toy_box", "name": "toy box", "accessibility": 0.8, "surfaces": [{"center": [2, 0, 0.3], "extent": [0.6, 0.6]}]},
              {"id": "small_box", "name": "small box", "accessibility": 0.8, "surfaces": [{"center": [4, 0, 0.3], "extent": [0.2, 0.2]}]}],
            "commonsense": [
              {"object": "yellow_shirt", "receptacle": "drawer", "score": 0.6},
              {"object": "yellow_shirt", "receptacle": "toy_box", "score": 0.2},
              {"object": "yellow_shirt", "receptacle": "small_box", "score": 0.2},
              {"object": "dark_purple_shirt", "receptacle": "drawer", "score": 0.3},
              {"object": "dark_purple_shirt", "receptacle": "toy_box", "score": 0.8},
              {"object": "dark_purple_shirt", "receptacle": "small_box", "score": 0.4},
              {"object": "teddy", "receptacle": "drawer", "score": 1.0},
              {"object": "teddy", "receptacle": "toy_box", "score": 0.0},
              {"object": "teddy", "receptacle": "small_box", "score": 0.0}]}"#;
        from_json_str(text, "laundry.json").expect("the test scene is valid")
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    const RULES: &str = "Shirts go in the drawer. Toys go in the toy box.";

    #[test]
    fn the_shrinkage_is_the_documented_one() {
        let c = [0.3, 0.8, 0.4];
        let out = shrink_toward(&c, 0, 1.0);
        assert!(
            close(out[0], 0.65) && close(out[1], 0.4) && close(out[2], 0.2),
            "{out:?}"
        );
        // κ = 0 (or nonsense) changes nothing; a huge κ is the one-hot row.
        assert_eq!(shrink_toward(&c, 0, 0.0), c.to_vec());
        assert_eq!(shrink_toward(&c, 0, f64::NAN), c.to_vec());
        let big = shrink_toward(&c, 2, 1e12);
        assert!(big[2] > 0.999 && big[0] < 1e-9, "{big:?}");
        // With κ_r = 1, r̂ is never below another receptacle, for any row in [0, 1].
        for a in [0.0, 0.2, 0.5, 1.0] {
            for b in [0.0, 0.3, 0.7, 1.0] {
                let o = shrink_toward(&[a, b], 0, KAPPA_RULES);
                assert!(o[0] >= o[1] - 1e-12, "{a} {b}: {o:?}");
                assert!(o.iter().all(|x| (0.0..=1.0).contains(x)));
            }
        }
    }

    #[test]
    fn unshown_objects_follow_the_rule_and_cite_it() {
        let mut s = scene();
        let before = s.clone();
        let shown = vec![Some(0), None, None];
        let (shirt, teddy) = (1, 2);
        let done = condition_on_rules(&mut s, &shown, &[(shirt, 0), (teddy, 1)], RULES);
        assert_eq!(done, vec![shirt, teddy]);
        // The dark purple shirt: the population said toy box (0.8), the rule says drawer.
        assert!(close(s.commonsense_score(shirt, 0), (0.3 + 1.0) / 2.0));
        assert!(close(s.commonsense_score(shirt, 1), 0.4));
        assert!(close(s.commonsense_score(shirt, 2), 0.2));
        assert!(s.commonsense_score(shirt, 0) > s.commonsense_score(shirt, 1));
        assert_eq!(
            s.commonsense_notes.get(&(shirt, 0)).map(String::as_str),
            Some("your rule: shirts go in the drawer")
        );
        // The teddy: the prior was certain against the rule; they now tie at ½.
        assert!(close(s.commonsense_score(teddy, 1), 0.5));
        assert!(close(s.commonsense_score(teddy, 0), 0.5));
        assert_eq!(
            s.commonsense_notes.get(&(teddy, 1)).map(String::as_str),
            Some("your rule: toys go in the toy box")
        );
        // The shown shirt is untouched.
        for r in 0..3 {
            assert_eq!(s.commonsense_score(0, r), before.commonsense_score(0, r));
        }
        assert!(!s.commonsense_notes.keys().any(|&(o, _)| o == 0));
    }

    #[test]
    fn bad_pairs_are_skipped_and_the_first_pair_wins() {
        let mut s = scene();
        let before = s.clone();
        let shown = vec![Some(0), None, None];
        let implied = [
            (0, 1), // a shown object
            (7, 0), // no such object
            (1, 9), // no such receptacle
            (2, 2), // the teddy does not fit in the small box
            (1, 2), // the first pair of the shirt wins…
            (1, 0), // …so this one is ignored
        ];
        let done = condition_on_rules(&mut s, &shown, &implied, RULES);
        assert_eq!(done, vec![1]);
        assert!(close(s.commonsense_score(1, 2), (0.4 + 1.0) / 2.0));
        assert!(close(s.commonsense_score(1, 0), 0.15));
        for r in 0..3 {
            assert_eq!(s.commonsense_score(0, r), before.commonsense_score(0, r));
            assert_eq!(s.commonsense_score(2, r), before.commonsense_score(2, r));
        }
        // No rule names the small box: the note quotes the rules, cut short.
        let note = s.commonsense_notes.get(&(1, 2)).unwrap();
        assert!(
            note.starts_with("your rule: shirts go in the drawer"),
            "{note}"
        );
        // A `shown` shorter than the scene reads as "not shown"; nothing to do is fine.
        let mut t = scene();
        assert_eq!(condition_on_rules(&mut t, &[], &[(0, 0)], RULES), vec![0]);
        assert!(condition_on_rules(&mut t, &[], &[], RULES).is_empty());
    }

    fn names(xs: &[&str]) -> Vec<String> {
        xs.iter().map(|x| x.to_string()).collect()
    }

    #[test]
    fn notes_are_short_and_pick_the_clause_that_names_the_place() {
        let s = scene();
        assert_eq!(receptacle_aliases(&s, 0), names(&["drawer"]));
        // "box" would also name the small box: only the full name counts.
        assert_eq!(receptacle_aliases(&s, 1), names(&["toy box"]));
        assert!(receptacle_aliases(&s, 9).is_empty());
        assert_eq!(
            rule_note("Shirts in the drawer, toys in the box", &names(&["box"])),
            "your rule: shirts in the drawer, toys in the box"
        );
        assert_eq!(
            rule_note(
                "Keep shirts in the drawer; TV remotes on the shelf.",
                &names(&["top shelf", "shelf"])
            ),
            "your rule: TV remotes on the shelf"
        );
        let long = format!(
            "Everything the person wears, {} goes in the drawer, and toys in the box",
            "from socks and scarves to shirts and jumpers of every colour and size,"
        );
        assert_eq!(
            rule_note(&long, &names(&["box"])),
            "your rule: and toys in the box"
        );
        let rambling = "word ".repeat(60);
        let note = rule_note(&rambling, &names(&["cupboard"]));
        assert!(
            note.chars().count() <= "your rule: ".len() + MAX_NOTE_CHARS + 1,
            "{note}"
        );
        assert!(note.ends_with('…'), "{note}");
        assert_eq!(rule_note("", &names(&["drawer"])), "your rule: ");
    }
}
