//! A second view of a grid cloth's springs, laid out for a vectorised
//! stencil: for each of the six "forward" neighbour offsets of a grid vertex
//! (+1, +2, nx−1, nx, nx+1, 2·nx in index space), the rest length, stiffness
//! and damping of the spring starting there, as flat arrays over the cloth's
//! rows, each row padded with zeros to a whole number of vector blocks
//! (zero also where no such spring exists). The backward neighbours read
//! the same arrays at the neighbour's place. Built once from [`Springs`], so
//! the values are bit-for-bit those of the general per-vertex gather.

use super::springs::Springs;
use std::ops::Range;

/// Lanes of the stencil's vector blocks; rows are padded to a multiple of it.
pub const BLOCK: usize = 16;

/// Stencil data of one grid cloth.
#[derive(Debug, Clone, PartialEq)]
pub struct GridStencil {
    /// First global vertex index of the cloth.
    pub base: u32,
    pub nx: u32,
    pub ny: u32,
    /// Index offsets of the six forward neighbours, in increasing order.
    pub forward: [u32; 6],
    /// Padded row length of the arrays: nx rounded up to a multiple of [`BLOCK`].
    pub width: u32,
    /// `rest[o][r·width + i]`, `stiffness[o][..]`, `damping[o][..]`: the spring
    /// from the vertex in row r, column i to the local vertex r·nx + i + forward[o].
    pub rest: [Vec<f32>; 6],
    pub stiffness: [Vec<f32>; 6],
    pub damping: [Vec<f32>; 6],
}

impl GridStencil {
    /// Builds the stencil of the cloth whose vertices are `vertices` (an
    /// nx × ny grid) from the springs in `springs` (the cloth's are those
    /// touching its vertices). `None` if a spring does not fit the stencil,
    /// or the grid is too small to have an interior.
    pub fn build(springs: &Springs, spring_range: Range<usize>, vertices: Range<u32>, nx: u32, ny: u32) -> Option<GridStencil> {
        if nx < 5 || ny < 5 {
            return None;
        }
        let n = (nx * ny) as usize;
        let forward = [1, 2, nx - 1, nx, nx + 1, 2 * nx];
        let width = (nx as usize).next_multiple_of(BLOCK);
        let zeros = || std::array::from_fn(|_| vec![0.0f32; width * ny as usize]);
        let mut st = GridStencil { base: vertices.start, nx, ny, forward, width: width as u32, rest: zeros(), stiffness: zeros(), damping: zeros() };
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
            let at = (a / nx) as usize * width + ai as usize;
            st.rest[o][at] = springs.rest[s];
            st.stiffness[o][at] = springs.stiffness[s];
            st.damping[o][at] = springs.damping[s];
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

    /// True when global vertex `i` belongs to this cloth.
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        let b = self.base as usize;
        i >= b && i < b + (self.nx * self.ny) as usize
    }
}
