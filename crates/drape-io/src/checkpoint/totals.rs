//! What a run has recorded up to its checkpoint, so that the summary of a
//! resumed run covers every frame, not only the resumed ones; the one place
//! where a frame's facts are added to the run's (the CLI and Python both).

use super::CheckpointError;
use super::bytes::{Decoder, Encoder};
use drape::contact::{GuaranteeStats, Unsaved};
use drape::{Model, SolveStats, State, StepReport};
use std::io::{self, Write};

/// The run's statistics up to a checkpoint's frame: maxima over frames,
/// and sums where a summary gives totals.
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
    /// Most cloth edges inside a collider in a frame, and that frame
    /// (counted with the self-intersections).
    pub max_crossings: u64,
    pub max_crossings_frame: u64,
    /// The implicit integrator's linear solves.
    pub solve: SolveStats,
    /// Guaranteed contact: the most of each per step, the conditions it
    /// could not meet, and the first of them.
    pub guaranteed: GuaranteeStats,
    /// The time of the frame that reported the first unmet condition [s].
    pub first_unsaved_time: f64,
    /// The first frame the strain, contact, marble and self-intersection
    /// maxima cover: 0, unless the run was resumed from a checkpoint
    /// (version 1) that did not keep them.
    pub maxima_from: u32,
    /// The first frame the crossing, solve and guaranteed-contact figures
    /// cover: 0, unless the run was resumed from a checkpoint (version 1
    /// or 2) that did not keep them.
    pub counted_from: u32,
}

impl RunTotals {
    /// The totals of a run starting at `state`.
    pub fn new(model: &Model, state: &State) -> RunTotals {
        RunTotals { max_strain: state.max_strain(model), ..RunTotals::default() }
    }

    /// The totals of a run resumed at `frame` (`state`) from a checkpoint
    /// without any (version 1): they count from there.
    pub fn resumed_without(model: &Model, state: &State, frame: u32) -> RunTotals {
        RunTotals { maxima_from: frame, counted_from: frame, ..RunTotals::new(model, state) }
    }

    /// Adds a frame that ended at `state`, whose steps' merged report is `r`.
    pub fn record(&mut self, model: &Model, state: &State, r: &StepReport) {
        self.max_strain = self.max_strain.max(state.max_strain(model));
        self.max_contacts = self.max_contacts.max(r.contacts.contacts);
        self.max_penetration = self.max_penetration.max(r.contacts.max_penetration);
        self.max_still_inside = self.max_still_inside.max(r.contacts.still_inside);
        self.max_marble_pairs = self.max_marble_pairs.max(r.marbles.overlapping_pairs);
        self.solve.merge(&r.solve);
        if self.guaranteed.first_unsaved.is_none() && r.guaranteed.first_unsaved.is_some() {
            self.first_unsaved_time = state.time;
        }
        self.guaranteed.merge(&r.guaranteed);
    }

    /// The first condition guaranteed contact could not meet, in words, and
    /// the time of the frame that reported it [s].
    pub fn first_unsaved(&self, model: &Model) -> Option<(String, f64)> {
        self.guaranteed.first_unsaved.map(|u| (u.describe(model), self.first_unsaved_time))
    }

    pub(super) fn encode<W: Write>(&self, e: &mut Encoder<W>) -> io::Result<()> {
        e.u32(self.max_strain.to_bits())?;
        e.u32(self.max_contacts)?;
        e.u32(self.max_penetration.to_bits())?;
        e.u32(self.max_still_inside)?;
        e.u32(self.max_marble_pairs)?;
        e.u64(self.max_intersections)?;
        e.u64(self.max_intersections_frame)?;
        e.u64(self.max_crossings)?;
        e.u64(self.max_crossings_frame)?;
        let s = &self.solve;
        for x in [s.steps, s.max_iterations, s.max_residual.to_bits(), s.unconverged, s.contacts] {
            e.u32(x)?;
        }
        e.u64(s.iterations)?;
        let g = &self.guaranteed;
        for x in [g.pushed_pairs, g.pushed_triangles, g.rounds, g.limited, g.unsaved] {
            e.u32(x)?;
        }
        let (kind, a, b) = match g.first_unsaved {
            None => (0, 0, 0),
            Some(Unsaved::Vertices(a, b)) => (1, a, b),
            Some(Unsaved::Collider { vertex, collider }) => (2, vertex, collider),
        };
        e.u8(kind)?;
        e.u32(a)?;
        e.u32(b)?;
        e.f64(self.first_unsaved_time)?;
        e.u32(self.maxima_from)?;
        e.u32(self.counted_from)
    }

    /// Reads the totals of a checkpoint of format `version` (2 or later) at
    /// `frame`; version 2 has no crossing, solve or guaranteed-contact
    /// figures, so those count from `frame`.
    pub(super) fn decode(d: &mut Decoder<'_>, version: u32, frame: u32) -> Result<RunTotals, CheckpointError> {
        let what = "the run totals";
        let mut t = RunTotals {
            max_strain: f32::from_bits(d.u32(what)?),
            max_contacts: d.u32(what)?,
            max_penetration: f32::from_bits(d.u32(what)?),
            max_still_inside: d.u32(what)?,
            max_marble_pairs: d.u32(what)?,
            max_intersections: d.u64(what)?,
            max_intersections_frame: d.u64(what)?,
            counted_from: frame,
            ..RunTotals::default()
        };
        if version >= 3 {
            t.max_crossings = d.u64(what)?;
            t.max_crossings_frame = d.u64(what)?;
            let mut u = [0u32; 5];
            for x in &mut u {
                *x = d.u32(what)?;
            }
            t.solve = SolveStats { steps: u[0], max_iterations: u[1], max_residual: f32::from_bits(u[2]), unconverged: u[3], contacts: u[4], iterations: d.u64(what)? };
            for x in &mut u {
                *x = d.u32(what)?;
            }
            let (kind, a, b) = (d.u8(what)?, d.u32(what)?, d.u32(what)?);
            let first_unsaved = match kind {
                // Written as 0, 0: anything else would not write back the same bytes.
                0 if (a, b) != (0, 0) => return Err(CheckpointError::Invalid(format!("the run totals name no unmet condition but vertices {a} and {b}"))),
                0 => None,
                1 => Some(Unsaved::Vertices(a, b)),
                2 => Some(Unsaved::Collider { vertex: a, collider: b }),
                x => return Err(CheckpointError::Invalid(format!("the run totals name an unmet condition of kind {x}, not 0, 1 or 2"))),
            };
            t.guaranteed = GuaranteeStats { pushed_pairs: u[0], pushed_triangles: u[1], rounds: u[2], limited: u[3], unsaved: u[4], first_unsaved };
            t.first_unsaved_time = d.f64(what)?;
            t.maxima_from = d.u32(what)?;
            t.counted_from = d.u32(what)?;
        }
        if !(t.max_strain.is_finite() && t.max_penetration.is_finite() && t.max_penetration >= 0.0 && t.solve.max_residual.is_finite() && t.first_unsaved_time.is_finite()) {
            return Err(CheckpointError::Invalid(format!(
                "the run totals hold a strain of {}, a penetration of {}, a residual of {} and a time of {}",
                t.max_strain, t.max_penetration, t.solve.max_residual, t.first_unsaved_time
            )));
        }
        if t.counted_from > frame || t.maxima_from > t.counted_from {
            return Err(CheckpointError::Invalid(format!("the run totals count from frames {} and {}, past each other or the checkpoint's frame {frame}", t.maxima_from, t.counted_from)));
        }
        Ok(t)
    }
}
