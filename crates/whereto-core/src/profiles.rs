//! Weight profiles usable with `--profile`: the four of the paper's Table 3 (embedded,
//! from `profiles/`), or any profile file (the export format, `profiles/README.md`).

use crate::constructs::Weights;
use crate::profile::file as profile_file;

/// The Table 3 profiles shipped with whereto.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "spatial-dominant",
        include_str!("../../../profiles/spatial-dominant.json"),
    ),
    ("balanced", include_str!("../../../profiles/balanced.json")),
    (
        "habitual-dominant",
        include_str!("../../../profiles/habitual-dominant.json"),
    ),
    (
        "semantic-dominant",
        include_str!("../../../profiles/semantic-dominant.json"),
    ),
];

#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    #[error("no profile named '{0}': use one of {known} or the path of a profile file", known = BUILTIN.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "))]
    NotFound(String),
    #[error("{path}: cannot read profile: {error}")]
    Io { path: String, error: String },
    #[error("{path}: not a JSON profile file: {error}")]
    Json { path: String, error: String },
    #[error("{path}: {field}: {message}")]
    Field {
        path: String,
        field: String,
        message: String,
    },
    #[error("{path}: the profile has no weights (answers incomplete and no \"weights\")")]
    NoWeights { path: String },
}

/// The text of a built-in profile, by name.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The weights of a built-in profile by name (`None` for any other name).
pub fn builtin_weights(name: &str) -> Option<Result<(String, Weights), ProfileError>> {
    builtin(name).map(|text| weights_from_str(text, &format!("embedded:{name}")))
}

/// The user and weights of a profile file's text; `source` is what errors call it.
pub fn weights_from_str(text: &str, source: &str) -> Result<(String, Weights), ProfileError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| ProfileError::Json {
        path: source.to_string(),
        error: e.to_string(),
    })?;
    let file = profile_file::parse(&value).map_err(|e| ProfileError::Field {
        path: source.to_string(),
        field: e.field,
        message: e.message,
    })?;
    let weights = match file.weights {
        Some(w) => w,
        None => file
            .answers
            .get(&None)
            .and_then(|a| crate::questionnaire::weights_from_answers(a).ok())
            .ok_or(ProfileError::NoWeights {
                path: source.to_string(),
            })?,
    };
    Ok((file.user, weights))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_profiles_are_table_3() {
        let expect = [
            ("spatial-dominant", [0.37, 0.29, 0.17, 0.17]),
            ("balanced", [0.25, 0.25, 0.25, 0.25]),
            ("habitual-dominant", [0.34, 0.40, 0.18, 0.08]),
            ("semantic-dominant", [0.26, 0.21, 0.30, 0.23]),
        ];
        for (name, w) in expect {
            let (_, got) = builtin_weights(name)
                .expect("a builtin profile")
                .expect("builtin profile loads");
            for (g, e) in got.as_array().iter().zip(w) {
                assert!((g - e).abs() < 1e-9, "{name}");
            }
        }
        assert!(builtin_weights("nope").is_none());
    }
}
