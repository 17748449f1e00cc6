//! [`RenderError`]: everything that can go wrong between a scene and a picture.

use std::path::PathBuf;

/// What to install when no graphics adapter can be found.
pub const NO_ADAPTER_HINT: &str = "install a Vulkan driver; on a machine without a GPU, Mesa's software \
driver works (Debian/Ubuntu: `apt-get install mesa-vulkan-drivers`)";

/// Why a picture could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No Vulkan or OpenGL adapter exists on this machine.
    #[error("no graphics adapter found ({detail}); {hint}")]
    NoAdapter { detail: String, hint: &'static str },
    /// The adapter refused to create a device.
    #[error("the graphics adapter {adapter} could not open a device: {detail}")]
    Device { adapter: String, detail: String },
    /// A width or height of zero, or past what the adapter can render.
    #[error("image size {width}x{height} is not allowed: expected a width and height from 1 to {max} pixels")]
    Size { width: u32, height: u32, max: u32 },
    /// An MSAA sample count the renderer does not support.
    #[error("MSAA sample count {0} is not allowed: expected 1 or 4")]
    Msaa(u32),
    /// The scene handed to the renderer is inconsistent (what, and why).
    #[error("invalid scene: {0}")]
    Scene(String),
    /// The output file name ends in an extension no encoder writes.
    #[error("{path}: unknown output extension {ext:?}; expected .png, .gif or .mp4")]
    UnknownExtension { path: PathBuf, ext: String },
    /// `ffmpeg` is needed for MP4 and could not be started.
    #[error("{path}: writing .mp4 needs ffmpeg, and `{program}` could not be started ({detail}); install ffmpeg (Debian/Ubuntu: `apt-get install ffmpeg`) or write a .gif instead")]
    FfmpegMissing { path: PathBuf, program: String, detail: String },
    /// `ffmpeg` started but failed.
    #[error("{path}: ffmpeg failed: {detail}")]
    Ffmpeg { path: PathBuf, detail: String },
    /// A frame whose size differs from the animation's.
    #[error("{path}: frame {index} is {got_w}x{got_h}, but the animation is {width}x{height}")]
    FrameSize { path: PathBuf, index: usize, got_w: u32, got_h: u32, width: u32, height: u32 },
    /// A frame asked for that the run does not have.
    #[error("frame {index} is past the end: the run has {frames} frames (0 to {last})", last = frames.saturating_sub(1))]
    FrameIndex { index: usize, frames: usize },
    /// Writing or encoding an image file failed.
    #[error("{path}: {detail}")]
    Write { path: PathBuf, detail: String },
    /// Reading back a rendered frame from the GPU failed.
    #[error("reading the rendered frame back from the GPU failed: {0}")]
    Readback(String),
    /// The viewer's window or its surface could not be made.
    #[error("viewer: {0}")]
    Window(String),
}

impl RenderError {
    pub(crate) fn write(path: &std::path::Path, detail: impl std::fmt::Display) -> RenderError {
        RenderError::Write { path: path.to_path_buf(), detail: detail.to_string() }
    }
}
