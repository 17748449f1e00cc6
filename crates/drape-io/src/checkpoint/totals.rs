//! What a run has recorded up to its checkpoint, so that the summary of a
//! resumed run covers every frame, not only the resumed ones.

use super::CheckpointError;
use super::bytes::{Decoder, Encoder};
use std::io::{self, Write};

/// The run's statistics up to a checkpoint's frame: maxima over frames.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunTotals {
    /// Largest structural strain of any frame (dimensionless; negative if
    /// every frame was compressed).
    pub max_strain: f32,
    /// Most vertices in contact with a collider in a frame.
    pub max_contacts: u32,
    /// Deepest penetration found before the response [m], ≥ 0.
    pub max_penetration: f32,
    /// Most vertices left inside a collider after the response.
    pub max_still_inside: u32,
    /// Most overlapping marble pairs found in a step.
    pub max_marble_pairs: u32,
    /// Most self-intersecting triangle pairs in a frame, and that frame.
    pub max_intersections: u64,
    pub max_intersections_frame: u64,
}

impl RunTotals {
    pub(super) fn encode<W: Write>(&self, e: &mut Encoder<W>) -> io::Result<()> {
        e.u32(self.max_strain.to_bits())?;
        e.u32(self.max_contacts)?;
        e.u32(self.max_penetration.to_bits())?;
        e.u32(self.max_still_inside)?;
        e.u32(self.max_marble_pairs)?;
        e.u64(self.max_intersections)?;
        e.u64(self.max_intersections_frame)
    }

    pub(super) fn decode(d: &mut Decoder<'_>) -> Result<RunTotals, CheckpointError> {
        let what = "the run totals";
        let t = RunTotals {
            max_strain: f32::from_bits(d.u32(what)?),
            max_contacts: d.u32(what)?,
            max_penetration: f32::from_bits(d.u32(what)?),
            max_still_inside: d.u32(what)?,
            max_marble_pairs: d.u32(what)?,
            max_intersections: d.u64(what)?,
            max_intersections_frame: d.u64(what)?,
        };
        if !(t.max_strain.is_finite() && t.max_penetration.is_finite() && t.max_penetration >= 0.0) {
            return Err(CheckpointError::Invalid(format!("the run totals hold a strain of {} and a penetration of {}", t.max_strain, t.max_penetration)));
        }
        Ok(t)
    }
}
