//! The phrasing corpus (`tests/corpus/phrasings.txt`) through `dialogue::understand`:
//! every line is scored as understood, asked back, refused or misread, per kind of
//! vectors — none, the lexical fallback, and the local all-MiniLM-L6-v2 model when it is
//! installed (else that mode says it is skipped). Misreading is never allowed; the
//! scores are printed (`cargo test --test understanding -- --nocapture`).

mod common;

use std::collections::BTreeMap;
use whereto::constructs::Construct;
use whereto::dialogue::{
    Context, Direction, Embeddings, Intent, Reading, VectorKind, WeightChange, understand,
};
use whereto::scene::Scene;

/// One corpus line.
#[derive(Debug, Clone)]
struct Case {
    line: usize,
    expect: String,
    scene: &'static str,
    last: Option<String>,
    text: String,
}

fn corpus(file: &str) -> Vec<Case> {
    let text = std::fs::read_to_string(format!("tests/corpus/{file}")).expect("the corpus exists");
    let mut out = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let (expect, rest) = line
            .split_once(" | ")
            .unwrap_or_else(|| panic!("line {}: no ' | ' in {line:?}", k + 1));
        let mut rest = rest.trim();
        let mut scene = "kitchen";
        if let Some(r) = rest.strip_prefix("[living]") {
            scene = "living_room";
            rest = r.trim();
        }
        let mut last = None;
        if let Some(r) = rest.strip_prefix('@') {
            let (id, r) = r.split_once(' ').expect("@object then words");
            last = Some(id.to_string());
            rest = r.trim();
        }
        out.push(Case {
            line: k + 1,
            expect: expect.trim().to_string(),
            scene,
            last,
            text: rest.to_string(),
        });
    }
    out
}

fn construct(s: &str) -> Construct {
    Construct::from_key(s).unwrap_or_else(|| panic!("unknown construct {s}"))
}

/// Does `got` do what `expect` says?
fn matches(expect: &str, got: &Intent, scene: &Scene, last: Option<usize>) -> bool {
    let o = |id: &str| {
        scene
            .object_index(id)
            .unwrap_or_else(|| panic!("no object {id}"))
    };
    let r = |id: &str| {
        scene
            .receptacle_index(id)
            .unwrap_or_else(|| panic!("no receptacle {id}"))
    };
    let num = |s: &str| s.parse::<f64>().expect("a number");
    let close = |a: f64, b: f64| (a - b).abs() < 1e-6;
    let w: Vec<&str> = expect.split_whitespace().collect();
    match (w.as_slice(), got) {
        (
            ["set", c, v],
            Intent::SetWeight {
                construct: k,
                value,
            },
        ) => *k == construct(c) && close(*value, num(v)),
        (["top", c], Intent::Rank { construct: k, top }) => *k == construct(c) && *top,
        (["bottom", c], Intent::Rank { construct: k, top }) => *k == construct(c) && !*top,
        (
            ["relate", a, b, f],
            Intent::Relate {
                construct,
                to,
                factor,
            },
        ) => {
            *construct == self::construct(a) && *to == self::construct(b) && close(*factor, num(f))
        }
        (
            ["usage", id, n],
            Intent::Usage {
                object, per_week, ..
            },
        ) => *object == o(id) && close(*per_week, num(n)),
        (["pin", a, b], Intent::Pin { object, receptacle }) => {
            *object == o(a) && *receptacle == r(b)
        }
        (["ban", a, b], Intent::Ban { object, receptacle }) => {
            *object == o(a) && *receptacle == r(b)
        }
        (["unban", a, b], Intent::Unban { object, receptacle }) => {
            *object == o(a) && *receptacle == r(b)
        }
        (["unpin", a], Intent::Unpin { object }) => *object == o(a),
        (["with", a, b], Intent::PinWith { object, with }) => *object == o(a) && *with == o(b),
        (
            ["group", list, b],
            Intent::PlaceGroup {
                objects,
                receptacle,
            },
        ) => *objects == list.split(',').map(o).collect::<Vec<_>>() && *receptacle == r(b),
        (
            ["bangroup", list, b],
            Intent::BanGroup {
                objects,
                receptacle,
            },
        ) => *objects == list.split(',').map(o).collect::<Vec<_>>() && *receptacle == r(b),
        (["why", a], Intent::WhyHere { object }) => *object == o(a),
        (["whynot", a, b], Intent::WhyNot { object, receptacle }) => {
            // No object named means the one last talked about.
            *receptacle == r(b) && (object.or(last) == if *a == "-" { None } else { Some(o(a)) })
        }
        (["undo"], Intent::Undo)
        | (["weights"], Intent::ShowWeights)
        | (["matters"], Intent::WhatMatters)
        | (["changed"], Intent::WhatChanged)
        | (["help"], Intent::Help)
        | (["replan"], Intent::Replan)
        | (["quit"], Intent::Quit)
        | (["reset"], Intent::ResetWeights)
        | (["learned"], Intent::UseLearned) => true,
        (_, Intent::Reweight(changes)) if ["more", "less", "zero"].contains(&w[0]) => {
            reweight_matches(expect, changes)
        }
        _ => false,
    }
}

