//! Demonstration files (`--demo FILE`, `demo add FILE`): read against the room, and
//! added to a session's demonstrations.

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use whereto::learn::Demonstration;
use whereto::scene::Scene;
use whereto::session::Session;

/// Largest demonstration file read.
pub const MAX_DEMO_BYTES: u64 = 4 * 1024 * 1024;

/// Read the demonstration file at `path` against `scene`: a regular file of at most
/// [`MAX_DEMO_BYTES`], every name in the scene, at least one placement. Errors name the
/// file and the field.
pub fn read_demo_file(path: &Path, scene: &Scene) -> Result<Demonstration> {
    let shown = path.display().to_string();
    let text = whereto::input::read_text(path, MAX_DEMO_BYTES)
        .with_context(|| format!("cannot read the demonstration file {shown}"))?;
    let demo = Demonstration::parse(&text, scene, &shown)?;
    if demo.placements.is_empty() {
        anyhow::bail!(
            "{shown}: placements: empty; a demonstration puts at least one object of {} somewhere",
            scene.id
        );
    }
    Ok(demo)
}

/// Read the `--demo` files and add them to the session's demonstrations (after the
/// person's stored ones); the caller learns.
pub fn add_demos(session: &mut Session, paths: &[PathBuf]) -> Result<()> {
    for path in paths {
        let demo = read_demo_file(path, session.priors_scene())?;
        session.demonstrations.push(demo);
    }
    Ok(())
}
