//! The vectorised spring kernel for grid cloths, band by band and row by row.
//!
//! A grid cloth is cut into bands of rows, each an independent work item
//! with buffers of its own. A band walks its rows, starting two rows above
//! its first (the halo). For row r it (1) copies row r + 2 of the positions
//! and velocities into a ring of three structure-of-arrays rows; (2) computes
//! the force of every spring starting in row r, once, at its lower-index end,
//! for the six forward neighbour offsets (+1, +2, nx−1, nx, nx+1, 2·nx) into
//! a ring of force rows per offset, as deep as its backward springs reach
//! (`DEPTH`; of the two halo rows, only the springs that reach the band);
//! (3) if r is the band's own, sums for each of its vertices minus its six
//! backward springs (rows r − 2 … r) and plus its six forward ones, and hands
//! the total to a [`Sink`]. Sixteen vertices go at once; the rings (about
//! 33 KB at 128 columns, with the spring parameters of a row about the size
//! of the level-1 data cache) stay in the L1 cache.
//! Every ring row starts a cache line ([`Aligned`]), so no block written
//! straddles two lines.
//!
//! The arithmetic is [`crate::spring_law`], in the order of
//! [`super::springs::gather`], its fused multiply–adds only where the law
//! writes `mul_add`: a spring's force seen from its other end is the exact
//! negation (IEEE subtraction and multiplication are sign-symmetric, and so
//! is the fused multiply–add: fma(−a, −b, c) = fma(a, b, c) and
//! fma(−a, b, −c) = −fma(a, b, c) under round-to-nearest), a missing spring
//! (k = c = 0, across the border, or a padding lane) contributes an exact
//! zero, and lane-wise IEEE operations give the same bits at every vector
//! width. So the stencil
//! gives exactly the gather's bits, whatever the processor or the banding:
//! the gather is its oracle in the tests.

use super::Context;
use crate::aligned::Aligned;
use crate::spring_law;
use super::sink::Sink;
use super::grid_stencil::GridStencil;
use crate::simd::Isa;
use std::ops::Range;

/// Lanes per block.
pub(crate) const LANES: usize = super::grid_stencil::BLOCK;
pub(crate) type Lane = [f32; LANES];

/// Rows in the state ring; a fourth row stays zero and stands for the rows past the cloth.
const RING: usize = 3;

/// Rows kept of the forces of each forward offset (+1, +2, nx−1, nx, nx+1,
/// 2·nx): as many as rows back its backward springs reach, plus one. One
/// more row, after them, stays zero and stands for the rows above the cloth.
/// (Keeping three of each would not fit the level-1 cache at 128 columns.)
const DEPTH: [usize; 6] = [1, 1, 2, 2, 2, 3];

/// Buffers of one band. Aligned to two cache lines, so that no two bands'
/// threads ever write to one line (the bands' scratch lies side by side in
/// a vector: one band's statistics would share a line with the next band's
/// ring pointers, read at every row).
#[derive(Debug, Clone, Default)]
#[repr(align(128))]
pub struct BandScratch {
    /// Ring of rows: position x, y, z, then velocity x, y, z.
    state: [Aligned; 6],
    /// `force[o][c]`: ring of rows of component c of the force of the spring
    /// from a vertex to its forward neighbour o.
    force: [[Aligned; 3]; 6],
    /// Contacts and checks of the band's last evaluation.
    pub(crate) tally: super::Tally,
    /// Time the band's last evaluation took [ns], when it was measured (0 otherwise).
    pub(crate) nanos: f32,
}

/// Where things are in the ring buffers: a row has `LANES` zeros of padding
/// on each side, so the neighbour loads at columns −2 … width + 1 stay in bounds.
#[derive(Debug, Clone, Copy)]
struct Ring {
    nx: usize,
    ny: usize,
    width: usize,
    stride: usize,
}

impl Ring {
    fn new(st: &GridStencil) -> Ring {
        let width = st.width as usize;
        Ring { nx: st.nx as usize, ny: st.ny as usize, width, stride: width + 2 * LANES }
    }
    /// State-ring buffer index of column 0 of cloth row `r`.
    #[inline(always)]
    fn row(&self, r: isize) -> usize {
        Self::slot(r, RING) * self.stride + LANES
    }
    /// Force-ring buffer index of column 0 of cloth row `r` for forward offset `o` (negative: above the cloth).
    #[inline(always)]
    fn force_row(&self, o: usize, r: isize) -> usize {
        Self::slot(r, DEPTH[o]) * self.stride + LANES
    }
    #[inline(always)]
    fn slot(r: isize, depth: usize) -> usize {
        if r < 0 { depth } else { r as usize % depth }
    }
    /// Length of a ring of `depth` rows and its zero row.
    fn len(&self, depth: usize) -> usize {
        (depth + 1) * self.stride
    }
}

