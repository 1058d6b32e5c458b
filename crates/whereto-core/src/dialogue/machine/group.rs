//! A rule about several objects ("keep all the fruit in the bowl"): recorded as one
//! demonstration the person states — a `demo_add` event with their words — so that undo
//! takes it back whole, `whereto demo list` shows it, and the learning reads it as it
//! reads what was shown: the objects named go there, and those not named learn from them
//! by likeness. Before it is recorded, it must be plannable with every object named in
//! that receptacle and the pins and bans in force.

use super::conversation::{Conversation, print};
use super::events::Effect;
use super::format::{at_place, object_name};
use crate::planner::Problem;
use crate::profile::{Change, DemoPlacement};
use crate::scene::Scene;
use crate::situation::Situation;

impl Conversation {
    /// Record "these objects go in `receptacle`" as a stated demonstration, or say why not;
    /// `from_llm`: the LLM read it, so the person confirms it first.
    pub(super) fn place_group(
        &mut self,
        s: &mut Situation,
        objects: &[usize],
        receptacle: usize,
        words: &str,
        from_llm: bool,
    ) -> Vec<Effect> {
        let scene = s.scene();
        let Some(objects) = in_scene(scene, objects, receptacle) else {
            return vec![print("I don't know that place. Nothing changed.")];
        };
        let at = at_place(scene, receptacle);
        let c = s.constraints();
        // What a pin or ban already settles, or what does not fit, stays out (and is said).
        let why_not = |o: usize| -> Option<String> {
            let name = object_name(scene, o);
            let stays = if crate::explain::is_plural(&scene.objects[o]) {
                "stay"
            } else {
                "stays"
            };
            match c.pinned(o) {
                Some(r) if r != receptacle => Some(format!(
                    "the {name} {stays} pinned {} (say 'unpin the {name}' first)",
                    at_place(scene, r)
                )),
                _ if c.banned(o, receptacle) => Some(format!(
                    "you banned the {name} from there (say 'the {name} may go {at}' first)"
                )),
                _ if !scene.fits_in(o, receptacle) => Some(format!("the {name} does not fit {at}")),
                _ => None,
            }
        };
        let (objects, left_out): (Vec<usize>, Vec<String>) =
            objects
                .iter()
                .fold((Vec::new(), Vec::new()), |(mut ok, mut out), &o| {
                    match why_not(o) {
                        Some(why) => out.push(why),
                        None => ok.push(o),
                    }
                    (ok, out)
                });
        let told = if left_out.is_empty() {
            String::new()
        } else {
            format!(" Left out: {}.", left_out.join("; "))
        };
        if objects.is_empty() {
            return vec![print(format!(
                "None of them can go {at}: {}. Nothing changed.",
                left_out.join("; ")
            ))];
        }
        let names = listed(scene, &objects);
        let mut all_there = c.clone();
        all_there
            .pins
            .extend(objects.iter().map(|&o| (o, receptacle)));
        if let Err(e) = Problem::new(scene, s.weights(), all_there) {
            return vec![print(format!(
                "I can't put {names} {at}: {e}. Nothing changed."
            ))];
        }
        self.last_object = objects.last().copied();
        let change = Change::DemoAdd {
            scene: s.base().id.clone(),
            placements: objects
                .iter()
                .map(|&o| DemoPlacement {
                    object: scene.objects[o].id.clone(),
                    receptacle: scene.receptacles[receptacle].id.clone(),
                    position: None,
                })
                .collect(),
        };
        let done = format!(
            "Noted: {names} {} {at}.{told} I'll learn from that as from things you showed me, and what you didn't name learns from them by likeness.",
            if objects.len() == 1 && !crate::explain::is_plural(&scene.objects[objects[0]]) {
                "goes"
            } else {
                "go"
            },
        );
        let what = format!("put {names} {at}");
        let question = from_llm.then(|| {
            format!("Put {names} {at}, and learn from it as from something you showed me?")
        });
        self.commit_or_ask(s, change, words, done, what, question)
    }

