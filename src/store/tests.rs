use super::*;
use crate::constructs::Weights;
use crate::questionnaire::{Answers, ITEMS, weights_from_answers};
use serde_json::{Value, json};

const P24: [u8; 12] = [4, 4, 5, 5, 5, 5, 2, 2, 3, 1, 1, 1];

fn answer_events(values: [u8; 12], scope: Option<&str>) -> Vec<NewEvent> {
    ITEMS
        .iter()
        .zip(values)
        .map(|(it, v)| {
            NewEvent::new(
                Change::Answer {
                    item: it.id,
                    value: v,
                },
                Source::Questionnaire,
            )
            .scoped(scope)
        })
        .collect()
}

fn store_with_p24() -> Store {
    let s = Store::open_in_memory().unwrap();
    s.ensure_user("p24").unwrap();
    s.record_all("p24", answer_events(P24, None)).unwrap();
    s
}

fn p24_weights() -> Weights {
    weights_from_answers(&Answers::from_canonical(P24).unwrap()).unwrap()
}

#[test]
fn user_names_are_validated() {
    assert!(validate_user_name("Ana María").is_ok());
    assert!(validate_user_name("").is_err());
    assert!(validate_user_name(&"x".repeat(65)).is_err());
    assert!(validate_user_name(&"é".repeat(64)).is_ok());
    assert!(validate_user_name("a\tb").is_err());
    assert!(validate_user_name(" a").is_err());
    let s = Store::open_in_memory().unwrap();
    assert!(matches!(
        s.ensure_user("bad\nname"),
        Err(StoreError::InvalidUserName { .. })
    ));
}

#[test]
fn unknown_user_lists_known_users() {
    let s = Store::open_in_memory().unwrap();
    let e = s.require_user("zed").unwrap_err().to_string();
    assert!(
        e.contains("no users yet; create one with whereto questionnaire --user NAME"),
        "{e}"
    );
    s.ensure_user("bob").unwrap();
    s.ensure_user("alice").unwrap();
    assert_eq!(
        s.require_user("zed").unwrap_err().to_string(),
        "unknown user 'zed'; known users: alice, bob"
    );
    assert_eq!(s.users().unwrap(), ["alice", "bob"]);
}

#[test]
fn answers_give_weights_and_manual_set_overrides() {
    let s = store_with_p24();
    let st = s.state("p24", None).unwrap();
    assert!(st.complete);
    assert_eq!(st.weights, Some(p24_weights()));
    let w = Weights::new([1.0, 1.0, 0.0, 0.0]).unwrap();
    s.record(
        "p24",
        NewEvent::new(Change::WeightsSet { weights: w }, Source::Manual),
    )
    .unwrap();
    let st = s.state("p24", None).unwrap();
    assert_eq!(st.weights, Some(w));
    assert!(matches!(
        st.weights_source,
        WeightsSource::Event {
            source: Source::Manual,
            ..
        }
    ));
}

#[test]
fn undo_last_returns_what_it_undid() {
    let s = store_with_p24();
    let w = Weights::new([1.0, 0.0, 0.0, 0.0]).unwrap();
    let id = s
        .record(
            "p24",
            NewEvent::new(Change::WeightsSet { weights: w }, Source::Conversation)
                .with_words(Some("space first")),
        )
        .unwrap();
    let undone = s
        .undo_last("p24", None, Source::Conversation, Some("no, undo that"))
        .unwrap()
        .unwrap();
    assert_eq!(undone.id, id);
    assert_eq!(undone.words.as_deref(), Some("space first"));
    assert_eq!(s.state("p24", None).unwrap().weights, Some(p24_weights()));
    let h = s.history("p24").unwrap();
    assert_eq!(h.last().unwrap().undoes, Some(id));
    assert_eq!(h.last().unwrap().words.as_deref(), Some("no, undo that"));
}

#[test]
fn undo_with_nothing_to_undo() {
    let s = Store::open_in_memory().unwrap();
    s.ensure_user("new").unwrap();
    assert_eq!(
        s.undo_last("new", None, Source::Manual, None).unwrap(),
        None
    );
    assert!(matches!(
        s.record("new", NewEvent::new(Change::Undo, Source::Manual)),
        Err(StoreError::NothingToUndo(_))
    ));
    assert!(s.history("new").unwrap().is_empty());
}

