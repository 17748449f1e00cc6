//! `drape resume DIR`: continues the run whose checkpoint is in DIR, to its
//! last frame or to `--frames N`. The checkpoint holds the scene text and the
//! files it read, so nothing else is needed; the model rebuilt from them must
//! have the fingerprint the checkpoint recorded.

use crate::interrupt::Interrupt;
use crate::session::Session;
use crate::{Failure, budget, run};
use anyhow::{Context, anyhow};
use clap::Args;
use drape_io::OutputDir;
use drape_io::checkpoint::{CHECKPOINT_FILE_NAME, Checkpoint, RunSettings};
use drape_io::export::{Format, Layout, frame_file_name, resumed_exporter};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct ResumeArgs {
    /// The output folder of the run to continue; it holds checkpoint.drape.
    pub dir: PathBuf,
    /// Go on to frame N instead of the run's last frame: extends a finished
    /// run that kept its checkpoint (`--checkpoint-every`).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: Option<u32>,
    /// Worker threads of the solver (default: one per CPU core); the
    /// results are the same bits whatever the number.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub threads: Option<u32>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// Skip the disk and memory guard rails (see `drape run --force`).
    #[arg(long)]
    pub force: bool,
    /// Also render the whole run into FILE, as `drape run --render` does:
    /// the frames before the checkpoint are read back from the run folder
    /// (or, for GLB, from the checkpoint), the rest as they are simulated.
    #[cfg(feature = "render")]
    #[arg(long, value_name = "FILE")]
    pub render: Option<PathBuf>,
    #[cfg(feature = "render")]
    #[command(flatten)]
    pub picture: crate::picture::PictureArgs,
}

pub fn resume(args: ResumeArgs) -> Result<(), Failure> {
    crate::run::start_threads(args.threads)?;
    let path = args.dir.join(CHECKPOINT_FILE_NAME);
    let label = path.display().to_string();
    let bytes = std::fs::read(&path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => anyhow!("{label}: no checkpoint to resume from (a run writes one with --checkpoint-every N, or when it is interrupted)"),
        _ => anyhow!("{label}: cannot read the checkpoint: {e}"),
    });
    let ckpt = Checkpoint::read(&bytes.map_err(Failure::Input)?).map_err(|e| Failure::Input(anyhow!("{label}: {e}")))?;
    let frames = args.frames.unwrap_or(ckpt.run.frames);
    if frames <= ckpt.frame {
        return Err(Failure::Input(match args.frames {
            Some(n) => anyhow!("--frames {n}: the checkpoint in {} is at frame {} already; ask for more frames", args.dir.display(), ckpt.frame),
            None => anyhow!("{label}: the run is complete (frame {} of {}); pass --frames N to extend it", ckpt.frame, ckpt.run.frames),
        }));
    }
    let format = ckpt.run.format;
    let plan = ckpt.source.plan(&format!("stored in {label}")).map_err(Failure::input)?;
    let source_bytes = ckpt.source.text.len() + ckpt.source.files.iter().map(|f| f.1.len()).sum::<usize>();
    let estimate = budget::estimate(plan.size, format, frames, true, source_bytes as u64);
    budget::check(estimate, frames, format, &args.dir, args.force).map_err(Failure::Input)?;
    let mut scene = plan.build().map_err(Failure::input)?;
    scene.timing.frames = frames;
    ckpt.check_resumable(&scene).map_err(|e| Failure::Input(anyhow!("{label}: {e}")))?;
    #[cfg(feature = "render")]
    let film = {
        let mut film = crate::run_film::RunFilm::prepare(args.render.as_deref(), &args.picture, &scene, args.quiet).map_err(Failure::Input)?;
        if let Some(film) = &mut film {
            earlier_frames(film, &args.dir, &scene, format, &ckpt).map_err(Failure::Input)?;
        }
        film
    };
    #[cfg(not(feature = "render"))]
    let film = None;
    let interrupt = Interrupt::install().context("cannot install the Ctrl-C handler").map_err(Failure::Run)?;
    let mut out = OutputDir::prepare(&args.dir).map_err(Failure::input)?;
    out.remove_stale_temporaries();
    if !args.quiet {
        let missing = match format {
            Format::Glb => 0,
            f => (0..=ckpt.frame as usize).filter(|&k| !args.dir.join(frame_file_name(k, f.name())).exists()).count(),
        };
        if missing > 0 {
            eprintln!("warning: {}: {missing} of the frames 0..={} written before the checkpoint are missing", args.dir.display(), ckpt.frame);
        }
    }
    let run = RunSettings { frames, ..ckpt.run };
    let start = Instant::now();
    let exporter = resumed_exporter(format, Layout::of(&scene.model), scene.timing.fps, ckpt.kept_frames);
    let mut film = run::Film(film);
    let mut session = Session { scene: &scene, run, out: &mut out, quiet: args.quiet, interrupt: &interrupt, observer: &mut film, profile: false };
    let outcome = session.simulate(ckpt.state, ckpt.frame, ckpt.totals.as_ref(), exporter);
    run::finish(outcome, &scene, run, &mut out, args.quiet, start, ckpt.frame)
}

#[cfg(feature = "render")]
/// Hands the film frames 0..=the checkpoint's, read back from the run folder
/// (or the checkpoint's kept frames, for GLB), at the times the solver gave
/// them: the same sums of step lengths, so moving colliders are posed alike.
fn earlier_frames(film: &mut crate::run_film::RunFilm, dir: &std::path::Path, scene: &drape_io::Scene, format: Format, ckpt: &Checkpoint) -> anyhow::Result<()> {
    let n = scene.model.vertex_count();
    for (k, time) in scene.timing.clock().frame_times().take(ckpt.frame as usize + 1).enumerate() {
        let positions = match format {
            Format::Glb => ckpt.kept_frames[k].clone(),
            f => drape_io::export::read_frame_positions(dir, k, f, n).map_err(|e| anyhow!("--render needs every frame of the run: {e}"))?,
        };
        film.push_positions(time, positions);
    }
    Ok(())
}
