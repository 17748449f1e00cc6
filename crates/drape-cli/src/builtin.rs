//! The built-in scenes: the TOML files of `scenes/`, compiled in, with the
//! files they name.

use drape_io::scene::EmbeddedFiles;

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
        drape_io::scene_description(self.text).unwrap_or_default()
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
    Builtin {
        name: "mesh-drape",
        text: include_str!("../../../scenes/mesh-drape.toml"),
        files: &[("meshes/torus.obj", include_str!("../../../scenes/meshes/torus.obj"))],
    },
    scene!("pinned-middle"),
    scene!("pinned-middle-no-self"),
];

pub fn find(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

/// The names, comma-separated, for messages.
pub fn names() -> String {
    BUILTINS.iter().map(|b| b.name).collect::<Vec<_>>().join(", ")
}