crate::simd::multiversion! {
    /// Computes the forces on the rows `band` of the cloth and hands every
    /// vertex's total force to `sink`, whose outputs `out` start at global vertex `start`.
    pub(crate) fn band<S: Sink>(ctx: &Context, st: &GridStencil, band: Range<usize>, sc: &mut BandScratch, sink: &S, out: (&mut [S::A], &mut [S::B], usize)) => band_body
}

#[inline(always)]
fn band_body<I: Isa, S: Sink>(isa: I, ctx: &Context, st: &GridStencil, band: Range<usize>, sc: &mut BandScratch, sink: &S, out: (&mut [S::A], &mut [S::B], usize)) {
    let (oa, ob, start) = out;
    let ring = Ring::new(st);
    let rings = sc.state.iter_mut().map(|a| (a, RING)).chain(sc.force.iter_mut().zip(DEPTH).flat_map(|(f, d)| f.iter_mut().map(move |a| (a, d))));
    for (a, depth) in rings {
        let len = ring.len(depth);
        if a.len() != len {
            // Padding and the zero row are never written afterwards.
            *a = Aligned::zeroed(len);
        }
    }
    // Gathered on the stack and stored in the scratch once, at the end.
    let mut tally = super::Tally::default();
    let first = band.start.saturating_sub(2);
    load_row(isa, ctx, st, &ring, first, &mut sc.state);
    load_row(isa, ctx, st, &ring, first + 1, &mut sc.state);
    for r in first..band.end {
        load_row(isa, ctx, st, &ring, r + 2, &mut sc.state);
        // A halo row, `above` rows over the band, needs only the springs
        // reaching into the band's own rows (the band above owns, computes and
        // checks all of them): the offsets whose rings reach back that far.
        let above = band.start.saturating_sub(r);
        tally.overstretched |= springs_of_row(st, &ring, r, above, &sc.state, &mut sc.force, ctx.stretch2);
        if r >= band.start {
            finish_row(isa, ctx, st, &ring, r, sc, &mut tally, sink, (&mut *oa, &mut *ob, start));
        }
    }
    sc.tally = tally;
}

/// Copies row `r` of the positions and velocities into its ring slot
/// (zeros past the last row, where only missing springs look).
#[inline(always)]
fn load_row(isa: impl Isa, ctx: &Context, st: &GridStencil, ring: &Ring, r: usize, state: &mut [Aligned; 6]) {
    let at = ring.row(r as isize);
    let [px, py, pz, vx, vy, vz] = state;
    if r >= ring.ny {
        for a in [px, py, pz, vx, vy, vz] {
            a[at..at + ring.nx].fill(0.0);
        }
        return;
    }
    let g = st.base as usize + r * ring.nx;
    let cells = g..g + ring.nx;
    let (x, v) = (&ctx.x[cells.clone()], &ctx.v[cells]);
    isa.deinterleave3(bytemuck::cast_slice(x), &mut px[at..at + ring.nx], &mut py[at..at + ring.nx], &mut pz[at..at + ring.nx]);
    isa.deinterleave3(bytemuck::cast_slice(v), &mut vx[at..at + ring.nx], &mut vy[at..at + ring.nx], &mut vz[at..at + ring.nx]);
}