fn reweight_matches(expect: &str, changes: &[WeightChange]) -> bool {
    let wanted: Vec<(Construct, Direction, bool, Option<f64>)> = expect
        .split(" & ")
        .map(|part| {
            let (way, rest) = part.trim().split_once(' ').expect("way and construct");
            let (c, strength) = match rest.split_once(':') {
                Some((c, s)) => (c, Some(s.parse::<f64>().expect("strength"))),
                None => (rest, None),
            };
            let (dir, zero) = match way {
                "more" => (Direction::More, false),
                "less" => (Direction::Less, false),
                "zero" => (Direction::Less, true),
                other => panic!("unknown way {other}"),
            };
            (construct(c), dir, zero, strength)
        })
        .collect();
    wanted.len() == changes.len()
        && wanted.iter().all(|(c, d, z, s)| {
            changes.iter().any(|ch| {
                ch.construct == *c
                    && ch.direction == *d
                    && ch.zero == *z
                    && s.is_none_or(|s| (ch.strength - s).abs() < 1e-9)
            })
        })
}

/// What a question back must name for `ask A/B`.
fn asks_about(expect: &str, question: &str, scene: &Scene) -> bool {
    let Some(names) = expect.strip_prefix("ask ") else {
        return false;
    };
    names.split('/').all(|n| {
        let shown = Construct::from_key(n)
            .map(|c| c.title().to_string())
            .or_else(|| scene.object_index(n).map(|o| scene.objects[o].name.clone()))
            .or_else(|| {
                scene
                    .receptacle_index(n)
                    .map(|r| scene.receptacles[r].name.clone())
            })
            .unwrap_or_else(|| panic!("ask names unknown {n}"));
        question.contains(&shown)
    })
}

#[derive(Debug, Default, Clone, Copy)]
struct Score {
    understood: usize,
    asked: usize,
    refused: usize,
    misread: usize,
}

impl Score {
    fn total(&self) -> usize {
        self.understood + self.asked + self.refused + self.misread
    }
}

/// Vectors of texts, in order.
type Embed<'a> = &'a dyn Fn(&[String]) -> Vec<Vec<f32>>;

/// Score a corpus file with vectors from `embed` (None: no vectors at all).
fn score(file: &str, kind: VectorKind, embed: Option<Embed>) -> (Score, Vec<String>) {
    let scenes: BTreeMap<&str, Scene> = ["kitchen", "living_room"]
        .into_iter()
        .map(|id| {
            (
                id,
                whereto::scenes::load_scene(id).expect("reference scene"),
            )
        })
        .collect();
    let mut vectors: BTreeMap<&str, Embeddings> = BTreeMap::new();
    for (id, scene) in &scenes {
        let mut e = Embeddings::new(kind);
        if let Some(f) = embed {
            let vocab = whereto::dialogue::semantic::vocabulary(scene);
            for (t, v) in vocab.iter().zip(f(&vocab)) {
                e.insert(t, v);
            }
        }
        vectors.insert(id, e);
    }
    let mut s = Score::default();
    let mut notes = Vec::new();
    for case in corpus(file) {
        let scene = &scenes[case.scene];
        let e = vectors.get_mut(case.scene).expect("vectors");
        let last = case.last.as_deref().map(|id| {
            scene
                .object_index(id)
                .unwrap_or_else(|| panic!("line {}: no object {id}", case.line))
        });
        if let Some(f) = embed {
            for _ in 0..4 {
                let cx = Context {
                    scene,
                    vectors: e,
                    last_object: last,
                };
                let missing = whereto::dialogue::texts_to_embed(&case.text, &cx);
                if missing.is_empty() {
                    break;
                }
                for (t, v) in missing.iter().zip(f(&missing)) {
                    e.insert(t, v);
                }
            }
        }
        let cx = Context {
            scene,
            vectors: e,
            last_object: last,
        };
        let got = understand(&case.text, &cx);
        let expect = case.expect.as_str();
        let verdict = match (&got, expect) {
            (Reading::Refuse(_), "refuse") => "understood",
            (Reading::Intent(_), "refuse") => "misread",
            (Reading::Ask(_), "refuse") => "asked",
            // A question back about other readings than expected still asks.
            (Reading::Ask(q), e) if e.starts_with("ask") => {
                if asks_about(e, &q.text, scene) {
                    "understood"
                } else {
                    "asked"
                }
            }
            (Reading::Intent(_), e) if e.starts_with("ask") => "misread",
            (Reading::Refuse(_), e) if e.starts_with("ask") => "refused",
            (Reading::Intent(i), e) => {
                if matches(e, i, scene, last) {
                    "understood"
                } else {
                    "misread"
                }
            }
            (Reading::Ask(_), _) => "asked",
            (Reading::Refuse(_), _) => "refused",
        };
        match verdict {
            "understood" => s.understood += 1,
            "asked" => s.asked += 1,
            "refused" => s.refused += 1,
            _ => s.misread += 1,
        }
        if verdict != "understood" {
            let what = match &got {
                Reading::Intent(i) => format!("{i:?}"),
                Reading::Ask(q) => format!("asked {:?}", q.text),
                Reading::Refuse(e) => format!("refused: {}", e.reason),
            };
            notes.push(format!(
                "  {verdict:>7}  line {:>3}  {:?}  expected `{expect}`, got {what}",
                case.line, case.text
            ));
        }
    }
    (s, notes)
}

