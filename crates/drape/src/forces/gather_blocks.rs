//! The per-vertex gather of [`SpringGather`], laid out for 16 vertices at
//! once: the vertices of a range that no grid stencil covers (mesh cloths)
//! in blocks of [`LANES`] consecutive ones, and each block's springs in slots,
//! slot k holding the k-th spring of every lane's gather row. A block has as
//! many slots as its longest row; the shorter rows are padded with springs
//! that pull with exactly +0 (stiffness and damping 0, rest length 1, the
//! vertex itself as the other end), and adding +0 changes no sum that starts
//! at +0. Each lane adds its springs in its row's order, so the forces are
//! the gather's bit for bit, while the spring law runs across the lanes in
//! vector registers. Lanes past the end of the range (in a part-filled last
//! block) read vertex `first` and are thrown away.

use super::gather::SpringGather;
use super::stencil::{LANES, Lane};
use crate::simd::Isa;
use crate::spring_law;
use glam::Vec3;
use std::ops::Range;

/// One range of vertices in blocks (see the module's documentation).
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct GatherBlocks {
    /// The vertices [first, first + len) of the model.
    pub first: usize,
    pub len: usize,
    /// Vertices of the model: every `other` is below it.
    points: usize,
    /// Block b's slots are `slots[b]..slots[b + 1]`.
    slots: Vec<u32>,
    /// The other end of each slot's spring, per lane (a vertex index).
    other: Vec<[u32; LANES]>,
    rest: Vec<Lane>,
    stiffness: Vec<Lane>,
    damping: Vec<Lane>,
}

impl GatherBlocks {
    /// The blocks of the vertices `range`, from the gather rows of `g`.
    /// `None` when the model is too large for the gathers' 32-bit offsets
    /// (over 715 million vertices), whose vertices then go one by one.
    pub fn build(g: &SpringGather, range: Range<usize>) -> Option<GatherBlocks> {
        let points = g.offsets.len() - 1;
        if 3 * points > i32::MAX as usize {
            return None;
        }
        let (first, len) = (range.start, range.len());
        let mut b = GatherBlocks { first, len, points, slots: vec![0], ..GatherBlocks::default() };
        for block in range.clone().step_by(LANES) {
            let lanes = block..(block + LANES).min(range.end);
            let depth = lanes.clone().map(|v| g.range(v).len()).max().unwrap_or(0);
            for k in 0..depth {
                let (mut other, mut rest, mut stiffness, mut damping) = ([first as u32; LANES], [1.0f32; LANES], [0.0f32; LANES], [0.0f32; LANES]);
                for (l, v) in lanes.clone().enumerate() {
                    other[l] = v as u32;
                    if let Some(s) = g.range(v).nth(k) {
                        (other[l], rest[l], stiffness[l], damping[l]) = (g.other[s], g.rest[s], g.stiffness[s], g.damping[s]);
                    }
                }
                b.other.push(other);
                b.rest.push(rest);
                b.stiffness.push(stiffness);
                b.damping.push(damping);
            }
            b.slots.push(b.other.len() as u32);
        }
        Some(b)
    }

    /// Global index of block `b`'s first vertex, and how many of its lanes are vertices.
    #[inline(always)]
    pub fn lanes(&self, b: usize) -> (usize, usize) {
        let g0 = self.first + b * LANES;
        (g0, (self.first + self.len - g0).min(LANES))
    }

    /// The spring force on each lane of block `b` [N], summed in each lane's
    /// gather order, and the largest squared ratio length / rest length of
    /// its springs (as [`super::gather::gather`] gives them); `xi`, `vi` are
    /// the block's own positions and velocities.
    ///
    /// # Panics
    /// When `x` or `v` has fewer points than the model these blocks were built for.
    #[inline(always)]
    pub fn forces(&self, isa: impl Isa, x: &[Vec3], v: &[Vec3], b: usize, xi: [&Lane; 3], vi: [&Lane; 3]) -> ([Lane; 3], Lane) {
        let (x, v): (&[f32], &[f32]) = (bytemuck::cast_slice(&x[..self.points]), bytemuck::cast_slice(&v[..self.points]));
        let mut acc = [[0.0f32; LANES]; 3];
        let mut longest2 = [0.0f32; LANES];
        for s in self.slots[b] as usize..self.slots[b + 1] as usize {
            let (other, rest, k, c) = (&self.other[s], &self.rest[s], &self.stiffness[s], &self.damping[s]);
            // SAFETY: every `other` is below `points` (built so), and x and v
            // hold exactly that many points, 3·points ≤ i32::MAX floats
            // (checked when built).
            let (xj, vj) = unsafe { (isa.gather3(x, other), isa.gather3(v, other)) };
            // Lanes outermost, so the compiler vectorises across them.
            for l in 0..LANES {
                let d = [xj[0][l] - xi[0][l], xj[1][l] - xi[1][l], xj[2][l] - xi[2][l]];
                let dv = [vj[0][l] - vi[0][l], vj[1][l] - vi[1][l], vj[2][l] - vi[2][l]];
                let (f, l2) = spring_law::force(d, dv, rest[l], k[l], c[l]);
                for q in 0..3 {
                    acc[q][l] += f[q];
                }
                let r2 = l2 / (rest[l] * rest[l]);
                longest2[l] = if r2 <= longest2[l] {
                    longest2[l]
                } else if r2.is_nan() {
                    f32::INFINITY
                } else {
                    r2
                };
            }
        }
        (acc, longest2)
    }
}

