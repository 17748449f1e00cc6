//! `drape run`: load and check the scene, check the guard rails (disk,
//! memory) and the output folder, simulate, export, summarise.

use crate::Failure;
use crate::interrupt::Interrupt;
use crate::session::{FrameObserver, Outcome, Session};
use crate::{budget, report};
use anyhow::{Context, anyhow};
use clap::Args;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use drape::{Model, State};
use drape_io::OutputDir;
use drape_io::checkpoint::{CHECKPOINT_FILE_NAME, RunSettings};
use drape_io::export::{self, Format, Layout};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args)]
pub struct RunArgs {
    /// A scene file (TOML, see scenes/README.md), or the name of a built-in
    /// scene (see `drape scenes`). An existing file wins over a built-in name.
    pub scene: String,
    /// Number of frames to simulate after the initial one, overriding the
    /// scene's `[simulation] frames`. Frames 0..=N are written.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: Option<u32>,
    /// Output folder, overriding the scene's `[output] dir`; default
    /// out/SCENE-NAME. Created if missing; files of the same names are replaced.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Output format, overriding the scene's `[output] format` (default obj):
    /// obj = frame_0000.obj ... with normals; ply = frame_0000.ply ... binary
    /// with normals; glb = one animation.glb with a morph target per frame.
    #[arg(long, value_name = "FORMAT", value_parser = PossibleValuesParser::new(["obj", "ply", "glb"]).map(|s| s.parse::<Format>().expect("one of the possible values")))]
    pub format: Option<Format>,
    /// Worker threads of the solver (default: one per CPU core). The results
    /// are bit-identical whatever the number.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub threads: Option<u32>,
    /// Print where the time went: setup, the fused forces + integration +
    /// object response, marbles, the guard, output; and each part of a step
    /// timed apart on the final state.
    #[arg(long)]
    pub profile: bool,
    /// Count the pairs of triangles that intersect each other (sharing no
    /// vertex) after every frame, and in scenes with colliders the cloth
    /// edges that pass into one (deeper than 1 % of their length); report
    /// them per frame and at the end.
    #[arg(long)]
    pub check_intersections: bool,
    /// Print nothing but errors (no progress, no summary, no warnings).
    #[arg(long, short)]
    pub quiet: bool,
    /// Write a checkpoint (DIR/checkpoint.drape: the full simulation state)
    /// every N frames and after the last one, so that `drape resume DIR` can
    /// continue after a crash or extend the run. A checkpoint is also written
    /// when the run is interrupted (Ctrl-C, SIGTERM), with or without this.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub checkpoint_every: Option<u32>,
    /// Run even if the output is estimated above 2 GiB, or the memory needed
    /// above what the machine has available, and start over in a folder that
    /// holds an earlier run's checkpoint (which is removed).
    #[arg(long)]
    pub force: bool,
    /// Also render the run into FILE as it is simulated: .png (the last
    /// frame, or --frame), .gif or .mp4 (through ffmpeg); see `drape render`.
    #[cfg(feature = "render")]
    #[arg(long, value_name = "FILE")]
    pub render: Option<PathBuf>,
    #[cfg(feature = "render")]
    #[command(flatten)]
    pub picture: crate::picture::PictureArgs,
}

