//! Questions: "why is the kettle there?", "why not the drawers?", "what about …".

use super::spans::{content, object_of, place_of, split_prep};
use super::words::starts;
use super::{Parsed, refuse_with};
use crate::dialogue::intent::Intent;
use crate::scene::Scene;

pub(super) fn question(w: &[&str], scene: &Scene) -> Option<Parsed> {
    let why = starts(w, &["why"]) || starts(w, &["how", "come"]);
    let where_ = starts(w, &["where"]) || starts(w, &["explain"]);
    let about = starts(w, &["what", "about"]) || starts(w, &["how", "about"]);
    if !(why || where_ || about) {
        return None;
    }
    let words = content(w);
    let (x, y) = match split_prep(&words) {
        Some((x, _, y)) => (x.to_vec(), y.to_vec()),
        None => (words.clone(), Vec::new()),
    };
    let negated = w.contains(&"not") || about;
    Some(if negated {
        why_not(scene, &words, &x, &y)
    } else if x.is_empty() {
        Err(refuse_with(
            "which object? Ask, for example, 'why is the kettle on the countertop?'",
            &[
                "why is the kettle on the countertop?",
                "why not the drawers?",
            ],
        ))
    } else {
        object_of(scene, &x).map(|object| Intent::WhyHere { object })
    })
}

pub(super) fn why_not(scene: &Scene, words: &[&str], x: &[&str], y: &[&str]) -> Parsed {
    // "why not the drawers?": no preposition, the words name the place.
    let (x, y) = if y.is_empty() {
        (&[][..], words)
    } else {
        (x, y)
    };
    if y.is_empty() {
        return Err(refuse_with(
            "which place? Ask, for example, 'why not the drawers?'",
            &[
                "why not the drawers?",
                "why not put the kettle in the drawers?",
            ],
        ));
    }
    let receptacle = place_of(scene, y)?;
    let object = if x.is_empty() {
        None
    } else {
        Some(object_of(scene, x)?)
    };
    Ok(Intent::WhyNot { object, receptacle })
}
