//! The blow-up guard: after every step, every position and velocity finite
//! and no spring stretched past `max_stretch` × its rest length; otherwise
//! [`StepError::BlowUp`] with the step, time, vertex, cause and a hint.
//!
//! Runaway stretch persists, so springs are looked at every
//! [`STRETCH_CHECK_INTERVAL`] steps and at the end of every batch of steps;
//! non-finite values after every step. A stepper that makes these checks on
//! the way (the fused symplectic Euler pass, nearly for free) says so in its
//! [`Checked`], and the guard then only names the culprit of what it flagged.

use crate::error::{BLOWUP_HINT, StepError};
use crate::forces::ForceLayout;
use crate::model::{Model, Springs};
use crate::state::State;
use glam::Vec3;

/// Steps between two checks of the stretch limit.
const STRETCH_CHECK_INTERVAL: u64 = 8;

/// Checks a stepper made on the way.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Checked {
    /// A new position or velocity (of a free vertex, before pins are set) is not finite.
    pub non_finite: bool,
    /// A spring of the start-of-step positions is longer than the stretch
    /// limit, or has a length that is not finite (looked for when a limit was given).
    pub overstretched_at_start: bool,
}

/// What the guard needs to know about the step just taken.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepDone<'a> {
    /// Its start-of-step positions.
    pub start: &'a [Vec3],
    /// The checks its stepper made on the way, if it made them.
    pub checked: Option<Checked>,
    /// Vertices were moved after the stepper (by the marbles or guaranteed contact).
    pub moved: bool,
    /// It was due to check the springs ([`Guard::stretch_due`]).
    pub stretch_due: bool,
    /// Its number, and its start time [s].
    pub step: u64,
    pub t0: f64,
}

/// The guard of one solver.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Guard {
    /// Dimensionless stretch limit (see [`crate::SolverSettings::max_stretch`]).
    pub max_stretch: f32,
}

impl Guard {
    /// Whether step number `step` checks the springs.
    pub fn stretch_due(step: u64) -> bool {
        step.is_multiple_of(STRETCH_CHECK_INTERVAL)
    }

    /// After step `s.step` (from `s.t0` to `state`): what the stepper
    /// checked, if anything, needs looking into, and values moved after it
    /// (by the marbles) are checked again; without its checks, everything,
    /// springs when due.
    pub fn after_step(&self, layout: &ForceLayout, model: &Model, state: &State, s: &StepDone) -> Result<(), StepError> {
        let StepDone { start, checked, moved, stretch_due, step, t0 } = *s;
        match checked {
            Some(c) => {
                if c.overstretched_at_start {
                    self.check_stretch(layout, model, start, step.saturating_sub(1), t0)?;
                }
                if c.non_finite || moved {
                    check_finite(state, step)?;
                }
                Ok(())
            }
            None => {
                check_finite(state, step)?;
                if stretch_due { self.check_stretch(layout, model, &state.positions, step, state.time) } else { Ok(()) }
            }
        }
    }

    /// Everything, on `state` after step `step`.
    pub fn full(&self, layout: &ForceLayout, model: &Model, state: &State, step: u64) -> Result<(), StepError> {
        check_finite(state, step)?;
        self.check_stretch(layout, model, &state.positions, step, state.time)
    }

    /// No spring of `positions` (the state after `step`, at `time`) past the stretch limit.
    fn check_stretch(&self, layout: &ForceLayout, model: &Model, positions: &[Vec3], step: u64, time: f64) -> Result<(), StepError> {
        // The quick test first; which spring, only when there is one.
        if !any_overstretched(layout, model, positions, self.max_stretch) {
            return Ok(());
        }
        let sp = &model.springs;
        let Some(s) = first_overstretched(sp, positions, self.max_stretch) else { return Ok(()) };
        let ratio = (positions[sp.a[s] as usize] - positions[sp.b[s] as usize]).length() / sp.rest[s];
        Err(StepError::BlowUp {
            step,
            time,
            vertex: sp.a[s],
            cause: format!("a {} spring stretched to {ratio:.1}x its rest length (limit {}x)", sp.kind[s].name(), self.max_stretch),
            hint: BLOWUP_HINT,
        })
    }
}

fn check_finite(state: &State, step: u64) -> Result<(), StepError> {
    if all_finite(&state.positions) && all_finite(&state.velocities) {
        return Ok(());
    }
    let fail = |vertex: usize, cause: String| StepError::BlowUp { step, time: state.time, vertex: vertex as u32, cause, hint: BLOWUP_HINT };
    for (i, (x, v)) in state.positions.iter().zip(&state.velocities).enumerate() {
        if !x.is_finite() {
            return Err(fail(i, format!("non-finite position {x}")));
        }
        if !v.is_finite() {
            return Err(fail(i, format!("non-finite velocity {v}")));
        }
    }
    Ok(())
}

