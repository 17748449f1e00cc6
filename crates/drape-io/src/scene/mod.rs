//! Scene files (TOML): one file describes the cloths, pins, forces, solver,
//! timing and output of a run. The reference of every field is
//! `scenes/README.md`. Loading checks everything, the core's own checks
//! included, and reports the first problem with its file, line, column and
//! field path.

mod camera;
mod collider;
mod convert;
mod document;
mod files;
mod schema;
mod self_collision;

pub use camera::SceneCamera;
pub use convert::Timing;
pub use files::{DirFiles, EmbeddedFiles, SceneFiles};

use crate::error::SceneError;
use crate::export::Format;
use document::Document;
use drape::{Model, ModelError, SolverSettings};
use std::path::{Path, PathBuf};

/// A loaded, fully validated scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// File stem or built-in name.
    pub name: String,
    /// The scene's one-line description (empty if it has none).
    pub description: String,
    pub model: Model,
    pub solver: SolverSettings,
    pub timing: Timing,
    /// `[output] format`, default OBJ.
    pub format: Format,
    /// `[output] dir` as written (relative to the current folder), if given.
    pub output_dir: Option<PathBuf>,
    /// `[camera]`, if given: where pictures are taken from.
    pub camera: Option<SceneCamera>,
}

/// Reads and validates a scene file; files it names are relative to its folder.
pub fn load_scene_file(path: &Path) -> Result<Scene, SceneError> {
    let label = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read { file: label.clone(), source })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into());
    parse_scene(&name, &label, &text, &DirFiles::new(base))
}

/// Validates scene text. `label` names the file in messages; `files` reads
/// the files the scene refers to.
pub fn parse_scene(name: &str, label: &str, text: &str, files: &dyn SceneFiles) -> Result<Scene, SceneError> {
    let invalid_at = |doc: Option<&Document>, span: std::ops::Range<usize>, field: String, message: String| SceneError::Invalid {
        location: match doc {
            Some(d) => d.location(span.start),
            None => document::location(label, text, span.start),
        },
        field,
        message,
    };
    let doc = Document::parse(label, text).map_err(|e| invalid_at(None, e.span().unwrap_or(0..0), String::new(), e.message().to_string()))?;
    if let Some((path, span, literal)) = doc.first_non_finite() {
        return Err(invalid_at(Some(&doc), span, path, format!("expected a finite number, got {literal}")));
    }
    let file: schema::SceneFile = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        invalid_at(Some(&doc), span.clone(), doc.path_at(&span), e.message().to_string())
    })?;
    let camera = camera::convert(file.camera.as_ref()).map_err(|(path, message)| invalid_at(Some(&doc), doc.span_of(&path), path, message))?;
    let converted = convert::convert(&file, files).map_err(|f| match f {
        convert::Failure::Field { path, message } => invalid_at(Some(&doc), doc.span_of(&path), path, message),
        convert::Failure::Mesh { path, error } => SceneError::Mesh { location: doc.location(doc.span_of(&path).start), field: path, error: Box::new(error) },
    })?;
    let model = converted.builder.build().map_err(|e| {
        let path = e.field().to_string();
        invalid_at(Some(&doc), doc.span_of(&path), path, model_error_message(&e))
    })?;
    Ok(Scene {
        name: name.to_string(),
        description: file.description.unwrap_or_default(),
        model,
        solver: converted.solver,
        timing: converted.timing,
        format: file.output.format.unwrap_or_default(),
        output_dir: file.output.dir.map(PathBuf::from),
        camera,
    })
}

/// The one-line description of scene text, without validating the rest.
pub fn scene_description(text: &str) -> Option<String> {
    let doc = toml::de::DeTable::parse(text).ok()?;
    doc.get_ref().get("description")?.get_ref().as_str().map(str::to_string)
}

/// What the core said, without its field path (printed separately).
fn model_error_message(e: &ModelError) -> String {
    match e {
        ModelError::InvalidParameter { expected, got, .. } => format!("expected {expected}, got {got}"),
        ModelError::InvalidMesh { message, .. } | ModelError::InvalidPin { message, .. } | ModelError::InvalidCollider { message, .. } => {
            message.clone()
        }
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod collider_tests;
