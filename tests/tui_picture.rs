//! The plan screen's picture (issue 13) and its fit at 80×24 (issue 10): the room from
//! the scene's geometry as a floor plan and a side view, for both reference scenes at
//! 80×24 and 120×40; every placement reachable, the selected object always on show, the
//! explanation in full; `NO_COLOR` honoured; the grid for scenes without geometry.

mod tui_common;

use crossterm::event::KeyCode;
use ratatui::buffer::Buffer;
use ratatui::style::{Color, Modifier};
use tui_common::{Harness, to_plan};
use whereto::tui::app::Focus;
use whereto::tui::screens::plan::PictureView;

const SIZES: [(u16, u16); 2] = [(80, 24), (120, 40)];

fn snapshot_views(scene: &str) {
    let mut h = to_plan(scene);
    // The third object: it has a runner-up to draw as a dashed outline.
    h.key(KeyCode::Down);
    h.key(KeyCode::Down);
    for (w, ht) in SIZES {
        insta::assert_snapshot!(format!("{scene}_floor_{w}x{ht}"), h.screen(w, ht));
    }
    h.key(KeyCode::Char('v'));
    assert_eq!(h.app.plan_screen().view(), PictureView::Side);
    for (w, ht) in SIZES {
        insta::assert_snapshot!(format!("{scene}_side_{w}x{ht}"), h.screen(w, ht));
    }
    h.key(KeyCode::Char('v'));
    assert_eq!(h.app.plan_screen().view(), PictureView::Floor);
}

#[test]
fn snapshot_kitchen_floor_plan_and_side_view() {
    snapshot_views("kitchen");
}

#[test]
fn snapshot_living_room_floor_plan_and_side_view() {
    snapshot_views("living_room");
}

/// The rows of the screen as strings.
fn rows(screen: &str) -> Vec<String> {
    screen
        .lines()
        .filter_map(|l| l.strip_prefix('"').and_then(|l| l.strip_suffix('"')))
        .map(str::to_string)
        .collect()
}

/// The text inside the "Why …" panel (None when the panel is not on show).
fn why_panel(screen: &str) -> Option<(String, Vec<String>)> {
    let rows = rows(screen);
    let top = rows.iter().position(|r| r.starts_with("┌ Why the "))?;
    let bottom = top + rows[top..].iter().position(|r| r.starts_with('└'))?;
    let inner = rows[top + 1..bottom]
        .iter()
        .map(|r| {
            r.trim_start_matches('│')
                .trim_end_matches('│')
                .trim_end()
                .to_string()
        })
        .collect();
    Some((rows[bottom].clone(), inner))
}

/// Whether the words of `text` appear, in order, in `seen`.
fn in_order(text: &str, seen: &str) -> bool {
    let mut rest = seen;
    for w in text.split_whitespace() {
        match rest.find(w) {
            Some(k) => rest = &rest[k + w.len()..],
            None => return false,
        }
    }
    true
}

/// At this size, every placement can be selected, the selected object is marked and named
/// in the picture, and its explanation can be read in full (scrolling if it must).
fn every_placement_readable(scene: &str, w: u16, ht: u16) {
    let mut h = to_plan(scene);
    let view = h.app.plan().cloned().unwrap();
    let n = view.objects.len();
    for i in 0..n {
        assert_eq!(h.app.plan_screen().selected(), i);
        let screen = h.screen(w, ht);
        let name = &view.objects[i];
        // In the list (cut to its column, at least the first 8 characters show).
        let head: String = name.chars().take(8).collect();
        assert!(
            screen.contains(&head),
            "{scene} {w}×{ht}: {name} not listed\n{screen}"
        );
        // In the picture: exactly one selected mark, and the name next to it (on its
        // line, or the line above or below).
        assert_eq!(screen.matches('◉').count(), 1, "{scene}: {name}\n{screen}");
        let stem: String = name.chars().take(3).collect();
        let r = rows(&screen);
        let at = r.iter().position(|l| l.contains('◉')).unwrap();
        let near = r[at - 1..=at + 1].join("\n");
        assert!(near.contains(&stem), "{scene}: {name} not named\n{screen}");
        // The explanation in full: the sentence first, then the numbers.
        let e = &view.explanations[i];
        let mut seen = String::new();
        let mut pages = 0;
        loop {
            let (bottom, inner) = why_panel(&h.screen(w, ht)).expect("the Why panel");
            if pages == 0 {
                assert!(
                    inner[0]
                        .starts_with(name.chars().next().unwrap().to_uppercase().next().unwrap())
                );
            }
            seen.push_str(&inner.join(" "));
            seen.push(' ');
            pages += 1;
            if !bottom.contains("PgDn") || pages > 20 {
                break;
            }
            h.key(KeyCode::PageDown);
        }
        assert!(in_order(&e.text, &seen), "{scene} {w}×{ht}: {name}: {seen}");
        if e.runner_up.is_some() {
            let why_not = seen.find("Why not the").expect("the numbers");
            assert!(
                why_not
                    > seen
                        .find(e.text.split_whitespace().last().unwrap())
                        .unwrap()
            );
            assert!(seen.contains("spatial") || seen.contains("habitual"));
        }
        h.key(KeyCode::Down);
    }
}

