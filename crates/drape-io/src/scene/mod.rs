//! Scene files (TOML): one file describes the cloths, pins, forces, solver,
//! timing and output of a run. The reference of every field is
//! `scenes/README.md`. Loading checks everything, the core's own checks
//! included, and reports the first problem with its file, line, column and
//! field path.

mod camera;
mod cloth;
mod collider;
mod convert;
mod document;
mod files;
mod schema;
mod self_collision;
mod contact;

pub use camera::SceneCamera;
pub use convert::{SceneSize, Timing};
pub use files::{DirFiles, EmbeddedFiles, SceneFiles, StoredFiles};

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
    /// What loading repaired (see [`crate::mesh::repair`]): one line each,
    /// starting with the file and line of the first case.
    pub warnings: Vec<String>,
    /// Everything the scene was made from, so it can be loaded again.
    pub source: SceneSource,
}

/// The text a scene was loaded from and every file it read: enough to load
/// it again anywhere (a checkpoint stores it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneSource {
    pub name: String,
    /// The scene file's label in messages (its path, or `NAME.toml (built in)`).
    pub label: String,
    pub text: String,
    /// (path as written in the scene, text) of every file it read.
    pub files: Vec<(String, String)>,
}

impl SceneSource {
    /// Loads the scene again from the stored text and files; `origin` says
    /// where they are kept, for messages.
    pub fn plan(&self, origin: &str) -> Result<ScenePlan, SceneError> {
        let files = StoredFiles { files: self.files.clone(), origin: origin.to_string() };
        let mut plan = plan_scene(&self.name, &format!("{} ({origin})", self.label), &self.text, &files)?;
        // The origin is for this load's messages; the source stays as it was.
        plan.source.label = self.label.clone();
        Ok(plan)
    }
}

/// A scene read and checked up to the point of building its model: its size
/// is known (for memory estimates) but nothing big is allocated yet.
#[derive(Debug, Clone)]
pub struct ScenePlan {
    pub name: String,
    pub description: String,
    pub timing: Timing,
    pub format: Format,
    pub output_dir: Option<PathBuf>,
    pub camera: Option<SceneCamera>,
    pub size: SceneSize,
    pub warnings: Vec<String>,
    pub source: SceneSource,
    label: String,
    converted: convert::Converted,
}

/// Reads and validates a scene file; files it names are relative to its folder.
pub fn load_scene_file(path: &Path) -> Result<Scene, SceneError> {
    plan_scene_file(path)?.build()
}

/// Reads a scene file and checks it up to building the model.
pub fn plan_scene_file(path: &Path) -> Result<ScenePlan, SceneError> {
    SceneText::read(path)?.plan()
}

/// A scene as read, before it is checked: its name, the label messages give
/// it, its text, and where the files it names are read from.
pub struct SceneText {
    pub name: String,
    pub label: String,
    pub text: String,
    pub files: Box<dyn SceneFiles + Sync>,
}

impl SceneText {
    /// Reads a scene file; the files it names are relative to its folder.
    pub fn read(path: &Path) -> Result<SceneText, SceneError> {
        let label = path.display().to_string();
        let text = crate::text::read_text(path).map_err(|error| SceneError::Read { file: label.clone(), error })?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scene".into());
        Ok(SceneText { name, label, text, files: Box::new(DirFiles::new(base)) })
    }

    /// Checks it up to building the model.
    pub fn plan(&self) -> Result<ScenePlan, SceneError> {
        plan_scene(&self.name, &self.label, &self.text, self.files.as_ref())
    }
}

/// Validates scene text. `label` names the file in messages; `files` reads
/// the files the scene refers to.
pub fn parse_scene(name: &str, label: &str, text: &str, files: &dyn SceneFiles) -> Result<Scene, SceneError> {
    plan_scene(name, label, text, files)?.build()
}

