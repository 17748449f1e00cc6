//! Checkpoints: the full state of a run, written atomically into its output
//! folder, from which `drape resume` continues bit-for-bit.
//!
//! # Format (version 3; versions 1 and 2 are read too)
//!
//! A binary file, little-endian throughout:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `DRAPECKP` |
//! | 4 | format version, `u32` (3; 1 for a file without run totals) |
//! | 8 | payload length in bytes, `u64` |
//! | payload | see below |
//! | 8 | FNV-1a 64 hash of the payload, `u64` |
//!
//! The payload, in order (strings are a `u64` byte length and UTF-8 bytes):
//! the writing drape's version (string); the scene's name, label and text
//! (strings) and the files it read (`u64` count, then path and text strings);
//! the model fingerprint (`u64`, see [`fingerprint`]); the run settings:
//! last frame (`u32`), format (`u8`: 0 obj, 1 ply, 2 glb), checkpoint
//! interval in frames (`u32`, 0 = none), self-intersection counting (`u8`);
//! the frame the state is at (`u32`); the state: time (`f64`), step (`u64`),
//! vertex count n (`u64`), n positions and n velocities (3 × `f32` each);
//! the frames an exporter keeps in memory (the GLB's: `u64` count, then n
//! positions per frame); from version 2, the run's totals so far
//! ([`RunTotals`]: strain and penetration as `f32` bits in a `u32`, the
//! counts as `u32`, the self-intersection maximum and its frame as `u64`);
//! from version 3, after those: the collider-crossing maximum and its frame
//! (`u64` each); the linear solves' steps, most iterations, largest
//! residual (`f32` bits), unconverged steps and most held contacts (`u32`
//! each) and iterations (`u64`); guaranteed contact's most pushed pairs,
//! pushed triangles, rounds and vertices cut short and its unmet conditions
//! (`u32` each), the first of these (`u8` kind: 0 none, 1 two vertices, 2 a
//! vertex and a collider; then two `u32`, 0 for none) and its frame's time
//! (`f64`); the first frames the maxima and the other figures cover (`u32`
//! each: not 0 when an earlier checkpoint of the run lacked them).
//!
//! Every count is checked against the bytes left before anything is
//! allocated, so a corrupt file is an error, never a huge allocation.

mod bytes;
mod fingerprint;
mod totals;

pub use fingerprint::{Fnv, fingerprint};
pub use totals::RunTotals;

use crate::export::Format;
use crate::scene::SceneSource;
use bytes::{DecodeError, Decoder, Encoder};
use drape::State;
use glam::Vec3;
use std::io::{self, Write};
use thiserror::Error;

/// The name of the checkpoint file in the output folder.
pub const CHECKPOINT_FILE_NAME: &str = "checkpoint.drape";
/// The first 8 bytes of every checkpoint.
pub const MAGIC: &[u8; 8] = b"DRAPECKP";
/// The format version this drape writes (a checkpoint with every run total).
pub const VERSION: u32 = 3;
/// The oldest format version this drape reads (no run totals).
pub const OLDEST_VERSION: u32 = 1;

/// How the run was asked to go; a resumed run goes on the same way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSettings {
    /// The last frame of the run (frames 0..=frames are written).
    pub frames: u32,
    pub format: Format,
    /// A checkpoint every this many frames (0: only when interrupted).
    pub checkpoint_every: u32,
    /// Count self-intersections after every frame (`--check-intersections`).
    pub check_intersections: bool,
}

impl RunSettings {
    /// Whether a checkpoint is due after `frame`: every `checkpoint_every`
    /// frames, and at the last.
    pub fn checkpoint_due(&self, frame: u32) -> bool {
        self.checkpoint_every > 0 && (frame % self.checkpoint_every == 0 || frame == self.frames)
    }
}

/// Everything needed to continue a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// The version of drape that wrote it.
    pub drape_version: String,
    pub source: SceneSource,
    /// [`fingerprint`] of the scene the run simulated.
    pub model_fingerprint: u64,
    pub run: RunSettings,
    /// The frame `state` is at; frames 0..=frame are written.
    pub frame: u32,
    pub state: State,
    /// Frames 0..=frame for exporters that keep them in memory (GLB), else empty.
    pub kept_frames: Vec<Vec<Vec3>>,
    /// The run's statistics up to `frame`; `None` from a version-1 file.
    pub totals: Option<RunTotals>,
}

