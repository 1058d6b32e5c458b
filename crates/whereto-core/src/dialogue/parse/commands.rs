//! Commands: help, quit, undo ("go back to how it was", "put it back"), replan, show
//! weights, what matters most, what changed, reset to the questionnaire, and "use what
//! you learned" (adopt the weights inferred from the person's demonstrations).

use super::words::{has, join, strip_politeness};
use crate::dialogue::intent::Intent;

const HELP: &[&str] = &[
    "help",
    "h",
    "what can i say",
    "what can i ask",
    "what do you understand",
    "what can i tell you",
    "what can you do",
    "what can i do",
    "what do i say",
    "commands",
    "examples",
    "how does this work",
    "how do i use this",
    "what are my options",
];

const QUIT: &[&str] = &[
    "quit",
    "exit",
    "bye",
    "goodbye",
    "good bye",
    "q",
    "i am done",
    "i am finished",
    "that will do for today",
    "that will do for now",
    "ta ra",
    "tara",
    "cheerio",
    "night night",
    "see you later",
    "i am off",
    "i am all done",
    "that is all for now",
    "that will do",
    "good night",
    "later",
    "cya",
    "stop",
    "bye bye",
    "that is all",
    "that is it",
    "see you",
    "we are done",
    "all done",
    "done",
];

const UNDO: &[&str] = &[
    "undo",
    "undo that",
    "undo it",
    "undo this",
    "undo the last change",
    "undo last change",
    "undo my last change",
    "undo the last thing",
    "go back",
    "go back one step",
    "go back to how it was",
    "go back to the way it was",
    "go back to what it was",
    "go back to before",
    "put it back",
    "put it back how it was",
    "put it back the way it was",
    "put that back",
    "put things back",
    "put everything back",
    "change it back",
    "change that back",
    "take that back",
    "take it back",
    "revert",
    "revert that",
    "revert it",
    "revert the last change",
    "reverse that",
    "scratch that",
    "scratch that last one",
    "scratch the last one",
    "undo the last one",
    "forget the last one",
    "forget the last change",
    "go back to before that",
    "forget that",
    "forget it",
    "never mind that",
    "cancel that",
    "cancel the last change",
    "oops",
    "oops undo",
    "that was a mistake",
    "i did not mean that",
    "i did not mean it",
    "back to how it was",
    "back to before",
    "make it like before",
    "restore it",
    "restore the previous plan",
    "restore the last plan",
];

const REPLAN: &[&str] = &[
    "replan",
    "plan",
    "plan again",
    "plan it again",
    "re plan",
    "make a new plan",
    "redo the plan",
    "recompute",
    "update the plan",
    "new plan",
    "try again",
    "rearrange",
    "re arrange",
    "rearrange everything",
    "run it again",
    "have another go",
    "have another go at it",
    "have another go at placing everything",
    "have another go at placing things",
    "another go",
    "sort it all out again",
    "sort it out again",
    "sort everything out again",
    "do it again",
    "try that again",
    "go again",
    "redo it",
    "redo",
    "rearrange it all",
    "work it out again",
];

const SHOW_WEIGHTS: &[&str] = &[
    "show weights",
    "show my weights",
    "show the weights",
    "weights",
    "my weights",
    "what are my weights",
    "what are the weights",
    "what are my current weights",
    "current weights",
    "show preferences",
    "show my preferences",
    "what are my preferences",
    "my preferences",
    "show my profile",
    "my profile",
    "what is my profile",
    "how much does each thing matter",
    "how much does each construct matter",
    "how are things weighted",
    "how is it weighted",
    "how is everything weighted",
    "what are the current weights",
    "show me my weights",
    "show me the weights",
    "what do my weights look like",
    "what are the numbers",
    "what are the numbers looking like",
    "show me the numbers",
    "show the numbers",
    "where do my weights stand",
    "what are my settings",
];

const WHAT_MATTERS: &[&str] = &[
    "what matters most to me",
    "what matters most",
    "what matters to me",
    "what matters to me most",
    "what do i care about most",
    "what do i care about",
    "what do i care most about",
    "what is most important to me",
    "what is the most important thing to me",
    "what is important to me",
    "what is my top priority",
    "what is my priority",
    "what are my priorities",
    "what do i value most",
    "what counts most for me",
    "what counts most",
    "which construct matters most",
    "which matters most",
    "what is my biggest priority",
];

const WHAT_CHANGED: &[&str] = &[
    "what changed",
    "what has changed",
    "what did you change",
    "what did that change",
    "what moved",
    "what has moved",
    "what did you move",
    "which things moved",
    "what is different",
    "what is different now",
    "changes",
    "diff",
    "what did change",
    "show me the changes",
    "show the changes",
    "show changes",
    "what is different from before",
    "what is new",
    "what moved around",
    "what got moved",
];

