//! `whereto questionnaire` end to end, on a temporary database.

mod common;

use common::{P24, P24_ANSWERS, whereto};
use predicates::prelude::*;
use serde_json::Value;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;
use whereto::questionnaire::{ITEMS, order_for};

fn show_json(db: &Path, user: &str, scene: Option<&str>) -> Value {
    let mut c = whereto(db);
    c.args(["profile", "show", user, "--json"]);
    if let Some(s) = scene {
        c.args(["--scene", s]);
    }
    let out = c.assert().success().get_output().stdout.clone();
    serde_json::from_slice(&out).expect("show --json prints JSON")
}

fn rounded_weights(v: &Value) -> [f64; 4] {
    ["spatial", "habitual", "semantic", "commonsense"]
        .map(|k| (v["weights"][k].as_f64().unwrap() * 1000.0).round() / 1000.0)
}

/// The P24 answer for the item whose text is on this prompt line `(k/12) text`.
fn p24_answer_for_prompt(line: &str) -> u8 {
    let text = line.split_once(") ").map(|(_, t)| t).expect("prompt line");
    let k = ITEMS
        .iter()
        .position(|it| it.text == text)
        .expect("prompt shows an item verbatim");
    P24[k]
}

/// Lines of the child's stdout, read on a thread.
fn line_channel(stdout: std::process::ChildStdout) -> mpsc::Receiver<String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// Wait for the prompt line of item `k` (1-based).
fn wait_for_prompt(rx: &mpsc::Receiver<String>, k: usize) -> String {
    let tag = format!("({k}/12) ");
    loop {
        let line = rx
            .recv_timeout(Duration::from_secs(30))
            .unwrap_or_else(|_| panic!("no prompt {tag}"));
        if let Some(pos) = line.find(&tag) {
            return line[pos..].to_string();
        }
    }
}

#[test]
fn killed_mid_way_resumes_at_the_first_unanswered_item() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let mut child = Command::new(assert_cmd::cargo::cargo_bin!("whereto"))
        .env_remove("WHERETO_DB")
        .args(["--db"])
        .arg(&db)
        .args(["questionnaire", "--user", "p24"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let rx = line_channel(child.stdout.take().unwrap());
    let mut asked = Vec::new();
    for k in 1..=5 {
        let prompt = wait_for_prompt(&rx, k);
        asked.push(prompt.clone());
        writeln!(stdin, "{}", p24_answer_for_prompt(&prompt)).unwrap();
        stdin.flush().unwrap();
    }
    // The sixth prompt appears only after the fifth answer was stored.
    wait_for_prompt(&rx, 6);
    child.kill().unwrap();
    child.wait().unwrap();

    let st = show_json(&db, "p24", None);
    assert_eq!(st["answers"].as_object().unwrap().len(), 5, "{st}");
    assert_eq!(st["complete"], false);
    assert_eq!(st["weights"], Value::Null);

    // Resume: the next run starts at item 6 of the same order.
    let order = order_for("p24", None);
    let rest: String = order[5..]
        .iter()
        .map(|&k| format!("{}\n", P24[k]))
        .collect();
    let out = whereto(&db)
        .args(["questionnaire", "--user", "p24"])
        .write_stdin(rest)
        .assert()
        .success();
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(
        stdout.contains("Resuming: 5 of 12 already answered."),
        "{stdout}"
    );
    assert!(
        !stdout.contains("(5/12)"),
        "answered items are not asked again"
    );
    let first_asked = stdout
        .lines()
        .find(|l| l.starts_with("(6/12) "))
        .expect("resumes at 6");
    assert_eq!(first_asked, format!("(6/12) {}", ITEMS[order[5]].text));
    assert_eq!(asked[0], format!("(1/12) {}", ITEMS[order[0]].text));

    let st = show_json(&db, "p24", None);
    assert_eq!(st["complete"], true);
    assert_eq!(rounded_weights(&st), [0.342, 0.395, 0.184, 0.079]);
}

#[test]
fn eof_stops_cleanly_and_says_how_to_resume() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    whereto(&db)
        .args(["questionnaire", "--user", "ana"])
        .write_stdin("3\n4\n5\n")
        .assert()
        .success()
        .stderr(
            predicate::str::contains("3 of 12")
                .and(predicate::str::contains("whereto questionnaire --user ana")),
        );
    assert_eq!(
        show_json(&db, "ana", None)["answers"]
            .as_object()
            .unwrap()
            .len(),
        3
    );
}

#[test]
fn invalid_lines_are_asked_again() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    whereto(&db)
        .args(["questionnaire", "--user", "ana"])
        .write_stdin("0\nfour\n\n 2 \n")
        .assert()
        .success()
        .stdout(
            predicate::str::contains("0 is outside the scale")
                .and(predicate::str::contains("'four' is not a number"))
                .and(predicate::str::contains("no answer given"))
                .and(predicate::str::contains("(2/12)")),
        );
    let st = show_json(&db, "ana", None);
    let answers = st["answers"].as_object().unwrap();
    assert_eq!(answers.len(), 1);
    let first = ITEMS[order_for("ana", None)[0]].id;
    assert_eq!(answers[first], 2);
}

#[test]
fn constructs_are_not_named_while_answering_and_labels_are_shown() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let input: String = std::iter::repeat_n("3\n", 12).collect();
    let out = whereto(&db)
        .args(["questionnaire", "--user", "ana"])
        .write_stdin(input)
        .assert()
        .success();
    let stdout = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let (answering, summary) = stdout
        .split_once("All 12 statements answered")
        .expect("completes");
    for word in [
        "spatial",
        "habitual",
        "semantic",
        "commonsense",
        "practicality",
        "convenience",
        "coherence",
    ] {
        assert!(
            !answering.to_lowercase().contains(word),
            "construct word '{word}' shown while answering"
        );
    }
    assert!(answering.contains("1 Strongly disagree   2 Disagree   3 Neither agree nor disagree   4 Agree   5 Strongly agree"));
    for it in &ITEMS {
        assert!(answering.contains(it.text), "item {} shown verbatim", it.id);
    }
    assert!(summary.contains("spatial practicality"));
}

