//! Issue 10, defect 1: every file whereto reads must be a regular file and is read
//! through a bounded reader. `/dev/zero`, a FIFO and a symlink to a device are refused at
//! once (each command is killed after 30 s, so an unbounded read fails the test instead
//! of hanging it).

mod common;

use common::whereto;
use std::time::Duration;

#[test]
fn scene_profile_truth_and_answers_refuse_what_is_not_a_regular_file() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let db = dir.path().join("w.db");
    let fifo = dir.path().join("fifo");
    let c = std::ffi::CString::new(fifo.to_str().expect("utf-8")).expect("no NUL");
    // SAFETY: a valid NUL-terminated path in our own temp dir.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let link = dir.path().join("zero.json");
    std::os::unix::fs::symlink("/dev/zero", &link).expect("a symlink");
    for p in [
        "/dev/zero",
        fifo.to_str().expect("utf-8"),
        link.to_str().expect("utf-8"),
    ] {
        for args in [
            vec!["plan", "--scene", p, "--profile", "balanced"],
            vec!["plan", "--scene", "kitchen", "--profile", p],
            vec!["scene", "show", p],
            vec![
                "eval",
                "--scene",
                "kitchen",
                "--profile",
                "balanced",
                "--truth",
                p,
            ],
            vec![
                "plan",
                "--scene",
                "kitchen",
                "--profile",
                "balanced",
                "--demo",
                p,
            ],
        ] {
            let out = whereto(&db)
                .args(&args)
                .timeout(Duration::from_secs(30))
                .output()
                .expect("runs");
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
            assert!(err.contains("not a regular file"), "{args:?}: {err}");
        }
    }
    assert!(!db.exists(), "reading commands create no database");
}