/// Why a checkpoint cannot be read.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum CheckpointError {
    #[error("not a drape checkpoint (it does not start with `DRAPECKP`)")]
    NotACheckpoint,
    #[error("checkpoint format version {found}, but this drape ({}) reads versions {OLDEST_VERSION} to {VERSION} only; resume with the drape that wrote it", env!("CARGO_PKG_VERSION"))]
    Version { found: u32 },
    #[error("truncated: the file ends in the middle of {what}")]
    Truncated { what: &'static str },
    #[error("corrupt: its content does not match its checksum")]
    Corrupt,
    #[error("invalid: {0}")]
    Invalid(String),
}

impl From<DecodeError> for CheckpointError {
    fn from(e: DecodeError) -> Self {
        match e {
            DecodeError::Truncated { what } => CheckpointError::Truncated { what },
            DecodeError::Invalid(m) => CheckpointError::Invalid(m),
        }
    }
}

fn format_code(f: Format) -> u8 {
    match f {
        Format::Obj => 0,
        Format::Ply => 1,
        Format::Glb => 2,
    }
}

/// A checkpoint made of borrowed parts, to write one without copying the
/// state or the kept frames of a running simulation.
#[derive(Debug, Clone, Copy)]
pub struct CheckpointView<'a> {
    pub drape_version: &'a str,
    pub source: &'a SceneSource,
    pub model_fingerprint: u64,
    pub run: RunSettings,
    pub frame: u32,
    pub state: &'a State,
    pub kept_frames: &'a [Vec<Vec3>],
    /// Written as the current version with them, as version 1 without.
    pub totals: Option<&'a RunTotals>,
}

impl Checkpoint {
    /// Whether `scene`, rebuilt from this checkpoint's source by this drape,
    /// is the model the checkpoint's state belongs to; the error says why not.
    pub fn check_resumable(&self, scene: &crate::Scene) -> Result<(), String> {
        let built = fingerprint(scene);
        let n = scene.model.vertex_count();
        if built != self.model_fingerprint || self.state.positions.len() != n {
            return Err(format!(
                "this drape ({}) builds another model from the stored scene than drape {} did when it wrote the checkpoint (fingerprint {built:016x}, expected {:016x}); resume with that version",
                env!("CARGO_PKG_VERSION"),
                self.drape_version,
                self.model_fingerprint
            ));
        }
        let kept = if self.run.format == Format::Glb { self.frame as usize + 1 } else { 0 };
        if self.kept_frames.len() != kept || self.kept_frames.iter().any(|f| f.len() != n) {
            return Err(format!("invalid: it keeps {} frames for {} output at frame {}", self.kept_frames.len(), self.run.format.name(), self.frame));
        }
        Ok(())
    }

    pub fn view(&self) -> CheckpointView<'_> {
        CheckpointView {
            drape_version: &self.drape_version,
            source: &self.source,
            model_fingerprint: self.model_fingerprint,
            run: self.run,
            frame: self.frame,
            state: &self.state,
            kept_frames: &self.kept_frames,
            totals: self.totals.as_ref(),
        }
    }

    /// Writes the checkpoint; see [`CheckpointView::write`].
    pub fn write(&self, w: &mut impl Write) -> io::Result<()> {
        self.view().write(w)
    }
}

impl CheckpointView<'_> {
    /// Writes the checkpoint (header, payload, checksum). The payload is
    /// encoded twice, once to measure and hash it, so nothing big is copied.
    pub fn write(&self, w: &mut impl Write) -> io::Result<()> {
        let mut measure = Encoder::new(io::sink());
        self.payload(&mut measure)?;
        let version = if self.totals.is_some() { VERSION } else { OLDEST_VERSION };
        w.write_all(MAGIC)?;
        w.write_all(&version.to_le_bytes())?;
        w.write_all(&measure.len.to_le_bytes())?;
        self.payload(&mut Encoder::new(&mut *w))?;
        w.write_all(&measure.hash.finish().to_le_bytes())
    }

    fn payload<W: Write>(&self, e: &mut Encoder<W>) -> io::Result<()> {
        e.str(self.drape_version)?;
        let s = self.source;
        e.str(&s.name)?;
        e.str(&s.label)?;
        e.str(&s.text)?;
        e.u64(s.files.len() as u64)?;
        for (path, text) in &s.files {
            e.str(path)?;
            e.str(text)?;
        }
        e.u64(self.model_fingerprint)?;
        e.u32(self.run.frames)?;
        e.u8(format_code(self.run.format))?;
        e.u32(self.run.checkpoint_every)?;
        e.u8(self.run.check_intersections as u8)?;
        e.u32(self.frame)?;
        e.f64(self.state.time)?;
        e.u64(self.state.step)?;
        e.u64(self.state.positions.len() as u64)?;
        e.vec3s(&self.state.positions)?;
        e.vec3s(&self.state.velocities)?;
        e.u64(self.kept_frames.len() as u64)?;
        for f in self.kept_frames {
            e.vec3s(f)?;
        }
        if let Some(t) = self.totals {
            t.encode(e)?;
        }
        Ok(())
    }
}

