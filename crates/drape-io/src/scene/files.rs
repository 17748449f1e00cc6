//! Where the files a scene names (meshes) come from: the scene's folder, or
//! the files embedded with a built-in scene.

use std::io;
use std::path::PathBuf;

/// Reads a file named in a scene.
pub trait SceneFiles {
    /// The file's label for messages and its text. `path` is as written in
    /// the scene, relative to the scene file.
    fn read(&self, path: &str) -> io::Result<(String, String)>;
}

/// Files relative to a folder on disk.
pub struct DirFiles {
    base: PathBuf,
}

impl DirFiles {
    pub fn new(base: PathBuf) -> Self {
        DirFiles { base }
    }
}

impl SceneFiles for DirFiles {
    fn read(&self, path: &str) -> io::Result<(String, String)> {
        let full = self.base.join(path);
        let text = std::fs::read_to_string(&full)?;
        Ok((full.display().to_string(), text))
    }
}

/// Files compiled into the program: (path as written in the scene, text).
pub struct EmbeddedFiles {
    pub files: &'static [(&'static str, &'static str)],
}

impl SceneFiles for EmbeddedFiles {
    fn read(&self, path: &str) -> io::Result<(String, String)> {
        self.files
            .iter()
            .find(|(p, _)| *p == path)
            .map(|(p, t)| (format!("{p} (built in)"), t.to_string()))
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file among the built-in scene's files"))
    }
}