fn report(mode: &str, s: &Score, notes: &[String]) {
    let pct = |n: usize| 100.0 * n as f64 / s.total().max(1) as f64;
    println!(
        "understanding [{mode}]: {} phrasings — understood {} ({:.1}%), asked back {}, refused {}, misread {}",
        s.total(),
        s.understood,
        pct(s.understood),
        s.asked,
        s.refused,
        s.misread
    );
    for n in notes {
        println!("{n}");
    }
}

#[test]
fn the_corpus_is_big_enough_and_well_formed() {
    let cases = corpus("phrasings.txt");
    assert!(cases.len() >= 200, "{} phrasings", cases.len());
    let refusals = cases.iter().filter(|c| c.expect == "refuse").count();
    let asks = cases.iter().filter(|c| c.expect.starts_with("ask")).count();
    assert!(
        refusals >= 12 && asks >= 12,
        "{refusals} refusals, {asks} asks"
    );
}

#[test]
fn no_vectors_never_misread() {
    let (s, notes) = score("phrasings.txt", VectorKind::None, None);
    report("no vectors", &s, &notes);
    assert_eq!(s.misread, 0, "misread with no vectors");
}

fn lexical(texts: &[String]) -> Vec<Vec<f32>> {
    use whereto::embed::Embedder;
    let e = whereto::embed::LexicalEmbedder::new();
    let refs: Vec<&str> = texts.iter().map(String::as_str).collect();
    e.embed(&refs).expect("lexical vectors")
}

/// The local model, when installed (`WHERETO_EMBED_MODEL` or the default place).
fn local_model() -> Option<whereto::embed::LocalEmbedder> {
    let dir = whereto::embed::model_dir(&|k| std::env::var(k).ok())?;
    whereto::embed::LocalEmbedder::load(&dir).ok()
}

#[test]
fn lexical_vectors_never_misread() {
    let (s, notes) = score("phrasings.txt", VectorKind::Lexical, Some(&lexical));
    report("lexical", &s, &notes);
    assert_eq!(s.misread, 0, "misread with the lexical fallback");
}

#[test]
fn local_model_understands_the_whole_corpus() {
    use whereto::embed::Embedder;
    let Some(model) = local_model() else {
        eprintln!(
            "SKIPPED: all-MiniLM-L6-v2 is not installed (set WHERETO_EMBED_MODEL; .ci/minilm.sh installs it)"
        );
        println!("SKIPPED: the local model is not installed");
        return;
    };
    let embed = |texts: &[String]| -> Vec<Vec<f32>> {
        let refs: Vec<&str> = texts.iter().map(String::as_str).collect();
        model.embed(&refs).expect("local vectors")
    };
    let (s, notes) = score("phrasings.txt", VectorKind::Model, Some(&embed));
    report("local all-MiniLM-L6-v2", &s, &notes);
    assert_eq!(s.misread, 0, "misread with the local model");
    assert_eq!(s.understood, s.total(), "every phrasing of the corpus");
}

#[test]
#[ignore = "development aid: scores the independent sets; run with --ignored --nocapture"]
fn independent_sets() {
    use whereto::embed::Embedder;
    let model = local_model();
    let local = |texts: &[String]| -> Vec<Vec<f32>> {
        let refs: Vec<&str> = texts.iter().map(String::as_str).collect();
        model
            .as_ref()
            .expect("checked")
            .embed(&refs)
            .expect("local vectors")
    };
    for file in [
        "heldout_a.txt",
        "heldout_b.txt",
        "heldout_c.txt",
        "heldout_d.txt",
    ] {
        let mut modes: Vec<(&str, VectorKind, Option<Embed>)> = vec![
            ("no vectors", VectorKind::None, None),
            ("lexical", VectorKind::Lexical, Some(&lexical)),
        ];
        if model.is_some() {
            modes.push(("local", VectorKind::Model, Some(&local)));
        }
        for (mode, kind, embed) in modes {
            let (s, notes) = score(file, kind, embed);
            let label = format!("{file} / {mode}");
            // The last set is held out: only its misreads are listed.
            if file != "heldout_d.txt" || std::env::var_os("WHERETO_SHOW_HELDOUT").is_some() {
                report(&label, &s, &notes);
            } else {
                let misread: Vec<String> = notes
                    .into_iter()
                    .filter(|n| n.contains("misread"))
                    .collect();
                report(&label, &s, &misread);
            }
        }
    }
}
