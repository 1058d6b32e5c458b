//! Receptacles named by where they are. "Top shelf", "middle shelf" and "bottom shelf",
//! or "drawer one" and "drawer two", say nothing of what each of them holds: their names
//! differ only in words of place, order or label ([`PLACE_WORDS`], numbers, single
//! letters). An object's name is nonetheless a little nearer one of them than the other
//! (all-MiniLM-L6-v2 puts "thimble" at 0.30 to "top shelf" and 0.20 to "bottom shelf"),
//! and the names' commonsense, which reads ±0.15 of cosine as ±0.5, would take that noise
//! for a preference, as would the receptacles' prototypes.
//!
//! So the receptacles whose names are the same but for such words form a group
//! ([`PlaceGroups::of`]), and an object's cosines to the members of a group are pooled
//! to their mean ([`PlaceGroups::pool`]): the names still tell the group from the other receptacles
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

/// The groups of a room's receptacles whose names are the same but for words of place,
/// order or label. Two receptacles whose names are wholly such words ("left", "right")
/// are one group; a name that differs otherwise ("pen pot") is alone.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceGroups {
    /// The groups of two or more receptacles.
    groups: Vec<Vec<usize>>,
    receptacles: usize,
}

impl PlaceGroups {
    /// Group the receptacles named `names`.
    pub fn of(names: &[&str]) -> PlaceGroups {
        let mut by_what: Vec<(Vec<String>, Vec<usize>)> = Vec::new();
        for (r, name) in names.iter().enumerate() {
            let what = what_it_is(name);
            match by_what.iter_mut().find(|(w, _)| *w == what) {
                Some((_, members)) => members.push(r),
                None => by_what.push((what, vec![r])),
            }
        }
        PlaceGroups {
            groups: by_what
                .into_iter()
                .map(|(_, m)| m)
                .filter(|m| m.len() > 1)
                .collect(),
            receptacles: names.len(),
        }
    }

    /// The groups of two or more receptacles, each in the room's order.
    pub fn groups(&self) -> &[Vec<usize>] {
        &self.groups
    }

    /// The other members of receptacle r's group (empty when it is alone).
    pub fn others(&self, r: usize) -> Vec<usize> {
        self.groups
            .iter()
            .find(|g| g.contains(&r))
            .map(|g| g.iter().copied().filter(|&q| q != r).collect())
            .unwrap_or_default()
    }

    /// Replace an object's cosines to the receptacles of each group by their mean
    /// (`cos` over the same receptacles; nothing changes when its length differs).
    pub fn pool(&self, cos: &mut [f32]) {
        if cos.len() != self.receptacles {
            return;
        }
        for g in &self.groups {
            let mean = g.iter().map(|&r| cos[r]).sum::<f32>() / g.len() as f32;
            for &r in g {
                cos[r] = mean;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_differ_only_in_place_form_a_group() {
        assert_eq!(
            PlaceGroups::of(&["top shelf", "middle shelf", "bottom shelf"]).groups(),
            [vec![0, 1, 2]]
        );
        assert_eq!(
            PlaceGroups::of(&["left drawer", "right drawer", "pen pot"]).groups(),
            [vec![0, 1]]
        );
        assert_eq!(
            PlaceGroups::of(&["Drawer 1", "drawer 2", "box A", "Box b"]).groups(),
            [vec![0, 1], vec![2, 3]]
        );
        // What a receptacle holds, or is, tells it apart.
        assert!(
            PlaceGroups::of(&["paper bin", "plastic bin", "shoe rack", "whites basket"])
                .groups()
                .is_empty()
        );
        assert_eq!(PlaceGroups::of(&["left", "right"]).groups(), [vec![0, 1]]);
        assert!(PlaceGroups::of(&[]).groups().is_empty());
        assert_eq!(PlaceGroups::of(&["a", "b", "shelf c"]).others(1), vec![0]);
    }

    #[test]
    fn cosines_within_a_group_are_pooled_to_their_mean() {
        let groups = PlaceGroups::of(&["top shelf", "pen pot", "bottom shelf"]);
        let mut cos = [0.30f32, 0.50, 0.20];
        groups.pool(&mut cos);
        assert!((cos[0] - 0.25).abs() < 1e-6 && (cos[2] - 0.25).abs() < 1e-6);
        assert_eq!(cos[1], 0.50);
        // A table of the wrong length is left as it is.
        let mut short = [0.3f32, 0.2];
        groups.pool(&mut short);
        assert_eq!(short, [0.3, 0.2]);
    }
}
