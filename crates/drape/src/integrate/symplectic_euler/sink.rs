//! The fused step's [`Sink`]: each vertex advanced by symplectic Euler and
//! its contacts resolved as soon as its force is known.

use crate::collide::ContactQuery;
use crate::forces::{LANES, Lane, Sink, Tally};
use crate::simd::Isa;
use glam::Vec3;
use std::ops::Range;

/// Advances vertices by symplectic Euler: v' = v + (f/m)·dt, x' = x + v'·dt,
/// then applies the cloth–object response to the free vertices that may be
/// in contact (the same per-vertex code as the solver's separate response pass);
/// writes x' [m] and v' [m/s].
pub(super) struct AdvanceSink<'a> {
    pub dt: f32,
    pub inv_mass: &'a [f32],
    pub contacts: Option<&'a ContactQuery<'a>>,
}

impl Sink for AdvanceSink<'_> {
    type A = Vec3;
    type B = Vec3;
    #[inline(always)]
    fn lanes<I: Isa>(&self, isa: I, xo: &mut [Vec3], vo: &mut [Vec3], acc: &mut Tally, start: usize, g0: usize, lanes: Range<usize>, f: &[Lane; 3], x: [&Lane; 3], v: [&Lane; 3], w: &Lane) {
        let dt = self.dt;
        let (mut xn, mut vn) = ([[0.0f32; LANES]; 3], [[0.0f32; LANES]; 3]);
        // Lanes outermost, so the compiler vectorises across them.
        let ([fx, fy, fz], [x0, x1, x2], [v0, v1, v2]) = (f, x, v);
        for l in 0..LANES {
            let (vx, vy, vz) = (v0[l] + fx[l] * w[l] * dt, v1[l] + fy[l] * w[l] * dt, v2[l] + fz[l] * w[l] * dt);
            (vn[0][l], vn[1][l], vn[2][l]) = (vx, vy, vz);
            (xn[0][l], xn[1][l], xn[2][l]) = (x0[l] + vx * dt, x1[l] + vy * dt, x2[l] + vz * dt);
        }
        let k0 = g0 as isize - start as isize;
        // Free vertices of the block that may touch a collider.
        let mut todo = 0;
        if let Some(contacts) = self.contacts {
            let free = isa.mask_nonzero(w);
            let in_range = ((1u32 << lanes.end) - 1) & !((1u32 << lanes.start) - 1);
            let near = contacts.candidates(isa, [&xn[0], &xn[1], &xn[2]]);
            // All at once where it can; the lanes it hands back go one by one below.
            todo = contacts.resolve_block(isa, near.any & free & in_range, &near, x, &mut xn, &mut vn, &mut acc.contacts);
        }
        if lanes == (0..LANES) {
            // The usual case, a whole block: interleaved stores of 16 vertices.
            let k0 = k0 as usize;
            interleave(isa, &xn, &mut xo[k0..k0 + LANES]);
            interleave(isa, &vn, &mut vo[k0..k0 + LANES]);
        } else {
            for l in lanes.clone() {
                let k = (k0 + l as isize) as usize;
                xo[k] = Vec3::new(xn[0][l], xn[1][l], xn[2][l]);
                vo[k] = Vec3::new(vn[0][l], vn[1][l], vn[2][l]);
            }
        }
        // Every new value finite? Padding lanes hold zeros.
        let mut bad = false;
        for l in 0..LANES {
            for c in 0..3 {
                bad |= !(xn[c][l].is_finite() & vn[c][l].is_finite());
            }
        }
        acc.non_finite |= bad;
        let Some(contacts) = self.contacts else { return };
        // The rest one by one.
        while todo != 0 {
            let l = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            let k = (k0 + l as isize) as usize;
            contacts.resolve(Vec3::new(x[0][l], x[1][l], x[2][l]), &mut xo[k], &mut vo[k], &mut acc.contacts);
            acc.non_finite |= !(xo[k].is_finite() && vo[k].is_finite());
        }
    }
    #[inline(always)]
    fn one(&self, xo: &mut [Vec3], vo: &mut [Vec3], acc: &mut Tally, start: usize, i: usize, f: Vec3, x: Vec3, v: Vec3) {
        let a = f * self.inv_mass[i];
        let mut vn = v + a * self.dt;
        let mut xn = x + vn * self.dt;
        if let Some(c) = self.contacts.filter(|_| self.inv_mass[i] != 0.0) {
            c.resolve(x, &mut xn, &mut vn, &mut acc.contacts);
        }
        acc.non_finite |= !(xn.is_finite() && vn.is_finite());
        vo[i - start] = vn;
        xo[i - start] = xn;
    }
}

/// Writes lanes of x, y, z components as 16 consecutive vectors.
#[inline(always)]
fn interleave(isa: impl Isa, lanes: &[Lane; 3], out: &mut [Vec3]) {
    let flat: &mut [f32] = bytemuck::cast_slice_mut(out);
    let flat = flat.first_chunk_mut::<{ 3 * LANES }>().expect("16 vectors are 48 floats");
    isa.interleave3(&lanes[0], &lanes[1], &lanes[2], flat);
}
