//! Films: the frames of a run rendered into one file, named by its extension
//! — `.png` (one frame, by default the last), `.gif` or `.mp4` — with the
//! camera framed on the whole run. What `drape render` and `drape run
//! --render` call.
//!
//! [`FilmWriter`] takes frames as they are simulated (the caller gives the
//! region the run occupies up front, or `None` to frame on the first frame);
//! [`write_film`] and [`write_comparison`] take a recorded run and frame it
//! on all its frames.

mod compare_film;
mod writer;

pub use compare_film::write_comparison;
pub use writer::{FilmWriter, Frame, run_bounds, write_film};

use crate::encode::EncoderSettings;
use crate::scene::{CameraSpec, RenderOptions};

/// How a film is made.
#[derive(Debug, Clone, PartialEq)]
pub struct FilmSettings {
    /// Picture size [pixels]. Default 1280×720.
    pub size: (u32, u32),
    /// 1 or 4. Default 4.
    pub msaa: u32,
    /// Default framed on the run.
    pub camera: CameraSpec,
    pub options: RenderOptions,
    /// For a `.png`: the frame to draw (0 is the initial state). Default `None`: the last.
    pub frame: Option<usize>,
    /// Frame rate and encoder settings of animations.
    pub encoder: EncoderSettings,
}

impl Default for FilmSettings {
    fn default() -> Self {
        FilmSettings { size: (1280, 720), msaa: 4, camera: CameraSpec::Auto, options: RenderOptions::default(), frame: None, encoder: EncoderSettings::default() }
    }
}