#[cfg(test)]
mod tests {
    use crate::forces::{ForceLayout, Forces, Inputs};
    use crate::*;

    /// A mesh whose vertex degrees vary: an n × n grid's triangles, less
    /// some, with a fan of extra triangles around one vertex, the vertices
    /// shuffled so rows mix far and near neighbours.
    fn ragged(n: u32, seed: u32) -> ClothSpec {
        let m = ModelBuilder::new().cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, n, n))).build().unwrap();
        let count = m.rest_positions.len();
        let mut r = crate::testing::Xorshift32::new(seed | 1);
        let mut rnd = move || r.next_u32();
        let mut order: Vec<u32> = (0..count as u32).collect();
        for i in (1..count).rev() {
            order.swap(i, rnd() as usize % (i + 1));
        }
        let positions = order.iter().map(|&v| m.rest_positions[v as usize]).collect();
        let mut new_index = vec![0u32; count];
        for (k, &v) in order.iter().enumerate() {
            new_index[v as usize] = k as u32;
        }
        let triangles = m.triangles.iter().enumerate().filter(|(t, _)| t % 7 != 3).map(|(_, t)| t.map(|v| new_index[v as usize])).collect();
        ClothSpec::mesh(positions, triangles)
    }

    /// Blocks give the gather's forces and stretch verdict bit for bit: two
    /// ragged meshes around a grid (two runs of blocks, part-filled last
    /// blocks), on 1, 2 and 3 threads, a stretched spring included.
    #[test]
    fn blocks_give_the_bits_of_the_gather() {
        for (n, threads) in [(9u32, 1usize), (23, 2), (40, 3)] {
            rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
                let model = ModelBuilder::new().cloth(ragged(n, n)).cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, 11, 7))).cloth(ragged(n + 3, 7 * n)).build().unwrap();
                let layout = ForceLayout::new(&model);
                assert_eq!(layout.block_runs(), 2, "a run of blocks on each side of the grid");
                let (mut x, v) = crate::testing::perturbed(&model, n);
                for stretch in [None, Some(1.2f32)] {
                    if stretch.is_some() {
                        x[5] += Vec3::new(0.2, 0.0, 0.0); // one vertex far out: its springs are long
                    }
                    let at = Inputs { x: &x, v: &v, inv_mass: &model.inv_mass, stretch2: stretch.map(|s| s * s) };
                    let (mut a, mut b) = (vec![Vec3::ZERO; x.len()], vec![Vec3::ZERO; x.len()]);
                    let ta = Forces::with_layout(layout.clone()).run(&model, at, &crate::forces::ForceSink, &mut a, &mut vec![(); x.len()]);
                    let tb = Forces::with_layout(ForceLayout::gather_only(&model)).run(&model, at, &crate::forces::ForceSink, &mut b, &mut vec![(); x.len()]);
                    assert!(a.iter().filter(|f| f.length() > 1e-3).count() > x.len() / 2, "springs should be loaded");
                    assert_eq!(ta, tb, "{n}, {threads} threads, stretch {stretch:?}");
                    assert_eq!(ta.overstretched, stretch.is_some(), "the stretched spring is seen");
                    for i in 0..x.len() {
                        assert_eq!(a[i].to_array().map(f32::to_bits), b[i].to_array().map(f32::to_bits), "{n}, {threads} threads: vertex {i}: {} vs {}", a[i], b[i]);
                    }
                }
            });
        }
    }
}
