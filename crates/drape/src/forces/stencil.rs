//! The vectorised spring kernel for grid cloths, band by band.
//!
//! A grid cloth is cut into bands of rows, each an independent work item
//! with buffers of its own: (1) copy the band's positions and velocities,
//! plus two rows of halo on each side, into structure-of-arrays form;
//! (2) compute the force of every spring once, at its lower-index end, for
//! the six forward neighbour offsets (+1, +2, nx−1, nx, nx+1, 2·nx) of each
//! vertex of the band and of the two rows above it; (3) for each vertex of
//! the band, sum minus its six backward springs and plus its six forward
//! ones, and hand the total to a [`Store`]. Sixteen vertices go at once.
//!
//! The arithmetic is that of [`super::springs::gather`], in the same order,
//! with no fused multiply–add: a spring's force seen from its other end is the
//! exact negation (IEEE subtraction and multiplication are sign-symmetric), a
//! missing spring (k = c = 0, across the border) contributes an exact zero,
//! and lane-wise add, mul, div and sqrt give the same bits at every vector
//! width. So the stencil gives exactly the gather's bits, whatever the
//! processor or the banding: the gather is its oracle in the tests.

use super::Context;
use super::store::Store;
use crate::model::GridStencil;
use std::ops::Range;

/// Lanes per block.
pub const LANES: usize = 16;
pub(crate) type Lane = [f32; LANES];

/// Buffers of one band.
#[derive(Debug, Clone, Default)]
pub struct BandScratch {
    pos: [Vec<f32>; 3],
    vel: [Vec<f32>; 3],
    /// `force[o][c][k]`: component c of the force of the spring from buffer
    /// vertex k to k + forward[o].
    force: [[Vec<f32>; 3]; 6],
    /// Contact statistics of the band's last evaluation.
    pub(crate) contacts: crate::collide::ContactStats,
}

/// The rows a band computes, and the layout of its buffers.
#[derive(Debug, Clone)]
struct Layout {
    nx: usize,
    /// Zeros before and after the filled rows, so every neighbour load is in bounds.
    pad: usize,
    /// First row copied into the buffers (two above the band, clipped).
    first_row: usize,
    /// Rows copied: the band and two rows of halo on each side, clipped.
    rows: Range<usize>,
}

impl Layout {
    fn new(st: &GridStencil, band: &Range<usize>) -> Layout {
        let (nx, ny) = (st.nx as usize, st.ny as usize);
        let first_row = band.start.saturating_sub(2);
        Layout { nx, pad: (2 * nx + 2).next_multiple_of(LANES), first_row, rows: first_row..(band.end + 2).min(ny) }
    }
    /// Buffer index of the cloth's local vertex `i`.
    #[inline(always)]
    fn at(&self, i: usize) -> usize {
        self.pad + i - self.first_row * self.nx
    }
    fn len(&self) -> usize {
        2 * self.pad + self.rows.len() * self.nx
    }
}

#[inline(always)]
fn lane(s: &[f32], at: usize) -> &Lane {
    // Callers stay within `pad` of the filled rows, which the padding covers.
    s[at..at + LANES].first_chunk::<LANES>().expect("stencil loads stay inside the padded buffers")
}

/// Blocks of LANES covering `range`: `(start, first_new_lane)`. A block
/// never starts past `limit − LANES` (the stencil's arrays end at `limit`), so
/// the last block may overlap its predecessor, and a short range gets one
/// block that begins before it; the lanes before `first_new_lane` were done
/// already or lie outside the range (recomputed lanes give the same bits).
fn blocks(range: Range<usize>, limit: usize) -> impl Iterator<Item = (usize, usize)> {
    let last = limit - LANES;
    (0..range.len().div_ceil(LANES)).map(move |b| {
        let nominal = range.start + b * LANES;
        let start = nominal.min(range.end.saturating_sub(LANES)).min(last);
        (start, nominal - start)
    })
}

crate::simd::multiversion! {
    /// Computes the forces on the rows `band` of the cloth and hands every
    /// vertex's total force to `store`, whose outputs `out` start at global vertex `start`.
    pub(crate) fn band<S: Store>(ctx: &Context, st: &GridStencil, band: Range<usize>, sc: &mut BandScratch, store: &S, out: (&mut [S::A], &mut [S::B], usize)) => band_body
}

