//! Rules about several objects at once: "keep all the fruit in the bowl", "every shirt
//! goes in the drawer", "the apples and the bananas on the rack", "all the food except
//! the potatoes in the fridge". A group is named by a word its members share — in their
//! names ("the shirts") or their tags ("the fruit") — by a kind WordNet files them under
//! ("all the clothing": shirts and jeans; "the footwear": shoes and boots), or by a list.
//! Nothing is guessed from similarity: a group is exactly the objects whose words or
//! kinds match, and the person is told which they are before anything is planned.

use super::reading_types::{Choice, Context, NotUnderstood, Reading, refuse_with};
use super::spans::{FILLER, Found, find, which, with_place};
use super::words::join;
use crate::dialogue::intent::Intent;
use crate::dialogue::names::{Kind, content_words, word_eq};

/// Words that make a span about every object it names (not "whole": "whole milk").
const QUANTIFIERS: &[&str] = &["all", "every", "each", "both", "any"];

/// Words that take objects out of a group ("all the food except the potatoes").
const EXCEPT: &[&[&str]] = &[
    &["except", "for"],
    &["except"],
    &["apart", "from"],
    &["other", "than"],
    &["but"],
    &["besides"],
];

/// Words that name no object in a group's span ("all the food *stuff*").
const NO_NAME: &[&str] = &[
    "stuff", "things", "thing", "items", "item", "objects", "kinds",
];

/// Most items a list may name at once (each is resolved against every object).
pub const MAX_LIST: usize = 100;

/// What a group's span names.
#[derive(Debug)]
pub(super) enum Group {
    /// The objects, in scene order, without repeats.
    Objects(Vec<usize>),
    Refuse(NotUnderstood),
    /// A list of more than [`MAX_LIST`] things (refused before any is read).
    TooLong(NotUnderstood),
}

/// The objects `w` names together, or `None` when `w` is not about several objects (no
/// "all"/"every"/"both", no list, no exception): the one-object rules read it then.
pub(super) fn group_of(cx: &Context, w: &[&str]) -> Option<Group> {
    let w: Vec<&str> = w.iter().copied().filter(|t| !FILLER.contains(t)).collect();
    let (named, except) = split_except(&w);
    let items = parts(named);
    let excepted = except.map(parts).unwrap_or_default();
    if items.len() + excepted.len() > MAX_LIST {
        return Some(Group::TooLong(refuse_with(
            format!(
                "that names {} things; name at most {MAX_LIST} at once, or the kind they are ('all the mugs')",
                items.len() + excepted.len()
            ),
            &["keep all the fruit in the bowl"],
        )));
    }
    let quantified = named.iter().any(|t| QUANTIFIERS.contains(t))
        || matches!(items.as_slice(), [one] if plural_of_several(cx, one));
    if !quantified && items.len() < 2 && except.is_none() {
        return None;
    }
    let mut objects = Vec::new();
    for part in &items {
        match part_objects(cx, part, quantified) {
            Some(Ok(os)) => objects.extend(os),
            // "All the …" must name objects; a list only is one when each item does
            // ("since I grab the bags on my way out, they …" is no list).
            Some(Err(e)) if quantified => return Some(Group::Refuse(e)),
            Some(Err(_)) | None => return None,
        }
    }
    if except.is_some() {
        for part in excepted {
            match part_objects(cx, &part, true) {
                Some(Ok(os)) => objects.retain(|o| !os.contains(o)),
                Some(Err(e)) => return Some(Group::Refuse(e)),
                None => {
                    return Some(Group::Refuse(refuse_with(
                        format!("which objects are the exception in '{}'?", join(&part)),
                        &["keep all the food except the potatoes in the fridge"],
                    )));
                }
            }
        }
    }
    objects.sort_unstable();
    objects.dedup();
    if objects.is_empty() {
        return Some(Group::Refuse(refuse_with(
            "that leaves no object to place",
            &["keep all the fruit in the bowl"],
        )));
    }
    Some(Group::Objects(objects))
}

/// The reading of a group rule with the place `y`: one object is a pin (`ban`: a ban)
/// as ever, several are a [`Intent::PlaceGroup`] (an [`Intent::BanGroup`]).
pub(super) fn place_group(cx: &Context, group: Group, y: &[&str], ban: bool) -> Reading {
    match group {
        Group::Refuse(e) | Group::TooLong(e) => Reading::Refuse(e),
        Group::Objects(os) => with_place(cx, y, &|receptacle| rule_of(&os, receptacle, ban)),
    }
}

/// The intent of putting `objects` in `receptacle` (`ban`: keeping them out).
fn rule_of(objects: &[usize], receptacle: usize, ban: bool) -> Intent {
    match (objects, ban) {
        ([object], false) => Intent::Pin {
            object: *object,
            receptacle,
        },
        ([object], true) => Intent::Ban {
            object: *object,
            receptacle,
        },
        (_, false) => Intent::PlaceGroup {
            objects: objects.to_vec(),
            receptacle,
        },
        (_, true) => Intent::BanGroup {
            objects: objects.to_vec(),
            receptacle,
        },
    }
}

