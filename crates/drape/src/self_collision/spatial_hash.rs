//! The broad phase: a uniform spatial hash rebuilt from scratch for every
//! query set of positions.
//!
//! Space is cut into cubes whose side is the search distance d (the marble
//! diameter 2r) enlarged by a guard of 2⁻¹⁰, so that two points whose computed
//! distance is below d always lie in the same or in neighbouring cells, even
//! after rounding. Each cell hashes to one of a power-of-two number of buckets
//! (at least twice the point count); a parallel counting sort
//! ([`super::counting_sort`]) lays the point indices out bucket by bucket in
//! flat arrays, with a bucket's entries ordered by cell and index, so each
//! occupied cell is one contiguous run — no allocation per cell, no hash
//! map, cost linear in the number of points.
//!
//! The all-pairs search walks the runs: pairs within a run, then pairs with
//! the 13 neighbouring cells that come after it (a half stencil, so every pair
//! is met once and each cell is looked up about 13 times instead of 27 times
//! per point). A search around given points visits their 27 cells. Either way
//! only points really in the visited cell count (several cells may share a
//! bucket), and only those closer than d.
//!
//! Cell coordinates are computed in f64 and saturate at the i32 range: points
//! more than ~2·10⁹ cells from the origin share boundary cells and are still
//! found, only more slowly. Every result equals what the brute-force search
//! [`brute_force_pairs`] returns, bit for bit and in the same order.

use crate::parallel;
use glam::Vec3;

/// Relative enlargement of the cell over the search distance.
const GUARD: f64 = 1.0 / 1024.0;

/// The 13 neighbour offsets that come after (0, 0, 0) in (z, y, x) order.
const FORWARD: [[i32; 3]; 13] = [
    [1, 0, 0],
    [-1, 1, 0],
    [0, 1, 0],
    [1, 1, 0],
    [-1, -1, 1],
    [0, -1, 1],
    [1, -1, 1],
    [-1, 0, 1],
    [0, 0, 1],
    [1, 0, 1],
    [-1, 1, 1],
    [0, 1, 1],
    [1, 1, 1],
];

/// Reusable hash over a set of points.
#[derive(Debug, Clone, Default)]
pub struct SpatialHash {
    /// 1 / cell side [1/m], in f64.
    inv_cell: f64,
    /// The reach the hash was built for [m].
    reach: f32,
    /// Cell of each point.
    cells: Vec<[i32; 3]>,
    /// Packed cell of each point ([`pack`]).
    keys: Vec<u64>,
    /// Bucket of each point.
    bucket_of: Vec<u32>,
    /// `starts[b]..starts[b + 1]` is bucket b's range in `entries`.
    starts: Vec<u32>,
    /// Point indices, bucket by bucket, by cell key then index within a bucket.
    entries: Vec<u32>,
    /// Position of each point in `entries`.
    slot: Vec<u32>,
    /// 64 − log2(bucket count).
    shift: u32,
    /// Per work chunk of the all-pairs search: its pairs.
    chunk_pairs: Vec<Vec<(u32, u32)>>,
    /// Buffers of the counting sort.
    sort: super::counting_sort::SortScratch,
}

/// Points per work chunk of the all-pairs search.
const CHUNK: usize = 2048;

/// The cell coordinates packed in 21 bits each. Cells a multiple of 2²¹
/// apart share a key; that only adds candidates, which the distance test
/// rejects.
#[inline]
fn pack(c: [i32; 3]) -> u64 {
    const M: u64 = (1 << 21) - 1;
    (c[0] as u32 as u64 & M) | (c[1] as u32 as u64 & M) << 21 | (c[2] as u32 as u64 & M) << 42
}

/// Fibonacci hashing: the high bits of the product with 2⁶⁴/φ are well mixed
/// even for the runs of neighbouring cells a cloth occupies.
#[inline]
fn bucket(key: u64, shift: u32) -> usize {
    (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> shift) as usize
}

#[inline]
fn offset(c: [i32; 3], o: [i32; 3]) -> [i32; 3] {
    [c[0].wrapping_add(o[0]), c[1].wrapping_add(o[1]), c[2].wrapping_add(o[2])]
}

impl SpatialHash {
    /// Hashes `points` for searches of pairs closer than `reach` [m] (> 0).
    pub fn build(&mut self, points: &[Vec3], reach: f32) {
        let n = points.len();
        self.inv_cell = 1.0 / (reach as f64 * (1.0 + GUARD));
        self.reach = reach;
        let buckets = (2 * n).next_power_of_two().max(16);
        self.shift = 64 - buckets.trailing_zeros();
        let inv = self.inv_cell;
        // `as i32` saturates (and maps NaN to 0), which keeps the hash total.
        self.cells.resize(n, [0; 3]);
        parallel::for_each_chunk(&mut self.cells, CHUNK, |first, cells| {
            for (c, p) in cells.iter_mut().zip(&points[first..]) {
                *c = [p.x, p.y, p.z].map(|x| (x as f64 * inv).floor() as i32);
            }
        });
        self.keys.resize(n, 0);
        self.bucket_of.resize(n, 0);
        let (cells, shift) = (&self.cells, self.shift);
        let mut units = vec![(); n.div_ceil(CHUNK)];
        parallel::for_each_chunk2_with(&mut self.keys, &mut self.bucket_of, CHUNK, &mut units, |k, keys, buckets, _| {
            for ((key, b), c) in keys.iter_mut().zip(buckets.iter_mut()).zip(&cells[k * CHUNK..]) {
                *key = pack(*c);
                *b = bucket(*key, shift) as u32;
            }
        });
        super::counting_sort::sort(&self.bucket_of, &self.keys, buckets, &mut self.sort, &mut self.starts, &mut self.entries);
        self.slot.clear();
        self.slot.resize(n, 0);
        for (k, &i) in self.entries.iter().enumerate() {
            self.slot[i as usize] = k as u32;
        }
    }

