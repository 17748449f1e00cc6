//! Run folders from Python: the frames exported and the checkpoints written
//! by drape-io's code, with the CLI's rules (frame 0 first, a checkpoint
//! every N frames and at the last), so a folder started here can be resumed
//! by `drape resume` and the other way round.

use crate::errors::{export_error, scene_error, value_error};
use crate::simulation::Simulation;
use drape::State;
use drape_io::checkpoint::{CHECKPOINT_FILE_NAME, Checkpoint, CheckpointView, RunSettings, RunTotals, fingerprint};
use drape_io::export::{self, Exporter, Format, Layout, resumed_exporter};
use drape_io::{ExportError, OutputDir, Scene};
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

/// The folder a simulation writes into.
pub struct Recording {
    pub out: OutputDir,
    exporter: Box<dyn Exporter>,
    /// As asked; a checkpoint past `run.frames` records its own frame as the last.
    run: RunSettings,
    fingerprint: u64,
}

impl Recording {
    /// A new run folder, with frame 0 written.
    pub fn start(scene: &Scene, state: &State, dir: &Path, format: Option<&str>, frames: u32, checkpoint_every: u32, force: bool) -> PyResult<Recording> {
        let format = match format {
            None => scene.format,
            Some(f) => f.parse::<Format>().map_err(|e| value_error(format!("format: {e}")))?,
        };
        if dir.join(CHECKPOINT_FILE_NAME).exists() && !force {
            return Err(value_error(format!(
                "{}: holds the checkpoint of an earlier run: continue it with drape.resume({:?}), or pass force=True to start over",
                dir.display(),
                dir.display().to_string()
            )));
        }
        let mut out = OutputDir::prepare(dir).map_err(export_error)?;
        out.remove_earlier(CHECKPOINT_FILE_NAME).map_err(export_error)?;
        let mut exporter = export::exporter(format, Layout::of(&scene.model), scene.timing.fps);
        exporter.frame(&mut out, 0, 0.0, &state.positions).map_err(export_error)?;
        let run = RunSettings { frames, format, checkpoint_every, check_intersections: false };
        Ok(Recording { out, exporter, run, fingerprint: fingerprint(scene) })
    }

    /// Exports frame `frame` and writes the checkpoint when one is due.
    pub fn frame(&mut self, scene: &Scene, state: &State, frame: u32, totals: &RunTotals) -> Result<(), ExportError> {
        self.exporter.frame(&mut self.out, frame as usize, state.time, &state.positions)?;
        if self.run.checkpoint_due(frame) {
            self.checkpoint(scene, state, frame, totals)?;
        }
        Ok(())
    }

    pub fn checkpoint(&mut self, scene: &Scene, state: &State, frame: u32, totals: &RunTotals) -> Result<PathBuf, ExportError> {
        let view = CheckpointView {
            drape_version: env!("CARGO_PKG_VERSION"),
            source: &scene.source,
            model_fingerprint: self.fingerprint,
            run: RunSettings { frames: self.run.frames.max(frame), ..self.run },
            frame,
            state,
            kept_frames: self.exporter.kept_frames(),
            totals: Some(totals),
        };
        self.out.write(CHECKPOINT_FILE_NAME, |w| view.write(w))
    }

    pub fn finish(&mut self) -> Result<(), ExportError> {
        self.exporter.finish(&mut self.out)
    }

    /// Removes the files this recording wrote.
    pub fn abort(&mut self) {
        self.out.abort();
    }
}

/// resume(out, frames=None, threads=None)
/// --
///
/// Continues the run whose checkpoint is in the folder `out` (written by
/// Simulation.record or `drape run --checkpoint-every`): returns a
/// Simulation at the checkpoint's frame, recording into `out` again, so the
/// frames that follow are bit-identical to an uninterrupted run's.
/// `frames`: go on to this frame instead of the run's last.
#[pyfunction]
#[pyo3(signature = (out, frames = None, threads = None))]
pub fn resume(py: Python<'_>, out: PathBuf, frames: Option<u32>, threads: Option<usize>) -> PyResult<Simulation> {
    let path = out.join(CHECKPOINT_FILE_NAME);
    let label = path.display().to_string();
    let bytes = std::fs::read(&path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(format!("{label}: no checkpoint to resume from (record(out, checkpoint_every=N) writes one)")),
        _ => pyo3::exceptions::PyOSError::new_err(format!("{label}: cannot read the checkpoint: {e}")),
    })?;
    let ckpt = Checkpoint::read(&bytes).map_err(|e| value_error(format!("{label}: {e}")))?;
    if let Some(n) = frames.filter(|&n| n < ckpt.frame) {
        return Err(value_error(format!("frames={n}: the checkpoint in {} is at frame {} already", out.display(), ckpt.frame)));
    }
    let plan = ckpt.source.plan(&format!("stored in {label}")).map_err(scene_error)?;
    let scene = py.detach(|| plan.build()).map_err(scene_error)?;
    ckpt.check_resumable(&scene).map_err(|e| value_error(format!("{label}: {e}")))?;
    let run = RunSettings { frames: frames.unwrap_or(ckpt.run.frames), ..ckpt.run };
    let layout = Layout::of(&scene.model);
    let fps = scene.timing.fps;
    let mut sim = Simulation::new(py, scene, threads)?;
    let dir = OutputDir::prepare(&out).map_err(export_error)?;
    dir.remove_stale_temporaries();
    let exporter = resumed_exporter(run.format, layout, fps, ckpt.kept_frames);
    sim.recording = Some(Recording { out: dir, exporter, run, fingerprint: ckpt.model_fingerprint });
    sim.run_frames = run.frames.max(ckpt.frame);
    sim.totals = ckpt.totals.unwrap_or_else(|| RunTotals::resumed_without(&sim.scene.model, &ckpt.state, ckpt.frame));
    sim.restore(ckpt.state, ckpt.frame);
    Ok(sim)
}