/// Sizes rayon's global pool for `--threads`. First thing of a command:
/// building a scene may already use the pool (the marbles' exemption search
/// hashes the cloth), and a pool once started cannot be resized.
pub fn start_threads(threads: Option<u32>) -> Result<(), Failure> {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new().num_threads(n as usize).build_global().context("cannot start the worker threads").map_err(Failure::Input)?;
    }
    Ok(())
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    start_threads(args.threads)?;
    let plan = drape_io::builtin::plan_scene_arg(&args.scene).map_err(Failure::input)?;
    let frames = args.frames.unwrap_or(plan.timing.frames);
    let format = args.format.unwrap_or(plan.format);
    let dir = args.out.clone().or_else(|| plan.output_dir.clone()).unwrap_or_else(|| PathBuf::from("out").join(&plan.name));
    // Guard rails from the scene's size, before anything big is allocated.
    let source_bytes = plan.source.text.len() + plan.source.files.iter().map(|f| f.1.len()).sum::<usize>();
    let estimate = budget::estimate(plan.size, format, frames, true, source_bytes as u64);
    budget::check(estimate, frames, format, &dir, args.force).map_err(Failure::Input)?;
    let mut scene = plan.build().map_err(Failure::input)?;
    scene.timing.frames = frames;
    #[cfg(feature = "render")]
    let film = crate::run_film::RunFilm::prepare(args.render.as_deref(), &args.picture, &scene, args.quiet).map_err(Failure::Input)?;
    #[cfg(not(feature = "render"))]
    let film = None;
    if dir.join(CHECKPOINT_FILE_NAME).exists() && !args.force {
        return Err(Failure::Input(anyhow!(
            "{}: holds the checkpoint of an earlier run: continue it with `drape resume {}`, or pass --force to start over",
            dir.display(),
            dir.display()
        )));
    }
    let interrupt = Interrupt::install().context("cannot install the Ctrl-C handler").map_err(Failure::Run)?;
    // Nothing is written before the scene and the folder are known to be good.
    let mut out = OutputDir::prepare(&dir).map_err(Failure::input)?;
    out.remove_earlier(CHECKPOINT_FILE_NAME).map_err(Failure::input)?;
    if !args.quiet {
        for w in &scene.warnings {
            eprintln!("warning: {w}");
        }
    }
    let run = RunSettings { frames, format, checkpoint_every: args.checkpoint_every.unwrap_or(0), check_intersections: args.check_intersections };
    let start = Instant::now();
    let exporter = export::exporter(format, Layout::of(&scene.model), scene.timing.fps);
    let mut film = Film(film);
    let mut session = Session { scene: &scene, run, out: &mut out, quiet: args.quiet, interrupt: &interrupt, observer: &mut film, profile: args.profile };
    let outcome = session.simulate(State::new(&scene.model), 0, None, exporter);
    finish(outcome, &scene, run, &mut out, args.quiet, start, 0)
}

/// Reports how a session ended and turns it into the exit status: the
/// summary, the interruption's message (exit code 130), or a failure (the
/// files this run wrote are removed, exit code 1).
pub fn finish(outcome: anyhow::Result<Outcome>, scene: &drape_io::Scene, run: RunSettings, out: &mut OutputDir, quiet: bool, start: Instant, first: u32) -> Result<(), Failure> {
    match outcome {
        Ok(Outcome::Finished(stats)) => {
            if !quiet {
                report::summary(scene, run.format, out, &stats, start.elapsed().as_secs_f64(), first);
            }
            if let Some(p) = &stats.profile {
                crate::profile_report::print(p);
            }
            Ok(())
        }
        Ok(Outcome::Interrupted { frame }) => Err(Failure::Interrupted(interrupted_message(out.path(), frame, run.frames))),
        Err(e) => {
            out.abort();
            Err(Failure::Run(e))
        }
    }
}

fn interrupted_message(dir: &Path, frame: u32, frames: u32) -> String {
    format!(
        "interrupted after frame {frame} of {frames}: frames 0..={frame} and a checkpoint are in {}; continue with `drape resume {}`",
        dir.display(),
        dir.display()
    )
}

/// The `--render` film, if any, as the session's frame observer.
pub(crate) struct Film(pub Option<Recording>);

#[cfg(feature = "render")]
pub(crate) type Recording = crate::run_film::RunFilm;
/// Built without pictures there is no film.
#[cfg(not(feature = "render"))]
pub(crate) enum Recording {}

impl FrameObserver for Film {
    fn frame(&mut self, state: &State) {
        #[cfg(feature = "render")]
        if let Some(f) = &mut self.0 {
            f.push(state);
        }
        #[cfg(not(feature = "render"))]
        let _ = state;
    }
    fn finish(&mut self, model: &Model) -> anyhow::Result<()> {
        match self.0.take() {
            #[cfg(feature = "render")]
            Some(f) => f.finish(model),
            #[cfg(not(feature = "render"))]
            Some(never) => match never {},
            None => {
                let _ = model;
                Ok(())
            }
        }
    }
}
