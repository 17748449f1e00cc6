//! MP4 (H.264) by piping raw RGBA frames into `ffmpeg`.

use super::{EncoderSettings, commit, partial_path};
use crate::error::RenderError;
use image::RgbaImage;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::thread::JoinHandle;

pub struct Mp4Writer {
    path: PathBuf,
    partial: PathBuf,
    child: Option<Child>,
    stdin: Option<ChildStdin>,
    /// Collects ffmpeg's messages, so a full pipe never blocks it.
    stderr: Option<JoinHandle<String>>,
}

impl Mp4Writer {
    pub fn create(path: &Path, width: u32, height: u32, s: &EncoderSettings) -> Result<Mp4Writer, RenderError> {
        let partial = partial_path(path);
        let mut cmd = Command::new(&s.ffmpeg);
        cmd.args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y"]);
        cmd.args(["-f", "rawvideo", "-pixel_format", "rgba", "-video_size", &format!("{width}x{height}")]);
        cmd.args(["-framerate", &s.fps.to_string(), "-i", "pipe:0"]);
        // yuv420p (what players expect) needs even sides: pad odd ones by a pixel.
        cmd.args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "20"]);
        cmd.args(["-movflags", "+faststart", "-f", "mp4"]).arg(&partial);
        cmd.stdin(Stdio::piped()).stdout(Stdio::null()).stderr(Stdio::piped());
        let mut child = cmd.spawn().map_err(|e| RenderError::FfmpegMissing {
            path: path.to_path_buf(),
            program: s.ffmpeg.to_string_lossy().into_owned(),
            detail: e.to_string(),
        })?;
        let stdin = child.stdin.take();
        let stderr = child.stderr.take().map(|mut err| {
            std::thread::spawn(move || {
                let mut s = String::new();
                let _ = err.read_to_string(&mut s);
                s
            })
        });
        Ok(Mp4Writer { path: path.to_path_buf(), partial, child: Some(child), stdin, stderr })
    }

    pub fn push(&mut self, frame: &RgbaImage) -> Result<(), RenderError> {
        let Some(stdin) = self.stdin.as_mut() else { return Err(RenderError::write(&self.path, "the MP4 was already finished")) };
        if let Err(e) = stdin.write_all(frame.as_raw()) {
            // ffmpeg stopped reading: its own message says why.
            let detail = self.stop().unwrap_or_default();
            return Err(RenderError::Ffmpeg { path: self.path.clone(), detail: if detail.trim().is_empty() { e.to_string() } else { detail.trim().to_string() } });
        }
        Ok(())
    }

    /// Closes ffmpeg's input and waits for it; returns its messages.
    fn stop(&mut self) -> Option<String> {
        drop(self.stdin.take());
        let status = self.child.take().map(|mut c| c.wait());
        let messages = self.stderr.take().and_then(|h| h.join().ok()).unwrap_or_default();
        match status {
            Some(Ok(s)) if s.success() => None,
            Some(Ok(s)) => Some(format!("{} ({s})", messages.trim())),
            Some(Err(e)) => Some(format!("{e}: {}", messages.trim())),
            None => Some(messages),
        }
    }

    pub fn finish(mut self) -> Result<(), RenderError> {
        if let Some(detail) = self.stop() {
            let _ = std::fs::remove_file(&self.partial);
            return Err(RenderError::Ffmpeg { path: self.path.clone(), detail });
        }
        commit(&self.partial, &self.path)
    }
}

impl Drop for Mp4Writer {
    fn drop(&mut self) {
        if self.child.is_some() {
            if let Some(c) = self.child.as_mut() {
                let _ = c.kill();
            }
            let _ = self.stop();
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}