#[inline(always)]
fn band_body<S: Store>(ctx: &Context, st: &GridStencil, band: Range<usize>, sc: &mut BandScratch, store: &S, out: (&mut [S::A], &mut [S::B], usize)) {
    let (x, v) = (ctx.x, ctx.v);
    let (oa, ob, start) = out;
    let lay = Layout::new(st, &band);
    sc.contacts = Default::default();
    let len = lay.len();
    for a in sc.pos.iter_mut().chain(sc.vel.iter_mut()).chain(sc.force.iter_mut().flatten()) {
        if a.len() != len {
            *a = vec![0.0; len];
        }
    }
    let nx = lay.nx;
    let base = st.base as usize;
    // (1) SoA copy of the filled rows.
    let filled = base + lay.rows.start * nx..base + lay.rows.end * nx;
    let (p0, p1) = (lay.pad, lay.pad + filled.len());
    for (src, dst) in [(&x[filled.clone()], &mut sc.pos), (&v[filled.clone()], &mut sc.vel)] {
        let [a, b, c] = dst;
        deinterleave(bytemuck::cast_slice(src), &mut a[p0..p1], &mut b[p0..p1], &mut c[p0..p1]);
    }
    // (2) Forward springs of the band and the two rows above it.
    let n = (st.nx * st.ny) as usize;
    let springs = lay.first_row * nx..band.end * nx;
    for o in 0..6 {
        for (i, _) in blocks(springs.clone(), n) {
            spring_block(st, &lay, &sc.pos, &sc.vel, o, i, &mut sc.force[o]);
        }
    }
    // (3) Per-vertex sums, handed to the store with the vertex's SoA state.
    let own = band.start * nx..band.end * nx;
    for (i, first_new) in blocks(own.clone(), n) {
        let spring = sum_block(st, &lay, &sc.force, i);
        let a = lay.at(i);
        let xs = [lane(&sc.pos[0], a), lane(&sc.pos[1], a), lane(&sc.pos[2], a)];
        let vs = [lane(&sc.vel[0], a), lane(&sc.vel[1], a), lane(&sc.vel[2], a)];
        let (g0, l1) = (base + i, LANES.min(own.end - i));
        let f = ctx.total_lanes(g0, first_new..l1, &spring, vs);
        store.lanes(oa, ob, &mut sc.contacts, start, g0, first_new..l1, &f, xs, vs);
    }
}

/// Splits x0 y0 z0 x1 y1 z1 ... into three arrays.
#[inline(always)]
fn deinterleave(src: &[f32], a: &mut [f32], b: &mut [f32], c: &mut [f32]) {
    for (((t, a), b), c) in src.chunks_exact(3).zip(a.iter_mut()).zip(b.iter_mut()).zip(c.iter_mut()) {
        *a = t[0];
        *b = t[1];
        *c = t[2];
    }
}

/// Forces of the springs from local vertices i..i+LANES to i+forward[o]..:
/// F = (k·(l − l₀) + c·(v_j − v_i)·n)·n.
#[inline(always)]
fn spring_block(st: &GridStencil, lay: &Layout, pos: &[Vec<f32>; 3], vel: &[Vec<f32>; 3], o: usize, i: usize, out: &mut [Vec<f32>; 3]) {
    let (a, b) = (lay.at(i), lay.at(i) + st.forward[o] as usize);
    let xi = [lane(&pos[0], a), lane(&pos[1], a), lane(&pos[2], a)];
    let vi = [lane(&vel[0], a), lane(&vel[1], a), lane(&vel[2], a)];
    let xj = [lane(&pos[0], b), lane(&pos[1], b), lane(&pos[2], b)];
    let vj = [lane(&vel[0], b), lane(&vel[1], b), lane(&vel[2], b)];
    let (rest, k, c) = (lane(&st.rest[o], i), lane(&st.stiffness[o], i), lane(&st.damping[o], i));
    let mut f = [[0.0f32; LANES]; 3];
    for l in 0..LANES {
        let dx = xj[0][l] - xi[0][l];
        let dy = xj[1][l] - xi[1][l];
        let dz = xj[2][l] - xi[2][l];
        let len = (dx * dx + dy * dy + dz * dz).sqrt();
        let inv = if len > 0.0 { 1.0 / len } else { 0.0 };
        let (nx, ny, nz) = (dx * inv, dy * inv, dz * inv);
        let rel = (vj[0][l] - vi[0][l]) * nx + (vj[1][l] - vi[1][l]) * ny + (vj[2][l] - vi[2][l]) * nz;
        let mag = k[l] * (len - rest[l]) + c[l] * rel;
        f[0][l] = mag * nx;
        f[1][l] = mag * ny;
        f[2][l] = mag * nz;
    }
    for (comp, out) in f.iter().zip(out.iter_mut()) {
        out[a..a + LANES].copy_from_slice(comp);
    }
}

/// The total spring force on local vertices i..i+LANES, in the gather's order.
#[inline(always)]
fn sum_block(st: &GridStencil, lay: &Layout, force: &[[Vec<f32>; 3]; 6], i: usize) -> [Lane; 3] {
    let mut acc = [[0.0f32; LANES]; 3];
    let a = lay.at(i);
    // Backward springs, most distant first: minus the force seen from the other end...
    for o in (0..6).rev() {
        let b = a - st.forward[o] as usize;
        for c in 0..3 {
            let f = lane(&force[o][c], b);
            for l in 0..LANES {
                acc[c][l] += -f[l];
            }
        }
    }
    // ...then forward springs, nearest first.
    for o in 0..6 {
        for c in 0..3 {
            let f = lane(&force[o][c], a);
            for l in 0..LANES {
                acc[c][l] += f[l];
            }
        }
    }
    acc
}
