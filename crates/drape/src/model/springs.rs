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
        let l2 = limit * limit;
        (0..self.len()).find(|&s| {
            let d = positions[self.b[s] as usize] - positions[self.a[s] as usize];
            let r = self.rest[s];
            // `!(a <= b)` also catches NaN. The length as the force law (and
            // the fused step's check) measures it.
            !(crate::forces::spring_law::length_squared(d.to_array()) <= l2 * r * r)
        })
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
