//! How the conversation words things: weights, numbers, changes and help. Everything a
//! person reads names objects and places by their names (with "in" or "on" as the place
//! takes), never by ids.

use crate::constructs::{Construct, Weights};
use crate::dialogue::parse::{EXAMPLES, NotUnderstood};
use crate::explain::preposition;
use crate::profile::Change;
use crate::questionnaire::{ITEMS, LIKERT};
use crate::scene::Scene;

/// "spatial 0.37, habitual 0.29, semantic 0.17, commonsense 0.17"
pub fn weights_line(w: &Weights) -> String {
    Construct::ALL
        .iter()
        .map(|c| format!("{} {:.2}", c.key(), w.get(*c)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// "spatial 0.37 → 0.31, habitual 0.29 → 0.40, …"
pub fn weights_diff(a: &Weights, b: &Weights) -> String {
    Construct::ALL
        .iter()
        .map(|c| format!("{} {:.2} → {:.2}", c.key(), a.get(*c), b.get(*c)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether two weight vectors are the same to 1e-9.
pub fn same_weights(a: &Weights, b: &Weights) -> bool {
    a.as_array()
        .iter()
        .zip(b.as_array())
        .all(|(x, y)| (x - y).abs() < 1e-9)
}

/// A count or rate without trailing zeros ("7", "0.5", "3.25").
pub fn fmt_num(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// A reward, to three decimals.
pub fn fmt_r(x: f64) -> String {
    format!("{x:.3}")
}

/// The object's name, or `?` for an index the scene does not have.
pub fn object_name(scene: &Scene, o: usize) -> &str {
    scene.objects.get(o).map_or("?", |x| x.name.as_str())
}

/// "in the drawers", "on the kitchen island": the receptacle with its preposition.
pub fn at_place(scene: &Scene, r: usize) -> String {
    match scene.receptacles.get(r) {
        Some(rec) => format!("{} the {}", preposition(rec), rec.name),
        None => "somewhere unknown".into(),
    }
}

/// "the apples, the bananas and the cracker box".
pub fn listed(names: &[String]) -> String {
    let names: Vec<String> = names.iter().map(|n| format!("the {n}")).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        Some((last, _)) => last.clone(),
        None => String::new(),
    }
}

/// The name of the object with this id, falling back to the id itself.
fn object_named<'a>(scene: &'a Scene, id: &'a str) -> &'a str {
    scene
        .object_index(id)
        .map_or(id, |o| scene.objects[o].name.as_str())
}

/// The name of the receptacle with this id, falling back to the id itself.
fn receptacle_named<'a>(scene: &'a Scene, id: &'a str) -> &'a str {
    scene
        .receptacle_index(id)
        .map_or(id, |r| scene.receptacles[r].name.as_str())
}

/// A short description of a change, with names ("pin of the kettle to the kitchen
/// island"); `words` are the person's own, when the change has no better name.
pub fn describe_change(scene: &Scene, change: &Change, words: Option<&str>) -> String {
    let o = |id: &str| object_named(scene, id).to_string();
    let r = |id: &str| receptacle_named(scene, id).to_string();
    match change {
        Change::WeightsSet { .. } => match words {
            Some(w) => format!("weight change (\"{w}\")"),
            None => "weight change".into(),
        },
        Change::WeightsReset => "reset of the weights to your questionnaire's".into(),
        Change::UsageSet { object, .. } => format!("usage of the {}", o(object)),
        Change::Pin { object, receptacle } => {
            format!("pin of the {} to the {}", o(object), r(receptacle))
        }
        Change::Unpin { object } => format!("unpinning of the {}", o(object)),
        Change::Ban { object, receptacle } => {
            format!("ban of the {} from the {}", o(object), r(receptacle))
        }
        Change::Unban { object, receptacle } => {
            format!("lifted ban of the {} from the {}", o(object), r(receptacle))
        }
        Change::BanAll {
            objects,
            receptacle,
        } => {
            let names: Vec<String> = objects.iter().map(|id| o(id)).collect();
            format!("ban of {} from the {}", listed(&names), r(receptacle))
        }
        Change::Answer { item, value } => {
            let text = ITEMS
                .iter()
                .find(|it| it.id == *item)
                .map_or(*item, |it| it.text);
            let label = LIKERT[usize::from(*value).saturating_sub(1).min(4)];
            format!("answer {value} ({label}) to “{text}”")
        }
        Change::QuestionnaireRestart => "restart of the questionnaire".into(),
        Change::Undo => "undo".into(),
        Change::Imported { .. } => "profile import".into(),
        Change::DemoAdd { placements, .. } => match words {
            Some(w) => format!(
                "demonstration of the room ({} object{}: \"{w}\")",
                placements.len(),
                if placements.len() == 1 { "" } else { "s" }
            ),
            None => "demonstration of the room".into(),
        },
        Change::DemoDelete { .. } => "deletion of a demonstration".into(),
    }
}

/// The "help" text.
pub fn help_text() -> String {
    let examples: Vec<String> = EXAMPLES.iter().map(|e| format!("  {e}")).collect();
    format!(
        "Tell me what matters to you, how you use things, or where things must (not) go; ask why. For example:\n{}",
        examples.join("\n")
    )
}

/// What to say when an utterance was not understood, with examples.
pub fn not_understood(e: &NotUnderstood, after_llm: bool) -> String {
    let lead = if after_llm {
        "Neither the language model nor the built-in rules understood that"
    } else {
        "Sorry, I didn't understand that"
    };
    let reason = e
        .reason
        .strip_prefix("I didn't understand that; ")
        .unwrap_or(&e.reason);
    let stop = if reason.ends_with(['.', '?', '!']) {
        ""
    } else {
        "."
    };
    let mut text = format!("{lead}: {reason}{stop}");
    if !e.suggestions.is_empty() {
        let shown: Vec<String> = e
            .suggestions
            .iter()
            .take(8)
            .map(|s| format!("  {s}"))
            .collect();
        text.push_str(&format!("\nYou could say:\n{}", shown.join("\n")));
    }
    text
}
