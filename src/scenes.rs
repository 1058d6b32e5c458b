//! Loading scenes: a reference scene by id, a metric scene file, or a room given as a
//! list of names (`scene::names_only`), for which the shell embeds the names with the
//! configured sentence-embedding backend (the local model when installed, else the
//! lexical fallback; `WHERETO_EMBED` chooses) and hands the vectors to the core, which
//! derives the scene. The backend used is recorded in the scene's provenance.

use crate::dialogue::{Embeddings, VectorKind};
use crate::embed::{EmbedSettings, Embedder, build_embedder};
use std::path::Path;
use whereto_core::scene::{
    self as core_scene, Scene, SceneError, from_scene_file, names_derived, names_only,
};

/// Whether `bytes` hold a names-only scene (cheap: JSON shape only).
pub fn is_names_only(bytes: &[u8]) -> Option<serde_json::Value> {
    let text = std::str::from_utf8(bytes).ok()?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    names_only::is_names_only(&v).then_some(v)
}

/// The scene provenance's key for what the person should know about the vectors (the
/// lexical fallback's notice when the model is not installed); [`scene_notices`] reads it.
pub const VECTORS_NOTICES: &str = "vectors_notices";

/// The vectors of `texts` from the default backend, the backend's id and its notices, or
/// why there are none (no backend can be built).
fn vectors(texts: &[String]) -> Result<(Embeddings, String, Vec<String>), String> {
    let resolved = EmbedSettings::default()
        .resolve()
        .map_err(|e| e.to_string())?;
    let (embedder, notices) = build_embedder(&resolved).map_err(|e| e.to_string())?;
    let e = vectors_from(embedder.as_ref(), texts, true)?;
    Ok((e, embedder.model_id().to_string(), notices))
}

/// The vectors of `texts` from `embedder` (`kept`: read from and written to the vectors
/// kept in the database, [`crate::vectors_kept`]).
fn vectors_from(
    embedder: &dyn Embedder,
    texts: &[String],
    kept: bool,
) -> Result<Embeddings, String> {
    let kind = crate::embed::vector_kind(embedder);
    let refs: Vec<&str> = texts.iter().map(String::as_str).collect();
    let vs = if kept {
        crate::vectors_kept::embed(embedder, &refs)
    } else {
        embedder.embed(&refs)
    }
    .map_err(|e| e.to_string())?;
    let mut e = Embeddings::new(kind);
    for (t, v) in texts.iter().zip(vs) {
        e.insert(t, v);
    }
    Ok(e)
}

/// The scene of a names-only file with the names embedded by `embedder` rather than the
/// default backend (`whereto bench` plans a whole home with the lexical fallback, the
/// same on every machine).
pub fn scene_with_embedder(
    v: &serde_json::Value,
    source: &str,
    embedder: &dyn Embedder,
) -> Result<Scene, SceneError> {
    let parsed = names_only::parse(v, source)?;
    let texts = names_only::texts_needed(&parsed);
    let e = vectors_from(embedder, &texts, false).map_err(|why| SceneError::Parse {
        source_name: source.to_string(),
        error: format!("no sentence embeddings: {why}"),
    })?;
    let model = embedder.model_id().to_string();
    assemble(&parsed, &e, model, Vec::new(), source, true)
}

/// The scene of a parsed names-only room from its names' vectors, recording the backend
/// (`model`) and its notices in the provenance.
fn assemble(
    parsed: &names_only::NamesOnly,
    e: &Embeddings,
    model: String,
    notices: Vec<String>,
    source: &str,
    housekeep: bool,
) -> Result<Scene, SceneError> {
    let derived = names_derived::derive_with(parsed, e, housekeep);
    let mut file = names_derived::to_scene_file(parsed, &derived, source)?;
    file.provenance
        .insert("vectors".into(), serde_json::json!(model));
    if !notices.is_empty() {
        file.provenance
            .insert(VECTORS_NOTICES.into(), serde_json::json!(notices));
    }
    let mut scene = from_scene_file(file, source)?;
    scene.commonsense_from_names = names_derived::scored_by_names(&derived);
    scene.usage_stated = names_derived::usage_stated(parsed);
    scene.accessibility_unknown = names_derived::accessibility_unknown(parsed);
    Ok(scene)
}

/// What a scene's provenance says the person should know about how it was derived: the
/// embedding backend's notices for a names-only room (empty for any other scene).
pub fn scene_notices(scene: &Scene) -> Vec<String> {
    scene
        .provenance
        .get(VECTORS_NOTICES)
        .and_then(|v| v.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|n| n.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default()
}

/// Build the scene of a names-only file.
pub fn scene(v: &serde_json::Value, source: &str) -> Result<Scene, SceneError> {
    scene_with(v, source, true)
}

/// [`scene`], with Housekeep's votes used for commonsense or not.
pub fn scene_with(
    v: &serde_json::Value,
    source: &str,
    housekeep: bool,
) -> Result<Scene, SceneError> {
    let parsed = names_only::parse(v, source)?;
    let texts = names_only::texts_needed(&parsed);
    let (e, model, notices) = match vectors(&texts) {
        Ok(x) => x,
        Err(why) => (
            Embeddings::new(VectorKind::None),
            format!("none ({why})"),
            vec![format!(
                "no sentence embeddings ({why}): the room's priors come from Housekeep's votes and WordNet's kinship where they know its names, else they are neutral"
            )],
        ),
    };
    assemble(&parsed, &e, model, notices, source, housekeep)
}

/// A reference scene by id, or a scene file by path.
pub fn load_scene(id_or_path: &str) -> Result<Scene, SceneError> {
    if let Some(scene) = core_scene::reference(id_or_path) {
        return scene;
    }
    let path = Path::new(id_or_path);
    if std::fs::symlink_metadata(path).is_err() {
        return Err(core_scene::not_found(id_or_path));
    }
    scene_file(path)
}

/// A scene file by path.
pub fn scene_file(path: &Path) -> Result<Scene, SceneError> {
    let shown = path.display().to_string();
    match crate::input::read_bounded(path, core_scene::MAX_FILE_BYTES) {
        Ok(bytes) => match is_names_only(&bytes) {
            Some(v) => scene(&v, &shown),
            None => core_scene::from_json_bytes(&bytes, &shown),
        },
        Err(crate::input::ReadError::Io(error)) => Err(SceneError::Io { path: shown, error }),
        Err(crate::input::ReadError::TooLarge { limit, size }) => Err(SceneError::Invalid {
            source_name: shown,
            field: "(file)".into(),
            problem: match size {
                Some(n) => format!("file is {n} bytes; scene files are limited to {limit}"),
                None => format!("file is larger than the limit of {limit} bytes for scene files"),
            },
        }),
        Err(e @ crate::input::ReadError::NotRegular(_)) => Err(SceneError::Invalid {
            source_name: shown,
            field: "(file)".into(),
            problem: format!("{e}; give a scene file"),
        }),
    }
}
