//! Smoke test in a real terminal: `whereto tui` inside a detached 80×24 tmux session,
//! driven with `send-keys` and read with `capture-pane`. Skipped when tmux is missing.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn tmux(args: &[&str]) -> Option<String> {
    let out = Command::new("tmux").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

fn capture(session: &str) -> String {
    tmux(&["capture-pane", "-p", "-t", session]).unwrap_or_default()
}

/// Wait until the pane satisfies `ok`, or fail with what it shows.
fn wait_for(session: &str, what: &str, ok: impl Fn(&str) -> bool) -> String {
    let start = Instant::now();
    loop {
        let screen = capture(session);
        if ok(&screen) {
            return screen;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = tmux(&["kill-session", "-t", session]);
            panic!("timed out waiting for {what}; the screen:\n{screen}");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

struct Session(String);

impl Session {
    /// A detached tmux session `name`, `width` × 24, running `cmd`; killed when dropped.
    fn start(name: &str, width: u16, cmd: &str) -> Session {
        tmux(&[
            "new-session",
            "-d",
            "-s",
            name,
            "-x",
            &width.to_string(),
            "-y",
            "24",
            cmd,
        ])
        .expect("tmux starts a session");
        Session(name.to_string())
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = tmux(&["kill-session", "-t", &self.0]);
    }
}

/// A temporary directory with the database's and the exit status's paths in it; `None`
/// (saying so) when tmux is not installed.
fn workspace() -> Option<(tempfile::TempDir, PathBuf, PathBuf)> {
    if tmux(&["-V"]).is_none() {
        println!("skipped: tmux is not installed");
        return None;
    }
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("whereto.db");
    let status = dir.path().join("status");
    Some((dir, db, status))
}

fn wait_for_file(path: &Path) -> String {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(20) {
        if let Ok(s) = std::fs::read_to_string(path)
            && s.contains('\n')
        {
            return s;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    panic!("{} was not written", path.display());
}

#[test]
fn tmux_new_user_twelve_keys_to_a_plan_and_q_exits_0() {
    let Some((dir, db, status)) = workspace() else {
        return;
    };
    let name = format!("whereto-tui-test-{}", std::process::id());
    let cmd = format!(
        "cd '{}' && '{}' tui --user NEW --scene kitchen --db '{}'; echo EXIT=$? > '{}'",
        dir.path().display(),
        env!("CARGO_BIN_EXE_whereto"),
        db.display(),
        status.display()
    );
    let _guard = Session::start(&name, 80, &cmd);

    let first = wait_for(&name, "a questionnaire item", |s| {
        s.contains("Statement 1 / 12")
    });
    assert!(first.contains("Strongly agree"), "{first}");

    for k in 0..12 {
        let key = ["4", "2", "5", "3"][k % 4];
        tmux(&["send-keys", "-t", &name, key]).unwrap();
        let want = format!("{} answered", k + 1);
        if k < 11 {
            wait_for(&name, &want, |s| s.contains(&want));
        }
    }
    // The whole profile frame (a capture can fall between two partial writes).
    let profile = wait_for(&name, "the profile", |s| {
        s.contains("What matters to NEW") && s.contains("Enter: plan the room")
    });
    assert!(profile.contains("first"), "{profile}");
    tmux(&["send-keys", "-t", &name, "Enter"]).unwrap();
    // The whole frame (a capture can fall between two partial writes: wait for all).
    wait_for(&name, "a plan naming receptacles and constructs", |s| {
        s.contains("Placements")
            && s.contains("Why the")
            && ["countertop", "drawers"].iter().all(|r| s.contains(r))
            && ["spatial", "habitual", "semantic", "commonsense"]
                .iter()
                .any(|c| s.contains(c))
    });
    tmux(&["send-keys", "-t", &name, "q"]).unwrap();
    assert_eq!(wait_for_file(&status).trim(), "EXIT=0");
}

/// `tui --scene S --demo FILE` reads the file before the screen is taken over: a file
/// naming an object the room lacks is an error that names the file and the object, on
/// the ordinary terminal, with exit status 1.
#[test]
fn tmux_a_bad_demonstration_file_is_an_error_before_the_screen_is_taken() {
    let Some((dir, db, status)) = workspace() else {
        return;
    };
    let bad = dir.path().join("bad.json");
    std::fs::write(
        &bad,
        r#"{"scene": "kitchen", "placements": [{"object": "sock puppet", "receptacle": "drawers"}]}"#,
    )
    .unwrap();
    let name = format!("whereto-tui-demo-test-{}", std::process::id());
    let cmd = format!(
        "cd '{}' && '{}' tui --user NEW --scene kitchen --demo '{}' --db '{}'; echo EXIT=$? > '{}'; sleep 30",
        dir.path().display(),
        env!("CARGO_BIN_EXE_whereto"),
        bad.display(),
        db.display(),
        status.display()
    );
    let _guard = Session::start(&name, 100, &cmd);
    assert_eq!(wait_for_file(&status).trim(), "EXIT=1");
    let screen = wait_for(&name, "the error", |s| s.contains("sock puppet"));
    assert!(screen.contains("bad.json"), "{screen}");
    assert!(!db.exists(), "nothing was opened");
}
