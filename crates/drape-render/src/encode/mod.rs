//! Writing pictures: one PNG, or an animation (GIF, or MP4 through ffmpeg),
//! chosen by the file's extension. Nothing is left at the destination unless
//! the whole file was written: encoders write a hidden `.partial` file next
//! to it and rename it when done.

mod gif;
mod mp4;
mod png;

pub use self::png::save_png;

use crate::error::RenderError;
use image::RgbaImage;
use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// What a file name asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
    Png,
    Gif,
    Mp4,
}

impl OutputKind {
    /// From the extension (case-insensitive): `.png`, `.gif` or `.mp4`.
    pub fn from_path(path: &Path) -> Result<OutputKind, RenderError> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        match ext.as_str() {
            "png" => Ok(OutputKind::Png),
            "gif" => Ok(OutputKind::Gif),
            "mp4" => Ok(OutputKind::Mp4),
            _ => Err(RenderError::UnknownExtension { path: path.to_path_buf(), ext }),
        }
    }

    /// True for the formats that hold many frames.
    pub fn is_animation(self) -> bool {
        self != OutputKind::Png
    }
}

/// Settings of the animation encoders.
#[derive(Debug, Clone, PartialEq)]
pub struct EncoderSettings {
    /// Frames per second. Default 30.
    pub fps: u32,
    /// The ffmpeg program: a name looked up on PATH, or a path. Default `ffmpeg`.
    pub ffmpeg: OsString,
    /// GIF colour quantisation speed, 1 (best, slowest) to 30. Default 10, the
    /// gif crate's own default trade-off.
    pub gif_speed: i32,
}

impl Default for EncoderSettings {
    fn default() -> Self {
        EncoderSettings { fps: 30, ffmpeg: "ffmpeg".into(), gif_speed: 10 }
    }
}

/// The hidden file an encoder writes before it is complete: `dir/.name.partial`.
pub(crate) fn partial_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

/// Moves a finished `.partial` file into place.
pub(crate) fn commit(partial: &Path, path: &Path) -> Result<(), RenderError> {
    std::fs::rename(partial, path).map_err(|e| {
        let _ = std::fs::remove_file(partial);
        RenderError::write(path, format!("cannot move the finished file into place: {e}"))
    })
}

enum Inner {
    Gif(gif::GifWriter),
    Mp4(mp4::Mp4Writer),
}

/// An animation being written, frame by frame. Call [`AnimationWriter::finish`]:
/// a writer dropped before that removes what it wrote.
pub struct AnimationWriter {
    path: PathBuf,
    width: u32,
    height: u32,
    frames: usize,
    inner: Option<Inner>,
}

impl std::fmt::Debug for AnimationWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AnimationWriter").field("path", &self.path).field("size", &(self.width, self.height)).field("frames", &self.frames).finish()
    }
}

impl AnimationWriter {
    /// Starts a `.gif` or `.mp4` of `width`×`height` frames at `fps` (default settings otherwise).
    pub fn create(path: &Path, width: u32, height: u32, fps: u32) -> Result<AnimationWriter, RenderError> {
        AnimationWriter::create_with(path, width, height, &EncoderSettings { fps, ..EncoderSettings::default() })
    }

    pub fn create_with(path: &Path, width: u32, height: u32, settings: &EncoderSettings) -> Result<AnimationWriter, RenderError> {
        if settings.fps == 0 || settings.fps > 1000 {
            return Err(RenderError::write(path, format!("frame rate {} fps is not allowed: expected 1 to 1000", settings.fps)));
        }
        if width == 0 || height == 0 || width > u16::MAX as u32 || height > u16::MAX as u32 {
            return Err(RenderError::Size { width, height, max: u16::MAX as u32 });
        }
        let inner = match OutputKind::from_path(path)? {
            OutputKind::Png => {
                return Err(RenderError::write(path, "a .png holds one picture; write an animation as .gif or .mp4"));
            }
            OutputKind::Gif => Inner::Gif(gif::GifWriter::create(path, width, height, settings)?),
            OutputKind::Mp4 => Inner::Mp4(mp4::Mp4Writer::create(path, width, height, settings)?),
        };
        Ok(AnimationWriter { path: path.to_path_buf(), width, height, frames: 0, inner: Some(inner) })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Frames written so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Appends a frame; it must have the animation's size.
    pub fn push(&mut self, frame: &RgbaImage) -> Result<(), RenderError> {
        if frame.dimensions() != (self.width, self.height) {
            return Err(RenderError::FrameSize {
                path: self.path.clone(),
                index: self.frames,
                got_w: frame.width(),
                got_h: frame.height(),
                width: self.width,
                height: self.height,
            });
        }
        match self.inner.as_mut() {
            Some(Inner::Gif(g)) => g.push(frame)?,
            Some(Inner::Mp4(m)) => m.push(frame)?,
            None => return Err(RenderError::write(&self.path, "the animation was already finished")),
        }
        self.frames += 1;
        Ok(())
    }

    /// Completes the file (it appears at its path only now).
    pub fn finish(mut self) -> Result<(), RenderError> {
        if self.frames == 0 {
            return Err(RenderError::write(&self.path, "an animation needs at least one frame"));
        }
        match self.inner.take() {
            Some(Inner::Gif(g)) => g.finish(),
            Some(Inner::Mp4(m)) => m.finish(),
            None => Ok(()),
        }
    }
}

impl Drop for AnimationWriter {
    fn drop(&mut self) {
        // Unfinished: the encoders' own drops remove their partial files.
        self.inner.take();
    }
}