    /// Record "none of these objects goes in `receptacle`" as one change, or say why not;
    /// `from_llm`: the person confirms it first.
    pub(super) fn ban_group(
        &mut self,
        s: &mut Situation,
        objects: &[usize],
        receptacle: usize,
        words: &str,
        from_llm: bool,
    ) -> Vec<Effect> {
        let scene = s.scene();
        let Some(objects) = in_scene(scene, objects, receptacle) else {
            return vec![print("I don't know that place. Nothing changed.")];
        };
        let at = at_place(scene, receptacle);
        let c = s.constraints();
        let (pinned, objects): (Vec<usize>, Vec<usize>) = objects
            .into_iter()
            .partition(|&o| c.pinned(o) == Some(receptacle));
        let (already, objects): (Vec<usize>, Vec<usize>) =
            objects.into_iter().partition(|&o| c.banned(o, receptacle));
        let mut told = String::new();
        if !pinned.is_empty() {
            told.push_str(&format!(
                " Left out: {} {} pinned there (say 'unpin' first).",
                listed(scene, &pinned),
                if pinned.len() == 1 && !crate::explain::is_plural(&scene.objects[pinned[0]]) {
                    "is"
                } else {
                    "are"
                }
            ));
        }
        if !already.is_empty() {
            told.push_str(&format!(" Already kept out: {}.", listed(scene, &already)));
        }
        if objects.is_empty() {
            return vec![print(format!(
                "Nothing new to keep out of {}.{told}",
                at.split_once(' ').map_or(at.as_str(), |(_, rest)| rest)
            ))];
        }
        self.last_object = objects.last().copied();
        let change = Change::BanAll {
            objects: objects
                .iter()
                .map(|&o| scene.objects[o].id.clone())
                .collect(),
            receptacle: scene.receptacles[receptacle].id.clone(),
        };
        let names = listed(scene, &objects);
        let done = format!("Banned: {names} never go {at}.{told}");
        let what = format!("keep {names} out of there");
        let question = from_llm.then(|| format!("Never put {names} {at}?"));
        self.commit_or_ask(s, change, words, done, what, question)
    }
}

/// The objects of the scene among `objects`, in scene order and each once; `None` when
/// `receptacle` is not one of its receptacles.
fn in_scene(scene: &Scene, objects: &[usize], receptacle: usize) -> Option<Vec<usize>> {
    if receptacle >= scene.n_receptacles() {
        return None;
    }
    let mut objects: Vec<usize> = objects
        .iter()
        .copied()
        .filter(|&o| o < scene.n_objects())
        .collect();
    objects.sort_unstable();
    objects.dedup();
    Some(objects)
}

/// "the apples, the bananas and the cracker box".
fn listed(scene: &Scene, objects: &[usize]) -> String {
    let names: Vec<String> = objects
        .iter()
        .map(|&o| object_name(scene, o).to_string())
        .collect();
    super::format::listed(&names)
}

#[cfg(test)]
mod tests {
    use crate::dialogue::machine::Conversation;
    use crate::dialogue::{Effect, Event};
    use crate::profile::Change;
    use crate::situation::Situation;

    fn kitchen() -> Situation {
        let scene = crate::scene::loaded_reference("kitchen");
        let prefs = crate::profile::Preferences::new(crate::constructs::Weights::uniform());
        Situation::new(std::sync::Arc::new(scene), prefs)
            .expect("the kitchen applies")
            .0
    }

    fn say(c: &mut Conversation, s: &mut Situation, line: &str) -> Vec<Effect> {
        c.handle(s, Event::Line(line.into()))
    }

