//! The self-intersection check: how many pairs of triangles that share no
//! vertex intersect (and, in `colliders`, how many cloth edges pass into a
//! collider). A cloth that passed through itself has such pairs; one
//! that only folded onto itself has none.
//!
//! Broad phase: a [`bvh::Bvh`] over the triangles' boxes, queried once per
//! triangle (O(n log n) on a cloth). Narrow phase: the exact closed
//! triangle–triangle test of [`triangle`], whose orientation predicates give
//! the sign of the exact determinant of the f32 inputs, so the count is the
//! same on every machine and thread count. Touching counts as intersecting;
//! pairs that share a vertex index are skipped, as are triangles with a
//! non-finite corner or a repeated index (see [`skipped_triangles`]).

pub mod bvh;
mod colliders;
mod expansion;
mod predicates;
pub mod triangle;

pub use colliders::count_collider_crossings;
pub use predicates::{orient2d, orient3d};
pub use triangle::{segment_intersects_triangle, triangles_intersect};

use crate::parallel;
use bvh::{Aabb, Bvh};
use glam::Vec3;

/// Triangles per parallel work item.
const CHUNK: usize = 512;

/// A triangle mesh prepared for intersection queries.
struct Check<'a> {
    positions: &'a [Vec3],
    triangles: &'a [[u32; 3]],
    bvh: Bvh,
    /// Per triangle: usable (indices in range, distinct, corners finite).
    usable: Vec<bool>,
}

impl<'a> Check<'a> {
    fn new(positions: &'a [Vec3], triangles: &'a [[u32; 3]]) -> Self {
        let usable: Vec<bool> = triangles.iter().map(|t| usable(positions, t)).collect();
        let boxes = triangles
            .iter()
            .zip(&usable)
            .map(|(t, &ok)| if ok { Aabb::of(&t.map(|v| positions[v as usize])) } else { Aabb::EMPTY })
            .collect();
        Check { positions, triangles, bvh: Bvh::build(boxes), usable }
    }

    /// Calls `f(u)` for every triangle u > t that intersects t and shares no vertex with it.
    fn for_each_hit(&self, t: usize, mut f: impl FnMut(u32)) {
        if !self.usable[t] {
            return;
        }
        let tri = self.triangles[t];
        let corners = tri.map(|v| self.positions[v as usize]);
        self.bvh.query(self.bvh.item_box(t as u32), |u| {
            let other = self.triangles[u as usize];
            if u as usize <= t || !self.usable[u as usize] || other.iter().any(|v| tri.contains(v)) {
                return;
            }
            if triangles_intersect(&corners, &other.map(|v| self.positions[v as usize])) {
                f(u);
            }
        });
    }
}

/// Indices in range and distinct, corners finite.
fn usable(positions: &[Vec3], t: &[u32; 3]) -> bool {
    let n = positions.len() as u32;
    t.iter().all(|&v| v < n && positions[v as usize].is_finite()) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2]
}

/// The number of pairs of triangles that share no vertex and intersect
/// (closed sets). Runs on all threads with the `parallel` feature; the count
/// does not depend on their number.
pub fn count_self_intersections(positions: &[Vec3], triangles: &[[u32; 3]]) -> usize {
    let check = Check::new(positions, triangles);
    let mut counts = vec![0u32; triangles.len()];
    parallel::for_each_chunk(&mut counts, CHUNK, |first, chunk| {
        for (k, c) in chunk.iter_mut().enumerate() {
            check.for_each_hit(first + k, |_| *c += 1);
        }
    });
    counts.iter().map(|&c| c as usize).sum()
}

/// The intersecting pairs (t, u), t < u, sorted, as [`count_self_intersections`] counts them.
pub fn self_intersecting_pairs(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<(u32, u32)> {
    let check = Check::new(positions, triangles);
    let mut out = Vec::new();
    for t in 0..triangles.len() {
        let first = out.len();
        check.for_each_hit(t, |u| out.push((t as u32, u)));
        out[first..].sort_unstable();
    }
    out
}

/// How many triangles the check skips: an index out of range, a repeated
/// index, or a non-finite corner.
pub fn skipped_triangles(positions: &[Vec3], triangles: &[[u32; 3]]) -> usize {
    triangles.iter().filter(|t| !usable(positions, t)).count()
}
