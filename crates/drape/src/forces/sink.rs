//! What becomes of a vertex's total force: a [`Sink`] takes it as soon as
//! it is known. [`ForceSink`] writes it out; an integrator may bring its own
//! sink and advance the vertex right away (the fused symplectic Euler step).

use super::stencil::Lane;
use super::Tally;
use crate::simd::Isa;
use glam::Vec3;
use std::ops::Range;

/// Receives total forces, one vertex or one block of stencil lanes at a time,
/// and writes into two output arrays whose chunk starts at global vertex
/// `start`; `acc` gathers the contact statistics and checks of the work item.
pub(crate) trait Sink: Sync {
    type A: Send;
    type B: Send;
    /// Lanes `lanes` of the block starting at global vertex `g0`, with the
    /// block's forces, positions, velocities and inverse masses as lanes.
    #[allow(clippy::too_many_arguments)]
    fn lanes<I: Isa>(&self, isa: I, a: &mut [Self::A], b: &mut [Self::B], acc: &mut Tally, start: usize, g0: usize, lanes: Range<usize>, f: &[Lane; 3], x: [&Lane; 3], v: [&Lane; 3], w: &Lane);
    /// One vertex.
    #[allow(clippy::too_many_arguments)]
    fn one(&self, a: &mut [Self::A], b: &mut [Self::B], acc: &mut Tally, start: usize, i: usize, f: Vec3, x: Vec3, v: Vec3);
}

/// Writes forces [N].
pub(crate) struct ForceSink;

impl Sink for ForceSink {
    type A = Vec3;
    type B = ();
    #[inline(always)]
    fn lanes<I: Isa>(&self, _: I, a: &mut [Vec3], _: &mut [()], _: &mut Tally, start: usize, g0: usize, lanes: Range<usize>, f: &[Lane; 3], _: [&Lane; 3], _: [&Lane; 3], _: &Lane) {
        for l in lanes {
            a[g0 + l - start] = Vec3::new(f[0][l], f[1][l], f[2][l]);
        }
    }
    #[inline(always)]
    fn one(&self, a: &mut [Vec3], _: &mut [()], _: &mut Tally, start: usize, i: usize, f: Vec3, _: Vec3, _: Vec3) {
        a[i - start] = f;
    }
}
