//! The built-in scenes: the TOML files of `scenes/`, compiled in, with the
//! files they name; and the scene argument of the command line and of Python
//! (a file path or a built-in name).

use crate::error::SceneError;
use crate::scene::{EmbeddedFiles, ScenePlan, SceneText};
use std::path::Path;

/// A scene compiled into the binary.
pub struct Builtin {
    pub name: &'static str,
    /// The scene file's text.
    pub text: &'static str,
    /// Files the scene names (path as written in it, text).
    pub files: &'static [(&'static str, &'static str)],
}

impl Builtin {
    pub fn files(&self) -> EmbeddedFiles {
        EmbeddedFiles { files: self.files }
    }
    pub fn description(&self) -> String {
        crate::scene_description(self.text).unwrap_or_default()
    }
}

macro_rules! scene {
    ($name:literal) => {
        Builtin { name: $name, text: include_str!(concat!("../../../scenes/", $name, ".toml")), files: &[] }
    };
}

pub const BUILTINS: &[Builtin] = &[
    scene!("hanging"),
    scene!("flag"),
    scene!("drape-on-sphere"),
    scene!("table"),
    scene!("pole"),
    Builtin { name: "mesh-drape", text: include_str!("../../../scenes/mesh-drape.toml"), files: &[("meshes/torus.obj", include_str!("../../../scenes/meshes/torus.obj"))] },
    scene!("pinned-middle"),
    scene!("pinned-middle-no-self"),
    scene!("twist"),
    scene!("twist-one-end"),
    scene!("thin-board"),
    scene!("thin-rod"),
    scene!("stack"),
    scene!("pinned-middle-guaranteed"),
    Builtin { name: "ring-pull", text: include_str!("../../../scenes/ring-pull.toml"), files: &[("meshes/torus.obj", include_str!("../../../scenes/meshes/torus.obj"))] },
];

pub fn find(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

/// The names, comma-separated, for messages.
pub fn names() -> String {
    BUILTINS.iter().map(|b| b.name).collect::<Vec<_>>().join(", ")
}

/// Reads a scene named by a user: a path that exists is read as a scene
/// file; otherwise a built-in name is looked up; otherwise the error says
/// which it looked like.
pub fn read_scene_arg(arg: &str) -> Result<SceneText, SceneError> {
    let path = Path::new(arg);
    if path.exists() {
        return SceneText::read(path);
    }
    if let Some(b) = find(arg) {
        return Ok(SceneText { name: b.name.to_string(), label: format!("{}.toml (built in)", b.name), text: b.text.to_string(), files: Box::new(b.files()) });
    }
    let looks_like_path = arg.contains(std::path::MAIN_SEPARATOR) || arg.contains('/') || path.extension().is_some();
    if looks_like_path {
        // Reading reports the missing file with the operating system's reason.
        return SceneText::read(path);
    }
    Err(SceneError::Unknown { name: arg.to_string(), builtins: names() })
}

/// [`read_scene_arg`], checked up to building the model: its size is known,
/// nothing big is allocated.
pub fn plan_scene_arg(arg: &str) -> Result<ScenePlan, SceneError> {
    read_scene_arg(arg)?.plan()
}