/// An error at a byte offset (or field path) of the scene text.
fn invalid_at(doc: &Document, span: std::ops::Range<usize>, field: String, message: String) -> SceneError {
    SceneError::Invalid { location: doc.location(span.start), field, message }
}

/// Validates scene text up to building the model (see [`ScenePlan`]).
pub fn plan_scene(name: &str, label: &str, text: &str, files: &dyn SceneFiles) -> Result<ScenePlan, SceneError> {
    let doc = Document::parse(label, text).map_err(|e| SceneError::Invalid {
        location: document::location(label, text, e.span().unwrap_or(0..0).start),
        field: String::new(),
        message: e.message().to_string(),
    })?;
    if let Some((path, span, literal)) = doc.first_non_finite() {
        return Err(invalid_at(&doc, span, path, format!("expected a finite number, got {literal}")));
    }
    let file: schema::SceneFile = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        invalid_at(&doc, span.clone(), doc.path_at(&span), plain_types(e.message()))
    })?;
    let camera = camera::convert(file.camera.as_ref()).map_err(|(path, message)| invalid_at(&doc, doc.span_of(&path), path, message))?;
    let recording = files::Recording::new(files);
    let converted = convert::convert(&file, &recording).map_err(|f| match f {
        convert::Failure::Field { path, message } => invalid_at(&doc, doc.span_of(&path), path, message),
        convert::Failure::Mesh { path, error } => SceneError::Mesh { location: doc.location(doc.span_of(&path).start), field: path, error: Box::new(error) },
    })?;
    let source = SceneSource { name: name.to_string(), label: label.to_string(), text: text.to_string(), files: recording.read.into_inner() };
    Ok(ScenePlan {
        name: name.to_string(),
        description: file.description.unwrap_or_default(),
        timing: converted.timing,
        format: file.output.format.unwrap_or_default(),
        output_dir: file.output.dir.map(PathBuf::from),
        camera,
        size: converted.size,
        warnings: converted.warnings.clone(),
        source,
        label: label.to_string(),
        converted,
    })
}

impl ScenePlan {
    /// Builds the model (the core's own checks, reported at their field).
    pub fn build(self) -> Result<Scene, SceneError> {
        let model = self.converted.builder.build().map_err(|e| {
            let path = e.field().to_string();
            // The text parsed when the plan was made.
            match Document::parse(&self.label, &self.source.text) {
                Ok(doc) => invalid_at(&doc, doc.span_of(&path), path, model_error_message(&e)),
                Err(_) => SceneError::Invalid { location: document::location(&self.label, "", 0), field: path, message: model_error_message(&e) },
            }
        })?;
        Ok(Scene {
            name: self.name,
            description: self.description,
            model,
            solver: self.converted.solver,
            timing: self.timing,
            format: self.format,
            output_dir: self.output_dir,
            camera: self.camera,
            warnings: self.warnings,
            source: self.source,
        })
    }
}

/// The one-line description of scene text, without validating the rest.
pub fn scene_description(text: &str) -> Option<String> {
    let doc = toml::de::DeTable::parse(text).ok()?;
    doc.get_ref().get("description")?.get_ref().as_str().map(str::to_string)
}

/// serde's messages name Rust types (`expected u32`); a scene's reader
/// wants them in words.
fn plain_types(message: &str) -> String {
    message
        .replace("expected u32", "expected a whole number from 0 to 4294967295")
        .replace("expected f32", "expected a number")
        .replace("expected a boolean", "expected true or false")
}

/// What the core said, without its field path (printed separately).
fn model_error_message(e: &ModelError) -> String {
    match e {
        ModelError::InvalidParameter { expected, got, .. } => format!("expected {expected}, got {got}"),
        ModelError::InvalidMesh { message, .. }
        | ModelError::InvalidPin { message, .. }
        | ModelError::InvalidCollider { message, .. }
        | ModelError::InvalidContact { message, .. } => {
            message.clone()
        }
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod collider_tests;
