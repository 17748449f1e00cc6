//! The broad phase: a uniform spatial hash rebuilt from scratch for every
//! query set of positions.
//!
//! Space is cut into cubes whose side is the search distance d (the marble
//! diameter 2r) enlarged by a guard of 2⁻¹⁰, so that two points whose computed
//! distance is below d always lie in the same or in neighbouring cells, even
//! after rounding. Each cell hashes to one of a power-of-two number of buckets
//! (at least twice the point count); a counting sort lays the point indices
//! out bucket by bucket in flat arrays, ascending within a bucket — no
//! allocation per cell, no hash map, cost linear in the number of points.
//! A query visits the 27 cells around a point and keeps the points that are
//! really in the visited cell (several cells may share a bucket, so no point is
//! seen twice) and closer than d.
//!
//! Cell coordinates are computed in f64 and saturate at the i32 range: points
//! more than ~2·10⁹ cells from the origin share boundary cells and are still
//! found, only more slowly. Every result equals what the brute-force search
//! [`brute_force_pairs`] returns, bit for bit and in the same order.

use glam::Vec3;

/// Relative enlargement of the cell over the search distance.
const GUARD: f64 = 1.0 / 1024.0;

/// Reusable hash over a set of points.
#[derive(Debug, Clone, Default)]
pub struct SpatialHash {
    /// 1 / cell side [1/m], in f64.
    inv_cell: f64,
    /// Squared search distance [m²].
    d2: f32,
    /// Cell of each point.
    cells: Vec<[i32; 3]>,
    /// `starts[b]..starts[b + 1]` is bucket b's range in `entries`.
    starts: Vec<u32>,
    /// Point indices, bucket by bucket, ascending within a bucket.
    entries: Vec<u32>,
    /// Bucket count − 1 (a power of two minus one).
    mask: u64,
}

#[inline]
fn bucket(c: [i32; 3], mask: u64) -> usize {
    let h = (c[0] as u32 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (c[1] as u32 as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ (c[2] as u32 as u64).wrapping_mul(0x1656_67B1_9E37_79F9);
    ((h ^ (h >> 29)) & mask) as usize
}

impl SpatialHash {
    /// Hashes `points` for searches of pairs closer than `distance` [m] (> 0).
    pub fn build(&mut self, points: &[Vec3], distance: f32) {
        let n = points.len();
        self.inv_cell = 1.0 / (distance as f64 * (1.0 + GUARD));
        self.d2 = distance * distance;
        let buckets = (2 * n).next_power_of_two().max(16);
        self.mask = buckets as u64 - 1;
        self.cells.clear();
        let inv = self.inv_cell;
        // `as i32` saturates (and maps NaN to 0), which keeps the hash total.
        self.cells.extend(points.iter().map(|p| [p.x, p.y, p.z].map(|x| (x as f64 * inv).floor() as i32)));
        self.starts.clear();
        self.starts.resize(buckets + 1, 0);
        for &c in &self.cells {
            self.starts[bucket(c, self.mask) + 1] += 1;
        }
        for b in 0..buckets {
            self.starts[b + 1] += self.starts[b];
        }
        self.entries.clear();
        self.entries.resize(n, 0);
        // Scatter with a moving cursor per bucket: `starts[b]` advances to the
        // end of bucket b, then the ranges are restored by shifting back.
        for (i, &c) in self.cells.iter().enumerate() {
            let b = bucket(c, self.mask);
            self.entries[self.starts[b] as usize] = i as u32;
            self.starts[b] += 1;
        }
        for b in (1..=buckets).rev() {
            self.starts[b] = self.starts[b - 1];
        }
        self.starts[0] = 0;
    }

    /// Calls `f(j)` for every hashed point j ≠ i closer than the search
    /// distance to point `i`, in a fixed but unspecified order.
    #[inline]
    pub fn for_each_near(&self, points: &[Vec3], i: usize, mut f: impl FnMut(u32)) {
        let (c, p) = (self.cells[i], points[i]);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let cell = [c[0].wrapping_add(dx), c[1].wrapping_add(dy), c[2].wrapping_add(dz)];
                    let b = bucket(cell, self.mask);
                    for &j in &self.entries[self.starts[b] as usize..self.starts[b + 1] as usize] {
                        if j as usize != i && self.cells[j as usize] == cell && (points[j as usize] - p).length_squared() < self.d2 {
                            f(j);
                        }
                    }
                }
            }
        }
    }

    /// Every pair (i, j), i < j, closer than the search distance and accepted
    /// by `keep(i, j)`, sorted, into `out` (cleared first). `points` must be
    /// the points the hash was built from.
    pub fn pairs(&self, points: &[Vec3], keep: impl Fn(u32, u32) -> bool, out: &mut Vec<(u32, u32)>) {
        out.clear();
        for i in 0..points.len() {
            let first = out.len();
            self.for_each_near(points, i, |j| {
                if j as usize > i && keep(i as u32, j) {
                    out.push((i as u32, j));
                }
            });
            out[first..].sort_unstable();
        }
    }

    /// Every pair (i, j), i < j, closer than the search distance, accepted by
    /// `keep`, with at least one end in `subset` (distinct indices), sorted and
    /// without duplicates, into `out` (cleared first).
    pub fn pairs_touching(&self, points: &[Vec3], subset: &[u32], keep: impl Fn(u32, u32) -> bool, out: &mut Vec<(u32, u32)>) {
        out.clear();
        for &i in subset {
            self.for_each_near(points, i as usize, |j| {
                let pair = (i.min(j), i.max(j));
                if keep(pair.0, pair.1) {
                    out.push(pair);
                }
            });
        }
        out.sort_unstable();
        out.dedup();
    }
}

/// The O(n²) oracle: every pair (i, j), i < j, with |p_i − p_j|² < d²
/// (computed as the hash computes it) and accepted by `keep`, sorted.
pub fn brute_force_pairs(points: &[Vec3], distance: f32, keep: impl Fn(u32, u32) -> bool) -> Vec<(u32, u32)> {
    let d2 = distance * distance;
    let mut out = Vec::new();
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            if (points[j] - points[i]).length_squared() < d2 && keep(i as u32, j as u32) {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}
