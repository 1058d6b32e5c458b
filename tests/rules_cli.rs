//! The person's rules, read by an LLM from a demonstration (issue 11, "With an LLM
//! configured"), through the real binary against a pretend OpenAI server (wiremock):
//! `plan --scene <names-only file> --demo FILE --llm openai` shows the rules (a notice
//! and `demonstration.rules` in `--json`), the object not shown is explained by the rule,
//! a second run asks nobody (the cache), and a garbage reply, unknown ids or an HTTP 500
//! are a notice beside a normal plan. With `--llm off` nothing is asked. Everything is
//! written in temporary directories.

mod common;

use common::llm::{completion, server, whereto_without_llm_env};
use common::placement;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use wiremock::matchers::{body_string_contains, method};
use wiremock::{Mock, MockServer, ResponseTemplate};

/// A phrase only the rules prompt has, and one only the commonsense prompt has.
const RULES_REQUEST: &str = "one or two sentences";
const PRIORS_REQUEST: &str = "how appropriate it is to keep";

const OBJECTS: &[&str] = &[
    "yellow_shirt",
    "blue_shirt",
    "teddy_bear",
    "toy_car",
    "dark_purple_shirt",
    "rubber_duck",
];
const RECEPTACLES: &[&str] = &["drawer", "toy_box", "basket"];

const RULES: &str = "Shirts go in the drawer. Toys go in the toy box.";

/// A temporary home: the names-only laundry room, a demonstration of four of its six
/// objects, and a database (so a fresh LLM cache) of its own.
struct Home {
    dir: tempfile::TempDir,
    scene: PathBuf,
    demo: PathBuf,
}

