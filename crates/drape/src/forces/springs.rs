//! Spring and dashpot forces, gathered per vertex.

use super::spring_law;
use crate::model::SpringGather;
use glam::Vec3;

/// Sum of the forces of all springs touching vertex `i`, in the fixed order of
/// its gather row ([`spring_law::force`], n pointing from i to j), and the
/// largest squared ratio length / rest length of those springs (NaN-safe:
/// infinite when a length is not finite).
///
/// Always inlined, so each copy of the kernel compiles it with its own
/// instructions (left out of line, it was compiled once without FMA, and its
/// fused multiply–adds were calls).
#[inline(always)]
pub fn gather(g: &SpringGather, x: &[Vec3], v: &[Vec3], i: usize) -> (Vec3, f32) {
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