    /// The run of points in the cell with key `key` (possibly empty). Buckets
    /// hold one or two cells as a rule, so a linear scan is the fastest.
    #[inline]
    fn run(&self, key: u64) -> &[u32] {
        let b = bucket(key, self.shift);
        let bucket = &self.entries[self.starts[b] as usize..self.starts[b + 1] as usize];
        let Some(lo) = bucket.iter().position(|&e| self.keys[e as usize] == key) else { return &[] };
        let len = bucket[lo..].iter().take_while(|&&e| self.keys[e as usize] == key).count();
        &bucket[lo..lo + len]
    }

    /// Calls `f(j)` for every hashed point j ≠ i with |points[j] − points[i]|
    /// < `distance`, in a fixed but unspecified order. `points` may differ
    /// from the hashed points by at most (reach − distance) / 2 each.
    #[inline]
    pub fn for_each_near(&self, points: &[Vec3], i: usize, distance: f32, mut f: impl FnMut(u32)) {
        debug_assert!(distance <= self.reach);
        let (c, p, d2) = (self.cells[i], points[i], distance * distance);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    for &j in self.run(pack(offset(c, [dx, dy, dz]))) {
                        if j as usize != i && (points[j as usize] - p).length_squared() < d2 {
                            f(j);
                        }
                    }
                }
            }
        }
    }

    /// The pairs of the runs whose first (lowest) point is in `lo..hi`,
    /// unsorted, into `out`. Runs are taken in point order, which on a cloth
    /// is spatially coherent, so the neighbouring cells are mostly in cache.
    fn pairs_of_runs(&self, points: &[Vec3], lo: usize, hi: usize, d2: f32, keep: &impl Fn(u32, u32) -> bool, out: &mut Vec<(u32, u32)>) {
        let key_at = |k: usize| self.keys[self.entries[k] as usize];
        let n = self.entries.len();
        let mut push = |i: u32, j: u32| {
            if (points[j as usize] - points[i as usize]).length_squared() < d2 {
                let pair = (i.min(j), i.max(j));
                if keep(pair.0, pair.1) {
                    out.push(pair);
                }
            }
        };
        for first in lo..hi {
            let (k, key) = (self.slot[first] as usize, self.keys[first]);
            if k > 0 && key_at(k - 1) == key {
                continue; // not the first point of its run
            }
            let mut e = k + 1;
            while e < n && key_at(e) == key {
                e += 1;
            }
            let run = &self.entries[k..e];
            for (a, &i) in run.iter().enumerate() {
                for &j in &run[a + 1..] {
                    push(i, j);
                }
            }
            let c = self.cells[first];
            for o in FORWARD {
                for &j in self.run(pack(offset(c, o))) {
                    for &i in run {
                        push(i, j);
                    }
                }
            }
        }
    }

    /// Every pair (i, j), i < j, with |points[j] − points[i]| < `distance`
    /// (at most the reach) and accepted by `keep(i, j)`, sorted, into `out`
    /// (cleared first). `points` must be the hashed points. Chunks of cells
    /// run in parallel; the final sort makes the result independent of them.
    pub fn pairs(&mut self, points: &[Vec3], distance: f32, keep: impl Fn(u32, u32) -> bool + Sync, out: &mut Vec<(u32, u32)>) {
        debug_assert!(distance <= self.reach);
        let d2 = distance * distance;
        let n = self.entries.len();
        let chunks = n.div_ceil(CHUNK).max(1);
        let mut bufs = std::mem::take(&mut self.chunk_pairs);
        bufs.resize_with(chunks, Vec::new);
        let this = &*self;
        parallel::for_each_chunk(&mut bufs[..chunks], 1, |c, buf| {
            buf[0].clear();
            this.pairs_of_runs(points, c * CHUNK, ((c + 1) * CHUNK).min(n), d2, &keep, &mut buf[0]);
        });
        out.clear();
        for b in &bufs[..chunks] {
            out.extend_from_slice(b);
        }
        self.chunk_pairs = bufs;
        out.sort_unstable();
    }

    /// Every pair (i, j), i < j, with |points[j] − points[i]| < `distance`,
    /// accepted by `keep`, with at least one end in `subset` (distinct
    /// indices), sorted and without duplicates, into `out` (cleared first).
    /// `points` may differ from the hashed points by at most
    /// (reach − distance) / 2 each.
    pub fn pairs_touching(&self, points: &[Vec3], subset: &[u32], distance: f32, keep: impl Fn(u32, u32) -> bool, out: &mut Vec<(u32, u32)>) {
        out.clear();
        for &i in subset {
            self.for_each_near(points, i as usize, distance, |j| {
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
