//! A mesh collider drawn flat-shaded: each triangle gets its own three
//! vertices and its face normal, so creases stay sharp.

use super::SurfaceMesh;
use glam::Vec3;

pub fn flat_mesh(positions: &[Vec3], triangles: &[[u32; 3]]) -> SurfaceMesh {
    let mut m = SurfaceMesh::default();
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let n = (b - a).cross(c - a).normalize_or_zero();
        let i = [a, b, c].map(|p| m.vertex(p, n));
        m.triangle(i[0], i[1], i[2]);
    }
    m
}