/// Some spring is longer than `limit` times its rest length, or its length
/// is not finite: what [`first_overstretched`] finds, without saying which.
/// Grid cloths are checked in their stencil's layout (contiguous rows, so
/// several times faster), the other springs one by one; the cloths in parallel.
///
/// # Panics
/// If `positions` has fewer entries than the model has vertices.
pub(crate) fn any_overstretched(layout: &ForceLayout, model: &Model, positions: &[Vec3], limit: f32) -> bool {
    let stencils = layout.stencils();
    let limit2 = limit * limit;
    let mut next = 0;
    let mut others = Vec::new();
    for st in stencils {
        others.push(next..st.springs.start);
        next = st.springs.end;
    }
    others.push(next..model.springs.len());
    let mut found = vec![false; stencils.len() + 1];
    crate::parallel::for_each_chunk(&mut found, 1, |k, out| {
        out[0] = match stencils.get(k) {
            Some(st) => st.any_overstretched(positions, limit2),
            None => others.iter().any(|r| first_overstretched_among(&model.springs, positions, limit, r.clone()).is_some()),
        };
    });
    found.contains(&true)
}

/// The first spring (in order) longer than `limit` × its rest length, or
/// whose length is not finite: a comparison of squared lengths, with no
/// square root or division per spring.
pub(crate) fn first_overstretched(springs: &Springs, positions: &[Vec3], limit: f32) -> Option<usize> {
    first_overstretched_among(springs, positions, limit, 0..springs.len())
}

/// [`first_overstretched`] among the springs `range`. Chunks of springs are
/// searched in parallel (the end of every batch of steps waits for this
/// check); the answer is the first chunk's find, whatever the thread count.
pub(crate) fn first_overstretched_among(springs: &Springs, positions: &[Vec3], limit: f32, range: std::ops::Range<usize>) -> Option<usize> {
    /// Springs per parallel work item.
    const CHUNK: usize = 16384;
    let limit2 = limit * limit;
    let mut found = vec![None; range.len().div_ceil(CHUNK)];
    crate::parallel::for_each_chunk(&mut found, 1, |k, out| {
        let first = range.start + k * CHUNK;
        out[0] = first_too_long(springs, positions, first..(first + CHUNK).min(range.end), limit2);
    });
    found.into_iter().flatten().next()
}

crate::simd::multiversion! {
    /// The first spring of `range` longer than √`limit2` times its rest
    /// length, its length measured as the force law (and the fused step's
    /// check) measures it. A kernel of its own, so the law's fused
    /// multiply–adds are instructions, not calls, where the processor has them.
    fn first_too_long(springs: &Springs, positions: &[Vec3], range: std::ops::Range<usize>, limit2: f32) -> Option<usize> => first_too_long_body
}

#[inline(always)]
fn first_too_long_body(_: impl crate::simd::Isa, springs: &Springs, positions: &[Vec3], mut range: std::ops::Range<usize>, limit2: f32) -> Option<usize> {
    range.find(|&s| {
        let d = positions[springs.b[s] as usize] - positions[springs.a[s] as usize];
        crate::spring_law::too_long(crate::spring_law::length_squared(d.to_array()), springs.rest[s], limit2)
    })
}

/// True when no component is NaN or infinite: a branch-free pass over the
/// raw floats, cheap enough for every step.
fn all_finite(values: &[Vec3]) -> bool {
    finite_floats(bytemuck::cast_slice(values))
}

crate::simd::multiversion! {
    fn finite_floats(flat: &[f32]) -> bool => finite_floats_body
}

#[inline(always)]
fn finite_floats_body(_: impl crate::simd::Isa, flat: &[f32]) -> bool {
    flat.chunks(1024).all(|c| c.iter().fold(true, |ok, x| ok & x.is_finite()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::topology::SpringKind;

    #[test]
    fn first_overstretched_is_the_first_in_order_across_the_parallel_chunks() {
        // 40 000 unit springs along x, three chunks of the parallel search.
        let n = 40_001;
        let mut positions: Vec<Vec3> = (0..n).map(|i| Vec3::new(i as f32, 0.0, 0.0)).collect();
        let mut sp = Springs::default();
        for i in 0..n as u32 - 1 {
            sp.push(i, i + 1, 1.0, 1.0, 0.0, SpringKind::Structural);
        }
        assert_eq!(first_overstretched(&sp, &positions, 2.0), None);
        // Stretch springs in the third and second chunks: the second's is first.
        positions[35_000].y = 5.0;
        assert_eq!(first_overstretched(&sp, &positions, 2.0), Some(34_999));
        positions[20_000].z = 3.0;
        assert_eq!(first_overstretched(&sp, &positions, 2.0), Some(19_999));
        // A NaN position counts as overstretched, before the others.
        positions[100].x = f32::NAN;
        assert_eq!(first_overstretched(&sp, &positions, 2.0), Some(99));
        // The same answer on one thread.
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        assert_eq!(one.install(|| first_overstretched(&sp, &positions, 2.0)), Some(99));
    }
}
