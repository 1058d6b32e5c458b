//! Commands: help, quit, undo, replan, show weights, what changed, reset.

use super::words::{has, join, strip_politeness};
use crate::dialogue::intent::Intent;

pub(super) fn command(w: &[&str]) -> Option<Intent> {
    let w = strip_politeness(w);
    let t = join(w);
    let is = |list: &[&str]| list.contains(&t.as_str());
    if (has(w, &["reset"]) || has(w, &["questionnaire"]))
        && !has(w, &["not"])
        && (w.len() <= 8)
        && (has(w, &["reset"])
            || ["back", "restore", "return", "use"]
                .iter()
                .any(|x| w.contains(x)))
    {
        return Some(Intent::ResetWeights);
    }
    if is(&[
        "help",
        "h",
        "what can i say",
        "what can you do",
        "commands",
        "examples",
        "how does this work",
    ]) {
        return Some(Intent::Help);
    }
    if is(&[
        "quit",
        "exit",
        "bye",
        "goodbye",
        "q",
        "i am done",
        "stop",
        "bye bye",
    ]) {
        return Some(Intent::Quit);
    }
    if is(&[
        "undo",
        "undo that",
        "undo the last change",
        "undo last change",
        "go back",
        "take that back",
        "revert",
        "revert that",
    ]) {
        return Some(Intent::Undo);
    }
    if is(&[
        "replan",
        "plan",
        "plan again",
        "re plan",
        "make a new plan",
        "redo the plan",
        "recompute",
        "update the plan",
        "new plan",
    ]) {
        return Some(Intent::Replan);
    }
    if is(&[
        "show weights",
        "show my weights",
        "show the weights",
        "weights",
        "my weights",
        "what are my weights",
        "what are the weights",
        "current weights",
        "show preferences",
        "show my preferences",
    ]) {
        return Some(Intent::ShowWeights);
    }
    if is(&[
        "what changed",
        "what has changed",
        "what did you change",
        "what moved",
        "what is different",
        "changes",
        "diff",
        "what did change",
    ]) {
        return Some(Intent::WhatChanged);
    }
    None
}
