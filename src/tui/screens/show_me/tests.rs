use super::*;
use crate::tui::theme::Theme;
use crossterm::event::KeyModifiers;

fn room(n_objects: usize, n_receptacles: usize) -> DemoRoom {
    DemoRoom {
        scene: "room.json".into(),
        scene_id: "room".into(),
        scene_name: "Room".into(),
        object_ids: (0..n_objects).map(|i| format!("o{i}")).collect(),
        objects: (0..n_objects).map(|i| format!("object {i}")).collect(),
        plural: vec![false; n_objects],
        receptacle_ids: (0..n_receptacles).map(|j| format!("r{j}")).collect(),
        receptacles: (0..n_receptacles).map(|j| format!("place {j}")).collect(),
        before: vec![None; n_objects],
        notices: Vec::new(),
        order_note: None,
    }
}

fn press(s: &mut ShowMeScreen, code: KeyCode) -> Action {
    let cx = Context {
        user: Some("u"),
        weights: None,
        scene_fixed: false,
        theme: Theme { color: false },
    };
    s.on_key(KeyEvent::new(code, KeyModifiers::NONE), &cx)
}

#[test]
fn numbers_of_two_digits_wait_for_the_second_or_enter() {
    let mut s = ShowMeScreen::open(room(4, 12), Screen::Plan);
    // "1" could be 1, 10, 11 or 12: it waits.
    press(&mut s, KeyCode::Char('1'));
    assert_eq!((s.pos(), s.cursor()), (0, 0));
    press(&mut s, KeyCode::Char('2'));
    assert_eq!(s.choices()[0], Some(11));
    // "3" cannot grow (30 > 12): chosen at once.
    press(&mut s, KeyCode::Char('3'));
    assert_eq!(s.choices()[1], Some(2));
    // "1" then Enter is 1.
    press(&mut s, KeyCode::Char('1'));
    press(&mut s, KeyCode::Enter);
    assert_eq!(s.choices()[2], Some(0));
    // "0" and "13" are no receptacle.
    press(&mut s, KeyCode::Char('0'));
    assert!(s.status().is_some_and(|m| m.contains("from 1 to 12")));
    press(&mut s, KeyCode::Char('1'));
    press(&mut s, KeyCode::Char('3'));
    assert_eq!(s.pos(), 3, "nothing chosen");
    // Backspace takes back a digit before it goes back an object.
    press(&mut s, KeyCode::Char('1'));
    press(&mut s, KeyCode::Backspace);
    assert_eq!(s.pos(), 3);
    press(&mut s, KeyCode::Backspace);
    assert_eq!(s.pos(), 2);
    assert_eq!(s.cursor(), 0, "the highlight is on its choice");
}

#[test]
fn skip_back_and_the_end() {
    let mut r = room(3, 3);
    r.before = vec![None, Some(2), None];
    let mut s = ShowMeScreen::open(r, Screen::Scenes);
    press(&mut s, KeyCode::Char('s'));
    assert_eq!(
        s.cursor(),
        2,
        "starts where the stored demonstration put it"
    );
    press(&mut s, KeyCode::Enter);
    press(&mut s, KeyCode::Char(' '));
    assert!(s.done());
    assert_eq!(s.choices(), [None, Some(2), None]);
    // Enter stores the one placement.
    assert_eq!(
        press(&mut s, KeyCode::Enter),
        Action::StoreDemo {
            scene: "room.json".into(),
            placements: vec![("o1".into(), "r2".into())],
        }
    );
    press(&mut s, KeyCode::Left);
    assert_eq!(s.pos(), 2);
    press(&mut s, KeyCode::Up);
    assert_eq!(
        press(&mut s, KeyCode::Esc),
        Action::Goto(Screen::Scenes),
        "Esc leaves without saving"
    );
}

