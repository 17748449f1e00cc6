//! Spring and dashpot forces, gathered per vertex.

use crate::model::SpringGather;
use glam::Vec3;

/// Sum of the forces of all springs touching vertex `i`, in the fixed order of
/// its gather row: F = (k·(l − l₀) + c·(v_j − v_i)·n)·n, n pointing from i to j.
#[inline]
pub fn gather(g: &SpringGather, x: &[Vec3], v: &[Vec3], i: usize) -> Vec3 {
    let (xi, vi) = (x[i], v[i]);
    let mut f = Vec3::ZERO;
    for s in g.range(i) {
        let j = g.other[s] as usize;
        let d = x[j] - xi;
        let l = d.length();
        let inv = if l > 0.0 { 1.0 / l } else { 0.0 };
        let n = d * inv;
        let mag = g.stiffness[s] * (l - g.rest[s]) + g.damping[s] * (v[j] - vi).dot(n);
        f += mag * n;
    }
    f
}
