//! The frame loop that `drape run` and `drape resume` share: simulate a
//! frame, export it, write a checkpoint every N frames, and stop cleanly
//! after the frame in progress when SIGINT or SIGTERM arrives.

use crate::interrupt::Interrupt;
use crate::progress::{FrameStatus, Progress};
use crate::profile_report::RunProfile;
use crate::report::RunStats;
use std::time::Instant;
use anyhow::anyhow;
use drape::{Control, Model, Solver, State};
use drape_io::checkpoint::{CHECKPOINT_FILE_NAME, CheckpointView, RunSettings, RunTotals, fingerprint};
use drape_io::{Exporter, OutputDir, Scene};

/// Something that sees every frame of a run besides the exporter (the
/// `--render` film).
pub trait FrameObserver {
    /// The state after each frame written, frame 0 included.
    fn frame(&mut self, state: &State);
    /// After the last frame of a finished run.
    fn finish(&mut self, model: &Model) -> anyhow::Result<()>;
}

/// One run, new or resumed.
pub struct Session<'a> {
    pub scene: &'a Scene,
    pub run: RunSettings,
    pub out: &'a mut OutputDir,
    pub quiet: bool,
    pub interrupt: &'a Interrupt,
    pub observer: &'a mut dyn FrameObserver,
    /// Time the phases (`--profile`); the profile ends up in the run's statistics.
    pub profile: bool,
}

/// How a session ended, when it did not fail.
pub enum Outcome {
    /// Every frame is written.
    Finished(RunStats),
    /// Stopped by a signal after `frame`, with a checkpoint there.
    Interrupted { frame: u32 },
}

impl Session<'_> {
    /// Goes on from `state`, which is at frame `at`: frame 0 (a new run,
    /// whose frame 0 is exported first) or a checkpoint's frame, with the
    /// run's totals up to it (`None` from an old checkpoint).
    pub fn simulate(&mut self, mut state: State, at: u32, before: Option<&RunTotals>, mut exporter: Box<dyn Exporter>) -> anyhow::Result<Outcome> {
        let (scene, run) = (self.scene, self.run);
        let (model, t) = (&scene.model, scene.timing);
        let model_fingerprint = fingerprint(scene);
        let mut solver = Solver::new(model, scene.solver);
        solver.set_profiling(self.profile);
        let mut timing = RunProfile::default();
        if at == 0 {
            exporter.frame(self.out, 0, 0.0, &state.positions)?;
            self.observer.frame(&state);
        }
        let progress = Progress::resumed(at as u64, run.frames as u64, self.quiet);
        let mut stats = RunStats::new(model, &state, run.check_intersections);
        if at > 0 {
            stats.continue_from(at, before);
        }
        let first_step = state.step;
        let checkpoint = |out: &mut OutputDir, frame: u32, state: &State, exporter: &dyn Exporter, totals: &RunTotals| {
            let view = CheckpointView {
                drape_version: env!("CARGO_PKG_VERSION"),
                source: &scene.source,
                model_fingerprint,
                run,
                frame,
                state,
                kept_frames: exporter.kept_frames(),
                totals: Some(totals),
            };
            out.write(CHECKPOINT_FILE_NAME, |w| view.write(w))
        };
        if self.interrupt.requested() && at < run.frames {
            checkpoint(self.out, at, &state, exporter.as_ref(), &stats.totals)?;
            return Ok(Outcome::Interrupted { frame: at });
        }
        for frame in at + 1..=run.frames {
            let report = solver.frame(model, &mut state, &Control::NONE, t.clock()).map_err(|e| {
                progress.finish();
                anyhow!(e)
            })?;
            let t_stats = Instant::now();
            let detail = stats.frame(frame as u64, model, &state, &report);
            let t_out = Instant::now();
            exporter.frame(self.out, frame as usize, state.time, &state.positions)?;
            timing.output += t_out.elapsed();
            let t_obs = Instant::now();
            self.observer.frame(&state);
            timing.other += t_obs.elapsed() + (t_out - t_stats);
            progress.frame(&FrameStatus { frame: frame as u64, time: state.time, steps: state.step - first_step, detail });
            let due = run.checkpoint_due(frame);
            if due {
                checkpoint(self.out, frame, &state, exporter.as_ref(), &stats.totals)?;
            }
            if self.interrupt.requested() && frame < run.frames {
                progress.finish();
                if !due {
                    checkpoint(self.out, frame, &state, exporter.as_ref(), &stats.totals)?;
                }
                return Ok(Outcome::Interrupted { frame });
            }
        }
        progress.finish();
        let t_fin = Instant::now();
        exporter.finish(self.out)?;
        timing.output += t_fin.elapsed();
        let t_fin = Instant::now();
        self.observer.finish(model)?;
        timing.other += t_fin.elapsed();
        stats.finish(model, &state);
        if let Some(p) = solver.profile() {
            timing.steps = *p;
            timing.vertices = state.positions.len();
            timing.threads = solver.threads();
            timing.parts = solver.time_parts(model, &state, t.clock().step_dt(), crate::profile_report::PARTS_REPS);
            stats.profile = Some(timing);
        }
        Ok(Outcome::Finished(stats))
    }
}
