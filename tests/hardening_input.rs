//! Issue 10 (hardening): a line of invalid UTF-8 in a conversation is a line not
//! understood, not the end of the session.

mod common;

use common::whereto;

#[test]
fn an_invalid_utf8_line_does_not_end_the_chat() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("w.db");
    let out = whereto(&db)
        .args([
            "chat",
            "--scene",
            "kitchen",
            "--weights",
            "1,1,1,1",
            "--iterations",
            "50",
        ])
        .write_stdin(b"\xff\xfe\x80\nundo\n".to_vec())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The line after it is still answered.
    assert!(stdout.contains("› undo"), "{stdout}");
    assert!(stdout.contains("nothing to undo"), "{stdout}");
}
