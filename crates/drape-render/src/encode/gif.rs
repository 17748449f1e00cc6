//! Animated GIF through the `gif` crate (looping forever; one palette per
//! frame, quantised with NeuQuant). After the first frame only the rectangle
//! that changed is stored, over the previous picture: with a still camera
//! that is the cloth and its shadow, which keeps files small.

use super::{EncoderSettings, commit, partial_path};
use crate::error::RenderError;
use image::RgbaImage;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

pub struct GifWriter {
    path: PathBuf,
    partial: PathBuf,
    encoder: Option<gif::Encoder<BufWriter<File>>>,
    speed: i32,
    fps: u32,
    frames: u64,
    previous: Option<RgbaImage>,
}

/// Delay of frame `k` [centiseconds, GIF's unit]: the rounded frame times'
/// differences, so 30 fps alternates 3 and 4 cs and never drifts.
pub fn frame_delay_cs(k: u64, fps: u32) -> u16 {
    let t = |k: u64| (k * 100 + fps as u64 / 2) / fps as u64;
    (t(k + 1) - t(k)).clamp(1, u16::MAX as u64) as u16
}

impl GifWriter {
    pub fn create(path: &Path, width: u32, height: u32, s: &EncoderSettings) -> Result<GifWriter, RenderError> {
        let partial = partial_path(path);
        let file = File::create(&partial).map_err(|e| RenderError::write(path, format!("cannot create the file: {e}")))?;
        let mut w = GifWriter { path: path.to_path_buf(), partial, encoder: None, speed: s.gif_speed.clamp(1, 30), fps: s.fps, frames: 0, previous: None };
        let mut enc = gif::Encoder::new(BufWriter::new(file), width as u16, height as u16, &[]).map_err(|e| RenderError::write(path, e))?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(|e| RenderError::write(path, e))?;
        w.encoder = Some(enc);
        Ok(w)
    }

    pub fn push(&mut self, frame: &RgbaImage) -> Result<(), RenderError> {
        let Some(enc) = self.encoder.as_mut() else { return Err(RenderError::write(&self.path, "the GIF was already finished")) };
        let (x, y, w, h) = match &self.previous {
            Some(p) => changed_rect(p, frame),
            None => (0, 0, frame.width(), frame.height()),
        };
        let mut pixels = image::imageops::crop_imm(frame, x, y, w, h).to_image().into_raw();
        let mut f = gif::Frame::from_rgba_speed(w as u16, h as u16, &mut pixels, self.speed);
        (f.left, f.top) = (x as u16, y as u16);
        f.dispose = gif::DisposalMethod::Keep;
        f.delay = frame_delay_cs(self.frames, self.fps);
        self.previous = Some(frame.clone());
        enc.write_frame(&f).map_err(|e| RenderError::write(&self.path, e))?;
        self.frames += 1;
        Ok(())
    }

    pub fn finish(mut self) -> Result<(), RenderError> {
        if let Some(enc) = self.encoder.take() {
            let file = enc.into_inner().map_err(|e| RenderError::write(&self.path, e))?;
            file.into_inner().map_err(|e| RenderError::write(&self.path, e.error()))?;
        }
        commit(&self.partial, &self.path)
    }
}

/// The smallest rectangle (x, y, width, height) holding every pixel that
/// differs; a single pixel when none does (a frame still needs its delay).
pub fn changed_rect(a: &RgbaImage, b: &RgbaImage) -> (u32, u32, u32, u32) {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for (x, y, p) in b.enumerate_pixels() {
        if a.get_pixel(x, y) != p {
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
    }
    if x0 == u32::MAX { (0, 0, 1, 1) } else { (x0, y0, x1 - x0 + 1, y1 - y0 + 1) }
}

impl Drop for GifWriter {
    fn drop(&mut self) {
        if self.encoder.take().is_some() {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{changed_rect, frame_delay_cs};
    use image::{Rgba, RgbaImage};

    #[test]
    fn the_changed_rectangle_is_tight() {
        let a = RgbaImage::from_pixel(10, 8, Rgba([1, 2, 3, 255]));
        let mut b = a.clone();
        assert_eq!(changed_rect(&a, &b), (0, 0, 1, 1));
        b.put_pixel(2, 5, Rgba([9, 9, 9, 255]));
        b.put_pixel(6, 3, Rgba([9, 9, 9, 255]));
        assert_eq!(changed_rect(&a, &b), (2, 3, 5, 3));
    }

    #[test]
    fn delays_add_up_to_the_frame_times() {
        for fps in [1u32, 24, 25, 30, 60] {
            let total: u64 = (0..fps as u64 * 3).map(|k| frame_delay_cs(k, fps) as u64).sum();
            assert_eq!(total, 300, "3 s at {fps} fps");
        }
        assert_eq!(frame_delay_cs(0, 25), 4);
    }
}
