//! Springs as structure of arrays, and their per-vertex gather view.

use crate::topology::SpringKind;
use glam::Vec3;

/// Every spring once. All arrays have the same length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Springs {
    pub a: Vec<u32>,
    pub b: Vec<u32>,
    /// Rest length [m].
    pub rest: Vec<f32>,
    /// Stiffness k [N/m].
    pub stiffness: Vec<f32>,
    /// Dashpot coefficient c [N·s/m].
    pub damping: Vec<f32>,
    pub kind: Vec<SpringKind>,
}

impl Springs {
    pub fn len(&self) -> usize {
        self.a.len()
    }
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }
    pub fn count(&self, kind: SpringKind) -> usize {
        self.kind.iter().filter(|&&k| k == kind).count()
    }
    pub fn mean_rest_length(&self, kind: SpringKind) -> f32 {
        let (mut sum, mut n) = (0.0f64, 0usize);
        for (r, k) in self.rest.iter().zip(&self.kind) {
            if *k == kind {
                sum += *r as f64;
                n += 1;
            }
        }
        if n == 0 { 0.0 } else { (sum / n as f64) as f32 }
    }
    pub(crate) fn push(&mut self, a: u32, b: u32, rest: f32, k: f32, c: f32, kind: SpringKind) {
        self.a.push(a);
        self.b.push(b);
        self.rest.push(rest);
        self.stiffness.push(k);
        self.damping.push(c);
        self.kind.push(kind);
    }
    /// The first spring (in order) longer than `limit` × its rest length, or
    /// whose length is not finite: a comparison of squared lengths, with no
    /// square root or division per spring.
    pub fn first_overstretched(&self, positions: &[Vec3], limit: f32) -> Option<usize> {
        self.first_overstretched_among(positions, limit, 0..self.len())
    }

    /// [`Self::first_overstretched`] among the springs `range`. Chunks of
    /// springs are searched in parallel (the end of every frame waits for
    /// this check); the answer is the first chunk's find, whatever the
    /// thread count.
    pub(crate) fn first_overstretched_among(&self, positions: &[Vec3], limit: f32, range: std::ops::Range<usize>) -> Option<usize> {
        /// Springs per parallel work item.
        const CHUNK: usize = 16384;
        let limit2 = limit * limit;
        let mut found = vec![None; range.len().div_ceil(CHUNK)];
        crate::parallel::for_each_chunk(&mut found, 1, |k, out| {
            let first = range.start + k * CHUNK;
            out[0] = first_too_long(self, positions, first..(first + CHUNK).min(range.end), limit2);
        });
        found.into_iter().flatten().next()
    }

    /// Largest ratio current length / rest length, and the spring where it occurs.
    pub fn max_stretch(&self, positions: &[Vec3]) -> (f32, usize) {
        let mut best = (0.0f32, 0usize);
        for s in 0..self.len() {
            let l = (positions[self.a[s] as usize] - positions[self.b[s] as usize]).length();
            let r = l / self.rest[s];
            // `!(r <= best)` also catches NaN.
            if !(r <= best.0) {
                best = (r, s);
                if r.is_nan() {
                    break;
                }
            }
        }
        best
    }
}

/// The springs seen from each vertex: row `v` lists every spring touching `v`
/// with the other end, sorted by the other end's index. Summing a row in order
/// gives the spring force on `v` with no write conflicts and a fixed order of
/// additions, whatever the number of threads.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SpringGather {
    pub offsets: Vec<u32>,
    pub other: Vec<u32>,
    pub rest: Vec<f32>,
    pub stiffness: Vec<f32>,
    pub damping: Vec<f32>,
}

impl SpringGather {
    pub fn build(vertex_count: usize, springs: &Springs) -> SpringGather {
        let mut entries: Vec<(u32, u32, u32)> = Vec::with_capacity(2 * springs.len());
        for s in 0..springs.len() {
            entries.push((springs.a[s], springs.b[s], s as u32));
            entries.push((springs.b[s], springs.a[s], s as u32));
        }
        entries.sort_unstable();
        let mut g = SpringGather { offsets: vec![0; vertex_count + 1], ..Default::default() };
        for &(v, o, s) in &entries {
            g.offsets[v as usize + 1] += 1;
            g.other.push(o);
            g.rest.push(springs.rest[s as usize]);
            g.stiffness.push(springs.stiffness[s as usize]);
            g.damping.push(springs.damping[s as usize]);
        }
        for v in 0..vertex_count {
            g.offsets[v + 1] += g.offsets[v];
        }
        g
    }
    #[inline]
    pub fn range(&self, v: usize) -> std::ops::Range<usize> {
        self.offsets[v] as usize..self.offsets[v + 1] as usize
    }
    /// True when `a` and `b` are joined by a spring of any kind.
    pub fn connected(&self, a: u32, b: u32) -> bool {
        self.other[self.range(a as usize)].binary_search(&b).is_ok()
    }
}

crate::simd::multiversion! {
    /// The first spring of `range` longer than √`limit2` times its rest
    /// length, its length measured as the force law (and the fused step's
    /// check) measures it. A kernel of its own, so the law's fused
    /// multiply–adds are instructions, not calls, where the processor has them.
    fn first_too_long(springs: &Springs, positions: &[Vec3], range: std::ops::Range<usize>, limit2: f32) -> Option<usize> => first_too_long_body
}

#[inline(always)]
fn first_too_long_body(_: impl crate::simd::Isa, springs: &Springs, positions: &[Vec3], mut range: std::ops::Range<usize>, limit2: f32) -> Option<usize> {
    range.find(|&s| {
        let d = positions[springs.b[s] as usize] - positions[springs.a[s] as usize];
        crate::forces::spring_law::too_long(crate::forces::spring_law::length_squared(d.to_array()), springs.rest[s], limit2)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_overstretched_is_the_first_in_order_across_the_parallel_chunks() {
        // 40 000 unit springs along x, three chunks of the parallel search.
        let n = 40_001;
        let mut positions: Vec<Vec3> = (0..n).map(|i| Vec3::new(i as f32, 0.0, 0.0)).collect();
        let mut sp = Springs::default();
        for i in 0..n as u32 - 1 {
            sp.push(i, i + 1, 1.0, 1.0, 0.0, SpringKind::Structural);
        }
        assert_eq!(sp.first_overstretched(&positions, 2.0), None);
        // Stretch springs in the third and second chunks: the second's is first.
        positions[35_000].y = 5.0;
        assert_eq!(sp.first_overstretched(&positions, 2.0), Some(34_999));
        positions[20_000].z = 3.0;
        assert_eq!(sp.first_overstretched(&positions, 2.0), Some(19_999));
        // A NaN position counts as overstretched, before the others.
        positions[100].x = f32::NAN;
        assert_eq!(sp.first_overstretched(&positions, 2.0), Some(99));
        // The same answer on one thread.
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        assert_eq!(one.install(|| sp.first_overstretched(&positions, 2.0)), Some(99));
    }
}
