//! A capped cylinder about the Y axis: a smooth side and two flat caps.

use super::{SurfaceMesh, ring};
use glam::Vec3;

pub fn cylinder(r: f32, half_height: f32, n: u32) -> SurfaceMesh {
    let mut m = SurfaceMesh::default();
    let top = Vec3::Y * half_height;
    for k in 0..=n {
        let d = ring(n, k % n);
        m.vertex(d * r + top, d);
        m.vertex(d * r - top, d);
    }
    for k in 0..n {
        let (a, b) = (2 * k, 2 * (k + 1));
        // a: top of column k, a + 1: its bottom.
        m.quad(a, a + 1, b + 1, b);
    }
    for (y, n_cap) in [(half_height, Vec3::Y), (-half_height, Vec3::NEG_Y)] {
        let centre = m.vertex(Vec3::Y * y, n_cap);
        let first = m.positions.len() as u32;
        for k in 0..n {
            m.vertex(ring(n, k) * r + Vec3::Y * y, n_cap);
        }
        for k in 0..n {
            let (a, b) = (first + k, first + (k + 1) % n);
            if y > 0.0 { m.triangle(centre, a, b) } else { m.triangle(centre, b, a) }
        }
    }
    m
}
