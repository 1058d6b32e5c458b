//! Receptacles named by where they are. "Top shelf", "middle shelf" and "bottom shelf",
//! or "drawer one" and "drawer two", say nothing of what each of them holds: their names
//! differ only in words of place, order or label ([`PLACE_WORDS`], numbers, single
//! letters). An object's name is nonetheless a little nearer one of them than the other
//! (all-MiniLM-L6-v2 puts "thimble" at 0.30 to "top shelf" and 0.20 to "bottom shelf"),
//! and the names' commonsense, which reads ±0.15 of cosine as ±0.5, would take that noise
//! for a preference, as would the receptacles' prototypes.
//!
//! So the receptacles whose names are the same but for such words form a group
//! ([`place_groups`]), and an object's cosines to the members of a group are pooled to
//! their mean ([`pool`]): the names still tell the group from the other receptacles
//! ("pen pot" from "left drawer" and "right drawer"), not its members from each other.
//! Only the person's examples do that.

/// Words that say where a receptacle is, or which one of several it is, rather than what
/// it holds.
pub const PLACE_WORDS: &[&str] = &[
    "top", "middle", "bottom", "upper", "lower", "left", "right", "centre", "center", "central",
    "front", "back", "rear", "inner", "outer", "high", "low", "first", "second", "third", "fourth",
    "fifth", "sixth", "seventh", "eighth", "ninth", "tenth", "last", "one", "two", "three", "four",
    "five", "six", "seven", "eight", "nine", "ten",
];

/// Is this word of a name one of place, order or label?
fn is_place_word(w: &str) -> bool {
    PLACE_WORDS.contains(&w)
        || w.chars().all(|c| c.is_ascii_digit())
        || (w.chars().count() == 1 && w.chars().all(char::is_alphabetic))
}

/// The words of a name that say what the receptacle is ("shelf" of "top shelf").
fn what_it_is(name: &str) -> Vec<String> {
    crate::text::words(name)
        .into_iter()
        .filter(|w| !is_place_word(w))
        .collect()
}

/// For each receptacle, the first receptacle whose name is the same as its own but for
/// words of place, order or label (itself when there is none before it): a group is the
/// receptacles that share this index. Two receptacles whose names are wholly such words
/// ("left", "right") are one group; a name that differs otherwise ("pen pot") is its own.
pub fn place_groups(names: &[&str]) -> Vec<usize> {
    let what: Vec<Vec<String>> = names.iter().map(|n| what_it_is(n)).collect();
    (0..names.len())
        .map(|r| (0..r).find(|&q| what[q] == what[r]).unwrap_or(r))
        .collect()
}

/// Replace an object's cosines to the receptacles of each group by their mean (`cos`
/// and `groups` are over the same receptacles; nothing changes when their lengths
/// differ).
pub fn pool(cos: &mut [f32], groups: &[usize]) {
    if cos.len() != groups.len() {
        return;
    }
    for g in 0..groups.len() {
        let members: Vec<usize> = (0..groups.len()).filter(|&r| groups[r] == g).collect();
        if members.len() < 2 {
            continue;
        }
        let mean = members.iter().map(|&r| cos[r]).sum::<f32>() / members.len() as f32;
        for r in members {
            cos[r] = mean;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_differ_only_in_place_form_a_group() {
        assert_eq!(
            place_groups(&["top shelf", "middle shelf", "bottom shelf"]),
            vec![0, 0, 0]
        );
        assert_eq!(
            place_groups(&["left drawer", "right drawer", "pen pot"]),
            vec![0, 0, 2]
        );
        assert_eq!(
            place_groups(&["Drawer 1", "drawer 2", "box A", "Box b"]),
            vec![0, 0, 2, 2]
        );
        // What a receptacle holds, or is, tells it apart.
        assert_eq!(
            place_groups(&["paper bin", "plastic bin", "shoe rack", "whites basket"]),
            vec![0, 1, 2, 3]
        );
        assert_eq!(place_groups(&["left", "right"]), vec![0, 0]);
        assert_eq!(place_groups(&[]), Vec::<usize>::new());
    }

    #[test]
    fn cosines_within_a_group_are_pooled_to_their_mean() {
        let groups = place_groups(&["top shelf", "pen pot", "bottom shelf"]);
        let mut cos = [0.30f32, 0.50, 0.20];
        pool(&mut cos, &groups);
        assert!((cos[0] - 0.25).abs() < 1e-6 && (cos[2] - 0.25).abs() < 1e-6);
        assert_eq!(cos[1], 0.50);
        // A table of the wrong length is left as it is.
        let mut short = [0.3f32, 0.2];
        pool(&mut short, &groups);
        assert_eq!(short, [0.3, 0.2]);
    }
}