#[test]
fn record_all_is_all_or_nothing() {
    let s = Store::open_in_memory().unwrap();
    s.ensure_user("u").unwrap();
    let mut evs = answer_events(P24, None);
    evs.push(NewEvent::new(Change::WeightsReset, Source::Manual).scoped(Some(" ")));
    assert!(matches!(
        s.record_all("u", evs),
        Err(StoreError::InvalidScope(_))
    ));
    assert!(s.history("u").unwrap().is_empty());
}

#[test]
fn delete_removes_only_that_user() {
    let s = store_with_p24();
    s.ensure_user("other").unwrap();
    s.record_all("other", answer_events([3; 12], None)).unwrap();
    s.save_plan(
        Some("p24"),
        "kitchen",
        &p24_weights(),
        &json!({"mug": "shelf"}),
    )
    .unwrap();
    s.delete_user("p24").unwrap();
    assert_eq!(s.users().unwrap(), ["other"]);
    assert_eq!(s.history("other").unwrap().len(), 12);
    assert!(s.plans(None, None).unwrap().is_empty());
    assert!(matches!(
        s.delete_user("p24"),
        Err(StoreError::UnknownUser { .. })
    ));
}

#[test]
fn cache_and_plans() {
    let s = Store::open_in_memory().unwrap();
    assert_eq!(s.cache_get("k").unwrap(), None);
    let e = CacheEntry {
        key: "k".into(),
        base_url: "http://x".into(),
        model: "m".into(),
        prompt_hash: "h".into(),
        request: "{}".into(),
        reply: "hi".into(),
    };
    s.cache_put(&e).unwrap();
    s.cache_put(&CacheEntry {
        reply: "hello".into(),
        ..e
    })
    .unwrap();
    assert_eq!(s.cache_get("k").unwrap().as_deref(), Some("hello"));
    let id = s
        .save_plan(None, "kitchen", &Weights::uniform(), &json!({"a": 1}))
        .unwrap();
    let plans = s.plans(None, Some("kitchen")).unwrap();
    assert_eq!(
        (plans[0].id, plans[0].user.clone(), plans[0].plan.clone()),
        (id, None, json!({"a": 1}))
    );
    assert!(s.plans(None, Some("garage")).unwrap().is_empty());
}

#[test]
fn export_import_roundtrip_keeps_weights_answers_history() {
    let s = store_with_p24();
    s.record_all("p24", answer_events([2; 12], Some("kitchen")))
        .unwrap();
    let pin = Change::Pin {
        object: "mug".into(),
        receptacle: "shelf".into(),
    };
    s.record(
        "p24",
        NewEvent::new(pin, Source::Conversation)
            .scoped(Some("kitchen"))
            .with_words(Some("mugs on the shelf")),
    )
    .unwrap();
    s.record(
        "p24",
        NewEvent::new(
            Change::WeightsSet {
                weights: Weights::uniform(),
            },
            Source::Manual,
        ),
    )
    .unwrap();
    s.undo_last("p24", None, Source::Manual, None).unwrap();
    let file = s.export_profile("p24").unwrap();

    let t = Store::open_in_memory().unwrap();
    assert_eq!(
        t.import_profile(&file, &ImportOptions::default()).unwrap(),
        "p24"
    );
    for scene in [None, Some("kitchen")] {
        assert_eq!(
            t.state("p24", scene).unwrap(),
            s.state("p24", scene).unwrap()
        );
    }
    let strip = |h: Vec<Event>| {
        h.into_iter()
            .map(|e| (e.at, e.scope, e.source, e.words, e.change))
            .collect::<Vec<_>>()
    };
    let mut imported = strip(t.history("p24").unwrap());
    let marker = imported.pop().unwrap();
    assert!(matches!(marker.4, Change::Imported { events: 27, .. }));
    assert_eq!(imported, strip(s.history("p24").unwrap()));
    // The undo still points at the (renumbered) weights_set.
    let h = t.history("p24").unwrap();
    let undo = &h[h.len() - 2];
    assert_eq!(
        h.iter()
            .find(|e| Some(e.id) == undo.undoes)
            .map(|e| e.change.kind()),
        Some("weights_set")
    );
}

