//! [`FilmWriter`]: frames in, one picture or animation out.

use super::FilmSettings;
use crate::encode::{AnimationWriter, OutputKind, save_png};
use crate::error::RenderError;
use crate::offscreen::Renderer;
use crate::scene::{Bounds, Camera, SceneView};
use drape::Model;
use glam::Vec3;
use image::RgbaImage;
use std::path::{Path, PathBuf};

/// One recorded frame: simulated time [s] and every vertex position [m].
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub time: f64,
    pub positions: Vec<Vec3>,
}

/// The region a run occupies: every frame's cloth and the colliders at each frame's time.
pub fn run_bounds(model: &Model, frames: &[Frame]) -> Bounds {
    let mut b = Bounds::EMPTY;
    for f in frames {
        b.include_points(&f.positions);
        for c in model.colliders() {
            b.include_collider(c.shape(), &c.pose_at(f.time));
        }
    }
    b
}

enum Sink {
    /// Keeps the wanted frame (or the latest) until `finish`.
    Png { wanted: Option<usize>, kept: Option<(usize, Frame)> },
    Animation(AnimationWriter),
}

/// Renders frames into `path` as they come.
pub struct FilmWriter {
    path: PathBuf,
    renderer: Renderer,
    settings: FilmSettings,
    stage: Option<Bounds>,
    camera: Option<Camera>,
    sink: Sink,
    frames: usize,
}

impl FilmWriter {
    /// Checks the path's extension and the settings, opens the renderer (and
    /// ffmpeg for `.mp4`). `stage`: the region the whole run occupies, which
    /// the camera frames; `None` frames the first frame.
    pub fn create(path: &Path, settings: &FilmSettings, stage: Option<Bounds>) -> Result<FilmWriter, RenderError> {
        let kind = OutputKind::from_path(path)?;
        let (w, h) = settings.size;
        let renderer = Renderer::new_offscreen(w, h, settings.msaa)?;
        let sink = match kind {
            OutputKind::Png => Sink::Png { wanted: settings.frame, kept: None },
            _ => Sink::Animation(AnimationWriter::create_with(path, w, h, &settings.encoder)?),
        };
        Ok(FilmWriter { path: path.to_path_buf(), renderer, settings: settings.clone(), stage, camera: None, sink, frames: 0 })
    }

    /// Frames received so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Adds the next frame of `model`'s run.
    pub fn push(&mut self, model: &Model, time: f64, positions: &[Vec3]) -> Result<(), RenderError> {
        if positions.len() != model.vertex_count() {
            return Err(RenderError::Scene(format!("frame {} has {} positions for a model of {} vertices", self.frames, positions.len(), model.vertex_count())));
        }
        let index = self.frames;
        self.frames += 1;
        match &mut self.sink {
            Sink::Png { wanted, kept } => {
                if wanted.is_none_or(|k| k == index) {
                    *kept = Some((index, Frame { time, positions: positions.to_vec() }));
                }
                Ok(())
            }
            Sink::Animation(_) => {
                let img = self.draw(model, time, positions)?;
                match &mut self.sink {
                    Sink::Animation(a) => a.push(&img),
                    Sink::Png { .. } => Ok(()),
                }
            }
        }
    }

    fn draw(&mut self, model: &Model, time: f64, positions: &[Vec3]) -> Result<RgbaImage, RenderError> {
        let (w, h) = self.settings.size;
        let stage = *self.stage.get_or_insert_with(|| run_bounds(model, &[Frame { time, positions: positions.to_vec() }]));
        let camera = *self.camera.get_or_insert_with(|| self.settings.camera.resolve(&stage, w as f32 / h as f32));
        let mut scene = SceneView::of_model(model, positions, time, camera);
        scene.options = self.settings.options.clone();
        scene.stage = Some(stage);
        self.renderer.render(&scene)
    }

    /// Completes the file: renders the wanted frame of a `.png`, or closes the animation.
    pub fn finish(mut self, model: &Model) -> Result<PathBuf, RenderError> {
        match std::mem::replace(&mut self.sink, Sink::Png { wanted: None, kept: None }) {
            Sink::Png { wanted, kept } => {
                let Some((_, f)) = kept else {
                    return Err(match wanted {
                        Some(k) if self.frames > 0 => RenderError::FrameIndex { index: k, frames: self.frames },
                        _ => RenderError::write(&self.path, "the run has no frames to draw"),
                    });
                };
                let img = self.draw(model, f.time, &f.positions)?;
                save_png(&self.path, &img)?;
            }
            Sink::Animation(a) => a.finish()?,
        }
        Ok(self.path)
    }
}

/// Renders a recorded run into `path`, framed on all its frames. `progress`
/// is called with (frames done, frames in all).
pub fn write_film(path: &Path, model: &Model, frames: &[Frame], settings: &FilmSettings, progress: &mut dyn FnMut(usize, usize)) -> Result<PathBuf, RenderError> {
    if let (OutputKind::Png, Some(k)) = (OutputKind::from_path(path)?, settings.frame)
        && k >= frames.len()
    {
        return Err(RenderError::FrameIndex { index: k, frames: frames.len() });
    }
    let mut w = FilmWriter::create(path, settings, Some(run_bounds(model, frames)))?;
    for (i, f) in frames.iter().enumerate() {
        w.push(model, f.time, &f.positions)?;
        progress(i + 1, frames.len());
    }
    w.finish(model)
}