    fn printed(effects: &[Effect]) -> String {
        effects
            .iter()
            .filter_map(|e| match e {
                Effect::Print(t) => Some(t.as_str()),
                _ => None,
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    fn demo_of(effects: &[Effect]) -> Option<Vec<(String, String)>> {
        effects.iter().find_map(|e| match e {
            Effect::Record(ev) => match &ev.change {
                Change::DemoAdd { placements, .. } => Some(
                    placements
                        .iter()
                        .map(|p| (p.object.clone(), p.receptacle.clone()))
                        .collect(),
                ),
                _ => None,
            },
            _ => None,
        })
    }

    /// The object ids of the demonstration `out` records (it must record one).
    fn named(out: &[Effect]) -> Vec<String> {
        demo_of(out)
            .unwrap_or_else(|| panic!("no demonstration in {out:?}"))
            .into_iter()
            .map(|p| p.0)
            .collect()
    }

    fn records_pin(out: &[Effect]) -> bool {
        out.iter()
            .any(|e| matches!(e, Effect::Record(ev) if matches!(ev.change, Change::Pin { .. })))
    }

    #[test]
    fn a_rule_about_a_tag_is_one_stated_demonstration() {
        let (mut c, mut s) = (Conversation::new(false), kitchen());
        let out = say(&mut c, &mut s, "keep all the fruit in the bowl");
        let demo = demo_of(&out).expect("a demonstration is recorded");
        let rec = "bowl_on_kitchen_island".to_string();
        assert_eq!(
            demo,
            vec![("apples".into(), rec.clone()), ("bananas".into(), rec)]
        );
        assert!(out.contains(&Effect::Replan), "{out:?}");
        let text = printed(&out);
        assert!(
            text.contains("Noted: the apples and the bananas go in the fruit bowl"),
            "{text}"
        );
        // Scoped to the room, with the person's words.
        let Some(Effect::Record(ev)) = out.iter().find(|e| matches!(e, Effect::Record(_))) else {
            panic!("no record in {out:?}")
        };
        assert_eq!(ev.scope.as_deref(), Some("kitchen"));
        assert_eq!(ev.words.as_deref(), Some("keep all the fruit in the bowl"));
    }

    #[test]
    fn lists_and_exceptions_name_exactly_their_objects() {
        let (mut c, mut s) = (Conversation::new(false), kitchen());
        let out = say(
            &mut c,
            &mut s,
            "all the food except the potatoes goes on the rack",
        );
        let demo = demo_of(&out).expect("recorded");
        let objects: Vec<&str> = demo.iter().map(|(o, _)| o.as_str()).collect();
        assert_eq!(objects, ["apples", "bananas", "cracker_box", "spice_jar"]);
        assert!(demo.iter().all(|(_, r)| r == "black_metal_rack"));
        let out = say(
            &mut c,
            &mut s,
            "the kettle and the tea towel on the countertop",
        );
        let objects = named(&out);
        assert_eq!(objects, ["electric_kettle", "tea_towel"]);
        // An exception said after the place belongs to the group.
        let out = say(
            &mut c,
            &mut s,
            "keep all the produce in the fridge except the potatoes",
        );
        let objects = named(&out);
        assert_eq!(objects, ["apples", "bananas"]);
        // A comma before a pronoun makes no list.
        let out = say(
            &mut c,
            &mut s,
            "since we eat the apples daily, they should always live in the fridge",
        );
        assert!(records_pin(&out), "{out:?}");
        // Words after "but" that name no object leave a one-object pin as it was.
        let out = say(
            &mut c,
            &mut s,
            "keep the kettle on the island but only when I cook",
        );
        assert!(records_pin(&out), "{out:?}");
    }

    #[test]
    fn a_plural_that_several_share_only_in_the_singular_is_all_of_them() {
        let scene = crate::scene::loaded_reference("living_room");
        let prefs = crate::profile::Preferences::new(crate::constructs::Weights::uniform());
        let mut s = Situation::new(std::sync::Arc::new(scene), prefs)
            .expect("the living room applies")
            .0;
        let mut c = Conversation::new(false);
        // "toys" is the plural of the legos' and the puzzle box's tag.
        let out = say(&mut c, &mut s, "the toys go in the bottom cupboard units");
        let objects = named(&out);
        assert_eq!(objects, ["legos", "puzzle_box"]);
    }

    #[test]
    fn which_one_offers_all_of_them() {
        let (mut c, mut s) = (Conversation::new(false), kitchen());
        let out = say(&mut c, &mut s, "the fruit goes in the fridge");
        let text = printed(&out);
        assert!(text.contains("Or both?"), "{text}");
        assert!(demo_of(&out).is_none());
        let out = say(&mut c, &mut s, "both");
        let demo = demo_of(&out).expect("both were recorded");
        assert_eq!(demo.len(), 2, "{demo:?}");
        // One of them is still a pin, as before.
        let out = say(&mut c, &mut s, "the fruit goes in the fridge");
        let _ = out;
        let out = say(&mut c, &mut s, "the bananas");
        assert!(records_pin(&out), "{out:?}");
    }

    #[test]
    fn an_llm_group_is_confirmed_first_and_checked_like_any_reply() {
        use crate::dialogue::parse_intent_json;
        use serde_json::json;
        let (mut c, mut s) = (Conversation::new(true), kitchen());
        let out = say(&mut c, &mut s, "stash the fruit up top");
        assert!(
            out.iter().any(|e| matches!(e, Effect::AskLlm { .. })),
            "{out:?}"
        );
        let reply = json!({"intent": "place_group", "objects": ["bananas", "Apples", "apples"],
                           "receptacle": "upper_cupboards"});
        let out = c.handle(&mut s, Event::IntentFromLlm(Ok(reply)));
        let text = printed(&out);
        assert!(
            text.contains(
                "Put the apples and the bananas in the upper cupboards, and learn from it"
            ),
            "{text}"
        );
        assert!(demo_of(&out).is_none(), "nothing before the yes");
        let out = say(&mut c, &mut s, "yes");
        assert_eq!(demo_of(&out).map(|d| d.len()), Some(2), "{out:?}");

        // The reply is untrusted: each item must be an object of the room.
        let scene = s.base().clone();
        let bad = |v: serde_json::Value| parse_intent_json(&v, &scene, "x").unwrap_err();
        let e = bad(json!({"intent": "place_group", "objects": [3], "receptacle": "drawers"}));
        assert!(e.contains("objects[0] must be a string"), "{e}");
        let e = bad(
            json!({"intent": "place_group", "objects": ["apples", "unicorn horn"],
                           "receptacle": "drawers"}),
        );
        assert!(e.starts_with("objects[1]"), "{e}");
        let many: Vec<&str> = vec!["apples"; 201];
        let e = bad(json!({"intent": "place_group", "objects": many, "receptacle": "drawers"}));
        assert!(e.contains("1 to 200"), "{e}");
        // One object is a pin.
        let one = json!({"intent": "place_group", "objects": ["apples"], "receptacle": "drawers"});
        assert!(matches!(
            parse_intent_json(&one, &scene, "x"),
            Ok(crate::dialogue::Intent::Pin { .. })
        ));
    }

    #[test]
    fn a_ban_of_a_group_is_one_change_and_leaves_out_what_is_pinned_there() {
        let (mut c, mut s) = (Conversation::new(false), kitchen());
        say(&mut c, &mut s, "keep the spice jar in the lower cabinet");
        let out = say(&mut c, &mut s, "never put any food in the lower cabinet");
        let recorded: Vec<&Change> = out
            .iter()
            .filter_map(|e| match e {
                Effect::Record(ev) => Some(&ev.change),
                _ => None,
            })
            .collect();
        assert_eq!(
            recorded,
            [&Change::BanAll {
                objects: vec![
                    "apples".into(),
                    "bag_of_potatoes".into(),
                    "bananas".into(),
                    "cracker_box".into()
                ],
                receptacle: "lower_cabinet".into(),
            }]
        );
        let text = printed(&out);
        assert!(
            text.contains("Banned: the apples, the bag of potatoes, the bananas and the cracker box never go in the lower cabinet. Left out: the spice jar is pinned there"),
            "{text}"
        );
        let lower = s
            .scene()
            .receptacle_index("lower_cabinet")
            .expect("lower cabinet");
        let bananas = s.scene().object_index("bananas").expect("bananas");
        assert!(s.constraints().banned(bananas, lower));
        // Said again: nothing new.
        let out = say(&mut c, &mut s, "don't put the fruit in the lower cabinet");
        let text = printed(&out);
        assert!(text.contains("Or both?"), "{text}");
        let out = say(&mut c, &mut s, "both");
        assert!(
            printed(&out).contains("Nothing new to keep out of the lower cabinet"),
            "{out:?}"
        );
    }

    #[test]
    fn a_list_too_long_is_refused_and_repeats_count_once() {
        let (mut c, mut s) = (Conversation::new(false), kitchen());
        let names = ["the apples", "the bananas"];
        let long: Vec<&str> = names.iter().copied().cycle().take(400).collect();
        let out = say(
            &mut c,
            &mut s,
            &format!("keep {} in the bowl", long.join(" and ")),
        );
        assert_eq!(
            named(&out),
            ["apples", "bananas"],
            "the same two, once each"
        );
        let many: Vec<String> = (0..150).map(|k| format!("the thing {k}")).collect();
        let out = say(
            &mut c,
            &mut s,
            &format!("keep {} in the bowl", many.join(" and ")),
        );
        assert!(
            printed(&out).contains("name at most 100 at once"),
            "{out:?}"
        );
        assert!(demo_of(&out).is_none());
    }

    #[test]
    fn what_cannot_be_planned_changes_nothing() {
        let (mut c, mut s) = (Conversation::new(false), kitchen());
        // Pinned elsewhere: left out, and said.
        let out = say(&mut c, &mut s, "keep the apples on the countertop");
        assert!(out.iter().any(|e| matches!(e, Effect::Record(_))));
        let out = say(&mut c, &mut s, "keep all the fruit in the fridge");
        let text = printed(&out);
        assert!(
            text.contains("the apples stay pinned on the countertop"),
            "{text}"
        );
        assert_eq!(demo_of(&out).expect("bananas recorded").len(), 1);
        // Every object in one small receptacle: refused whole.
        let out = say(&mut c, &mut s, "keep all the food on the oven handle bar");
        assert!(demo_of(&out).is_none(), "{out:?}");
        assert!(
            printed(&out).contains("Nothing changed"),
            "{}",
            printed(&out)
        );
    }
}