/// "Which object do you mean: the apples or the bananas?" for a pin (`ban`: a ban), with
/// one more choice — all of them — when the words may mean a group: a plural ("the
/// shirts") or a word none of their names holds as it is ("the fruit"), not "the bag"
/// of two bags.
pub(super) fn which_or_all(
    cx: &Context,
    x: &[&str],
    objects: &[usize],
    receptacle: usize,
    ban: bool,
) -> Reading {
    let mut reading = which(cx, Kind::Object, objects, &|object| {
        rule_of(&[object], receptacle, ban)
    });
    let words = naming_words(x);
    let singular = objects.iter().any(|&o| {
        let own = content_words(&cx.scene.objects[o].name);
        words.iter().all(|w| own.contains(w))
    });
    if let Reading::Ask(q) = &mut reading
        && !singular
    {
        let all = if objects.len() == 2 {
            "both"
        } else {
            "all of them"
        };
        q.text = format!("{} Or {all}?", q.text);
        q.choices.push(Choice {
            label: all.into(),
            keys: vec!["all".into(), "both".into(), "every".into(), "each".into()],
            intent: rule_of(objects, receptacle, ban),
        });
    }
    reading
}

/// Where an exception begins in `w` ("except", "apart from", …).
pub(super) fn except_at(w: &[&str]) -> Option<usize> {
    (0..w.len()).find(|&k| EXCEPT.iter().any(|pat| w[k..].starts_with(pat)))
}

/// The span before an exception word, and the span after it.
fn split_except<'a, 'b>(w: &'b [&'a str]) -> (&'b [&'a str], Option<&'b [&'a str]>) {
    match except_at(w) {
        Some(k) => {
            let len = EXCEPT
                .iter()
                .find(|pat| w[k..].starts_with(pat))
                .map_or(1, |pat| pat.len());
            (&w[..k], Some(&w[k + len..]))
        }
        None => (w, None),
    }
}

/// The items of a list ("the apples, the bananas and the crackers"), each once.
fn parts<'a>(w: &[&'a str]) -> Vec<Vec<&'a str>> {
    let mut seen = std::collections::HashSet::new();
    w.split(|t| matches!(*t, "and" | "," | "&" | "plus"))
        .map(<[&str]>::to_vec)
        .filter(|p| !content_words(&join(p)).is_empty() && seen.insert(p.clone()))
        .collect()
}

/// Whether `part` is a plural that several objects share only in the singular: "the
/// toys" (legos and a puzzle box, tagged "toy"), "the shirts" (a yellow shirt and a white
/// one) — all of them, as "all the toys" would be; not "the bags" where one object is
/// "reusable shopping bags", nor "the fruit".
fn plural_of_several(cx: &Context, part: &[&str]) -> bool {
    let words = naming_words(part);
    let members = members(cx, &words);
    members.len() >= 2
        && !words.is_empty()
        && words.iter().all(|w| {
            w.ends_with('s')
                && members.iter().all(|&o| {
                    let x = &cx.scene.objects[o];
                    !content_words(&x.name).contains(w)
                        && !x.tags.iter().any(|t| t.to_lowercase() == *w)
                })
        })
}

/// The words of a part that must each match a member's name or tags.
fn naming_words(part: &[&str]) -> Vec<String> {
    content_words(&join(part))
        .into_iter()
        .filter(|t| !QUANTIFIERS.contains(&t.as_str()) && !NO_NAME.contains(&t.as_str()))
        .collect()
}

/// The objects of one part: with "all" (or a plural, or a tag), every object whose
/// words hold each of the part's words; else the one object it names. `None`: the part
/// names no words at all ("all of it"). A part that names nothing is a refusal with the
/// nearest names.
fn part_objects(
    cx: &Context,
    part: &[&str],
    quantified: bool,
) -> Option<Result<Vec<usize>, NotUnderstood>> {
    let words = naming_words(part);
    if words.is_empty() {
        return None;
    }
    let members = members(cx, &words);
    let found = find(cx, Kind::Object, part);
    Some(match found {
        Found::One(o) if !quantified || members.is_empty() => Ok(vec![o]),
        _ if !members.is_empty() => Ok(members),
        Found::One(o) => Ok(vec![o]),
        // "All the electronics": no name, tag or WordNet kind says which things they are.
        Found::No(e) if quantified => Err(NotUnderstood {
            reason: format!(
                "I can't tell which things '{}' are: no name, tag or kind in this room says so; name them, e.g. 'the {} and the {}'",
                naming_words(part).join(" "),
                e.suggestions.first().map_or("kettle", String::as_str),
                e.suggestions.get(1).map_or("toaster", String::as_str),
            ),
            suggestions: e.suggestions,
        }),
        Found::Either(_) => Err(refuse_with(
            format!(
                "I'm not sure which objects '{}' means; name them, e.g. 'the apples and the bananas'",
                join(part)
            ),
            &["keep the apples and the bananas in the bowl"],
        )),
        Found::No(e) => Err(e),
    })
}

/// Words for a kind that WordNet files under a narrower sense than people mean: its
/// "clothes" is apparel, a sibling of the garments under "clothing".
const KIND_WORDS: &[(&str, &str)] = &[("clothes", "clothing")];

/// Every object each of whose `words` is a word of its name or id, or one of its tags;
/// or, when the words name a kind in WordNet ("the fruit", "all the clothing", "the
/// tools"), every object whose name is of that kind ([`crate::learn::wordnet`]).
fn members(cx: &Context, words: &[String]) -> Vec<usize> {
    let kind = words.join(" ");
    let kind = KIND_WORDS
        .iter()
        .find(|(w, _)| *w == kind)
        .map_or(kind.as_str(), |(_, k)| k);
    let wordnet = crate::learn::wordnet::wordnet();
    let kinds = wordnet.kind(kind);
    cx.scene
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| {
            let mut own = content_words(&o.name);
            own.extend(content_words(&o.id.replace('_', " ")));
            own.extend(o.tags.iter().map(|t| t.to_lowercase()));
            words.iter().all(|w| own.iter().any(|x| word_eq(w, x)))
                || kinds.as_ref().is_some_and(|k| wordnet.is_under(&o.name, k))
        })
        .map(|(k, _)| k)
        .collect()
}
