//! `drape run --render FILE`: the run's frames kept as they are simulated
//! and rendered at the end, framed on the whole run, with no second
//! simulation.

use crate::picture::{PictureArgs, Recording, thin};
use crate::render_progress::RenderProgress;
use anyhow::bail;
use drape::{Model, State};
use drape_io::Scene;
use drape_render::encode::OutputKind;
use drape_render::film::{FilmSettings, write_film};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub struct RunFilm {
    path: PathBuf,
    settings: FilmSettings,
    recording: Recording,
    /// The scene's frame rate [frames/s].
    scene_fps: f32,
    quiet: bool,
}

impl RunFilm {
    /// Checks the film's options before anything is simulated or written;
    /// `None` when no `--render` was given (and then no picture option may be).
    pub fn prepare(path: Option<&Path>, picture: &PictureArgs, scene: &Scene, quiet: bool) -> anyhow::Result<Option<RunFilm>> {
        let Some(path) = path else {
            let given = [(picture.size.is_some(), "--size"), (picture.fps.is_some(), "--fps"), (picture.wireframe, "--wireframe"), (picture.frame.is_some(), "--frame")];
            if let Some((_, flag)) = given.iter().find(|(set, _)| *set) {
                bail!("{flag} is a picture option: it needs --render FILE");
            }
            return Ok(None);
        };
        let settings = picture.settings_for(path, scene)?;
        Ok(Some(RunFilm { path: path.to_path_buf(), settings, recording: Recording::default(), scene_fps: scene.timing.fps, quiet }))
    }

    /// Keeps the frame just simulated (or the initial state).
    pub fn push(&mut self, state: &State) {
        self.recording.push(state);
    }

    /// Keeps a frame simulated before: its time [s] and positions [m].
    pub fn push_positions(&mut self, time: f64, positions: Vec<glam::Vec3>) {
        self.recording.frames.push(drape_render::film::Frame { time, positions });
    }

    /// Renders the kept frames into the file.
    pub fn finish(self, model: &Model) -> anyhow::Result<()> {
        let start = Instant::now();
        let png = matches!(OutputKind::from_path(&self.path), Ok(OutputKind::Png));
        let progress = RenderProgress::new(self.quiet || png);
        let frames = thin(self.recording.frames, &self.path, self.scene_fps, &self.settings);
        let written = write_film(&self.path, model, &frames, &self.settings, &mut |d, n| progress.update(d, n));
        progress.finish();
        written?;
        if !self.quiet {
            let pictures = if png { 1 } else { frames.len() };
            let s = start.elapsed().as_secs_f64();
            println!("rendered {} ({pictures} picture(s)) in {s:.2} s ({:.0} ms per picture)", self.path.display(), s * 1e3 / pictures as f64);
        }
        Ok(())
    }
}
