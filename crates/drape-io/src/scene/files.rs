//! Where the files a scene names (meshes) come from: the scene's folder, or
//! the files embedded with a built-in scene.

use std::cell::RefCell;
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
        let text = crate::text::read_text(&full)?;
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

/// Files held in memory with owned text (those a checkpoint stored):
/// (path as written in the scene, text); `origin` says where they came from
/// in the labels of messages.
pub struct StoredFiles {
    pub files: Vec<(String, String)>,
    pub origin: String,
}

impl SceneFiles for StoredFiles {
    fn read(&self, path: &str) -> io::Result<(String, String)> {
        self.files
            .iter()
            .find(|(p, _)| p == path)
            .map(|(p, t)| (format!("{p} ({})", self.origin), t.clone()))
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, format!("no such file among those {}", self.origin)))
    }
}

/// Reads through another [`SceneFiles`] and keeps a copy of every file read
/// (once per path, in the order first read).
pub(crate) struct Recording<'a> {
    inner: &'a dyn SceneFiles,
    pub read: RefCell<Vec<(String, String)>>,
}

impl<'a> Recording<'a> {
    pub fn new(inner: &'a dyn SceneFiles) -> Self {
        Recording { inner, read: RefCell::new(Vec::new()) }
    }
}

impl SceneFiles for Recording<'_> {
    fn read(&self, path: &str) -> io::Result<(String, String)> {
        let (label, text) = self.inner.read(path)?;
        let mut read = self.read.borrow_mut();
        if !read.iter().any(|(p, _)| p == path) {
            read.push((path.to_string(), text.clone()));
        }
        Ok((label, text))
    }
}