#[test]
fn a_room_in_order_asks_in_that_order_and_stores_by_id() {
    let mut r = room(4, 2);
    r.before = vec![None, None, Some(1), None];
    // 2 first, then 0; 9 is no object and 2 comes once; 1 and 3 follow.
    let r = r.in_order(&[2, 9, 0, 2], "least sure first");
    assert_eq!(r.object_ids, ["o2", "o0", "o1", "o3"]);
    assert_eq!(r.objects[0], "object 2");
    assert_eq!(
        r.before,
        [Some(1), None, None, None],
        "travels with its object"
    );
    assert_eq!(r.order_note.as_deref(), Some("least sure first"));
    let mut s = ShowMeScreen::open(r, Screen::Scenes);
    assert_eq!(s.status(), Some("least sure first"));
    assert_eq!(s.cursor(), 1, "o2 starts where it was before");
    press(&mut s, KeyCode::Enter);
    // `f` finishes early: what was not yet shown is left out.
    press(&mut s, KeyCode::Char('f'));
    assert!(s.done());
    assert_eq!(
        press(&mut s, KeyCode::Enter),
        Action::StoreDemo {
            scene: "room.json".into(),
            placements: vec![("o2".into(), "r1".into())],
        }
    );
    // The room's own order, when it is the one asked in, still asks again after answers.
    let same = room(3, 2).in_order(&[0, 1, 2], "why");
    assert_eq!(same.object_ids, ["o0", "o1", "o2"]);
    assert_eq!(same.order_note.as_deref(), Some("why"));
}

#[test]
fn nothing_shown_stores_nothing() {
    let mut s = ShowMeScreen::open(room(2, 2), Screen::Scenes);
    press(&mut s, KeyCode::Char('s'));
    press(&mut s, KeyCode::Char('s'));
    assert_eq!(press(&mut s, KeyCode::Enter), Action::None);
    assert!(s.status().is_some_and(|m| m.contains("nothing to store")));
}

#[test]
fn an_empty_room_goes_back() {
    let mut s = ShowMeScreen::open(room(0, 2), Screen::Plan);
    assert!(s.done());
    assert_eq!(press(&mut s, KeyCode::Enter), Action::None);
    assert_eq!(press(&mut s, KeyCode::Esc), Action::Goto(Screen::Plan));
}

#[test]
fn the_rest_is_reordered_and_what_was_seen_stays() {
    // Asked in the room's order (no order note), an answer asks nothing.
    let mut plain = ShowMeScreen::open(room(2, 2), Screen::Scenes);
    assert_eq!(press(&mut plain, KeyCode::Enter), Action::None);
    let r = room(4, 2).in_order(&[1, 0], "least sure first");
    let mut s = ShowMeScreen::open(r, Screen::Scenes);
    assert_eq!(s.room().unwrap().object_ids, ["o1", "o0", "o2", "o3"]);
    // An answer in the asked order asks for the order of the rest.
    assert_eq!(
        press(&mut s, KeyCode::Char('2')),
        Action::ShowMeAnswered {
            scene: "room.json".into(),
            placements: vec![("o1".into(), "r1".into())],
        }
    );
    s.reorder_rest(&["o3".into(), "o1".into(), "o2".into()]);
    let ids = &s.room().unwrap().object_ids;
    assert_eq!(
        ids,
        &["o1", "o3", "o2", "o0"],
        "o0 is not in the list: last"
    );
    assert_eq!(
        s.choices(),
        [Some(1), None, None, None],
        "o1's choice stays"
    );
    // Back to o1 and forward again: o1 keeps its place and its choice.
    press(&mut s, KeyCode::Left);
    assert_eq!(s.pos(), 0);
    s.reorder_rest(&["o0".into()]);
    assert_eq!(s.room().unwrap().object_ids[0], "o1");
    assert_eq!(
        s.room().unwrap().object_ids[1],
        "o0",
        "the unseen ones follow it"
    );
    // `f` (done) asks nothing.
    assert_eq!(press(&mut s, KeyCode::Char('f')), Action::None);
}
