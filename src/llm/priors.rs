//! Commonsense priors (f4) from an LLM: the scene as a JSON graph, one batched request
//! per scene, an untrusted reply checked pair by pair, and a cache keyed by (base URL,
//! model, prompt hash). On any failure the cached or curated priors are returned with
//! the error, so planning proceeds and the caller can tell the person.

use super::cache::{CachedRequest, PriorCache};
use super::client::ChatBackend;
use super::json::{FormatMode, json_messages, json_request};
use super::prompt::{COMMONSENSE_TEMPLATE, Template, data_json, render};
use crate::scene::Scene;
use crate::text::sanitize_snippet;
use serde_json::{Map, Value, json};
use std::collections::{BTreeMap, BTreeSet};

/// The name of the reply schema sent with `response_format` json_schema.
pub const SCHEMA_NAME: &str = "commonsense_scores";

/// The fixed reply schema: `{"scores": [{"object", "receptacle", "score"}]}`.
pub fn reply_schema() -> Value {
    json!({
        "type": "object",
        "properties": {
            "scores": {
                "type": "array",
                "items": {
                    "type": "object",
                    "properties": {
                        "object": {"type": "string", "description": "an object id from the scene"},
                        "receptacle": {"type": "string", "description": "a receptacle id from the scene"},
                        "score": {"type": "number", "description": "appropriateness from 0 (wrong place) to 1 (where it belongs)"}
                    },
                    "required": ["object", "receptacle", "score"],
                    "additionalProperties": false
                }
            }
        },
        "required": ["scores"],
        "additionalProperties": false
    })
}

/// Where a set of priors came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PriorSource {
    Llm,
    Cache,
    Curated,
}

impl PriorSource {
    pub fn as_str(self) -> &'static str {
        match self {
            PriorSource::Llm => "llm",
            PriorSource::Cache => "cache",
            PriorSource::Curated => "curated",
        }
    }
}

/// Options of [`derive_priors`].
#[derive(Debug, Clone, Default)]
pub struct PriorsOptions {
    /// Ask the LLM even when the cache has an answer.
    pub refresh: bool,
    /// The current arrangement (receptacle per object) to show the model; defaults to
    /// the scene's initial arrangement.
    pub arrangement: Option<Vec<usize>>,
}

/// The result of [`derive_priors`]: always a full table, whatever happened.
#[derive(Debug, Clone, PartialEq)]
pub struct PriorsOutcome {
    /// Every (object, receptacle, score), object-major: N×M entries.
    pub scores: Vec<(usize, usize, f64)>,
    /// The pairs whose score came from the model (now or from the cache); the others
    /// are the scene's curated prior.
    pub from_llm: BTreeSet<(usize, usize)>,
    pub source: PriorSource,
    /// The model asked (`curated` when no LLM was involved).
    pub model: String,
    /// The server (or `replay:FILE`) asked, when one was.
    pub base_url: Option<String>,
    pub prompt_hash: Option<String>,
    /// The response format that worked, when the LLM answered now.
    pub mode: Option<FormatMode>,
    /// LLM calls made (0 for a cache hit).
    pub llm_calls: u32,
    /// Things the person should know (sanitised, one line each).
    pub warnings: Vec<String>,
    /// Why the LLM could not be used, when it could not: the scores are then the cached
    /// or curated ones.
    pub error: Option<String>,
}

impl PriorsOutcome {
    pub fn score(&self, object: usize, receptacle: usize, n_receptacles: usize) -> f64 {
        self.scores
            .get(object * n_receptacles + receptacle)
            .map(|s| s.2)
            .unwrap_or(0.0)
    }
    /// Write the scores into the scene's commonsense table.
    pub fn apply(&self, scene: &mut Scene) {
        if self.source == PriorSource::Curated {
            return;
        }
        for &(i, j, s) in &self.scores {
            if i < scene.n_objects() && j < scene.n_receptacles() {
                scene.replace_commonsense(i, j, s);
            }
        }
    }
    /// The provenance label: `llm:<model>` for model-derived scores, else `curated`.
    pub fn provenance(&self) -> String {
        match self.source {
            PriorSource::Curated => "curated".into(),
            _ => format!("llm:{}", self.model),
        }
    }
}

/// The receptacles object `o` fits in (some slot), in scene order.
pub fn fitting_receptacles(scene: &Scene, o: usize) -> Vec<usize> {
    let set: BTreeSet<usize> = scene
        .fits
        .get(o)
        .into_iter()
        .flatten()
        .filter_map(|&s| scene.slots.get(s).map(|slot| slot.receptacle))
        .filter(|&r| r < scene.n_receptacles())
        .collect();
    set.into_iter().collect()
}