#[test]
fn import_refuses_existing_user_unless_replace() {
    let s = store_with_p24();
    let file = json!({"format": "whereto-profile", "version": 1, "user": "p24",
        "weights": {"spatial": 1, "habitual": 1, "semantic": 1, "commonsense": 1}});
    assert!(matches!(
        s.import_profile(&file, &ImportOptions::default()),
        Err(StoreError::UserExists(_))
    ));
    assert_eq!(s.state("p24", None).unwrap().weights, Some(p24_weights()));
    let opts = ImportOptions {
        replace: true,
        ..Default::default()
    };
    s.import_profile(&file, &opts).unwrap();
    let st = s.state("p24", None).unwrap();
    assert_eq!(st.weights, Some(Weights::uniform()));
    assert!(st.general.is_empty());
    let renamed = ImportOptions {
        rename: Some("copy".into()),
        replace: false,
    };
    assert_eq!(s.import_profile(&file, &renamed).unwrap(), "copy");
}

#[test]
fn minimal_import_records_answers_then_weights_with_source_import() {
    let s = Store::open_in_memory().unwrap();
    let file = json!({"format": "whereto-profile", "version": 1, "user": "u", "description": "test",
        "weights": {"spatial": 0.37, "habitual": 0.29, "semantic": 0.17, "commonsense": 0.17},
        "answers": {"kitchen": {"spatial_1": 5}}});
    s.import_profile(&file, &ImportOptions::default()).unwrap();
    let h = s.history("u").unwrap();
    assert_eq!(h.len(), 3);
    assert!(h.iter().all(|e| e.source == Source::Import));
    assert_eq!(h[0].scope.as_deref(), Some("kitchen"));
    assert_eq!(h[1].change.kind(), "weights_set");
    assert!(
        matches!(&h[2].change, Change::Imported { description: Some(d), events: 2 } if d == "test")
    );
    let st = s.state("u", Some("kitchen")).unwrap();
    assert_eq!(st.own_answers().get("spatial_1"), Some(5));
    assert!(
        (st.weights
            .unwrap()
            .get(crate::constructs::Construct::Spatial)
            - 0.37)
            .abs()
            < 1e-9
    );
}

#[test]
fn bad_import_writes_nothing() {
    let s = Store::open_in_memory().unwrap();
    let file = json!({"format": "whereto-profile", "version": 1, "user": "u",
        "answers": {"general": {"spatial_1": 5, "habitual_2": 9}}});
    let e = s
        .import_profile(&file, &ImportOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("answers.general.habitual_2"), "{e}");
    assert!(s.users().unwrap().is_empty());
}

#[test]
fn file_store_reopens() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sub").join("w.db");
    {
        let s = Store::open(&path).unwrap();
        s.ensure_user("a").unwrap();
    }
    let s = Store::open(&path).unwrap();
    assert_eq!(s.users().unwrap(), ["a"]);
    let mode: String = s
        .conn
        .pragma_query_value(None, "journal_mode", |r| r.get(0))
        .unwrap();
    assert_eq!(mode, "wal");
}

#[test]
fn empty_file_is_a_new_database() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.db");
    std::fs::write(&path, b"").unwrap();
    assert!(Store::open(&path).is_ok());
}

#[test]
fn refuses_foreign_files_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let junk = dir.path().join("junk.db");
    std::fs::write(&junk, b"hello, this is not a database at all").unwrap();
    let e = Store::open(&junk).unwrap_err();
    assert!(matches!(e, StoreError::NotWhereto { .. }), "{e}");
    assert_eq!(
        std::fs::read(&junk).unwrap(),
        b"hello, this is not a database at all"
    );

    let other = dir.path().join("other.db");
    rusqlite::Connection::open(&other)
        .unwrap()
        .execute_batch("CREATE TABLE t(x); INSERT INTO t VALUES (1);")
        .unwrap();
    let before = std::fs::read(&other).unwrap();
    assert!(matches!(
        Store::open(&other),
        Err(StoreError::NotWhereto { .. })
    ));
    assert_eq!(std::fs::read(&other).unwrap(), before);
}

