//! A second view of a grid cloth's springs, laid out for a vectorised
//! stencil: for each of the six "forward" neighbour offsets of a grid vertex
//! (+1, +2, nx−1, nx, nx+1, 2·nx in index space), the rest length, stiffness
//! and damping of the spring starting there, as flat arrays over the cloth's
//! rows, each row padded with zeros to a whole number of vector blocks
//! (zero also where no such spring exists). The backward neighbours read
//! the same arrays at the neighbour's place. Built once from [`Springs`], so
//! the values are bit-for-bit those of the general per-vertex gather.

use crate::model::Springs;
use crate::aligned::Aligned;
use glam::Vec3;
use std::ops::Range;

/// Lanes of the stencil's vector blocks; rows are padded to a multiple of it.
pub(crate) const BLOCK: usize = 16;

/// Stencil data of one grid cloth.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GridStencil {
    /// First global vertex index of the cloth.
    pub(crate) base: u32,
    pub(crate) nx: u32,
    pub(crate) ny: u32,
    /// Index offsets of the six forward neighbours, in increasing order.
    pub(crate) forward: [u32; 6],
    /// Padded row length of the arrays: nx rounded up to a multiple of [`BLOCK`].
    pub(crate) width: u32,
    /// Rest length [m], stiffness [N/m] and damping [N·s/m] of the springs,
    /// row after row: each row holds, for offset o = 0 … 5 and then for the
    /// three parameters, `width` values, the i-th for the spring from the
    /// vertex in column i to the local vertex r·nx + i + forward[o]. So a row
    /// of the stencil reads one contiguous, cache-line aligned stretch of
    /// memory (see [`Self::params`]).
    params: Aligned,
    /// The cloth's springs in [`Springs`]: exactly those this stencil holds.
    pub(crate) springs: Range<usize>,
}

impl GridStencil {
    /// Builds the stencil of the cloth whose vertices are `vertices` (an
    /// nx × ny grid) from the springs in `springs` (the cloth's are those
    /// touching its vertices). `None` if a spring does not fit the stencil,
    /// or the grid is too small to have an interior.
    pub(crate) fn build(springs: &Springs, spring_range: Range<usize>, vertices: Range<u32>, nx: u32, ny: u32) -> Option<GridStencil> {
        if nx < 5 || ny < 5 {
            return None;
        }
        let n = (nx * ny) as usize;
        let forward = [1, 2, nx - 1, nx, nx + 1, 2 * nx];
        let width = (nx as usize).next_multiple_of(BLOCK);
        let params = Aligned::zeroed(ny as usize * 6 * PARAMS * width);
        let mut st = GridStencil { base: vertices.start, nx, ny, forward, width: width as u32, params, springs: spring_range.clone() };
        let mut seen = vec![[false; 6]; n];
        for s in spring_range {
            let (a, b) = (springs.a[s] - vertices.start, springs.b[s] - vertices.start);
            let (a, b) = (a.min(b), a.max(b));
            let o = forward.iter().position(|&f| f == b - a)?;
            let (ai, bi) = (a % nx, b % nx);
            // The index offset must be the grid offset it stands for (no wrap-around).
            let di = bi as i64 - ai as i64;
            let expected = [1, 2, -1, 0, 1, 0][o];
            if di != expected || seen[a as usize][o] {
                return None;
            }
            seen[a as usize][o] = true;
            let (row, at) = ((a / nx) as usize, ai as usize);
            for (p, value) in [springs.rest[s], springs.stiffness[s], springs.damping[s]].into_iter().enumerate() {
                let i = st.param_index(row, o, p) + at;
                st.params[i] = value;
            }
        }
        // A grid built by `topology::grid_springs` gives every interior vertex
        // all twelve springs; anything else is not the grid this layout assumes.
        for j in 2..ny - 2 {
            for i in 2..nx - 2 {
                let v = (j * nx + i) as usize;
                for o in 0..6 {
                    if !seen[v][o] || !seen[v - forward[o] as usize][o] {
                        return None;
                    }
                }
            }
        }
        Some(st)
    }

    /// Where row `r`'s values of parameter `p` (0 rest length, 1 stiffness,
    /// 2 damping) for forward offset `o` start in `params`: a multiple of 16.
    #[inline(always)]
    fn param_index(&self, r: usize, o: usize, p: usize) -> usize {
        ((r * 6 + o) * PARAMS + p) * self.width as usize
    }

    /// Rest lengths, stiffnesses and dampings of the springs from row `r`
    /// along forward offset `o`: `width` values each.
    // Written out, not `array::from_fn`: see the stencil's `blocks6`.
    #[inline(always)]
    pub(crate) fn params(&self, r: usize, o: usize) -> [&[f32]; 3] {
        [self.param(r, o, 0), self.param(r, o, 1), self.param(r, o, 2)]
    }

    /// Parameter `p` (see [`Self::param_index`]) of the springs from row `r` along offset `o`.
    #[inline(always)]
    fn param(&self, r: usize, o: usize, p: usize) -> &[f32] {
        &self.params[self.param_index(r, o, p)..][..self.width as usize]
    }

    /// Some spring of this cloth, at global positions `x`, is longer than
    /// √`limit2` times its rest length, or its length is not finite: the test
    /// of [`crate::guard::first_overstretched`] for each of the cloth's springs,
    /// row by row and offset by offset in the stencil's layout (contiguous
    /// positions, so the compiler vectorises it; no gathers by index).
    pub(crate) fn any_overstretched(&self, x: &[Vec3], limit2: f32) -> bool {
        any_overstretched_rows(self, x, limit2)
    }
}

/// Parameters per spring in [`GridStencil::params`]: rest length, stiffness, damping.
const PARAMS: usize = 3;

crate::simd::multiversion! {
    fn any_overstretched_rows(st: &GridStencil, x: &[Vec3], limit2: f32) -> bool => any_overstretched_rows_body
}

#[inline(always)]
fn any_overstretched_rows_body(_: impl crate::simd::Isa, st: &GridStencil, x: &[Vec3], limit2: f32) -> bool {
    let (nx, base) = (st.nx as usize, st.base as usize);
    let cloth = &x[base..base + nx * st.ny as usize];
    let mut over = false;
    for r in 0..st.ny as usize {
        for (o, &f) in st.forward.iter().enumerate() {
            let a0 = r * nx;
            let b0 = (a0 + f as usize).min(cloth.len());
            // Columns whose neighbour along `o` lies in the cloth; the springs
            // past them do not exist (their rest length is 0 in the layout).
            let n = nx.min(cloth.len() - b0);
            let (xa, xb, rest) = (&cloth[a0..a0 + n], &cloth[b0..b0 + n], &st.param(r, o, 0)[..n]);
            for ((&a, &b), &l0) in xa.iter().zip(xb).zip(rest) {
                let l2 = crate::spring_law::length_squared((b - a).to_array());
                // Missing springs have rest length 0, which `too_long` skips.
                over |= crate::spring_law::too_long(l2, l0, limit2);
            }
        }
    }
    over
}
