//! Errors of this crate. Each one prints as a single line that starts with
//! the place it refers to (`file:line:column:` or `file:line:`), then the
//! field path when there is one, then what was expected. Control characters
//! that come from the input (a `\n` inside a TOML string, a file name) are
//! printed escaped, so that the line stays one line.

use std::borrow::Cow;
use std::fmt;
use thiserror::Error;

/// A place in a text file: 1-based line and, where known, 1-based column
/// (counted in characters).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub line: usize,
    pub column: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.column {
            Some(c) => write!(f, "{}:{}:{}", self.file, self.line, c),
            None => write!(f, "{}:{}", self.file, self.line),
        }
    }
}

/// A mesh (OBJ) file that cannot be used.
#[derive(Debug, Error)]
pub enum MeshError {
    /// `error` is not a `source`: the message already says it, once.
    #[error("{}", one_line(&format!("{file}: cannot read the mesh file: {error}")))]
    Read { file: String, error: std::io::Error },
    /// Something wrong at a line of the file (or at its end, for a file
    /// that lacks something).
    #[error("{}", one_line(&format!("{location}: {message}")))]
    Invalid { location: Location, message: String },
}

/// A scene that cannot be loaded.
#[derive(Debug, Error)]
pub enum SceneError {
    /// `error` is not a `source`: the message already says it, once.
    #[error("{}", one_line(&format!("{file}: cannot read the scene file: {error}")))]
    Read { file: String, error: std::io::Error },
    /// A syntax error, a wrong type, an unknown field or a value out of range.
    #[error("{}", one_line(&invalid_line(location, field, message)))]
    Invalid { location: Location, field: String, message: String },
    /// A file the scene refers to (a mesh) is wrong; `location` is where the
    /// scene names it.
    #[error("{error} (the mesh of {} at {})", one_line(field), one_line(&location.to_string()))]
    Mesh { location: Location, field: String, error: Box<MeshError> },
    /// Neither a file nor the name of a built-in scene.
    #[error("{}", one_line(&format!("unknown scene `{name}`: no such file, and no built-in scene of that name (built-in scenes: {builtins})")))]
    Unknown { name: String, builtins: String },
}

/// `s` with its control characters escaped as Rust writes them (`\n`, `\u{1b}`).
pub fn one_line(s: &str) -> Cow<'_, str> {
    if !s.chars().any(char::is_control) {
        return Cow::Borrowed(s);
    }
    Cow::Owned(s.chars().map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() }).collect())
}

fn invalid_line(location: &Location, field: &str, message: &str) -> String {
    if field.is_empty() { format!("{location}: {message}") } else { format!("{location}: {field}: {message}") }
}

impl SceneError {
    /// The field path the error refers to (empty when it is not about a field).
    pub fn field(&self) -> &str {
        match self {
            SceneError::Read { .. } | SceneError::Unknown { .. } => "",
            SceneError::Invalid { field, .. } | SceneError::Mesh { field, .. } => field,
        }
    }
}

/// Writing the output failed.
#[derive(Debug, Error)]
pub enum ExportError {
    #[error("{path}: {what}: {error}")]
    Io { path: String, what: &'static str, error: std::io::Error },
    /// A value that no file may hold (NaN or infinity); the guard should have
    /// stopped the simulation before this.
    #[error("frame {frame}: vertex {vertex} has a non-finite position; nothing was written for this frame")]
    NonFinite { frame: usize, vertex: usize },
    #[error("{0}")]
    Format(String),
}

impl ExportError {
    pub(crate) fn io(path: &std::path::Path, what: &'static str, error: std::io::Error) -> Self {
        ExportError::Io { path: path.display().to_string(), what, error }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by review while fuzzing (`scene_parse` checks for it but had not
    /// hit it): a `\n` in a TOML string echoed in an error split the line.
    #[test]
    fn multi_line_strings_in_messages_are_escaped() {
        let at = Location { file: "s\ttab.toml".into(), line: 4, column: Some(12) };
        let e = SceneError::Invalid { location: at.clone(), field: "cloth[0].pin[0].corners[0]".into(), message: "got `top\nleft`".into() };
        assert_eq!(e.to_string(), "s\\ttab.toml:4:12: cloth[0].pin[0].corners[0]: got `top\\nleft`");
        let m = MeshError::Invalid { location: at, message: "a\r\u{1b}b".into() };
        assert_eq!(m.to_string(), "s\\ttab.toml:4:12: a\\r\\u{1b}b");
        assert!(matches!(one_line("plain é"), Cow::Borrowed(_)));
    }
}
