//! Triangle meshes of everything that is drawn, made on the CPU: the cloth's
//! smooth normals and edges, and each collider shape in its own frame.

mod box_shape;
mod capsule;
mod cloth;
mod cylinder;
mod ground;
mod mesh;
mod sphere;

pub use cloth::{mean_edge_length, smooth_normals, unique_edges};
pub use ground::ground_square;

use drape::collide::{Pose, Shape};
use glam::Vec3;

/// Segments around a round shape (sphere, cylinder, capsule). 48 keeps the
/// silhouette smooth at 1280×720 while staying cheap to rebuild every frame.
pub const ROUND_SEGMENTS: u32 = 48;

/// An indexed triangle mesh with one normal per vertex; triangles are
/// counter-clockwise seen from outside.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SurfaceMesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub indices: Vec<u32>,
}

impl SurfaceMesh {
    /// Adds a vertex and returns its index.
    pub fn vertex(&mut self, position: Vec3, normal: Vec3) -> u32 {
        self.positions.push(position);
        self.normals.push(normal);
        (self.positions.len() - 1) as u32
    }

    pub fn triangle(&mut self, a: u32, b: u32, c: u32) {
        self.indices.extend_from_slice(&[a, b, c]);
    }

    /// Two triangles a-b-c and a-c-d (counter-clockwise a, b, c, d).
    pub fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.triangle(a, b, c);
        self.triangle(a, c, d);
    }

    /// The same mesh placed in the world by `pose`.
    pub fn posed(mut self, pose: &Pose) -> SurfaceMesh {
        for p in &mut self.positions {
            *p = pose.transform_point(*p);
        }
        for n in &mut self.normals {
            *n = pose.rotation * *n;
        }
        self
    }

    /// Removes triangles of (nearly) zero area, such as those at the poles of
    /// a UV sphere; `size` is the shape's scale [m].
    pub fn drop_degenerate(&mut self, size: f32) {
        let p = &self.positions;
        let min = 1e-12 * size.powi(4);
        let keep: Vec<u32> = self
            .indices
            .chunks(3)
            .filter(|t| (p[t[1] as usize] - p[t[0] as usize]).cross(p[t[2] as usize] - p[t[0] as usize]).length_squared() > min)
            .flatten()
            .copied()
            .collect();
        self.indices = keep;
    }

    /// Moves every vertex `depth` [m] against its normal: the surface shrinks
    /// into the solid (flat faces move parallel to themselves).
    pub fn inset(mut self, depth: f32) -> SurfaceMesh {
        for (p, n) in self.positions.iter_mut().zip(&self.normals) {
            *p -= *n * depth;
        }
        self
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// The surface of a bounded shape in its own frame, or `None` for a plane
/// (an infinite half-space is drawn as a ground square sized to the scene;
/// see [`ground_square`]).
pub fn shape_surface(shape: &Shape) -> Option<SurfaceMesh> {
    let n = ROUND_SEGMENTS;
    Some(match shape {
        Shape::Sphere { radius } => sphere::sphere(*radius, n),
        Shape::Plane => return None,
        Shape::Box { half_extents } => box_shape::cuboid(*half_extents),
        Shape::Cylinder { radius, half_height } => cylinder::cylinder(*radius, *half_height, n),
        Shape::Capsule { radius, half_height } => capsule::capsule(*radius, *half_height, n),
        Shape::Mesh(m) => mesh::flat_mesh(m.positions(), m.triangles()),
    })
}

/// A ring of `n` points of radius `r` at height `y`, with their outward
/// horizontal unit directions; angle 0 on +X, counter-clockwise seen from +Y
/// means towards −Z.
fn ring(n: u32, k: u32) -> Vec3 {
    let a = std::f32::consts::TAU * k as f32 / n as f32;
    Vec3::new(a.cos(), 0.0, -a.sin())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle of a closed convex shape centred on the origin faces
    /// outward: its normal points away from the centre, as do the vertex normals.
    pub(crate) fn assert_outward(m: &SurfaceMesh) {
        assert!(m.triangle_count() > 0);
        for t in m.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|i| m.positions[t[i] as usize]);
            let n = (b - a).cross(c - a);
            let centre = (a + b + c) / 3.0;
            assert!(n.dot(centre) > 0.0, "inward triangle at {centre}");
            for &i in t {
                assert!(m.normals[i as usize].dot(m.positions[i as usize]) > 0.0);
                assert!((m.normals[i as usize].length() - 1.0).abs() < 1e-4);
            }
        }
    }

    #[test]
    fn every_bounded_shape_faces_outward() {
        let shapes = [
            Shape::Sphere { radius: 0.5 },
            Shape::Box { half_extents: Vec3::new(0.3, 0.2, 0.1) },
            Shape::Cylinder { radius: 0.2, half_height: 0.4 },
            Shape::Capsule { radius: 0.2, half_height: 0.3 },
            Shape::Capsule { radius: 0.2, half_height: 0.0 },
        ];
        for s in &shapes {
            assert_outward(&shape_surface(s).unwrap());
        }
        assert!(shape_surface(&Shape::Plane).is_none());
    }

    #[test]
    fn inset_shrinks_a_sphere_and_moves_box_faces_in() {
        for p in shape_surface(&Shape::Sphere { radius: 1.0 }).unwrap().inset(0.1).positions {
            assert!((p.length() - 0.9).abs() < 1e-5);
        }
        let h = Vec3::new(0.3, 0.2, 0.1);
        for p in shape_surface(&Shape::Box { half_extents: h }).unwrap().inset(0.05).positions {
            // Each face moved in by 0.05; its corners stay at the full extent along the face's own axes.
            assert!((p.abs() - h).min_element().abs() < 1e-6 || (p.abs() - (h - Vec3::splat(0.05))).abs().min_element() < 1e-6);
            assert!(p.abs().cmple(h + Vec3::splat(1e-6)).all());
        }
    }

    #[test]
    fn posing_moves_points_and_turns_normals() {
        let m = shape_surface(&Shape::Sphere { radius: 1.0 }).unwrap();
        let pose = Pose::new(Vec3::new(1.0, 2.0, 3.0), glam::Quat::from_rotation_x(1.0));
        let p = m.clone().posed(&pose);
        for i in 0..m.positions.len() {
            assert!((p.positions[i] - pose.transform_point(m.positions[i])).length() < 1e-5);
            assert!(((p.positions[i] - pose.translation) - p.normals[i]).length() < 1e-4);
        }
    }
}
