//! Makes the README's pictures from the scene files with the film API — the
//! same calls `drape render` makes. scripts/make_readme_images.sh runs this
//! until the command line has `drape render`.
//!
//!   cargo run -p drape-render --example readme_images -- docs/images

use drape::{Solver, State};
use drape_render::film::{FilmSettings, Frame, write_comparison, write_film};
use drape_render::encode::EncoderSettings;
use std::path::{Path, PathBuf};

fn simulate(name: &str) -> Result<(drape::Model, Vec<Frame>, f32), Box<dyn std::error::Error>> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes").join(format!("{name}.toml"));
    let scene = drape_io::load_scene_file(&path)?;
    let model = scene.model;
    let mut state = State::new(&model);
    let mut solver = Solver::new(&model, scene.solver);
    let mut frames = vec![Frame { time: 0.0, positions: state.positions.clone() }];
    for _ in 0..scene.timing.frames {
        solver.frame(&model, &mut state, &drape::Control::NONE, scene.timing.clock())?;
        frames.push(Frame { time: state.time, positions: state.positions.clone() });
    }
    eprintln!("{name}: {} frames simulated", frames.len());
    Ok((model, frames, scene.timing.fps))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "docs/images".into()));
    std::fs::create_dir_all(&out)?;
    let quiet = &mut |_: usize, _: usize| {};
    let (model, frames, fps) = simulate("drape-on-sphere")?;
    // The GIF plays at 10 fps in real time: every third frame of the 30 fps run.
    let every = (fps / 10.0).round().max(1.0) as usize;
    let sparse: Vec<Frame> = frames.iter().step_by(every).cloned().collect();
    let gif = FilmSettings { size: (288, 180), encoder: EncoderSettings { fps: 10, ..EncoderSettings::default() }, ..FilmSettings::default() };
    write_film(&out.join("drape-on-sphere.gif"), &model, &sparse, &gif, quiet)?;
    write_film(&out.join("drape-on-sphere.png"), &model, &frames, &FilmSettings { size: (640, 400), ..FilmSettings::default() }, quiet)?;
    let (a, fa, _) = simulate("pinned-middle-no-self")?;
    let (b, fb, _) = simulate("pinned-middle")?;
    let cmp = FilmSettings { size: (400, 300), ..FilmSettings::default() };
    write_comparison(&out.join("pinned-middle-compare.png"), (&a, &fa, "pinned-middle-no-self"), (&b, &fb, "pinned-middle"), &cmp, quiet)?;
    for f in ["drape-on-sphere.gif", "drape-on-sphere.png", "pinned-middle-compare.png"] {
        let p: &Path = &out.join(f);
        println!("{} {} bytes", p.display(), std::fs::metadata(p)?.len());
    }
    Ok(())
}