/// The candidate pairs: for each object, the receptacles it fits in (some slot).
pub fn candidate_pairs(scene: &Scene) -> Vec<(usize, Vec<usize>)> {
    (0..scene.n_objects())
        .map(|i| (i, fitting_receptacles(scene, i)))
        .collect()
}

fn r3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

fn access_str(a: crate::scene::Access) -> &'static str {
    use crate::scene::Access;
    match a {
        Access::Open => "open",
        Access::Drawer => "drawer",
        Access::Door => "door",
        Access::Rail => "rail",
    }
}

/// The scene as a JSON graph for the prompt: objects, receptacles with their surfaces,
/// geometric relations (receptacle directly above another) and the current arrangement
/// (`arrangement`, else the scene's initial one). Curated scores are not included.
pub fn scene_graph(scene: &Scene, arrangement: Option<&[usize]>) -> Value {
    let objects: Vec<Value> = scene
        .objects
        .iter()
        .map(|o| {
            json!({
                "id": o.id,
                "name": o.name,
                "size_m": [r3(o.size[0]), r3(o.size[1]), r3(o.size[2])],
                "tags": o.tags,
            })
        })
        .collect();
    let receptacles: Vec<Value> = scene
        .receptacles
        .iter()
        .map(|r| {
            let surfaces: Vec<Value> = r
                .surfaces
                .iter()
                .map(|s| {
                    let mut m = Map::new();
                    if let Some(n) = &s.name {
                        m.insert("name".into(), json!(n));
                    }
                    m.insert("height_m".into(), json!(r3(s.center.z)));
                    m.insert("extent_m".into(), json!([r3(s.extent[0]), r3(s.extent[1])]));
                    if let Some(c) = s.clearance {
                        m.insert("clearance_m".into(), json!(r3(c)));
                    }
                    Value::Object(m)
                })
                .collect();
            json!({
                "id": r.id,
                "name": r.name,
                "access": access_str(r.access),
                "tags": r.tags,
                "surfaces": surfaces,
            })
        })
        .collect();
    let mut graph = Map::new();
    graph.insert("scene".into(), json!({"id": scene.id, "name": scene.name}));
    graph.insert("objects".into(), Value::Array(objects));
    graph.insert("receptacles".into(), Value::Array(receptacles));
    graph.insert("relations".into(), Value::Array(relations(scene)));
    let arr = arrangement.or(scene.initial.as_deref());
    if let Some(arr) = arr {
        let entries: Vec<Value> = arr
            .iter()
            .enumerate()
            .filter_map(|(i, &j)| {
                Some(json!({"object": scene.objects.get(i)?.id, "receptacle": scene.receptacles.get(j)?.id}))
            })
            .collect();
        graph.insert("arrangement".into(), Value::Array(entries));
    }
    Value::Object(graph)
}

/// `A above B` for each receptacle A and the highest receptacle B below it whose surface
/// overlaps A's in plan view (shelves in a cupboard, a counter over a drawer).
fn relations(scene: &Scene) -> Vec<Value> {
    let overlap = |a: &crate::scene::Surface, b: &crate::scene::Surface| {
        let ox = (a.extent[0] + b.extent[0]) / 2.0 - (a.center.x - b.center.x).abs();
        let oy = (a.extent[1] + b.extent[1]) / 2.0 - (a.center.y - b.center.y).abs();
        ox > 1e-6 && oy > 1e-6
    };
    let mut out = Vec::new();
    for (ia, a) in scene.receptacles.iter().enumerate() {
        // (gap, index) of the nearest receptacle below.
        let mut best: Option<(f64, usize)> = None;
        for (ib, b) in scene.receptacles.iter().enumerate() {
            if ia == ib {
                continue;
            }
            for sa in &a.surfaces {
                for sb in &b.surfaces {
                    let gap = sa.center.z - sb.center.z;
                    if gap > 0.02 && overlap(sa, sb) && best.is_none_or(|(g, _)| gap < g) {
                        best = Some((gap, ib));
                    }
                }
            }
        }
        if let Some((gap, ib)) = best {
            out.push(json!({
                "subject": a.id,
                "relation": "directly_above",
                "object": scene.receptacles[ib].id,
                "gap_m": r3(gap),
            }));
        }
    }
    out
}

/// The (system, user) texts of the commonsense request for a scene.
pub fn commonsense_prompt(scene: &Scene, arrangement: Option<&[usize]>) -> (String, String) {
    let template = Template::parse(COMMONSENSE_TEMPLATE).unwrap_or_else(|_| Template {
        system: String::new(),
        user: "{{scene_graph}}\n{{pairs}}".into(),
    });
    let graph = data_json(&scene_graph(scene, arrangement));
    let mut pairs = Map::new();
    for (i, rs) in candidate_pairs(scene) {
        if rs.is_empty() {
            continue;
        }
        let ids: Vec<Value> = rs.iter().map(|&j| json!(scene.receptacles[j].id)).collect();
        pairs.insert(scene.objects[i].id.clone(), Value::Array(ids));
    }
    let pairs = data_json(&Value::Object(pairs));
    let user = render(
        &template.user,
        &[("scene_graph", &graph), ("pairs", &pairs)],
    );
    (template.system, user)
}

