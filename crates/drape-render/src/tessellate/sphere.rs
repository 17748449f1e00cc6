//! A UV sphere.

use super::{SurfaceMesh, ring};
use glam::Vec3;

/// A sphere of radius `r` with `n` segments around and `n / 2` rings from
/// pole to pole.
pub fn sphere(r: f32, n: u32) -> SurfaceMesh {
    let mut m = SurfaceMesh::default();
    let rings = (n / 2).max(2);
    for j in 0..=rings {
        let polar = std::f32::consts::PI * j as f32 / rings as f32;
        let (s, c) = polar.sin_cos();
        for k in 0..=n {
            let d = ring(n, k % n) * s + Vec3::Y * c;
            m.vertex(d * r, d);
        }
    }
    let row = n + 1;
    for j in 0..rings {
        for k in 0..n {
            let (a, b) = (j * row + k, (j + 1) * row + k);
            // Row j is nearer the north pole (+Y); going around k turns counter-clockwise seen from +Y.
            m.quad(a, b, b + 1, a + 1);
        }
    }
    m.drop_degenerate(r);
    m
}
