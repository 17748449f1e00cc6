//! What becomes of a vertex's total force: a [`Store`] writes it into the
//! outputs of the chunk of vertices being processed.

use super::stencil::{LANES, Lane};
use glam::Vec3;
use std::ops::Range;

/// Receives total forces, one vertex or one block of stencil lanes at a time,
/// and writes into two output arrays whose chunk starts at global vertex `start`.
pub(crate) trait Store: Sync {
    type A: Send;
    type B: Send;
    /// Lanes `lanes` of the block starting at global vertex `g0`, with the
    /// block's forces, positions and velocities as lanes.
    #[allow(clippy::too_many_arguments)]
    fn lanes(&self, a: &mut [Self::A], b: &mut [Self::B], start: usize, g0: usize, lanes: Range<usize>, f: &[Lane; 3], x: [&Lane; 3], v: [&Lane; 3]);
    /// One vertex.
    #[allow(clippy::too_many_arguments)]
    fn one(&self, a: &mut [Self::A], b: &mut [Self::B], start: usize, i: usize, f: Vec3, x: Vec3, v: Vec3);
}

/// Writes forces [N].
pub(crate) struct ForceStore;

impl Store for ForceStore {
    type A = Vec3;
    type B = ();
    #[inline(always)]
    fn lanes(&self, a: &mut [Vec3], _: &mut [()], start: usize, g0: usize, lanes: Range<usize>, f: &[Lane; 3], _: [&Lane; 3], _: [&Lane; 3]) {
        for l in lanes {
            a[g0 + l - start] = Vec3::new(f[0][l], f[1][l], f[2][l]);
        }
    }
    #[inline(always)]
    fn one(&self, a: &mut [Vec3], _: &mut [()], start: usize, i: usize, f: Vec3, _: Vec3, _: Vec3) {
        a[i - start] = f;
    }
}

/// Advances vertices by symplectic Euler: v' = v + (f/m)·dt, x' = x + v'·dt;
/// writes x' [m] and v' [m/s].
pub(crate) struct SymplecticStore<'a> {
    pub dt: f32,
    pub inv_mass: &'a [f32],
}

impl Store for SymplecticStore<'_> {
    type A = Vec3;
    type B = Vec3;
    #[inline(always)]
    fn lanes(&self, xo: &mut [Vec3], vo: &mut [Vec3], start: usize, g0: usize, lanes: Range<usize>, f: &[Lane; 3], x: [&Lane; 3], v: [&Lane; 3]) {
        let w = &self.inv_mass[g0..g0 + LANES];
        let dt = self.dt;
        let (mut xn, mut vn) = ([[0.0f32; LANES]; 3], [[0.0f32; LANES]; 3]);
        for c in 0..3 {
            for l in 0..LANES {
                let a = f[c][l] * w[l];
                vn[c][l] = v[c][l] + a * dt;
                xn[c][l] = x[c][l] + vn[c][l] * dt;
            }
        }
        for l in lanes {
            let k = g0 + l - start;
            xo[k] = Vec3::new(xn[0][l], xn[1][l], xn[2][l]);
            vo[k] = Vec3::new(vn[0][l], vn[1][l], vn[2][l]);
        }
    }
    #[inline(always)]
    fn one(&self, xo: &mut [Vec3], vo: &mut [Vec3], start: usize, i: usize, f: Vec3, x: Vec3, v: Vec3) {
        let a = f * self.inv_mass[i];
        let vn = v + a * self.dt;
        vo[i - start] = vn;
        xo[i - start] = x + vn * self.dt;
    }
}