/// Verbs of taking up what was learned ("use", "adopt", "go with").
const ADOPT: &[&str] = &[
    "use", "adopt", "apply", "take", "try", "switch", "go", "plan",
];
/// What was learned ("what you learned", "the inferred weights").
const LEARNED: &[&str] = &["learned", "learnt", "inferred"];
/// What the person showed ("what I showed you", "my demonstration").
const SHOWN: &[&str] = &[
    "showed",
    "shown",
    "show",
    "demonstration",
    "demonstrations",
    "demo",
    "demonstrated",
    "arranged",
    "arrangement",
];

/// "use what you learned", "adopt the learned weights", "learn from what I showed you",
/// "use the weights from my demonstration": a short utterance that takes up what was
/// learned from the person's demonstration, with no negation.
fn is_use_learned(w: &[&str]) -> bool {
    if w.is_empty() || w.len() > 12 || w.contains(&"not") || w.contains(&"never") {
        return false;
    }
    let any = |list: &[&str]| w.iter().any(|t| list.contains(t));
    let adopt = any(ADOPT);
    let learned = any(LEARNED) || has(w, &["worked", "out"]);
    let learn_from_shown = has(w, &["learn", "from"]) && any(SHOWN);
    let weights_shown = adopt && w.contains(&"weights") && any(SHOWN);
    (adopt && learned) || learn_from_shown || weights_shown
}

fn is_reset(w: &[&str]) -> bool {
    let about_answers = ["questionnaire", "survey", "quiz", "answers", "questions"]
        .iter()
        .any(|x| w.contains(x));
    (has(w, &["reset"]) || about_answers)
        && !has(w, &["not"])
        && (w.len() <= 12)
        && (has(w, &["reset"])
            || [
                "back", "restore", "return", "use", "over", "start", "revert",
            ]
            .iter()
            .any(|x| w.contains(x)))
}

/// A command, when the whole utterance is one.
pub(super) fn command(w: &[&str]) -> Option<Intent> {
    if let Some(i) = whole(w) {
        return Some(i);
    }
    // "bye, I'm done", "ok, undo that": every clause the same command (or filler).
    let clauses: Vec<&[&str]> = w.split(|t| *t == ",").filter(|c| !c.is_empty()).collect();
    if clauses.len() > 1 {
        let read: Vec<Option<Intent>> = clauses.iter().map(|c| whole(c)).collect();
        // "I'm a bit lost, what can I say?": a short aside, then the command.
        if let Some(Some(last)) = read.last()
            && clauses[..clauses.len() - 1]
                .iter()
                .all(|c| c.len() <= 5 && c.iter().all(|t| ASIDE.contains(t)))
        {
            return Some(last.clone());
        }
        let first = read.iter().flatten().next()?.clone();
        let fillers = clauses.iter().zip(&read).all(|(c, r)| {
            r.as_ref() == Some(&first) || strip_politeness(c).is_empty() || is_filler(c)
        });
        if fillers {
            return Some(first);
        }
    }
    None
}

/// Words of a short aside before a command ("I'm a bit lost", "sorry", "hmm ok").
const ASIDE: &[&str] = &[
    "i", "am", "a", "bit", "lost", "confused", "sorry", "hmm", "ok", "okay", "so", "well", "oh",
    "right", "um", "not", "sure", "hi", "hello", "hey", "thanks", "great", "lovely", "good",
];

fn is_filler(c: &[&str]) -> bool {
    c.iter().all(|t| {
        matches!(
            *t,
            "ok" | "okay"
                | "so"
                | "well"
                | "right"
                | "thanks"
                | "please"
                | "hmm"
                | "oh"
                | "nah"
                | "no"
                | "yes"
                | "yeah"
        )
    })
}

fn whole(w: &[&str]) -> Option<Intent> {
    let w = strip_politeness(w);
    let w: Vec<&str> = w.iter().copied().filter(|t| *t != ",").collect();
    let t = join(&w);
    let t = t
        .trim_end_matches(" please")
        .trim_end_matches(" thanks")
        .trim_end_matches(" for me");
    let is = |list: &[&str]| list.contains(&t);
    if is_reset(&w) {
        return Some(Intent::ResetWeights);
    }
    if is_use_learned(&w) {
        return Some(Intent::UseLearned);
    }
    let table: [(&[&str], Intent); 7] = [
        (HELP, Intent::Help),
        (QUIT, Intent::Quit),
        (UNDO, Intent::Undo),
        (REPLAN, Intent::Replan),
        (SHOW_WEIGHTS, Intent::ShowWeights),
        (WHAT_MATTERS, Intent::WhatMatters),
        (WHAT_CHANGED, Intent::WhatChanged),
    ];
    table
        .into_iter()
        .find(|(list, _)| is(list))
        .map(|(_, intent)| intent)
}
