//! `drape view`: the scene's live simulation in a window (see
//! `drape_render::viewer` for the mouse and keys).

use crate::Failure;
use crate::camera;
use crate::picture::{check_folder, parse_size};
use anyhow::bail;
use clap::Args;
use drape_render::RenderOptions;
use drape_render::encode::OutputKind;
use drape_render::viewer::{self, ModelSimulation, Screenshot, ViewerOptions};
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct ViewArgs {
    /// A scene file (TOML, see scenes/README.md) or the name of a built-in
    /// scene (see `drape scenes`).
    pub scene: String,
    /// Play --frames frames, save the last one (panel included) to FILE (a
    /// .png) and close the window.
    #[arg(long, value_name = "FILE")]
    pub screenshot: Option<PathBuf>,
    /// Frames to play before the screenshot. Default 1.
    #[arg(long, value_name = "N", requires = "screenshot")]
    pub frames: Option<u32>,
    /// Initial window size in pixels, WIDTHxHEIGHT. Default 1280x720.
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Start with the wireframe on (W toggles it).
    #[arg(long)]
    pub wireframe: bool,
    /// Open paused (space plays).
    #[arg(long)]
    pub paused: bool,
}

pub fn view(args: ViewArgs) -> Result<(), Failure> {
    let scene = drape_io::builtin::plan_scene_arg(&args.scene).and_then(|p| p.build()).map_err(Failure::input)?;
    let size = match &args.size {
        Some(s) => parse_size(s).map_err(Failure::Input)?,
        None => ViewerOptions::default().size,
    };
    let screenshot = match &args.screenshot {
        Some(path) => Some(check_screenshot(path, args.frames.unwrap_or(1)).map_err(Failure::Input)?),
        None => None,
    };
    let sim = ModelSimulation::new(scene.model, scene.solver, scene.timing.clock()).map_err(|e| Failure::Input(e.into()))?;
    let options = ViewerOptions {
        title: format!("drape: {}", scene.name),
        size,
        render: RenderOptions { wireframe: args.wireframe, ..RenderOptions::default() },
        camera: camera::spec(scene.camera),
        play: !args.paused,
        screenshot,
        ..ViewerOptions::default()
    };
    viewer::run(Box::new(sim), options).map_err(|e| Failure::Run(e.into()))
}

fn check_screenshot(path: &Path, frames: u32) -> anyhow::Result<Screenshot> {
    if OutputKind::from_path(path)? != OutputKind::Png {
        bail!("{}: a screenshot is written as .png", path.display());
    }
    if frames == 0 {
        bail!("--frames 0: expected at least 1 frame before the screenshot");
    }
    check_folder(path)?;
    Ok(Screenshot { path: path.to_path_buf(), frames })
}
