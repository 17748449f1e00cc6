//! The picture options shared by `drape render` and `drape run --render`,
//! checked before anything is simulated or written, and the recording of a
//! run's frames for the renderer.

use crate::camera;
use anyhow::{anyhow, bail};
use clap::Args;
use drape::State;
use drape_io::Scene;
use drape_render::encode::{EncoderSettings, OutputKind};
use drape_render::film::{FilmSettings, Frame};
use drape_render::{CameraSpec, RenderError, RenderOptions};
use std::path::Path;

/// Largest width or height a picture may have [pixels].
pub const MAX_SIDE: u32 = drape_render::gpu::MAX_SIDE;

#[derive(Args, Debug, Clone, Default)]
pub struct PictureArgs {
    /// Picture size in pixels, WIDTHxHEIGHT, each 1 to 8192. Default 1280x720.
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Frame rate of a .gif or .mp4 [frames/s], 1 to 1000. Default: the
    /// scene's frame rate. Below it, only every k-th frame is kept (k = the
    /// scene's rate / N, rounded down) so the animation still plays in
    /// about real time, and is k times smaller.
    #[arg(long, value_name = "N")]
    pub fps: Option<u32>,
    /// Draw every cloth edge over the shading.
    #[arg(long)]
    pub wireframe: bool,
    /// For a .png: the frame to draw, 0 (the initial state) to the last.
    /// Default: the last.
    #[arg(long, value_name = "K")]
    pub frame: Option<usize>,
}

/// Reads WIDTHxHEIGHT and checks both sides are 1 to [`MAX_SIDE`].
pub fn parse_size(text: &str) -> anyhow::Result<(u32, u32)> {
    let bad = || anyhow!("--size {text:?}: expected WIDTHxHEIGHT in pixels, e.g. 1280x720");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let (width, height): (u32, u32) = (w.trim().parse().map_err(|_| bad())?, h.trim().parse().map_err(|_| bad())?);
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        bail!("--size {text}: {}", RenderError::Size { width, height, max: MAX_SIDE });
    }
    Ok((width, height))
}

impl PictureArgs {
    /// Checks everything that can be known before simulating: the output's
    /// extension and folder, the size, the frame rate, the frame index
    /// against a run of `frames` frames (0..frames), and ffmpeg for `.mp4`.
    pub fn settings(&self, out: &Path, fps: f32, camera: CameraSpec, frames: usize) -> anyhow::Result<FilmSettings> {
        let kind = OutputKind::from_path(out)?;
        let size = match &self.size {
            Some(s) => parse_size(s)?,
            None => FilmSettings::default().size,
        };
        let fps = match self.fps {
            Some(n) if n == 0 || n > 1000 => bail!("--fps {n}: expected a frame rate from 1 to 1000 frames per second"),
            Some(n) => n,
            None => (fps.round() as u32).clamp(1, 1000),
        };
        match (kind, self.frame) {
            (OutputKind::Png, Some(k)) if k >= frames => bail!("--frame {k}: {}", RenderError::FrameIndex { index: k, frames }),
            (OutputKind::Gif | OutputKind::Mp4, Some(k)) => {
                bail!("--frame {k}: a {} holds every frame; --frame picks the frame of a .png", out.display())
            }
            _ => {}
        }
        check_folder(out)?;
        if kind == OutputKind::Mp4 {
            check_ffmpeg(out, &EncoderSettings::default())?;
        }
        let options = RenderOptions { wireframe: self.wireframe, ..RenderOptions::default() };
        let encoder = EncoderSettings { fps, ..EncoderSettings::default() };
        Ok(FilmSettings { size, camera, options, frame: self.frame, encoder, ..FilmSettings::default() })
    }

    /// [`PictureArgs::settings`] for a whole scene: its frame rate, its camera, its frames 0..=N.
    pub fn settings_for(&self, out: &Path, scene: &Scene) -> anyhow::Result<FilmSettings> {
        self.settings(out, scene.timing.fps, camera::spec(scene.camera), scene.timing.frames as usize + 1)
    }
}

/// The folder the file goes into must exist.
pub fn check_folder(out: &Path) -> anyhow::Result<()> {
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!("{}: the folder {} does not exist", out.display(), parent.display());
    }
    if out.is_dir() {
        bail!("{}: is a folder; expected a file name ending in .png, .gif or .mp4", out.display());
    }
    Ok(())
}