impl Checkpoint {
    /// Reads a checkpoint from its bytes.
    pub fn read(bytes: &[u8]) -> Result<Checkpoint, CheckpointError> {
        if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
            return Err(CheckpointError::NotACheckpoint);
        }
        let mut d = Decoder::new(&bytes[MAGIC.len()..]);
        let found = d.u32("the header")?;
        if !(OLDEST_VERSION..=VERSION).contains(&found) {
            return Err(CheckpointError::Version { found });
        }
        let len = d.u64("the header")?;
        let payload = usize::try_from(len).ok().filter(|&n| n <= d.remaining()).ok_or(CheckpointError::Truncated { what: "the data" })?;
        let body = d.take(payload, "the data")?;
        let sum = d.u64("the checksum")?;
        if d.remaining() != 0 {
            return Err(CheckpointError::Invalid(format!("{} bytes follow the checksum", d.remaining())));
        }
        let mut h = Fnv::new();
        h.write(body);
        if h.finish() != sum {
            return Err(CheckpointError::Corrupt);
        }
        let c = Self::decode(&mut Decoder::new(body), found)?;
        Ok(c)
    }

    fn decode(d: &mut Decoder<'_>, version: u32) -> Result<Checkpoint, CheckpointError> {
        let drape_version = d.str("the drape version")?;
        let (name, label, text) = (d.str("the scene name")?, d.str("the scene label")?, d.str("the scene text")?);
        let n = d.count(16, "the scene's files")?;
        let mut files = Vec::with_capacity(n);
        for _ in 0..n {
            files.push((d.str("a file path")?, d.str("a file's text")?));
        }
        let model_fingerprint = d.u64("the model fingerprint")?;
        let frames = d.u32("the run settings")?;
        let format = match d.u8("the run settings")? {
            0 => Format::Obj,
            1 => Format::Ply,
            2 => Format::Glb,
            x => return Err(CheckpointError::Invalid(format!("unknown output format code {x}"))),
        };
        let checkpoint_every = d.u32("the run settings")?;
        // Exactly 0 or 1, so that what reads back writes back the same bytes
        // (found by fuzzing: 255 read as true was written back as 1).
        let check_intersections = match d.u8("the run settings")? {
            0 => false,
            1 => true,
            x => return Err(CheckpointError::Invalid(format!("the self-intersection flag is {x}, not 0 or 1"))),
        };
        let frame = d.u32("the frame index")?;
        let time = d.f64("the state")?;
        let step = d.u64("the state")?;
        let n = d.count(24, "the state")?;
        let positions = d.vec3s(n, "the positions")?;
        let velocities = d.vec3s(n, "the velocities")?;
        let k = d.count(n.saturating_mul(12), "the kept frames")?;
        let kept_frames = (0..k).map(|_| d.vec3s(n, "the kept frames")).collect::<Result<Vec<_>, _>>()?;
        let totals = if version >= 2 { Some(RunTotals::decode(d, version, frame)?) } else { None };
        if d.remaining() != 0 {
            return Err(CheckpointError::Invalid(format!("{} unread bytes at the end of the data", d.remaining())));
        }
        if frame > frames {
            return Err(CheckpointError::Invalid(format!("frame {frame} is past the run's last frame {frames}")));
        }
        if !(time.is_finite() && positions.iter().chain(&velocities).all(|v| v.is_finite())) {
            return Err(CheckpointError::Invalid("the state holds non-finite values".into()));
        }
        Ok(Checkpoint {
            drape_version,
            source: SceneSource { name, label, text, files },
            model_fingerprint,
            run: RunSettings { frames, format, checkpoint_every, check_intersections },
            frame,
            state: State { positions, velocities, time, step },
            kept_frames,
            totals,
        })
    }
}

#[cfg(test)]
mod tests;
