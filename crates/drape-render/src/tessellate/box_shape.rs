//! An oriented box, flat-shaded: four vertices per face so edges stay sharp.

use super::SurfaceMesh;
use glam::Vec3;

/// The box |x| ≤ h.x, |y| ≤ h.y, |z| ≤ h.z.
pub fn cuboid(h: Vec3) -> SurfaceMesh {
    let mut m = SurfaceMesh::default();
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            // Two tangents u, v with u × v = n, so the corners below run counter-clockwise.
            let mut u = Vec3::ZERO;
            u[(axis + 1) % 3] = 1.0;
            let v = n.cross(u);
            let corner = |a: f32, b: f32| m_point(h, n, u, v, a, b);
            let i = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)].map(|p| m.vertex(p, n));
            m.quad(i[0], i[1], i[2], i[3]);
        }
    }
    m
}

fn m_point(h: Vec3, n: Vec3, u: Vec3, v: Vec3, a: f32, b: f32) -> Vec3 {
    (n + u * a + v * b) * h
}
