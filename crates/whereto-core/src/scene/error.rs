//! What can go wrong finding, reading, parsing or validating a scene.

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("no scene named '{name}': give a reference scene ({}) or the path of a scene file", known.join(", "))]
    NotFound { name: String, known: Vec<String> },
    #[error("{path}: cannot read scene file: {error}")]
    Io { path: String, error: std::io::Error },
    #[error("{source_name}: not a valid scene file: {error}")]
    Parse { source_name: String, error: String },
    #[error("{source_name}: {field}: {problem}")]
    Invalid {
        source_name: String,
        field: String,
        problem: String,
    },
}
