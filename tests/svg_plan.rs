//! `whereto plan --svg FILE|-`: the picture parses as XML, shows every receptacle and
//! every object, puts each object where `plan --json` says it is (through the transform
//! documented in `whereto_core::picture::svg` and carried on each panel), carries the
//! weights, R and each object's reason, escapes untrusted names, stays self-contained,
//! and is written by the safe-write rules. Every file is written inside a temp dir.

use assert_cmd::cargo::cargo_bin_cmd;
use roxmltree::{Document, Node};
use serde_json::Value;
use std::path::Path;

fn whereto(args: &[&str], dir: &Path) -> std::process::Output {
    cargo_bin_cmd!("whereto")
        .args(args)
        .env("WHERETO_DB", dir.join("whereto.db"))
        .output()
        .expect("runs")
}

fn ok(args: &[&str], dir: &Path) -> Vec<u8> {
    let out = whereto(args, dir);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

fn attr(n: Node, name: &str) -> f64 {
    n.attribute(name)
        .unwrap_or_else(|| panic!("{name} on {:?}", n.tag_name()))
        .parse()
        .unwrap()
}

fn group<'a>(doc: &'a Document, id: &str) -> Node<'a, 'a> {
    doc.descendants()
        .find(|n| n.attribute("id") == Some(id))
        .unwrap_or_else(|| panic!("no <g id={id}>"))
}

fn with_class<'a>(root: Node<'a, 'a>, class: &str) -> Vec<Node<'a, 'a>> {
    root.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .collect()
}

fn title(n: Node) -> String {
    n.children()
        .find(|c| c.has_tag_name("title"))
        .and_then(|t| t.text())
        .unwrap_or_default()
        .to_string()
}

/// The documented transform of a panel: X = ox + (x − x0)·scale, Y = oy + (top − y)·scale.
fn to_px(panel: Node, x: f64, y: f64) -> (f64, f64) {
    let (x0, top, s) = (
        attr(panel, "data-x0"),
        attr(panel, "data-top"),
        attr(panel, "data-scale"),
    );
    (
        attr(panel, "data-ox") + (x - x0) * s,
        attr(panel, "data-oy") + (top - y) * s,
    )
}

