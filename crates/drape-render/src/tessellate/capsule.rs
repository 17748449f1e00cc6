//! A capsule about the Y axis: a cylinder of `half_height` closed by two
//! hemispheres, with smooth normals throughout.

use super::{SurfaceMesh, ring};
use glam::Vec3;

pub fn capsule(r: f32, half_height: f32, n: u32) -> SurfaceMesh {
    let mut m = SurfaceMesh::default();
    let quarter = (n / 4).max(2);
    // Rows from the north pole down: the upper hemisphere around +h, then the
    // lower one around −h; the two equators make the cylinder's side.
    let mut rows: Vec<(f32, f32)> = Vec::new(); // (polar angle, centre y)
    for j in 0..=quarter {
        rows.push((std::f32::consts::FRAC_PI_2 * j as f32 / quarter as f32, half_height));
    }
    for j in 0..=quarter {
        rows.push((std::f32::consts::FRAC_PI_2 * (1.0 + j as f32 / quarter as f32), -half_height));
    }
    for &(polar, cy) in &rows {
        let (s, c) = polar.sin_cos();
        for k in 0..=n {
            let d = ring(n, k % n) * s + Vec3::Y * c;
            m.vertex(d * r + Vec3::Y * cy, d);
        }
    }
    let row = n + 1;
    for j in 0..rows.len() as u32 - 1 {
        for k in 0..n {
            let (a, b) = (j * row + k, (j + 1) * row + k);
            m.quad(a, b, b + 1, a + 1);
        }
    }
    // Zero-area triangles: at the poles, and between the two equators of a sphere-capsule.
    m.drop_degenerate(r);
    m
}