/// One entry of a reply, as parsed (ids not yet checked against the scene).
#[derive(Debug, Clone, PartialEq)]
struct RawScore {
    object: String,
    receptacle: String,
    score: Option<f64>,
    raw_score: String,
}

/// Structural validation (the repair round's messages): an object with a `scores` array
/// of entries with string ids; at least one entry naming a known object and receptacle.
fn validate_reply(v: &Value, scene: &Scene) -> Result<(Vec<RawScore>, usize), String> {
    let arr = v
        .get("scores")
        .and_then(Value::as_array)
        .ok_or_else(|| "expected a JSON object with a \"scores\" array".to_string())?;
    let mut out = Vec::new();
    let mut malformed = 0;
    for e in arr {
        let (Some(o), Some(r)) = (
            e.get("object").and_then(Value::as_str),
            e.get("receptacle").and_then(Value::as_str),
        ) else {
            malformed += 1;
            continue;
        };
        let s = e.get("score");
        out.push(RawScore {
            object: o.to_string(),
            receptacle: r.to_string(),
            score: s.and_then(Value::as_f64),
            raw_score: s
                .map(|s| sanitize_snippet(&s.to_string(), 20))
                .unwrap_or_else(|| "missing".into()),
        });
    }
    if out.is_empty() {
        return Err(if arr.is_empty() {
            "the \"scores\" array is empty; score every candidate pair".into()
        } else {
            "no entry of \"scores\" has string \"object\" and \"receptacle\" ids".into()
        });
    }
    if !out.iter().any(|s| {
        scene.object_index(&s.object).is_some() && scene.receptacle_index(&s.receptacle).is_some()
    }) {
        return Err("none of the entries uses an object id and a receptacle id from the scene; use the ids exactly as given".into());
    }
    Ok((out, malformed))
}

fn list<T: AsRef<str>>(items: &[T], max: usize) -> String {
    let shown: Vec<&str> = items.iter().take(max).map(|s| s.as_ref()).collect();
    let mut s = shown.join(", ");
    if items.len() > max {
        s.push_str(&format!(" (and {} more)", items.len() - max));
    }
    s
}

/// A merged table, the pairs from the model, and warnings.
type Merged = (
    Vec<(usize, usize, f64)>,
    BTreeSet<(usize, usize)>,
    Vec<String>,
);

/// Merge checked entries over the curated table. Returns the table, the pairs from the
/// model, and warnings.
fn merge(scene: &Scene, entries: &[RawScore], malformed: usize) -> Merged {
    let m = scene.n_receptacles();
    let candidates: BTreeSet<(usize, usize)> = candidate_pairs(scene)
        .into_iter()
        .flat_map(|(i, rs)| rs.into_iter().map(move |j| (i, j)))
        .collect();
    let mut got: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let (mut unknown, mut not_candidate, mut out_of_range, mut dup) =
        (vec![], vec![], vec![], vec![]);
    let q = |s: &str| format!("{:?}", sanitize_snippet(s, 40));
    for e in entries {
        let (Some(i), Some(j)) = (
            scene.object_index(&e.object),
            scene.receptacle_index(&e.receptacle),
        ) else {
            unknown.push(format!("{}→{}", q(&e.object), q(&e.receptacle)));
            continue;
        };
        let pair = format!("{}→{}", e.object, e.receptacle);
        if !candidates.contains(&(i, j)) {
            not_candidate.push(pair);
            continue;
        }
        let score = match e.score {
            Some(s) if s.is_finite() && (-1e-9..=1.0 + 1e-9).contains(&s) => s.clamp(0.0, 1.0),
            _ => {
                out_of_range.push(format!("{pair} = {}", e.raw_score));
                continue;
            }
        };
        if got.contains_key(&(i, j)) {
            dup.push(pair);
            continue;
        }
        got.insert((i, j), score);
    }
    let mut warnings = Vec::new();
    if malformed > 0 {
        warnings.push(format!(
            "ignored {malformed} reply entries without string object/receptacle ids"
        ));
    }
    if !unknown.is_empty() {
        warnings.push(format!(
            "ignored {} scores with ids not in the scene: {}",
            unknown.len(),
            list(&unknown, 5)
        ));
    }
    if !not_candidate.is_empty() {
        warnings.push(format!(
            "ignored {} scores for pairs that were not asked (the object does not fit there): {}",
            not_candidate.len(),
            list(&not_candidate, 5)
        ));
    }
    if !out_of_range.is_empty() {
        warnings.push(format!(
            "dropped {} scores outside [0, 1] (those pairs keep the curated prior): {}",
            out_of_range.len(),
            list(&out_of_range, 5)
        ));
    }
    if !dup.is_empty() {
        warnings.push(format!(
            "{} pairs were scored more than once (kept the first score): {}",
            dup.len(),
            list(&dup, 5)
        ));
    }
    let missing: Vec<String> = candidates
        .iter()
        .filter(|p| !got.contains_key(p))
        .map(|&(i, j)| format!("{}→{}", scene.objects[i].id, scene.receptacles[j].id))
        .collect();
    if !missing.is_empty() {
        warnings.push(format!(
            "the reply left out {} of {} pairs; they keep the curated prior: {}",
            missing.len(),
            candidates.len(),
            list(&missing, 8)
        ));
    }
    let mut scores = Vec::with_capacity(scene.n_objects() * m);
    for i in 0..scene.n_objects() {
        for j in 0..m {
            let s = got
                .get(&(i, j))
                .copied()
                .unwrap_or_else(|| scene.commonsense_score(i, j));
            scores.push((i, j, s));
        }
    }
    (scores, got.into_keys().collect(), warnings)
}