/// Forces of the springs from row `r` to their six forward neighbours; true
/// when `stretch2` is given and one is longer than √`stretch2` times its rest length.
#[inline(always)]
fn springs_of_row(st: &GridStencil, ring: &Ring, r: usize, above: usize, state: &[Aligned; 6], force: &mut [[Aligned; 3]; 6], stretch2: Option<f32>) -> bool {
    let (ri, w) = (r as isize, ring.width);
    let a0 = ring.row(ri);
    // Buffer index of the neighbour of column 0 for each forward offset.
    let (down, down2) = (ring.row(ri + 1), ring.row(ri + 2));
    let b0 = [a0 + 1, a0 + 2, down - 1, down, down + 1, down2];
    let here = blocks6(state, a0, w);
    let blocks = w / LANES;
    let mut over = false;
    for (o, (b0, out)) in b0.into_iter().zip(force.iter_mut()).enumerate().filter(|(o, _)| DEPTH[*o] > above) {
        let there = blocks6(state, b0, w);
        let p = st.params(r, o).map(|s| s.as_chunks::<LANES>().0);
        let [ox, oy, oz] = out;
        let f0 = ring.force_row(o, ri);
        let mut out = [&mut ox[f0..f0 + w], &mut oy[f0..f0 + w], &mut oz[f0..f0 + w]].map(|s| s.as_chunks_mut::<LANES>().0);
        // Two copies of the loop, so the one without the check does no extra work.
        match stretch2 {
            Some(s2) => {
                for b in 0..blocks {
                    // SAFETY: b < blocks = w / LANES, the length of every row:
                    // each is w floats (`[x..x + w]` here and in `blocks6`,
                    // `[x..][..w]` in `GridStencil::params`; or the slicing
                    // panics) cut by `as_chunks::<LANES>()` into w / LANES.
                    over |= unsafe { spring_block::<true>(&here, &there, &p, &mut out, b, s2) };
                }
            }
            None => {
                for b in 0..blocks {
                    // SAFETY: as above.
                    unsafe { spring_block::<false>(&here, &there, &p, &mut out, b, 0.0) };
                }
            }
        }
    }
    over
}

/// The blocks of `w` floats from buffer index `at` of each of the six state
/// arrays. Written out, not `array::from_fn`, which the compiler may leave
/// as a call at every row and offset (and a call clears the vector registers).
#[inline(always)]
fn blocks6(s: &[Aligned; 6], at: usize, w: usize) -> [&[Lane]; 6] {
    let b = |q: usize| s[q][at..at + w].as_chunks::<LANES>().0;
    [b(0), b(1), b(2), b(3), b(4), b(5)]
}

/// Forces of the springs of block `b` from `i` to `j` (position x, y, z and
/// velocity x, y, z blocks), with rest length, stiffness and damping `p`:
/// [`spring_law::force`] lane by lane, written to block `b` of `out`. True
/// when `CHECK` and a spring (rest length > 0: not a missing one) has
/// l² > `stretch2`·l₀² or a length that is not finite.
///
/// The 21 accesses are not bounds-checked: whether the compiler hoists the
/// checks of rows held in arrays out of the loop depends on unrelated code.
///
/// # Safety
/// `b` must be less than the length of every row in `i`, `j`, `p` and `out`.
#[inline(always)]
unsafe fn spring_block<const CHECK: bool>(i: &[&[Lane]; 6], j: &[&[Lane]; 6], p: &[&[Lane]; 3], out: &mut [&mut [Lane]; 3], b: usize, stretch2: f32) -> bool {
    #[inline(always)]
    fn at(row: &[Lane], b: usize) -> &Lane {
        // SAFETY: b < every row's length (`spring_block`'s contract).
        unsafe { row.get_unchecked(b) }
    }
    // Plain indexing, not `array::map`: whether the compiler inlines a
    // `map` into this, the hottest loop, depends on unrelated code.
    let (xi, yi, zi, ui, vi, wi) = (at(i[0], b), at(i[1], b), at(i[2], b), at(i[3], b), at(i[4], b), at(i[5], b));
    let (xj, yj, zj, uj, vj, wj) = (at(j[0], b), at(j[1], b), at(j[2], b), at(j[3], b), at(j[4], b), at(j[5], b));
    let (rest, k, c) = (at(p[0], b), at(p[1], b), at(p[2], b));
    let mut f = [[0.0f32; LANES]; 3];
    let mut over = false;
    for l in 0..LANES {
        let d = [xj[l] - xi[l], yj[l] - yi[l], zj[l] - zi[l]];
        let dv = [uj[l] - ui[l], vj[l] - vi[l], wj[l] - wi[l]];
        let (fl, l2) = spring_law::force(d, dv, rest[l], k[l], c[l]);
        (f[0][l], f[1][l], f[2][l]) = (fl[0], fl[1], fl[2]);
        if CHECK {
            over |= spring_law::too_long(l2, rest[l], stretch2);
        }
    }
    for (comp, out) in f.into_iter().zip(out.iter_mut()) {
        // SAFETY: as above.
        *unsafe { out.get_unchecked_mut(b) } = comp;
    }
    over
}

