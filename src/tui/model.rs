//! What the worker thread reports ([`WorkerMsg`]) and what the plan screen draws
//! ([`PlanView`]): a plan with every name already made safe for the terminal, its
//! explanations and its [`Picture`].

use super::text::{sanitize_line, sanitize_text};
use crate::constructs::Weights;
use crate::explain::{self, Explanation};
use crate::picture::Picture;
use crate::planner::Progress;
use crate::session::{PlanOutcome, Session};
use std::path::{Path, PathBuf};

/// A plan as the plan view shows it: names already sanitized, explanations computed.
#[derive(Debug, Clone)]
pub struct PlanView {
    pub scene_id: String,
    pub scene_name: String,
    pub user: Option<String>,
    pub weights: Weights,
    /// The weights before the change that led to this plan (None for the first plan).
    pub weights_before: Option<Weights>,
    pub objects: Vec<String>,
    /// Whether each object's name is plural ("the bananas go").
    pub plural: Vec<bool>,
    pub receptacles: Vec<String>,
    /// "in" or "on", per receptacle.
    pub preposition: Vec<&'static str>,
    /// Receptacle of each object.
    pub placement: Vec<usize>,
    pub pinned: Vec<bool>,
    pub moved: Vec<usize>,
    pub explanations: Vec<Explanation>,
    /// The room's geometry, where everything is, and where moved things were.
    pub picture: Picture,
    pub scores: [f64; 4],
    pub reward: f64,
    pub notices: Vec<String>,
    pub planner: String,
}

impl PlanView {
    /// The view of `outcome`; `previous` is the arrangement before it (a slot per
    /// object), for the arrows of the things that `moved`.
    pub fn new(
        session: &Session,
        outcome: &PlanOutcome,
        moved: Vec<usize>,
        weights_before: Option<Weights>,
        previous: Option<&[usize]>,
    ) -> PlanView {
        let scene = session.scene();
        let arrangement = &outcome.plan.arrangement;
        let placement: Vec<usize> = arrangement
            .iter()
            .map(|&s| scene.slots.get(s).map_or(0, |sl| sl.receptacle))
            .collect();
        let explanations = match explain::check_arrangement(scene, arrangement) {
            Ok(()) => explain::explain_all(
                scene,
                &session.weights(),
                arrangement,
                session.constraints(),
            )
            .into_iter()
            .map(|mut e| {
                e.text = sanitize_text(&e.text, true);
                e.evidence = sanitize_line(&e.evidence);
                e
            })
            .collect(),
            Err(_) => Vec::new(),
        };
        let mut picture = Picture::new(scene, arrangement);
        if let Some(previous) = previous {
            picture = picture.with_moves(scene, previous, &moved);
        }
        let st = &outcome.plan.stats;
        PlanView {
            scene_id: sanitize_line(&scene.id),
            scene_name: sanitize_line(&scene.name),
            user: session.user.as_deref().map(sanitize_line),
            weights: session.weights(),
            weights_before,
            objects: scene
                .objects
                .iter()
                .map(|o| sanitize_line(&o.name))
                .collect(),
            plural: scene.objects.iter().map(explain::is_plural).collect(),
            receptacles: scene
                .receptacles
                .iter()
                .map(|r| sanitize_line(&r.name))
                .collect(),
            preposition: scene.receptacles.iter().map(explain::preposition).collect(),
            pinned: (0..scene.n_objects())
                .map(|i| session.constraints().pinned(i).is_some())
                .collect(),
            placement,
            moved,
            explanations,
            picture,
            scores: outcome.plan.scores.0,
            reward: outcome.plan.reward,
            notices: session.notices.iter().map(|n| sanitize_line(n)).collect(),
            planner: format!("{}, {} iterations", st.planner.name(), st.iterations),
        }
    }
}

/// Where a plan was saved.
#[derive(Debug, Clone, PartialEq)]
pub struct Saved {
    /// The plan as `plan --json`.
    pub json: PathBuf,
    /// Its picture (`plan --svg`).
    pub svg: PathBuf,
}

/// What the worker reports.
#[derive(Debug, Clone)]
pub enum WorkerMsg {
    Progress(Progress),
    Planned(Box<PlanView>),
    /// Conversation text (sanitized).
    Text(String),
    Saved(Saved),
    /// A command failed (the message says why).
    Failed(String),
    /// The conversation asked to end.
    Quit,
    /// One command is finished.
    Done,
    /// The worker thread panicked.
    Crashed(String),
    /// From the [`super::asker`] thread: the order of what "Show me" asks next in `scene`
    /// (object ids, first to ask first), answering the request numbered `serial`.
    AskOrder {
        serial: u64,
        scene: String,
        order: Result<Vec<String>, String>,
    },
}

/// The default file name for a saved plan: `whereto-plan-<scene>-<timestamp>.json`.
pub fn default_save_name(scene_id: &str) -> String {
    let stamp: String = crate::store::now_rfc3339()
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .collect();
    let scene: String = scene_id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("whereto-plan-{scene}-{stamp}.json")
}

/// Where a plan saved as `path` goes: the JSON there (or, for a `.svg` name, next to it
/// as `.json`) and the picture next to the JSON as `.svg`.
pub fn save_paths(path: &Path) -> Saved {
    let is_svg = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    let json = if is_svg {
        path.with_extension("json")
    } else {
        path.to_path_buf()
    };
    let svg = json.with_extension("svg");
    Saved { json, svg }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_picture_goes_next_to_the_json() {
        let s = save_paths(Path::new("/d/plan.json"));
        assert_eq!(s.json, Path::new("/d/plan.json"));
        assert_eq!(s.svg, Path::new("/d/plan.svg"));
        let s = save_paths(Path::new("room.SVG"));
        assert_eq!(
            (s.json.as_path(), s.svg.as_path()),
            (Path::new("room.json"), Path::new("room.svg"))
        );
        assert_eq!(save_paths(Path::new("plan")).svg, Path::new("plan.svg"));
    }
}
