//! Understanding one utterance: the commands, then questions, placement rules, usage
//! facts and re-weighting, in that order; else a refusal with the nearest examples.

use super::reading_types::{Context, NotUnderstood, Parsed, Reading, refuse, refuse_with};
use super::words::{self, normalize};
use super::{commands, placement, questions, usage, weights};
use crate::dialogue::examples::EXAMPLES;
use crate::dialogue::semantic::{Embeddings, ranked};
use crate::scene::Scene;

/// Understand one utterance.
pub fn understand(text: &str, cx: &Context) -> Reading {
    let owned = normalize(text);
    let w: Vec<&str> = owned.iter().map(String::as_str).collect();
    if w.iter().all(|x| *x == ",") {
        return Reading::Refuse(refuse("say something, for example one of these"));
    }
    let asked = words::is_question(text, &w);
    if let Some(i) = commands::command(&w) {
        return Reading::Intent(i);
    }
    let w = words::strip_politeness(&w);
    let stages: [&dyn Fn() -> Option<Reading>; 4] = [
        &|| questions::question(w, asked, cx),
        &|| placement::placement(w, cx),
        &|| usage::usage(w, cx, text),
        &|| weights::weights(w, cx),
    ];
    for stage in stages {
        if let Some(r) = stage() {
            return r;
        }
    }
    Reading::Refuse(nearest_examples(
        text,
        cx,
        "that doesn't fit anything I can change: I can change how much each construct matters, note how often you use things, pin or ban places, and explain the plan",
    ))
}

/// A refusal that offers the two examples nearest to what was said (by similarity,
/// when vectors are available), else the usual examples.
fn nearest_examples(text: &str, cx: &Context, reason: &str) -> NotUnderstood {
    let scored: Vec<(&str, f32)> = EXAMPLES
        .iter()
        .filter_map(|e| cx.vectors.similarity(text, e).map(|s| (*e, s)))
        .collect();
    if scored.len() == EXAMPLES.len() {
        let best = ranked(scored);
        return refuse_with(
            reason,
            &best.iter().take(2).map(|(e, _)| *e).collect::<Vec<_>>(),
        );
    }
    refuse(reason)
}

/// Parse one utterance with the grammar and the lexical name matcher only (no vectors,
/// no conversation): an intent, or why not (a question back is returned as its text).
pub fn parse(text: &str, scene: &Scene) -> Parsed {
    let none = Embeddings::none();
    match understand(text, &Context::plain(scene, &none)) {
        Reading::Intent(i) => Ok(i),
        Reading::Refuse(e) => Err(e),
        Reading::Ask(q) => Err(NotUnderstood {
            reason: q.text,
            suggestions: Vec::new(),
        }),
    }
}

/// The texts whose vectors would help to understand `text` (the driver embeds them and
/// adds them to the conversation's vectors before the line is handled).
pub fn texts_to_embed(text: &str, cx: &Context) -> Vec<String> {
    cx.vectors.take_missing();
    let _ = understand(text, cx);
    cx.vectors.take_missing()
}