fn curated(scene: &Scene) -> Vec<(usize, usize, f64)> {
    let m = scene.n_receptacles();
    (0..scene.n_objects())
        .flat_map(|i| (0..m).map(move |j| (i, j)))
        .map(|(i, j)| (i, j, scene.commonsense_score(i, j)))
        .collect()
}

/// Derive the commonsense priors of `scene` with `backend` (`None`: the LLM is off, the
/// curated priors are returned). Never fails: on an LLM failure the cached (with
/// `refresh`) or curated priors come back with `error` set.
pub fn derive_priors(
    scene: &Scene,
    backend: Option<&dyn ChatBackend>,
    cache: &dyn PriorCache,
    opts: &PriorsOptions,
) -> PriorsOutcome {
    let mut outcome = PriorsOutcome {
        scores: curated(scene),
        from_llm: BTreeSet::new(),
        source: PriorSource::Curated,
        model: "curated".into(),
        base_url: None,
        prompt_hash: None,
        mode: None,
        llm_calls: 0,
        warnings: Vec::new(),
        error: None,
    };
    let Some(backend) = backend else {
        return outcome;
    };
    let schema = reply_schema();
    let (system, user) = commonsense_prompt(scene, opts.arrangement.as_deref());
    let messages = json_messages(&system, &user, &schema);
    let model = backend.model().to_string();
    let req = CachedRequest::new(backend.base_url(), &model, None, &messages, &schema);
    outcome.base_url = Some(req.base_url.clone());
    outcome.prompt_hash = Some(req.prompt_hash.clone());

    let from_cache = |outcome: &mut PriorsOutcome| -> bool {
        let Some(cached) = req.cached(cache) else {
            return false;
        };
        match cached.and_then(|v| validate_reply(&v, scene)) {
            Ok((entries, malformed)) => {
                let (scores, from_llm, warnings) = merge(scene, &entries, malformed);
                outcome.scores = scores;
                outcome.from_llm = from_llm;
                outcome.source = PriorSource::Cache;
                outcome.model = model.clone();
                outcome.warnings.extend(warnings);
                true
            }
            Err(e) => {
                outcome.warnings.push(format!(
                    "the cached answer is unusable ({}); ignoring it",
                    sanitize_snippet(&e, 120)
                ));
                false
            }
        }
    };

    if !opts.refresh && from_cache(&mut outcome) {
        return outcome;
    }
    if candidate_pairs(scene).iter().all(|(_, rs)| rs.is_empty()) {
        outcome
            .warnings
            .push("no object fits any receptacle; nothing to ask the LLM".into());
        return outcome;
    }
    let result = json_request(backend, &system, &user, SCHEMA_NAME, &schema, |v| {
        validate_reply(v, scene).map(|r| (v.clone(), r))
    });
    match result {
        Ok(((value, (entries, malformed)), warnings, meta)) => {
            let (scores, from_llm, merge_warnings) = merge(scene, &entries, malformed);
            req.store(cache, &value);
            outcome.scores = scores;
            outcome.from_llm = from_llm;
            outcome.source = PriorSource::Llm;
            outcome.model = model.clone();
            outcome.mode = Some(meta.mode_used);
            outcome.llm_calls = meta.attempts;
            outcome
                .warnings
                .extend(warnings.into_iter().map(|w| sanitize_snippet(&w, 600)));
            outcome.warnings.extend(merge_warnings);
        }
        Err(e) => {
            outcome.error = Some(sanitize_snippet(&e.to_string(), 600));
            if opts.refresh && from_cache(&mut outcome) {
                outcome
                    .warnings
                    .push("the LLM failed; using the previously cached answer".into());
            }
        }
    }
    outcome
}