#[test]
fn at_80x24_every_placement_is_reachable_and_explained_in_full() {
    for scene in ["kitchen", "living_room"] {
        every_placement_readable(scene, 80, 24);
    }
}

#[test]
fn at_the_smallest_size_the_explanation_scrolls() {
    every_placement_readable("kitchen", 60, 16);
    let h = to_plan("kitchen");
    let (bottom, _) = why_panel(&h.screen(60, 16)).unwrap();
    assert!(bottom.contains("PgDn"), "{bottom}");
}

#[test]
fn at_80x24_the_chat_gets_the_lower_pane_while_typing() {
    let mut h = to_plan("kitchen");
    let listing = h.screen(80, 24);
    assert!(why_panel(&listing).is_some());
    assert!(!listing.contains("┌ Chat"));
    h.key(KeyCode::Tab);
    assert_eq!(h.app.plan_screen().focus(), Focus::Chat);
    let chatting = h.screen(80, 24);
    assert!(why_panel(&chatting).is_none());
    let r = rows(&chatting);
    let top = r.iter().position(|l| l.starts_with("┌ Chat")).unwrap();
    let bottom = top + r[top..].iter().position(|l| l.starts_with('└')).unwrap();
    let inside = bottom - top - 1;
    assert!(inside >= 7, "the chat pane is {inside} lines");
}

#[test]
fn the_chat_line_edits_in_the_middle() {
    let mut h = to_plan("kitchen");
    h.key(KeyCode::Tab);
    h.type_str("why not drawers?");
    for _ in 0..8 {
        h.key(KeyCode::Left);
    }
    h.type_str("the ");
    assert_eq!(h.app.plan_screen().input(), "why not the drawers?");
    h.key(KeyCode::End);
    h.key(KeyCode::Backspace);
    assert_eq!(h.app.plan_screen().input(), "why not the drawers");
}

/// Every cell's colours.
fn colours(b: &Buffer) -> Vec<(Color, Color)> {
    b.content().iter().map(|c| (c.fg, c.bg)).collect()
}

#[test]
fn no_color_draws_without_colours_and_with_them_otherwise() {
    for (color, view) in [(false, 'v'), (true, 'v')] {
        let mut h = tui_common::to_plan_in_color("kitchen", color);
        for _ in 0..2 {
            let b = h.buffer(120, 40);
            let used = colours(&b)
                .into_iter()
                .any(|(fg, bg)| fg != Color::Reset || bg != Color::Reset);
            assert_eq!(used, color, "colour {color}");
            if !color {
                // Emphasis without colour: the selection is in reverse video.
                assert!(
                    b.content()
                        .iter()
                        .any(|c| c.modifier.contains(Modifier::REVERSED))
                );
            }
            h.key(KeyCode::Char(view));
        }
    }
}

#[test]
fn moved_things_are_marked_with_where_they_were() {
    let mut h = to_plan("kitchen");
    h.key(KeyCode::Tab);
    h.type_str("convenience matters much more to me");
    h.key(KeyCode::Enter);
    h.settle();
    let view = h.app.plan().cloned().unwrap();
    assert!(!view.moved.is_empty());
    for m in &view.picture.objects {
        assert_eq!(
            m.from.is_some(),
            view.moved.contains(&m.object),
            "{}",
            m.object
        );
    }
    let screen = h.screen(120, 40);
    assert!(screen.contains('∘') || screen.contains('*'), "{screen}");
    insta::assert_snapshot!("kitchen_moved_120x40", screen);
}

#[test]
fn a_scene_without_geometry_gets_a_grid_of_boxes() {
    let dir = tempfile::tempdir().unwrap();
    let text = whereto::scene::REFERENCE_SCENES[0].1;
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    for r in v["receptacles"].as_array_mut().unwrap() {
        for s in r["surfaces"].as_array_mut().unwrap() {
            s["center"] = serde_json::json!([0.0, 0.0, 0.9]);
        }
    }
    let path = dir.path().join("flat.json");
    std::fs::write(&path, v.to_string()).unwrap();
    let h: Harness = to_plan(path.to_str().unwrap());
    let view = h.app.plan().unwrap();
    assert_eq!(view.picture.geometry, whereto::picture::Geometry::Abstract);
    for (w, ht) in SIZES {
        let screen = h.screen(w, ht);
        // The selected object is on show in its box.
        let first: String = view.objects[0].chars().take(6).collect();
        assert!(screen.contains(&first), "{screen}");
        insta::assert_snapshot!(format!("flat_{w}x{ht}"), screen);
    }
}
