//! drape-render's own demonstration: the cloth-over-ball scene, live in the
//! viewer, as a still, or timed. The `drape` command line is the real entry
//! point; this exists so the renderer can be tried and tested on its own.
//!
//!   drape-render-demo view [--screenshot FILE.png --frames N] [--size WxH]
//!   drape-render-demo still FILE.png [--size WxH]
//!   drape-render-demo anim FILE.gif|FILE.mp4 [--size WxH] [--frames N]
//!   drape-render-demo bench [--size WxH] [--frames N]

use drape::SolverSettings;
use drape_render::viewer::{ModelSimulation, Screenshot, ViewerOptions};
use drape_render::{Bounds, Camera, RenderError, Renderer, SceneView};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

struct Args {
    mode: String,
    file: Option<PathBuf>,
    size: (u32, u32),
    frames: Option<u32>,
    screenshot: Option<PathBuf>,
}

fn parse() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let mode = it.next().ok_or("expected a mode: view, still or bench")?;
    let mut a = Args { mode, file: None, size: (1280, 720), frames: None, screenshot: None };
    while let Some(arg) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        match arg.as_str() {
            "--size" => {
                let v = value("--size")?;
                let (w, h) = v.split_once('x').ok_or(format!("--size: expected WxH, got {v:?}"))?;
                a.size = (w.parse().map_err(|_| format!("--size: bad width {w:?}"))?, h.parse().map_err(|_| format!("--size: bad height {h:?}"))?);
            }
            "--frames" => {
                let v = value("--frames")?;
                a.frames = Some(v.parse().map_err(|_| format!("--frames: expected a count, got {v:?}"))?);
            }
            "--screenshot" => a.screenshot = Some(PathBuf::from(value("--screenshot")?)),
            f if !f.starts_with('-') && a.file.is_none() => a.file = Some(PathBuf::from(f)),
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    Ok(a)
}

fn still_scene(model: &drape::Model, positions: &[drape::Vec3], aspect: f32) -> Camera {
    let mut b = Bounds::EMPTY;
    b.include_points(positions);
    for c in model.colliders() {
        b.include_collider(c.shape(), &c.pose_at(0.0));
    }
    Camera::framing(&b, aspect)
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("drape-render-demo: {e}");
            return ExitCode::from(2);
        }
    };
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("drape-render-demo: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(a: Args) -> Result<(), RenderError> {
    let (w, h) = a.size;
    match a.mode.as_str() {
        "view" => {
            let model = drape_render::demo::drape_on_sphere(32);
            let sim = ModelSimulation::new(model, SolverSettings::default(), drape::Clock::new(1.0 / 60.0, 40))?;
            let screenshot = match (a.screenshot, a.frames) {
                (Some(path), frames) => Some(Screenshot { path, frames: frames.unwrap_or(1) }),
                (None, _) => None,
            };
            let options = ViewerOptions { size: a.size, screenshot, title: "drape-render demo".into(), ..ViewerOptions::default() };
            drape_render::viewer::run(Box::new(sim), options)
        }
        "still" => {
            let out = a.file.ok_or_else(|| RenderError::Scene("still needs an output file".into()))?;
            let model = drape_render::demo::drape_on_sphere(40);
            let pos = drape_render::demo::draped_positions(&model);
            let mut r = Renderer::new_offscreen(w, h, 4)?;
            let cam = still_scene(&model, &pos, w as f32 / h as f32);
            let img = r.render(&SceneView::of_model(&model, &pos, 0.0, cam))?;
            drape_render::encode::save_png(&out, &img)
        }
        "anim" => {
            let out = a.file.ok_or_else(|| RenderError::Scene("anim needs an output file".into()))?;
            let model = drape_render::demo::drape_on_sphere(32);
            let mut state = drape::State::new(&model);
            let mut solver = drape::Solver::new(&model, SolverSettings::default());
            // First simulate, keeping every frame, so the camera can frame the whole run.
            let mut frames = vec![(state.time, state.positions.clone())];
            let mut bounds = Bounds::EMPTY;
            bounds.include_points(&state.positions);
            for c in model.colliders() {
                bounds.include_collider(c.shape(), &c.pose_at(0.0));
            }
            for _ in 1..a.frames.unwrap_or(90) {
                solver.frame(&model, &mut state, &drape::Control::NONE, drape::Clock::new(1.0 / 30.0, 80)).map_err(|e| RenderError::Scene(e.to_string()))?;
                bounds.include_points(&state.positions);
                frames.push((state.time, state.positions.clone()));
            }
            let mut r = Renderer::new_offscreen(w, h, 4)?;
            let cam = Camera::framing(&bounds, w as f32 / h as f32);
            let mut writer = drape_render::encode::AnimationWriter::create(&out, w, h, 30)?;
            let t = Instant::now();
            for (time, pos) in &frames {
                let mut scene = SceneView::of_model(&model, pos, *time, cam);
                scene.stage = Some(bounds);
                writer.push(&r.render(&scene)?)?;
            }
            writer.finish()?;
            println!("{} frames in {:.1} s", frames.len(), t.elapsed().as_secs_f64());
            Ok(())
        }
        "bench" => {
            let model = drape_render::demo::drape_on_sphere(64);
            let pos = drape_render::demo::draped_positions(&model);
            let frames = a.frames.unwrap_or(20).max(1);
            for (msaa, shadows) in [(4, true), (4, false), (1, true), (1, false)] {
                let mut r = Renderer::new_offscreen(w, h, msaa)?;
                let cam = still_scene(&model, &pos, w as f32 / h as f32);
                let mut scene = SceneView::of_model(&model, &pos, 0.0, cam);
                scene.options.shadows = shadows;
                for _ in 0..2 {
                    r.render(&scene)?;
                }
                let t = Instant::now();
                for _ in 0..frames {
                    r.render(&scene)?;
                }
                let ms = t.elapsed().as_secs_f64() * 1000.0 / frames as f64;
                println!("{w}x{h} msaa {msaa} shadows {shadows}: {ms:.1} ms per frame (render + read back, {} triangles, {frames} frames) on {}", model.triangles().len(), r.adapter_name());
            }
            Ok(())
        }
        other => Err(RenderError::Scene(format!("unknown mode {other:?}: expected view, still or bench"))),
    }
}