#[test]
fn answers_flag_stores_all_twelve() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    whereto(&db)
        .args(["questionnaire", "--user", "p24", "--answers", P24_ANSWERS])
        .assert()
        .success()
        .stdout(predicate::str::contains("0.342").and(predicate::str::contains("0.079")));
    let st = show_json(&db, "p24", None);
    assert_eq!(st["user"], "p24");
    assert_eq!(st["complete"], true);
    assert_eq!(st["answers"]["spatial_1"], 4);
    assert_eq!(st["answers"]["commonsense_3"], 1);
    assert_eq!(rounded_weights(&st), [0.342, 0.395, 0.184, 0.079]);
    // Already complete: the interactive command says so and asks nothing.
    whereto(&db)
        .args(["questionnaire", "--user", "p24"])
        .write_stdin("")
        .assert()
        .success()
        .stdout(
            predicate::str::contains("already answered all 12")
                .and(predicate::str::contains("(1/12)").not()),
        );
}

#[test]
fn bad_answers_flag_is_refused_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let cases = [
        ("4,4,5", "expected 12 answers"),
        ("4,4,5,5,5,5,2,2,3,1,1,1,1", "got 13"),
        ("4,4,5,5,5,5,2,6,3,1,1,1", "answer 8 ('6')"),
        ("0,4,5,5,5,5,2,2,3,1,1,1", "answer 1 ('0')"),
        (
            "4,4,5,5,5,5,2,2,3,1,1,x",
            "answer 12 ('x'): 'x' is not a number",
        ),
        ("4,4,5,5,5,5,2,2,3,1,1,2.5", "answer 12 ('2.5')"),
    ];
    for (answers, message) in cases {
        whereto(&db)
            .args(["questionnaire", "--user", "ana", "--answers", answers])
            .assert()
            .failure()
            .stderr(predicate::str::contains(message));
    }
    // Nothing was written, not even the user.
    whereto(&db)
        .args(["profile", "show", "ana"])
        .assert()
        .failure()
        .stderr(
            predicate::str::contains("unknown user 'ana'")
                .and(predicate::str::contains("no users yet")),
        );
}

#[test]
fn restart_starts_over_and_keeps_history() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    whereto(&db)
        .args(["questionnaire", "--user", "ana", "--answers", P24_ANSWERS])
        .assert()
        .success();
    whereto(&db)
        .args(["questionnaire", "--user", "ana", "--restart"])
        .write_stdin("5\n")
        .assert()
        .success()
        .stdout(predicate::str::contains("(1/12)").and(predicate::str::contains("Resuming").not()));
    let st = show_json(&db, "ana", None);
    assert_eq!(st["answers"].as_object().unwrap().len(), 1);
    assert_eq!(st["weights"], Value::Null);
    let out = whereto(&db)
        .args(["profile", "history", "ana", "--json"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let history: Vec<Value> = serde_json::from_slice(&out).unwrap();
    assert_eq!(history.len(), 12 + 1 + 1);
    assert_eq!(history[12]["kind"], "questionnaire_restart");
}

#[test]
fn scene_answers_apply_to_their_scene_only() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    whereto(&db)
        .args([
            "questionnaire",
            "--user",
            "ana",
            "--answers",
            "3,3,3,3,3,3,3,3,3,3,3,3",
        ])
        .assert()
        .success();
    whereto(&db)
        .args([
            "questionnaire",
            "--user",
            "ana",
            "--scene",
            "kitchen",
            "--answers",
            P24_ANSWERS,
        ])
        .assert()
        .success();
    let kitchen = show_json(&db, "ana", Some("kitchen"));
    assert_eq!(rounded_weights(&kitchen), [0.342, 0.395, 0.184, 0.079]);
    assert_eq!(kitchen["answers_scope"], "kitchen");
    assert_eq!(kitchen["weights_source"], "questionnaire (kitchen)");
    let living = show_json(&db, "ana", Some("living_room"));
    assert_eq!(rounded_weights(&living), [0.25; 4]);
    assert_eq!(rounded_weights(&show_json(&db, "ana", None)), [0.25; 4]);
    // The scene's questionnaire has its own order and resumes on its own.
    whereto(&db)
        .args(["questionnaire", "--user", "ana", "--scene", "living_room"])
        .write_stdin("2\n")
        .assert()
        .success()
        .stdout(predicate::str::contains(format!(
            "(1/12) {}",
            ITEMS[order_for("ana", Some("living_room"))[0]].text
        )));
}

#[test]
fn a_scene_that_does_not_exist_is_refused_before_anything_is_stored() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let out = whereto(&db)
        .args(["questionnaire", "--user", "ana", "--scene", "attic"])
        .write_stdin("2\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("'attic'") && err.contains("kitchen, living_room"),
        "{err}"
    );
    assert!(!db.exists(), "nothing was written");
}

#[test]
fn an_invalid_utf8_line_is_an_answer_not_understood() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let mut input = b"\xff\xfe\n".to_vec();
    input.extend_from_slice(b"3\n3\n3\n3\n3\n3\n3\n3\n3\n3\n3\n3\n");
    let out = whereto(&db)
        .args(["questionnaire", "--user", "ana"])
        .write_stdin(input)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("is not a number"), "{stdout}");
    assert!(stdout.contains("All 12 statements answered"), "{stdout}");
    assert!(
        stdout.contains("You weigh all four about equally."),
        "{stdout}"
    );
}