/// Sums the spring forces on row `r` and hands each vertex's total to the sink.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn finish_row<I: Isa, S: Sink>(isa: I, ctx: &Context, st: &GridStencil, ring: &Ring, r: usize, sc: &BandScratch, tally: &mut super::Tally, sink: &S, out: (&mut [S::A], &mut [S::B], usize)) {
    let (oa, ob, start) = out;
    let (ri, w) = (r as isize, ring.width);
    // Backward springs, most distant first (offsets 2nx, nx+1, nx, nx−1, 2, 1):
    // the force-ring index, for column 0, of the vertex each starts from.
    let fr = |o: usize, dr: isize| ring.force_row(o, ri - dr);
    let back = [fr(5, 2), fr(4, 1) - 1, fr(3, 1), fr(2, 1) + 1, fr(1, 0) - 2, fr(0, 0) - 1];
    let f = &sc.force;
    let backward: [[&[Lane]; 3]; 6] = std::array::from_fn(|k| {
        let o = 5 - k;
        std::array::from_fn(|c| f[o][c][back[k]..back[k] + w].as_chunks::<LANES>().0)
    });
    let forward: [[&[Lane]; 3]; 6] = std::array::from_fn(|o| {
        let at = fr(o, 0);
        std::array::from_fn(|c| f[o][c][at..at + w].as_chunks::<LANES>().0)
    });
    let [xs, ys, zs, us, vs, ws] = blocks6(&sc.state, ring.row(ri), w);
    let model = ctx.model;
    let blocks = w / LANES;
    // What makes `sum_block`'s unchecked reads sound: every row has `blocks` blocks.
    assert!(backward.iter().chain(&forward).flatten().all(|row| row.len() == blocks), "force rows are one padded row long");
    for b in 0..blocks {
        // SAFETY: b < blocks, the length of every row (asserted above).
        let spring = unsafe { sum_block(&backward, &forward, b) };
        let (x, v) = ([&xs[b], &ys[b], &zs[b]], [&us[b], &vs[b], &ws[b]]);
        let col = b * LANES;
        let g0 = st.base as usize + r * ring.nx + col;
        let valid = (ring.nx - col).min(LANES);
        // Masses of the block; padding lanes get zeros (no force, no motion).
        let (m, iw) = match (model.mass[g0..].first_chunk::<LANES>(), ctx.inv_mass[g0..].first_chunk::<LANES>()) {
            (Some(m), Some(iw)) if valid == LANES => (*m, *iw),
            _ => {
                let (mut m, mut iw) = ([0.0f32; LANES], [0.0f32; LANES]);
                m[..valid].copy_from_slice(&model.mass[g0..g0 + valid]);
                iw[..valid].copy_from_slice(&ctx.inv_mass[g0..g0 + valid]);
                (m, iw)
            }
        };
        let f = ctx.total_lanes(g0, 0..valid, &spring, v, &m);
        sink.lanes(isa, oa, ob, tally, start, g0, 0..valid, &f, x, v, &iw);
    }
}

/// The total spring force on block `b` of a row, in the gather's order:
/// minus the backward springs' forces seen from their other ends (most
/// distant first), then the forward springs' (nearest first).
///
/// The 36 reads are not bounds-checked: the compiler cannot hoist the
/// checks of rows it holds in an array.
///
/// # Safety
/// `b` must be less than the length of every row in `backward` and `forward`.
#[inline(always)]
unsafe fn sum_block(backward: &[[&[Lane]; 3]; 6], forward: &[[&[Lane]; 3]; 6], b: usize) -> [Lane; 3] {
    let mut acc = [[0.0f32; LANES]; 3];
    for o in backward {
        for c in 0..3 {
            // SAFETY: b < every row's length (the function's contract).
            let f = unsafe { o[c].get_unchecked(b) };
            for l in 0..LANES {
                acc[c][l] += -f[l];
            }
        }
    }
    for o in forward {
        for c in 0..3 {
            // SAFETY: as above.
            let f = unsafe { o[c].get_unchecked(b) };
            for l in 0..LANES {
                acc[c][l] += f[l];
            }
        }
    }
    acc
}
