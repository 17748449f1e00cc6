//! The interactive viewer (`drape view`): a window with a live simulation,
//! orbit/pan/zoom, play/pause/step/reset, a panel, and a grabbed vertex.
//!
//! Mouse: drag the cloth to pull the vertex under the cursor; drag elsewhere
//! to orbit; right or middle drag to pan; wheel to zoom. Keys: space
//! play/pause, S or → one frame, R reset, W wireframe, F frame the scene,
//! Esc or Q quit.
//!
//! With [`ViewerOptions::screenshot`] it plays N frames, saves the last one
//! (panel included) as a PNG and closes: how the viewer is tested under Xvfb.

mod app;
mod input;
mod model_sim;
mod orbit;
mod panel;
mod pick;
mod simulation;
mod window;

pub use model_sim::ModelSimulation;
pub use orbit::Orbit;
pub use pick::{pick_vertex, ray_hit, ray_plane};
pub use simulation::{Controls, FrameStats, Grab, Simulation};

use crate::error::RenderError;
use crate::scene::{CameraSpec, RenderOptions};
use std::path::PathBuf;

/// Save the last of `frames` frames to `path` (a .png) and close.
#[derive(Debug, Clone, PartialEq)]
pub struct Screenshot {
    pub path: PathBuf,
    /// Frames to play first (≥ 1).
    pub frames: u32,
}

/// How the viewer opens.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewerOptions {
    /// Window title. Default "drape".
    pub title: String,
    /// Initial inner size [logical pixels]. Default 1280×720.
    pub size: (u32, u32),
    /// 1 or 4. Default 4.
    pub msaa: u32,
    pub render: RenderOptions,
    /// The initial camera; the user then moves it. Default framed on the first frame.
    pub camera: CameraSpec,
    /// Start playing (true) or paused. Default true.
    pub play: bool,
    pub screenshot: Option<Screenshot>,
}

impl Default for ViewerOptions {
    fn default() -> Self {
        ViewerOptions {
            title: "drape".into(),
            size: (1280, 720),
            msaa: 4,
            render: RenderOptions::default(),
            camera: CameraSpec::Auto,
            play: true,
            screenshot: None,
        }
    }
}

/// Opens the window and runs until it is closed (or the screenshot is saved).
/// Must be called on the main thread, once per process (a winit limit).
pub fn run(sim: Box<dyn Simulation>, options: ViewerOptions) -> Result<(), RenderError> {
    crate::offscreen::check_msaa(options.msaa)?;
    if let Some(s) = &options.screenshot {
        if s.frames == 0 {
            return Err(RenderError::Window("--frames must be at least 1".into()));
        }
        if crate::encode::OutputKind::from_path(&s.path)? != crate::encode::OutputKind::Png {
            return Err(RenderError::write(&s.path, "a screenshot is written as .png"));
        }
    }
    if options.size.0 == 0 || options.size.1 == 0 || options.size.0 > crate::gpu::MAX_SIDE || options.size.1 > crate::gpu::MAX_SIDE {
        return Err(RenderError::Size { width: options.size.0, height: options.size.1, max: crate::gpu::MAX_SIDE });
    }
    app::run(sim, options)
}