/// `.mp4` is written through ffmpeg: it must start.
fn check_ffmpeg(out: &Path, e: &EncoderSettings) -> anyhow::Result<()> {
    let probe = std::process::Command::new(&e.ffmpeg).arg("-version").stdout(std::process::Stdio::null()).stderr(std::process::Stdio::null()).status();
    match probe {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => Err(RenderError::FfmpegMissing { path: out.to_path_buf(), program: e.ffmpeg.to_string_lossy().into_owned(), detail: format!("`-version` exited with {s}") }.into()),
        Err(err) => Err(RenderError::FfmpegMissing { path: out.to_path_buf(), program: e.ffmpeg.to_string_lossy().into_owned(), detail: err.to_string() }.into()),
    }
}

/// Every how many frames of a run at `scene_fps` an animation at `fps` keeps one (≥ 1).
pub fn frame_step(scene_fps: f32, fps: u32) -> usize {
    ((scene_fps / fps as f32).floor() as usize).max(1)
}

/// The frames an animation at `settings`' rate keeps of a run at `scene_fps`:
/// frame 0 and every `frame_step`-th after it. A `.png` keeps them all (its
/// `--frame` counts the run's frames).
pub fn thin(frames: Vec<Frame>, out: &Path, scene_fps: f32, settings: &FilmSettings) -> Vec<Frame> {
    let step = frame_step(scene_fps, settings.encoder.fps);
    if step == 1 || matches!(OutputKind::from_path(out), Ok(OutputKind::Png)) {
        return frames;
    }
    frames.into_iter().step_by(step).collect()
}

/// The frames of a run, kept for the renderer.
#[derive(Default)]
pub struct Recording {
    pub frames: Vec<Frame>,
}

impl Recording {
    pub fn push(&mut self, state: &State) {
        self.frames.push(Frame { time: state.time, positions: state.positions.clone() });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lower_frame_rate_keeps_every_kth_frame_from_the_first() {
        assert_eq!(frame_step(30.0, 30), 1);
        assert_eq!(frame_step(30.0, 60), 1);
        assert_eq!(frame_step(30.0, 10), 3);
        assert_eq!(frame_step(30.0, 12), 2);
        let run: Vec<Frame> = (0..10).map(|i| Frame { time: i as f64, positions: vec![] }).collect();
        let gif = FilmSettings { encoder: EncoderSettings { fps: 10, ..EncoderSettings::default() }, ..FilmSettings::default() };
        let kept: Vec<f64> = thin(run.clone(), Path::new("a.gif"), 30.0, &gif).iter().map(|f| f.time).collect();
        assert_eq!(kept, [0.0, 3.0, 6.0, 9.0]);
        assert_eq!(thin(run, Path::new("a.png"), 30.0, &gif).len(), 10);
    }

    #[test]
    fn sizes_parse_and_out_of_range_sides_are_refused() {
        assert_eq!(parse_size("160x100").unwrap(), (160, 100));
        assert_eq!(parse_size("8192X1").unwrap(), (8192, 1));
        for bad in ["0x100", "100x0", "8193x10", "100000x100000", "100", "axb", "-1x5"] {
            let e = parse_size(bad).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--size {bad}")) || e.contains(bad), "{bad}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
    }

    #[test]
    fn a_frame_past_the_end_or_a_frame_of_an_animation_is_refused() {
        let dir = std::env::temp_dir();
        let args = PictureArgs { frame: Some(11), ..PictureArgs::default() };
        let e = args.settings(&dir.join("a.png"), 30.0, CameraSpec::Auto, 11).unwrap_err().to_string();
        assert!(e.contains("past the end") && e.contains("0 to 10"), "{e}");
        let ok = PictureArgs { frame: Some(10), ..PictureArgs::default() }.settings(&dir.join("a.png"), 30.0, CameraSpec::Auto, 11).unwrap();
        assert_eq!(ok.frame, Some(10));
        assert_eq!(ok.encoder.fps, 30);
        let e = PictureArgs { frame: Some(0), ..PictureArgs::default() }.settings(&dir.join("a.gif"), 30.0, CameraSpec::Auto, 11).unwrap_err();
        assert!(e.to_string().contains("picks the frame of a .png"), "{e}");
    }
}