fn check_scene(scene: &str) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plan.svg");
    let base = ["plan", "--scene", scene, "--profile", "balanced"];
    let json: Value = serde_json::from_slice(&ok(&[&base[..], &["--json"]].concat(), dir.path()))
        .expect("plan --json");
    let svg_arg = file.to_str().unwrap();
    ok(&[&base[..], &["--svg", svg_arg]].concat(), dir.path());
    let text = std::fs::read_to_string(&file).unwrap();
    let doc = Document::parse(&text).expect("the SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.w3.org/2000/svg")
    );

    let scene_json: Value =
        serde_json::from_slice(&ok(&["scene", "show", scene, "--json"], dir.path())).unwrap();
    let floor = group(&doc, "floor-plan");
    let side = group(&doc, "elevation");
    // Every receptacle in both views, with its name.
    for r in scene_json["receptacles"].as_array().unwrap() {
        let id = r["id"].as_str().unwrap();
        for panel in [floor, side] {
            let g = with_class(panel, "receptacle")
                .into_iter()
                .find(|g| g.attribute("data-id") == Some(id))
                .unwrap_or_else(|| panic!("receptacle {id} is drawn"));
            assert_eq!(title(g), r["name"].as_str().unwrap());
        }
    }
    // Every object where the plan puts it.
    let placements = json["placements"].as_array().unwrap();
    assert_eq!(with_class(floor, "object").len(), placements.len());
    for p in placements {
        let id = p["object"].as_str().unwrap();
        let pos: Vec<f64> = p["position"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let g = with_class(floor, "object")
            .into_iter()
            .find(|g| g.attribute("data-id") == Some(id))
            .unwrap_or_else(|| panic!("object {id} is drawn"));
        assert_eq!(g.attribute("data-receptacle"), p["receptacle"].as_str());
        let c = g.children().find(|c| c.has_tag_name("circle")).unwrap();
        let (x, y) = to_px(floor, pos[0], pos[1]);
        assert!((attr(c, "cx") - x).abs() < 0.01, "{id}: cx");
        assert!((attr(c, "cy") - y).abs() < 0.01, "{id}: cy");
        // In the elevation: a box standing on its surface at its x.
        let e = with_class(side, "object")
            .into_iter()
            .find(|g| g.attribute("data-id") == Some(id))
            .unwrap_or_else(|| panic!("object {id} in the elevation"));
        let r = e.children().find(|c| c.has_tag_name("rect")).unwrap();
        let (cx, bottom) = to_px(side, pos[0], pos[2]);
        let mid = attr(r, "x") + attr(r, "width") / 2.0;
        assert!((mid - cx).abs() < 0.02, "{id}: elevation x");
        assert!(
            (attr(r, "y") + attr(r, "height") - bottom).abs() < 0.02,
            "{id}: on its surface"
        );
        // Its one-line reason: the explanation's first sentence.
        let reason = with_class(root, "reason")
            .into_iter()
            .find(|t| t.attribute("data-object") == Some(id))
            .unwrap_or_else(|| panic!("a reason for {id}"));
        let said: String = reason
            .descendants()
            .filter_map(|n| n.text())
            .collect::<Vec<_>>()
            .join(" ");
        let said = said.split_whitespace().collect::<Vec<_>>().join(" ");
        let first = whereto::picture::first_sentence(p["explanation"].as_str().unwrap());
        assert!(said.contains(first), "{id}: {said:?} lacks {first:?}");
    }
    // The weights as four bars, and R.
    let bars = with_class(root, "bar");
    assert_eq!(bars.len(), 4);
    for b in bars {
        let key = b.attribute("data-construct").unwrap();
        let w = attr(b, "data-weight");
        assert!((w - json["weights"][key].as_f64().unwrap()).abs() < 1e-12);
    }
    let r = group(&doc, "reward");
    assert!((attr(r, "data-reward") - json["reward"].as_f64().unwrap()).abs() < 1e-12);
    self_contained(&text, &doc);
}

/// No scripts, images, foreign objects or links to anything outside the file.
fn self_contained(text: &str, doc: &Document) {
    for n in doc.descendants().filter(|n| n.is_element()) {
        let name = n.tag_name().name();
        assert!(
            !matches!(name, "script" | "image" | "foreignObject" | "a" | "use"),
            "<{name}>"
        );
        for a in n.attributes() {
            assert!(!a.name().contains("href"), "{} on <{name}>", a.name());
        }
    }
    assert!(!text.contains("@import") && !text.contains("url(http"));
    assert_eq!(text.matches("http").count(), 1, "only the SVG namespace");
}

#[test]
fn kitchen_svg_shows_every_receptacle_and_object_where_the_plan_puts_it() {
    check_scene("kitchen");
}

#[test]
fn living_room_svg_shows_every_receptacle_and_object_where_the_plan_puts_it() {
    check_scene("living_room");
}

#[test]
fn svg_to_stdout_is_the_only_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok(
        &[
            "plan",
            "--scene",
            "kitchen",
            "--profile",
            "balanced",
            "--svg",
            "-",
        ],
        dir.path(),
    );
    let text = String::from_utf8(out).unwrap();
    assert!(text.starts_with("<?xml"));
    Document::parse(&text).expect("stdout is the SVG");
    // Nothing was written next to it.
    assert!(std::fs::read_dir(dir.path()).unwrap().all(|e| {
        let name = e.unwrap().file_name();
        name.to_string_lossy().starts_with("whereto.db")
    }));
    let both = whereto(
        &["plan", "--scene", "kitchen", "--json", "--svg", "-"],
        dir.path(),
    );
    assert!(!both.status.success());
    assert!(String::from_utf8_lossy(&both.stderr).contains("both write to stdout"));
}

