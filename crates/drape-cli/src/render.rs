//! `drape render`: simulate a scene (or two, side by side) and render the
//! run into one picture or animation.

use crate::Failure;
use crate::camera;
use crate::picture::{PictureArgs, Recording, thin};
use crate::progress::{FrameStatus, Progress};
use crate::render_progress::RenderProgress;
use anyhow::anyhow;
use clap::Args;
use drape::{Solver, State};
use drape_io::Scene;
use drape_render::film::{Frame, write_comparison, write_film};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct RenderArgs {
    /// A scene file (TOML, see scenes/README.md) or the name of a built-in
    /// scene (see `drape scenes`).
    #[arg(required_unless_present = "compare", conflicts_with = "compare")]
    pub scene: Option<String>,
    /// Render two scenes side by side, labelled with their names, sharing
    /// one camera (each side is --size).
    #[arg(long, num_args = 2, value_names = ["A", "B"])]
    pub compare: Option<Vec<String>>,
    /// The file to write: .png (one frame, see --frame), .gif (animated) or
    /// .mp4 (through ffmpeg, which must be on PATH).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Number of frames to simulate after the initial one, overriding the
    /// scene's `[simulation] frames`: an animation holds frames 0..=N.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: Option<u32>,
    #[command(flatten)]
    pub picture: PictureArgs,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn render(args: RenderArgs) -> Result<(), Failure> {
    let load = |name: &str| -> Result<Scene, Failure> {
        let mut scene = drape_io::builtin::plan_scene_arg(name).and_then(|p| p.build()).map_err(Failure::input)?;
        if let Some(n) = args.frames {
            scene.timing.frames = n;
        }
        Ok(scene)
    };
    let start = Instant::now();
    let (pictures, simulated) = match (&args.scene, &args.compare) {
        (Some(name), None) => {
            let scene = load(name)?;
            let settings = args.picture.settings_for(&args.out, &scene).map_err(Failure::Input)?;
            let frames = thin(record(&scene, args.quiet).map_err(Failure::Run)?, &args.out, scene.timing.fps, &settings);
            let simulated = start.elapsed().as_secs_f64();
            // A .png renders one frame, at the end: no bar.
            let progress = RenderProgress::new(args.quiet || is_png(&args));
            let written = write_film(&args.out, &scene.model, &frames, &settings, &mut |d, n| progress.update(d, n));
            progress.finish();
            written.map_err(|e| Failure::Run(e.into()))?;
            (if is_png(&args) { 1 } else { frames.len() }, simulated)
        }
        (None, Some(pair)) if pair.len() == 2 => {
            let (a, b) = (load(&pair[0])?, load(&pair[1])?);
            let frames = a.timing.frames.max(b.timing.frames) as usize + 1;
            let spec = camera::spec(a.camera.or(b.camera));
            let settings = args.picture.settings(&args.out, a.timing.fps, spec, frames).map_err(Failure::Input)?;
            let (fa, fb) = (record(&a, args.quiet).map_err(Failure::Run)?, record(&b, args.quiet).map_err(Failure::Run)?);
            let (fa, fb) = (thin(fa, &args.out, a.timing.fps, &settings), thin(fb, &args.out, b.timing.fps, &settings));
            let frames = fa.len().max(fb.len());
            let simulated = start.elapsed().as_secs_f64();
            let progress = RenderProgress::new(args.quiet || is_png(&args));
            let written = write_comparison(&args.out, (&a.model, &fa, &a.name), (&b.model, &fb, &b.name), &settings, &mut |d, n| progress.update(d, n));
            progress.finish();
            written.map_err(|e| Failure::Run(e.into()))?;
            (if is_png(&args) { 1 } else { frames }, simulated)
        }
        _ => return Err(Failure::Input(anyhow!("give one SCENE, or --compare A B"))),
    };
    if !args.quiet {
        let total = start.elapsed().as_secs_f64();
        let rendered = total - simulated;
        println!(
            "wrote {} ({} picture(s)): simulated in {:.2} s, rendered in {:.2} s ({:.0} ms per picture)",
            args.out.display(),
            pictures,
            simulated,
            rendered,
            rendered * 1e3 / pictures.max(1) as f64
        );
    }
    Ok(())
}

fn is_png(args: &RenderArgs) -> bool {
    matches!(drape_render::encode::OutputKind::from_path(&args.out), Ok(drape_render::encode::OutputKind::Png))
}

/// Simulates `scene`, keeping every frame (0..=N), with the progress of `drape run`.
pub fn record(scene: &Scene, quiet: bool) -> anyhow::Result<Vec<Frame>> {
    let model = &scene.model;
    let t = scene.timing;
    let mut state = State::new(model);
    let mut solver = Solver::new(model, scene.solver);
    let mut rec = Recording::default();
    rec.push(&state);
    let progress = Progress::new(t.frames as u64, quiet);
    for frame in 1..=t.frames as u64 {
        if let Err(e) = solver.frame(model, &mut state, &drape::Control::NONE, t.clock()) {
            progress.finish();
            return Err(anyhow!("{}: frame {frame}: {e}", scene.name));
        }
        rec.push(&state);
        progress.frame(&FrameStatus { frame, time: state.time, steps: state.step, detail: String::new() });
    }
    progress.finish();
    Ok(rec.frames)
}
