//! Turns the SCENE argument into a loaded scene: a path to a TOML file, or
//! the name of a built-in scene.

use crate::builtin;
use anyhow::anyhow;
use drape_io::scene::{ScenePlan, plan_scene, plan_scene_file};
use std::path::Path;

/// A path that exists is read as a scene file; otherwise a built-in name is
/// looked up; otherwise the error says which it looked like.
#[cfg(feature = "render")]
pub fn load(arg: &str) -> Result<drape_io::Scene, anyhow::Error> {
    Ok(plan(arg)?.build()?)
}

/// As [`load`], up to building the model: the scene is checked and its size
/// known, nothing big allocated.
pub fn plan(arg: &str) -> Result<ScenePlan, anyhow::Error> {
    let path = Path::new(arg);
    if path.exists() {
        return Ok(plan_scene_file(path)?);
    }
    if let Some(b) = builtin::find(arg) {
        return Ok(plan_scene(b.name, &format!("{}.toml (built in)", b.name), b.text, &b.files())?);
    }
    let looks_like_path = arg.contains(std::path::MAIN_SEPARATOR) || arg.contains('/') || path.extension().is_some();
    if looks_like_path {
        // Reading reports the missing file with the operating system's reason.
        return Ok(plan_scene_file(path)?);
    }
    Err(anyhow!("unknown scene `{arg}`: no such file, and no built-in scene of that name (built-in scenes: {})", builtin::names()))
}