impl Home {
    fn new() -> Home {
        let dir = tempfile::tempdir().unwrap();
        let scene = dir.path().join("laundry.json");
        std::fs::write(
            &scene,
            json!({"id": "laundry", "name": "Laundry corner",
                "receptacles": ["drawer", "toy box", "basket"],
                "objects": ["yellow shirt", "blue shirt", "teddy bear", "toy car", "dark purple shirt", "rubber duck"]})
            .to_string(),
        )
        .unwrap();
        let demo = dir.path().join("shown.json");
        std::fs::write(
            &demo,
            json!({"scene": "laundry", "placements": [
                {"object": "yellow shirt", "receptacle": "drawer"},
                {"object": "blue shirt", "receptacle": "drawer"},
                {"object": "teddy bear", "receptacle": "toy box"},
                {"object": "toy car", "receptacle": "toy box"}]})
            .to_string(),
        )
        .unwrap();
        Home { dir, scene, demo }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    /// `chat` in the room as `user`, with `llm` and lexical embeddings, `input` typed:
    /// what it printed (it must succeed).
    fn chat(&self, user: &str, llm: &[String], input: &str) -> String {
        let out = self
            .whereto()
            .arg("chat")
            .arg("--scene")
            .arg(&self.scene)
            .args(["--user", user, "--embed", "lexical"])
            .args(refs(llm))
            .write_stdin(input.to_string())
            .output()
            .unwrap();
        succeeded(&out);
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// A person `user` with the demonstration stored for the room (`demo add`).
    fn store_demo_of(&self, user: &str) {
        common::new_user(&self.path().join("whereto.db"), user);
        self.add_demo(user, &self.demo);
    }

    /// `demo add` of the demonstration file `demo` for `user`.
    fn add_demo(&self, user: &str, demo: &Path) {
        let added = self
            .whereto()
            .args(["demo", "add", "--user", user, "--scene"])
            .arg(&self.scene)
            .arg(demo)
            .output()
            .unwrap();
        succeeded(&added);
    }

    /// The binary with a clean LLM environment, this home's database and config.
    fn whereto(&self) -> assert_cmd::Command {
        let mut c = whereto_without_llm_env();
        c.env_remove("WHERETO_DB");
        c.env("XDG_CONFIG_HOME", self.path())
            .env("XDG_DATA_HOME", self.path())
            .arg("--db")
            .arg(self.path().join("whereto.db"));
        c
    }

    /// `plan` of the laundry room with the demonstration, commonsense-heavy weights and
    /// `extra` arguments: (success, stdout, stderr).
    fn plan(&self, extra: &[&str]) -> (bool, String, String) {
        let out = self
            .whereto()
            .arg("plan")
            .arg("--scene")
            .arg(&self.scene)
            .arg("--demo")
            .arg(&self.demo)
            .args(["--weights", "0.05,0.05,0.05,0.85", "--iterations", "200"])
            .args(extra)
            .output()
            .expect("runs");
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    }
}

/// `--llm openai` at `server`, with model `model` (unique per test: the working response
/// format is remembered per server and model), no retries and short timeouts.
fn llm_args(server: &MockServer, model: &str) -> Vec<String> {
    [
        "--llm",
        "openai",
        "--llm-base-url",
        &format!("{}/v1", server.uri()),
        "--llm-model",
        model,
        "--llm-retries",
        "0",
        "--llm-timeout",
        "10",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// Assert that a run of the binary succeeded, showing its stderr if not.
fn succeeded(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// The pretend model's commonsense: every pair equally fine, so the rules decide.
fn flat_priors() -> Value {
    let scores: Vec<Value> = OBJECTS
        .iter()
        .flat_map(|o| {
            RECEPTACLES
                .iter()
                .map(move |r| json!({"object": o, "receptacle": r, "score": 0.5}))
        })
        .collect();
    completion(&json!({ "scores": scores }).to_string())
}

/// A server answering the commonsense request with [`flat_priors`] and the rules
/// request with `rules`.
fn mount(rt: &tokio::runtime::Runtime, server: &MockServer, rules: ResponseTemplate) {
    rt.block_on(
        Mock::given(method("POST"))
            .and(body_string_contains(RULES_REQUEST))
            .respond_with(rules)
            .mount(server),
    );
    rt.block_on(
        Mock::given(method("POST"))
            .and(body_string_contains(PRIORS_REQUEST))
            .respond_with(ResponseTemplate::new(200).set_body_json(flat_priors()))
            .mount(server),
    );
}

fn rules_reply(v: &Value) -> ResponseTemplate {
    ResponseTemplate::new(200).set_body_json(completion(&v.to_string()))
}

fn good_reply() -> Value {
    json!({"rules": RULES, "implied": [
        {"object": "dark_purple_shirt", "receptacle": "drawer"},
        {"object": "rubber_duck", "receptacle": "toy_box"}]})
}

/// How many requests of each kind the server saw: (rules, commonsense).
fn requests(rt: &tokio::runtime::Runtime, server: &MockServer) -> (usize, usize) {
    let reqs = rt.block_on(server.received_requests()).unwrap_or_default();
    let has = |r: &wiremock::Request, s: &str| String::from_utf8_lossy(&r.body).contains(s);
    (
        reqs.iter().filter(|r| has(r, RULES_REQUEST)).count(),
        reqs.iter().filter(|r| has(r, PRIORS_REQUEST)).count(),
    )
}

fn notices(plan: &Value) -> Vec<String> {
    plan["notices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn the_rules_are_shown_cited_and_cached() {
    let home = Home::new();
    let (rt, server) = server();
    mount(&rt, &server, rules_reply(&good_reply()));
    let llm = llm_args(&server, "rules-good");

    // The table: the notice, and the rule in the unshown shirt's explanation.
    let (ok, out, err) = home.plan(&refs(&llm));
    assert!(ok, "{err}");
    assert!(
        err.contains(&format!("note: your rules, as the LLM read them: {RULES}")),
        "{err}"
    );
    assert!(
        out.contains("Dark purple shirt → drawer, mainly for commonsense appropriateness: your rule: shirts go in the drawer."),
        "{out}"
    );
    assert!(
        out.contains("Rubber duck → toy box, mainly for commonsense appropriateness: your rule: toys go in the toy box."),
        "{out}"
    );
    assert_eq!(requests(&rt, &server), (1, 1), "one request of each kind");

    // The JSON, from the cache: the same plan, no new request.
    let mut args = refs(&llm);
    args.push("--json");
    let (ok, out, err) = home.plan(&args);
    assert!(ok, "{err}");
    let plan: Value = serde_json::from_str(&out).unwrap();
    let demo = &plan["demonstration"];
    assert_eq!(demo["rules"], RULES);
    assert_eq!(demo["objects"], 4, "every existing key is kept: {demo}");
    assert!(demo["source"].as_str().unwrap().ends_with("shown.json"));
    let shirt = placement(&plan, "dark_purple_shirt");
    assert_eq!(shirt["receptacle"], "drawer");
    assert!(
        shirt["explanation"]
            .as_str()
            .unwrap()
            .contains("your rule: shirts go in the drawer"),
        "{shirt}"
    );
    assert_eq!(placement(&plan, "rubber_duck")["receptacle"], "toy_box");
    // Shown objects are explained by what the person did, never by the rule.
    for shown in ["yellow_shirt", "blue_shirt", "teddy_bear", "toy_car"] {
        let e = placement(&plan, shown)["explanation"].as_str().unwrap();
        assert!(!e.contains("your rule"), "{shown}: {e}");
    }
    assert!(
        notices(&plan)
            .iter()
            .any(|n| n == &format!("your rules, as the LLM read them: {RULES}")),
        "{plan}"
    );
    assert_eq!(
        requests(&rt, &server),
        (1, 1),
        "the second run used the cache"
    );
}

#[test]
fn unknown_ids_are_dropped_with_a_notice_naming_them() {
    let home = Home::new();
    let (rt, server) = server();
    let reply = json!({"rules": "Shirts in the drawer.\u{1b}[2J", "implied": [
        {"object": "dark_purple_shirt", "receptacle": "drawer"},
        {"object": "ghost_sock", "receptacle": "drawer"},
        {"object": "rubber_duck", "receptacle": "attic"},
        {"object": "yellow_shirt", "receptacle": "basket"}]});
    mount(&rt, &server, rules_reply(&reply));
    let mut args = llm_args(&server, "rules-unknown");
    args.push("--json".into());
    let (ok, out, err) = home.plan(&refs(&args));
    assert!(ok, "{err}");
    let plan: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(plan["demonstration"]["rules"], "Shirts in the drawer.");
    let all = notices(&plan).join("\n");
    assert!(
        all.contains("rules: ignored 2 implied placement(s) naming ids not in the room: object \"ghost_sock\", receptacle \"attic\""),
        "{all}"
    );
    assert!(
        all.contains("objects you showed (your demonstration decides them): yellow_shirt"),
        "{all}"
    );
    assert!(
        all.contains("the rules imply no receptacle for 1 object(s) not shown")
            && all.contains("rubber_duck"),
        "{all}"
    );
    assert!(!all.contains('\u{1b}'), "{all}");
    // The shown shirt stays where the person put it, and the plan is whole.
    assert_eq!(placement(&plan, "yellow_shirt")["receptacle"], "drawer");
    assert_eq!(plan["placements"].as_array().unwrap().len(), OBJECTS.len());
}

#[test]
fn a_garbage_reply_is_a_notice_and_a_normal_plan() {
    let home = Home::new();
    let (rt, server) = server();
    mount(
        &rt,
        &server,
        ResponseTemplate::new(200).set_body_json(completion("Sure! Shirts go in the drawer.")),
    );
    let mut args = llm_args(&server, "rules-garbage");
    args.push("--json".into());
    let (ok, out, err) = home.plan(&refs(&args));
    assert!(ok, "{err}");
    let plan: Value = serde_json::from_str(&out).unwrap();
    assert!(plan["demonstration"].get("rules").is_none(), "{plan}");
    assert_eq!(plan["demonstration"]["objects"], 4);
    let all = notices(&plan).join("\n");
    assert!(
        all.contains("rules: the LLM could not read your rules ("),
        "{all}"
    );
    assert!(!all.contains("your rules, as the LLM read them"), "{all}");
    assert_eq!(plan["placements"].as_array().unwrap().len(), OBJECTS.len());
    for p in plan["placements"].as_array().unwrap() {
        assert!(
            !p["explanation"].as_str().unwrap().contains("your rule"),
            "{p}"
        );
    }
    // One repair round, then it gave up; nothing unusable was cached.
    assert_eq!(requests(&rt, &server).0, 2);
    let (ok, _, err) = home.plan(&refs(&llm_args(&server, "rules-garbage")));
    assert!(ok && err.contains("could not read your rules"), "{err}");
    assert_eq!(requests(&rt, &server).0, 4);
}

#[test]
fn a_server_error_is_a_notice_and_a_normal_plan() {
    let home = Home::new();
    let (rt, server) = server();
    mount(
        &rt,
        &server,
        ResponseTemplate::new(500)
            .set_body_string("{\"error\":{\"message\":\"the GPU caught fire\"}}"),
    );
    let (ok, out, err) = home.plan(&refs(&llm_args(&server, "rules-500")));
    assert!(ok, "{err}");
    assert!(
        err.contains("note: rules: the LLM could not read your rules (") && err.contains("500"),
        "{err}"
    );
    assert!(!err.contains("your rules, as the LLM read them"), "{err}");
    assert!(out.contains("Dark purple shirt → "), "{out}");
    assert!(!out.contains("your rule"), "{out}");
    assert_eq!(requests(&rt, &server), (1, 1));
}

#[test]
fn without_an_llm_nothing_is_asked_and_nothing_changes() {
    let home = Home::new();
    let (rt, server) = server();
    mount(&rt, &server, rules_reply(&good_reply()));
    // A server in the environment is not a reason to ask it: `--llm` is off by default.
    let out = home
        .whereto()
        .env("OPENAI_BASE_URL", format!("{}/v1", server.uri()))
        .arg("plan")
        .arg("--scene")
        .arg(&home.scene)
        .arg("--demo")
        .arg(&home.demo)
        .args([
            "--weights",
            "0.05,0.05,0.05,0.85",
            "--iterations",
            "200",
            "--json",
        ])
        .output()
        .unwrap();
    succeeded(&out);
    let plan: Value = serde_json::from_slice(&out.stdout).unwrap();
    let demo = plan["demonstration"].as_object().unwrap();
    assert_eq!(
        demo.keys().collect::<Vec<_>>(),
        ["objects", "source"],
        "no rules key without an LLM"
    );
    assert!(
        !notices(&plan).iter().any(|n| n.contains("rules")),
        "{plan}"
    );
    assert_eq!(requests(&rt, &server), (0, 0));
    assert!(
        !home.path().join("whereto.db").exists(),
        "a plan without an LLM or a person creates no database"
    );
}

#[test]
fn a_persons_stored_demonstration_is_read_too() {
    let home = Home::new();
    let (rt, server) = server();
    mount(&rt, &server, rules_reply(&good_reply()));
    home.store_demo_of("ann");
    let out = home
        .whereto()
        .arg("plan")
        .arg("--scene")
        .arg(&home.scene)
        .args(["--user", "ann", "--iterations", "200", "--json"])
        .args(refs(&llm_args(&server, "rules-stored")))
        .output()
        .unwrap();
    succeeded(&out);
    let plan: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(plan["demonstration"]["rules"], RULES, "{plan}");
    assert_eq!(plan["demonstration"]["objects"], 4);
    let n = notices(&plan);
    assert_eq!(
        n.iter()
            .filter(|n| n.starts_with("your rules, as the LLM read them"))
            .count(),
        1,
        "shown once: {n:?}"
    );
    assert_eq!(requests(&rt, &server), (1, 1));
}

#[test]
fn chat_reads_the_rules_of_a_persons_stored_demonstration() {
    let home = Home::new();
    let (rt, server) = server();
    mount(&rt, &server, rules_reply(&good_reply()));
    home.store_demo_of("ann");
    let text = home.chat("ann", &llm_args(&server, "rules-chat"), "quit\n");
    assert_eq!(
        text.matches(&format!("Note: your rules, as the LLM read them: {RULES}"))
            .count(),
        1,
        "the rules are shown once: {text}"
    );
    assert_eq!(requests(&rt, &server).0, 1, "one rules request");
}

#[test]
fn undoing_a_demonstration_in_chat_shows_the_rules_read_again() {
    let home = Home::new();
    let (rt, server) = server();
    // The second demonstration shows the rubber duck too; its rules say so.
    const DUCK_RULES: &str = "Shirts go in the drawer. Toys and ducks go in the toy box.";
    rt.block_on(
        Mock::given(method("POST"))
            .and(body_string_contains(RULES_REQUEST))
            .and(body_string_contains(r#"\"object\":\"rubber_duck\""#))
            .respond_with(rules_reply(&json!({"rules": DUCK_RULES, "implied": [
                {"object": "dark_purple_shirt", "receptacle": "drawer"}]})))
            .with_priority(1)
            .mount(&server),
    );
    mount(&rt, &server, rules_reply(&good_reply()));
    home.store_demo_of("ann");
    let duck = home.path().join("duck.json");
    std::fs::write(
        &duck,
        json!({"scene": "laundry", "placements": [
            {"object": "rubber duck", "receptacle": "toy box"}]})
        .to_string(),
    )
    .unwrap();
    home.add_demo("ann", &duck);
    let text = home.chat("ann", &llm_args(&server, "rules-undo"), "undo\nquit\n");
    let first = text
        .find(&format!(
            "Note: your rules, as the LLM read them: {DUCK_RULES}"
        ))
        .unwrap_or_else(|| panic!("the rules of both demonstrations first: {text}"));
    let again = text
        .find(&format!("Note: your rules, as the LLM read them: {RULES}"))
        .unwrap_or_else(|| panic!("the rules read again after undo: {text}"));
    assert!(first < again, "{text}");
    assert_eq!(requests(&rt, &server).0, 2, "one rules request per reading");
}
