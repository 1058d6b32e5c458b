//! Helpers shared by the binary-driving conversation tests.
#![allow(dead_code)]

use assert_cmd::cargo::cargo_bin_cmd;
use std::path::Path;

/// The P24 answers of the paper (item means 4.33, 5, 2.33, 1) in canonical order.
pub const P24_ANSWERS: &str = "4,4,5,5,5,5,2,2,3,1,1,1";

/// A person with a complete questionnaire in the database at `db`.
pub fn new_user(db: &Path, user: &str) {
    let out = cargo_bin_cmd!("whereto")
        .arg("--db")
        .arg(db)
        .args(["questionnaire", "--user", user, "--answers", P24_ANSWERS])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The lines of `tests/transcripts/NAME` without its `#` comment lines, as stdin text.
pub fn transcript(name: &str) -> String {
    std::fs::read_to_string(Path::new("tests/transcripts").join(name))
        .expect("transcript exists")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect()
}
