//! `drape run`: load, check the output folder, simulate, export, summarise.

use crate::Failure;
use crate::progress::{FrameStatus, Progress};
use crate::report::RunStats;
use crate::scene_arg;
use anyhow::{Context, anyhow};
use clap::Args;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use drape::{Solver, State};
use drape_io::export::{self, Format, Layout};
use drape_io::{OutputDir, Scene};
use std::path::PathBuf;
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
    /// Count the pairs of triangles that intersect each other (sharing no
    /// vertex) after every frame, and report them per frame and at the end.
    #[arg(long)]
    pub check_intersections: bool,
    /// Print nothing but errors (no progress, no summary).
    #[arg(long, short)]
    pub quiet: bool,
    /// Also render the run into FILE as it is simulated: .png (the last
    /// frame, or --frame), .gif or .mp4 (through ffmpeg); see `drape render`.
    #[arg(long, value_name = "FILE")]
    pub render: Option<PathBuf>,
    #[command(flatten)]
    pub picture: crate::picture::PictureArgs,
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    let mut scene = scene_arg::load(&args.scene).map_err(Failure::Input)?;
    if let Some(n) = args.frames {
        scene.timing.frames = n;
    }
    let format = args.format.unwrap_or(scene.format);
    let dir = args.out.clone().or_else(|| scene.output_dir.clone()).unwrap_or_else(|| PathBuf::from("out").join(&scene.name));
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new().num_threads(n as usize).build_global().context("cannot start the worker threads").map_err(Failure::Input)?;
    }
    let mut film = crate::run_film::RunFilm::prepare(args.render.as_deref(), &args.picture, &scene, args.quiet).map_err(Failure::Input)?;
    // Nothing is written before the scene and the folder are known to be good.
    let mut out = OutputDir::prepare(&dir).map_err(Failure::input)?;
    let start = Instant::now();
    match simulate(&scene, format, &mut out, &args, &mut film) {
        Ok(totals) => {
            if !args.quiet {
                summary(&scene, format, &out, &totals, start.elapsed().as_secs_f64());
            }
            Ok(())
        }
        Err(e) => {
            out.abort();
            Err(Failure::Run(e))
        }
    }
}

fn simulate(scene: &Scene, format: Format, out: &mut OutputDir, args: &RunArgs, film: &mut Option<crate::run_film::RunFilm>) -> anyhow::Result<RunStats> {
    let model = &scene.model;
    let t = scene.timing;
    let mut exporter = export::exporter(format, Layout::of(model), t.fps);
    let mut state = State::new(model);
    let mut solver = Solver::new(model, scene.solver);
    exporter.frame(out, 0, 0.0, &state.positions)?;
    film.iter_mut().for_each(|f| f.push(&state));
    let progress = Progress::new(t.frames as u64, args.quiet);
    let mut stats = RunStats::new(model, &state, args.check_intersections);
    for frame in 1..=t.frames as usize {
        let report = match solver.frame(model, &mut state, t.frame_dt(), t.substeps) {
            Ok(r) => r,
            Err(e) => {
                progress.finish();
                return Err(anyhow!(e));
            }
        };
        let detail = stats.frame(frame as u64, model, &state, &report);
        exporter.frame(out, frame, state.time, &state.positions)?;
        film.iter_mut().for_each(|f| f.push(&state));
        progress.frame(&FrameStatus { frame: frame as u64, time: state.time, steps: state.step, detail });
    }
    progress.finish();
    exporter.finish(out)?;
    if let Some(f) = film.take() {
        f.finish(model)?;
    }
    stats.finish(model, &state);
    Ok(stats)
}

fn summary(scene: &Scene, format: Format, out: &OutputDir, t: &RunStats, wall: f64) {
    let timing = scene.timing;
    println!(
        "{}: {} frames, {:.3} s simulated in {} steps of {:.4} ms ({})",
        scene.name,
        timing.frames,
        timing.frames as f64 / timing.fps as f64,
        t.steps,
        timing.dt() as f64 * 1e3,
        scene.solver.integrator.name()
    );
    println!("wall time {:.2} s, {:.0} steps/s", wall, t.steps as f64 / wall.max(1e-9));
    println!("max strain {:.2} %, energy at the end {:.6} J (kinetic {:.6} J)", t.max_strain * 100.0, t.energy, t.kinetic);
    for line in t.extra_lines() {
        println!("{line}");
    }
    println!("wrote {} {} file(s) to {}", out.written().len(), format.name().to_uppercase(), out.path().display());
}
