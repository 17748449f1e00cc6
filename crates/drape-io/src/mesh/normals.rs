//! Per-vertex normals for export.

use glam::Vec3;

/// Area-weighted vertex normals (the sum of the cross products of the
/// triangles around each vertex, normalised). A vertex whose triangles have
/// no area gets `fallback`, so every normal written is a finite unit vector.
pub fn vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]], fallback: Vec3, out: &mut Vec<Vec3>) {
    out.clear();
    out.resize(positions.len(), Vec3::ZERO);
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let n = (b - a).cross(c - a);
        for &i in t {
            out[i as usize] += n;
        }
    }
    for n in out.iter_mut() {
        *n = n.try_normalize().unwrap_or(fallback);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_counter_clockwise_square_faces_plus_z_and_degenerate_vertices_fall_back() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y, Vec3::splat(5.0)];
        let mut n = Vec::new();
        vertex_normals(&p, &[[0, 1, 2], [0, 2, 3]], Vec3::Y, &mut n);
        for v in &n[..4] {
            assert!((*v - Vec3::Z).length() < 1e-6);
        }
        assert_eq!(n[4], Vec3::Y);
        vertex_normals(&[Vec3::ZERO, Vec3::X, Vec3::X * 2.0], &[[0, 1, 2]], Vec3::Y, &mut n);
        assert_eq!(n, vec![Vec3::Y; 3]);
    }
}
