//! A plane collider drawn as a ground: a square of the collider frame's
//! y = 0 plane, centred under the scene.

use super::SurfaceMesh;
use drape::collide::Pose;
use glam::Vec3;

/// The square of half side `half_size` [m] of the plane y = 0 of `pose`,
/// centred on the point of the plane nearest `centre` (world), normal up
/// (+Y of the pose). Returns the world mesh and, for each vertex, its
/// coordinates in the plane relative to that centre (for the checker pattern).
pub fn ground_square(pose: &Pose, centre: Vec3, half_size: f32) -> (SurfaceMesh, [[f32; 2]; 4]) {
    let local = pose.inverse_transform_point(centre);
    let c = Vec3::new(local.x, 0.0, local.z);
    let mut m = SurfaceMesh::default();
    let uv = [[-1.0, 1.0], [1.0, 1.0], [1.0, -1.0], [-1.0, -1.0]].map(|[u, v]: [f32; 2]| [u * half_size, v * half_size]);
    let i = uv.map(|[u, v]| m.vertex(c + Vec3::new(u, 0.0, v), Vec3::Y));
    // (−,+z) → (+,+z) → (+,−z) → (−,−z) runs counter-clockwise seen from +Y.
    m.quad(i[0], i[1], i[2], i[3]);
    (m.posed(pose), uv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ground_faces_up_and_sits_under_the_centre() {
        let pose = Pose::at(Vec3::new(0.0, -0.5, 0.0));
        let (m, _) = ground_square(&pose, Vec3::new(2.0, 3.0, -1.0), 4.0);
        let [a, b, c] = [0, 1, 2].map(|i| m.positions[m.indices[i] as usize]);
        assert!((b - a).cross(c - a).y > 0.0);
        let mid = m.positions.iter().copied().sum::<Vec3>() / 4.0;
        assert!((mid - Vec3::new(2.0, -0.5, -1.0)).length() < 1e-5);
    }
}