#[test]
fn untrusted_names_are_escaped_and_stripped() {
    let dir = tempfile::tempdir().unwrap();
    let text = whereto::scene::REFERENCE_SCENES[0].1;
    let mut v: Value = serde_json::from_str(text).unwrap();
    let evil_obj = "app<script>alert(1)</script>les & \"co\" 'x' ]]> \u{1b}[31m\u{7}";
    let evil_rec = "<g onload=\"x\">fridge</g> &amp; \u{202e}";
    v["name"] = "Kitchen</title><script>x</script>".into();
    v["objects"][0]["name"] = evil_obj.into();
    v["receptacles"][0]["name"] = evil_rec.into();
    let path = dir.path().join("evil.json");
    std::fs::write(&path, v.to_string()).unwrap();
    let out = ok(
        &[
            "plan",
            "--scene",
            path.to_str().unwrap(),
            "--profile",
            "balanced",
            "--svg",
            "-",
        ],
        dir.path(),
    );
    let text = String::from_utf8(out).unwrap();
    let doc = Document::parse(&text).expect("still well-formed");
    assert!(!doc.descendants().any(|n| n.has_tag_name("script")));
    assert!(!doc.descendants().any(|n| n.attribute("onload").is_some()));
    assert!(!text.contains('\u{1b}') && !text.contains('\u{7}') && !text.contains('\u{202e}'));
    let id = v["objects"][0]["id"].as_str().unwrap();
    let g = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("object") && n.attribute("data-id") == Some(id))
        .unwrap();
    let clean = whereto::text::sanitize_line(evil_obj);
    assert!(title(g).starts_with(&clean), "{:?}", title(g));
    let rid = v["receptacles"][0]["id"].as_str().unwrap();
    let r = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("receptacle") && n.attribute("data-id") == Some(rid))
        .unwrap();
    assert_eq!(title(r), whereto::text::sanitize_line(evil_rec));
    self_contained(&text, &doc);
}

#[test]
fn svg_files_follow_the_safe_write_rules() {
    let dir = tempfile::tempdir().unwrap();
    let args = |target: &Path| {
        vec![
            "plan".to_string(),
            "--scene".into(),
            "kitchen".into(),
            "--profile".into(),
            "balanced".into(),
            "--svg".into(),
            target.to_str().unwrap().to_string(),
        ]
    };
    let run = |target: &Path| {
        let a = args(target);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        whereto(&a, dir.path())
    };
    // A directory is refused.
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let out = run(&sub);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a regular file"));
    // A regular file is replaced, and nothing else is left behind.
    let file = dir.path().join("old.svg");
    std::fs::write(&file, "old").unwrap();
    assert!(run(&file).status.success());
    assert!(std::fs::read_to_string(&file).unwrap().starts_with("<?xml"));
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with("whereto.db"))
        .collect();
    let mut names = names;
    names.sort();
    assert_eq!(names, ["old.svg", "sub"]);
    #[cfg(unix)]
    {
        // A planted symlink is refused and what it points at is untouched.
        let victim = dir.path().join("victim.txt");
        std::fs::write(&victim, "keep me").unwrap();
        let link = dir.path().join("link.svg");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        let out = run(&link);
        assert!(!out.status.success());
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
    }
}

#[test]
fn a_scene_without_geometry_is_drawn_as_boxes() {
    let dir = tempfile::tempdir().unwrap();
    let text = whereto::scene::REFERENCE_SCENES[0].1;
    let mut v: Value = serde_json::from_str(text).unwrap();
    for r in v["receptacles"].as_array_mut().unwrap() {
        for s in r["surfaces"].as_array_mut().unwrap() {
            s["center"] = serde_json::json!([0.0, 0.0, 0.9]);
        }
    }
    let path = dir.path().join("flat.json");
    std::fs::write(&path, v.to_string()).unwrap();
    let out = ok(
        &[
            "plan",
            "--scene",
            path.to_str().unwrap(),
            "--profile",
            "balanced",
            "--svg",
            "-",
        ],
        dir.path(),
    );
    let text = String::from_utf8(out).unwrap();
    let doc = Document::parse(&text).unwrap();
    let boxes = group(&doc, "boxes");
    assert!(
        !doc.descendants()
            .any(|n| n.attribute("id") == Some("floor-plan"))
    );
    assert_eq!(
        with_class(boxes, "receptacle").len(),
        v["receptacles"].as_array().unwrap().len()
    );
    assert_eq!(
        with_class(boxes, "object").len(),
        v["objects"].as_array().unwrap().len()
    );
}
