//! Spring and dashpot forces, gathered per vertex.

use crate::model::Springs;
use crate::spring_law;
use glam::Vec3;

/// The springs seen from each vertex: row `v` lists every spring touching `v`
/// with the other end, sorted by the other end's index. Summing a row in order
/// gives the spring force on `v` with no write conflicts and a fixed order of
/// additions, whatever the number of threads.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct SpringGather {
    pub(crate) offsets: Vec<u32>,
    pub(crate) other: Vec<u32>,
    pub(crate) rest: Vec<f32>,
    pub(crate) stiffness: Vec<f32>,
    pub(crate) damping: Vec<f32>,
}

impl SpringGather {
    pub(crate) fn build(vertex_count: usize, springs: &Springs) -> SpringGather {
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
    pub(crate) fn range(&self, v: usize) -> std::ops::Range<usize> {
        self.offsets[v] as usize..self.offsets[v + 1] as usize
    }
}

/// Sum of the forces of all springs touching vertex `i`, in the fixed order of
/// its gather row ([`spring_law::force`], n pointing from i to j), and the
/// largest squared ratio length / rest length of those springs (NaN-safe:
/// infinite when a length is not finite).
///
/// Always inlined, so each copy of the kernel compiles it with its own
/// instructions (out of line, its fused multiply–adds would be calls).
#[inline(always)]
pub(crate) fn gather(g: &SpringGather, x: &[Vec3], v: &[Vec3], i: usize) -> (Vec3, f32) {
    let (xi, vi) = (x[i], v[i]);
    let mut f = Vec3::ZERO;
    let mut longest2 = 0.0f32;
    for s in g.range(i) {
        let j = g.other[s] as usize;
        let (fs, l2) = spring_law::force((x[j] - xi).to_array(), (v[j] - vi).to_array(), g.rest[s], g.stiffness[s], g.damping[s]);
        f += Vec3::from_array(fs);
        let r2 = l2 / (g.rest[s] * g.rest[s]);
        longest2 = if r2 <= longest2 { longest2 } else if r2.is_nan() { f32::INFINITY } else { r2 };
    }
    (f, longest2)
}