#[test]
fn refuses_newer_schema_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("new.db");
    drop(Store::open(&path).unwrap());
    rusqlite::Connection::open(&path)
        .unwrap()
        .pragma_update(None, "user_version", 99)
        .unwrap();
    let before = std::fs::read(&path).unwrap();
    let e = Store::open(&path).unwrap_err();
    assert!(matches!(e, StoreError::TooNew { found: 99, .. }), "{e}");
    assert!(e.to_string().contains("newer whereto"));
    assert_eq!(std::fs::read(&path).unwrap(), before);
}

#[test]
fn weights_for_explains_missing_weights() {
    let s = Store::open_in_memory().unwrap();
    s.ensure_user("new").unwrap();
    s.record(
        "new",
        NewEvent::new(
            Change::Answer {
                item: "spatial_1",
                value: 3,
            },
            Source::Questionnaire,
        ),
    )
    .unwrap();
    let e = s
        .weights_for("new", Some("kitchen"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no weights yet (1 of 12"), "{e}");
    assert!(matches!(
        s.weights_for("ghost", None),
        Err(StoreError::UnknownUser { .. })
    ));
    let s = store_with_p24();
    assert_eq!(
        s.weights_for("p24", Some("kitchen")).unwrap(),
        p24_weights()
    );
}

fn kitchen() -> crate::scene::Scene {
    crate::scene::reference("kitchen")
        .expect("a reference scene")
        .expect("valid")
}

fn demo_of(scene: &crate::scene::Scene, pairs: &[(&str, &str)]) -> crate::learn::Demonstration {
    let list: Vec<Value> = pairs
        .iter()
        .map(|(o, r)| json!({"object": o, "receptacle": r}))
        .collect();
    let text = json!({"placements": list}).to_string();
    crate::learn::Demonstration::parse(&text, scene, "test").unwrap()
}

#[test]
fn demonstrations_add_list_delete_and_undo() {
    let s = store_with_p24();
    let k = kitchen();
    let a = s
        .add_demo(
            "p24",
            &k,
            &demo_of(&k, &[("apples", "fridge_interior")]),
            Source::Manual,
            Some("a.json"),
        )
        .unwrap();
    let b = s
        .add_demo(
            "p24",
            &k,
            &demo_of(
                &k,
                &[("cutlery", "drawers"), ("Bananas", "fridge_interior")],
            ),
            Source::Manual,
            None,
        )
        .unwrap();
    let ids = |v: Vec<StoredDemo>| v.into_iter().map(|d| d.id).collect::<Vec<_>>();
    assert_eq!(ids(s.demos("p24", Some("kitchen")).unwrap()), [a, b]);
    assert!(s.demos("p24", Some("living_room")).unwrap().is_empty());
    let st = s.state("p24", Some("kitchen")).unwrap();
    assert_eq!(st.demonstrations.len(), 2);
    assert_eq!(st.demonstrations[1].placements[1].object, "bananas");
    assert_eq!(st.weights, Some(p24_weights()), "weights untouched");
    let h = s.history("p24").unwrap();
    assert_eq!(h[h.len() - 2].scope.as_deref(), Some("kitchen"));
    assert_eq!(h[h.len() - 2].words.as_deref(), Some("a.json"));

    let gone = s.delete_demo("p24", a, Source::Manual).unwrap();
    assert_eq!(gone.id, a);
    assert_eq!(ids(s.demos("p24", None).unwrap()), [b]);
    assert_eq!(
        s.demo("p24", a).unwrap().status,
        DemoStatus::Deleted { by: a + 2 }
    );
    let e = s.delete_demo("p24", a, Source::Manual).unwrap_err();
    assert!(matches!(e, StoreError::DemoNotInForce { .. }), "{e}");
    assert!(e.to_string().contains("deleted (event #"), "{e}");
    let e = s.delete_demo("p24", 1, Source::Manual).unwrap_err();
    assert!(
        e.to_string().contains("no demonstration #1; theirs are: #"),
        "{e}"
    );
    // Undo the delete, then the second add.
    s.undo_last("p24", None, Source::Manual, None).unwrap();
    assert_eq!(ids(s.demos("p24", None).unwrap()), [a, b]);
    s.undo_last("p24", None, Source::Manual, None).unwrap();
    assert_eq!(ids(s.demos("p24", None).unwrap()), [a]);
    assert_eq!(s.demo("p24", b).unwrap().status, DemoStatus::Undone);
    assert_eq!(s.demo("p24", b).unwrap().demo.placements.len(), 2);
}

#[test]
fn demonstration_events_must_agree_with_the_history() {
    let s = store_with_p24();
    let k = kitchen();
    let payload = demo_of(&k, &[("apples", "fridge_interior")]).to_json(&k);
    let change = Change::from_parts("demo_add", &payload).unwrap();
    let e = s
        .record(
            "p24",
            NewEvent::new(change.clone(), Source::Manual).scoped(Some("living_room")),
        )
        .unwrap_err();
    assert!(matches!(e, StoreError::InvalidEvent { .. }), "{e}");
    let e = s
        .record("p24", NewEvent::new(change, Source::Manual))
        .unwrap_err();
    assert!(e.to_string().contains("scope"), "{e}");
    let e = s
        .record(
            "p24",
            NewEvent::new(Change::DemoDelete { of: 3 }, Source::Manual).scoped(Some("kitchen")),
        )
        .unwrap_err();
    assert!(matches!(e, StoreError::UnknownDemo { .. }), "{e}");
    assert!(s.demos("p24", None).unwrap().is_empty());
}

#[test]
fn demonstrations_survive_export_and_import() {
    let s = store_with_p24();
    let k = kitchen();
    let one = demo_of(&k, &[("apples", "fridge_interior")]);
    let two = demo_of(&k, &[("cutlery", "drawers")]);
    let a = s
        .add_demo("p24", &k, &one, Source::Manual, Some("one.json"))
        .unwrap();
    s.add_demo("p24", &k, &two, Source::Manual, Some("two.json"))
        .unwrap();
    s.delete_demo("p24", a, Source::Manual).unwrap();
    let file = s.export_profile("p24").unwrap();
    // A second person first, so that the imported events get other ids.
    s.ensure_user("someone").unwrap();
    s.add_demo("someone", &k, &one, Source::Manual, None)
        .unwrap();
    let name = s
        .import_profile(
            &file,
            &ImportOptions {
                rename: Some("copy".into()),
                replace: false,
            },
        )
        .unwrap();
    let copied = s.demos(&name, Some("kitchen")).unwrap();
    assert_eq!(copied.len(), 1, "the deleted one stays deleted");
    assert_eq!(copied[0].words.as_deref(), Some("two.json"));
    assert_eq!(copied[0].placements[0].object, "cutlery");
    let original = s.demos("p24", Some("kitchen")).unwrap();
    assert_ne!(copied[0].id, original[0].id);
    // And again: the export of the import imports.
    let again = s.export_profile(&name).unwrap();
    let name = s
        .import_profile(
            &again,
            &ImportOptions {
                rename: Some("copy2".into()),
                replace: false,
            },
        )
        .unwrap();
    assert_eq!(s.demos(&name, None).unwrap().len(), 1);
}

#[test]
fn a_damaged_demonstration_is_left_out_of_the_export_with_its_deletion() {
    let s = store_with_p24();
    let k = kitchen();
    let a = s
        .add_demo(
            "p24",
            &k,
            &demo_of(&k, &[("apples", "fridge_interior")]),
            Source::Manual,
            None,
        )
        .unwrap();
    s.delete_demo("p24", a, Source::Manual).unwrap();
    s.undo_last("p24", None, Source::Manual, None).unwrap();
    s.conn
        .execute(
            "UPDATE events SET payload = '{\"scene\": 7}' WHERE id = ?1",
            [a],
        )
        .unwrap();
    let file = s.export_profile("p24").unwrap();
    let kinds: Vec<&str> = file["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|e| e["kind"].as_str())
        .collect();
    assert!(!kinds.contains(&"demo_add") && !kinds.contains(&"demo_delete"));
    assert!(
        !kinds.contains(&"undo"),
        "the undo of the deletion goes too"
    );
    assert!(!s.take_warnings().is_empty());
    s.import_profile(
        &file,
        &ImportOptions {
            rename: Some("restored".into()),
            replace: false,
        },
    )
    .unwrap();
}
