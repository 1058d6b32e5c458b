//! A person's weights in plain words, for the profile summary (`profile show`, the end
//! of the questionnaire, the TUI's profile screen).

use crate::constructs::{Construct, Weights};

/// Weights closer than this count as equal in the plain-words summary.
pub const TIE: f64 = 0.01;

/// "You put habitual convenience first, then spatial practicality, then semantic
/// coherence; commonsense appropriateness matters least to you." Constructs whose
/// weights are within `TIE` of their neighbour's form one group ("A, B and C first"),
/// and every construct is named exactly once.
pub fn plain_words(w: &Weights) -> String {
    let mut cs = Construct::ALL;
    cs.sort_by(|a, b| w.get(*b).total_cmp(&w.get(*a)));
    let mut groups: Vec<Vec<Construct>> = Vec::new();
    for c in cs {
        match groups.last_mut() {
            Some(g) if g.last().is_some_and(|&p| w.get(p) - w.get(c) < TIE) => g.push(c),
            _ => groups.push(vec![c]),
        }
    }
    if groups.len() == 1 {
        return "You weigh all four about equally.".into();
    }
    let names = |g: &[Construct]| {
        let t: Vec<&str> = g.iter().map(|c| c.title()).collect();
        match t.split_last() {
            Some((last, [])) => (*last).to_string(),
            Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
            None => String::new(),
        }
    };
    let (last, rest) = groups.split_last().unwrap_or((&groups[0], &[]));
    let mut s = format!("You put {} first", names(&rest[0]));
    for g in &rest[1..] {
        s.push_str(&format!(", then {}", names(g)));
    }
    let verb = if last.len() == 1 { "matters" } else { "matter" };
    s.push_str(&format!("; {} {verb} least to you.", names(last)));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(raw: [f64; 4]) -> String {
        plain_words(&Weights::new(raw).unwrap())
    }

    #[test]
    fn every_construct_is_named_once() {
        assert_eq!(
            words([0.3, 0.4, 0.2, 0.1]),
            "You put habitual convenience first, then spatial practicality, then semantic coherence; commonsense appropriateness matters least to you."
        );
        assert_eq!(words([1.0; 4]), "You weigh all four about equally.");
        assert_eq!(
            words([0.35, 0.35, 0.15, 0.15]),
            "You put spatial practicality and habitual convenience first; semantic coherence and commonsense appropriateness matter least to you."
        );
        // A three-way tie at the top leaves nobody out.
        assert_eq!(
            words([0.3, 0.3, 0.3, 0.1]),
            "You put spatial practicality, habitual convenience and semantic coherence first; commonsense appropriateness matters least to you."
        );
        assert_eq!(
            words([0.4, 0.2, 0.2, 0.2]),
            "You put spatial practicality first; habitual convenience, semantic coherence and commonsense appropriateness matter least to you."
        );
        for raw in [
            [0.3, 0.3, 0.3, 0.1],
            [0.1, 0.3, 0.3, 0.3],
            [0.5, 0.2, 0.2, 0.1],
        ] {
            let s = words(raw);
            for c in Construct::ALL {
                assert_eq!(s.matches(c.title()).count(), 1, "{s}");
            }
        }
    }
}
