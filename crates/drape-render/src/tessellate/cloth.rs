//! The cloth's shading normals and its wireframe edges.

use glam::Vec3;

/// Area-weighted vertex normals of a triangle mesh (unit length; zero for a
/// vertex on no triangle of non-zero area). Accumulated in triangle order,
/// so the result does not depend on threads.
pub fn smooth_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut n = vec![Vec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        // The cross product's length is twice the area: the weight.
        let face = (b - a).cross(c - a);
        for &i in t {
            n[i as usize] += face;
        }
    }
    for v in &mut n {
        *v = v.normalize_or_zero();
    }
    n
}

/// Mean length of the triangles' edges [m] (shared edges counted twice; 0 without triangles).
pub fn mean_edge_length(positions: &[Vec3], triangles: &[[u32; 3]]) -> f32 {
    if triangles.is_empty() {
        return 0.0;
    }
    let sum: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            ((b - a).length() + (c - b).length() + (a - c).length()) as f64
        })
        .sum();
    (sum / (3 * triangles.len()) as f64) as f32
}

/// Every edge of the triangles once, as (smaller, larger) vertex index, sorted.
pub fn unique_edges(triangles: &[[u32; 3]]) -> Vec<[u32; 2]> {
    let mut e: Vec<[u32; 2]> = triangles
        .iter()
        .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    e.sort_unstable();
    e.dedup();
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_square_normals_point_up_and_edges_are_shared() {
        // Two counter-clockwise (seen from +Z) triangles of a unit square.
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let t = [[0, 1, 2], [0, 2, 3]];
        for n in smooth_normals(&p, &t) {
            assert!((n - Vec3::Z).length() < 1e-6);
        }
        assert_eq!(unique_edges(&t), vec![[0, 1], [0, 2], [0, 3], [1, 2], [2, 3]]);
    }

    #[test]
    fn a_fold_averages_by_area() {
        // A big triangle facing +Z and a small one facing +X share vertex 0.
        let p = [Vec3::ZERO, Vec3::X * 2.0, Vec3::Y * 2.0, Vec3::Y * 0.1, Vec3::Z * 0.1];
        let n = smooth_normals(&p, &[[0, 1, 2], [0, 3, 4]]);
        let expect = (Vec3::Z * 4.0 + Vec3::X * 0.01).normalize();
        assert!((n[0] - expect).length() < 1e-6);
    }
}
