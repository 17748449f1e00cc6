//! The cloth–collider crossing check: how many cloth edges pass into a
//! collider's solid. The easy model tests vertices only, so a cloth can
//! drape a thin rod with every vertex outside it and edges through it; this
//! counts such edges, for tests and `drape run --check-intersections`.
//!
//! An edge crosses when some point of it lies inside a collider deeper than
//! 1 % of the edge's length (a chord between two vertices resting on a
//! curved surface dips in by less than that unless the surface's radius is
//! under about 12 edges), so colliders thinner than that are not seen.
//! Convex primitives are searched along the edge (their signed distance is
//! convex along a line); meshes are sampled along it (see [`MESH_SAMPLES`]).

use crate::collide::{Collider, Shape};
use crate::model::Model;
use crate::parallel;
use glam::Vec3;

/// How deep a point of an edge must be, as a fraction of the edge's length.
const DEPTH: f32 = 0.01;
/// Points tested along an edge against a mesh, besides the ends: a part of
/// the mesh thinner than an eighth of the edge can be missed when an end
/// rests on the surface.
const MESH_SAMPLES: usize = 8;
/// Edges per parallel work item.
const CHUNK: usize = 2048;

/// The cloth edges (each once, as in the model's triangles) that pass into
/// some collider at time `t` [s] (the colliders posed as their motion has
/// them then). The count does not depend on the thread count.
pub fn count_collider_crossings(model: &Model, positions: &[Vec3], t: f64) -> usize {
    let colliders = model.colliders();
    if colliders.is_empty() {
        return 0;
    }
    let edges = &model.edges().ends;
    let poses: Vec<_> = colliders.iter().map(|c| c.pose_at(t)).collect();
    let mut counts = vec![0u32; edges.len().div_ceil(CHUNK)];
    parallel::for_each_item(&mut counts, |k, count| {
        for &[a, b] in &edges[k * CHUNK..((k + 1) * CHUNK).min(edges.len())] {
            let (pa, pb) = (positions[a as usize], positions[b as usize]);
            let crosses = colliders.iter().zip(&poses).any(|(c, pose)| edge_enters(c, pose.inverse_transform_point(pa), pose.inverse_transform_point(pb)));
            *count += crosses as u32;
        }
    });
    counts.iter().map(|&c| c as usize).sum()
}

/// Whether the segment ab (collider frame) reaches deeper than [`DEPTH`] of
/// its length into the collider's solid.
pub(crate) fn edge_enters(c: &Collider, a: Vec3, b: Vec3) -> bool {
    if !(a.is_finite() && b.is_finite()) {
        return false;
    }
    let depth = (DEPTH * (b - a).length()).max(1e-6);
    let shape = c.shape();
    if let Some((centre, radius)) = shape.bounding_ball() {
        // The segment's closest point to the ball's centre.
        let ab = b - a;
        let s = ((centre - a).dot(ab) / ab.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
        if (a + ab * s - centre).length() >= radius {
            return false;
        }
    }
    let inside = |p: Vec3| shape.project_local(p).distance < -depth;
    match shape {
        // Not convex: the ends, evenly spaced points, and the middle of the
        // stretch between where rays from either end first meet the surface.
        Shape::Mesh(m) => {
            let at = |s: f32| a + (b - a) * s;
            let mut points: Vec<Vec3> = (0..=MESH_SAMPLES).map(|k| at(k as f32 / MESH_SAMPLES as f32)).collect();
            if let (Some(s), Some(u)) = (m.segment_hit(a, b), m.segment_hit(b, a)) {
                points.push(at(0.5 * (s + 1.0 - u)));
            }
            points.into_iter().any(inside)
        }
        // Linear along the segment: the deepest point is an end.
        Shape::Plane => inside(a) || inside(b),
        _ => {
            if inside(a) || inside(b) {
                return true;
            }
            // Golden-section search of the convex signed distance along the segment.
            let f = |s: f32| shape.project_local(a + (b - a) * s).distance;
            let r = 0.5 * (5f32.sqrt() - 1.0);
            let (mut lo, mut hi) = (0.0f32, 1.0f32);
            let (mut x1, mut x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
            let (mut f1, mut f2) = (f(x1), f(x2));
            for _ in 0..40 {
                if f1 < -depth || f2 < -depth {
                    return true;
                }
                if f1 < f2 {
                    (hi, x2, f2) = (x2, x1, f1);
                    x1 = hi - r * (hi - lo);
                    f1 = f(x1);
                } else {
                    (lo, x1, f1) = (x1, x2, f2);
                    x2 = lo + r * (hi - lo);
                    f2 = f(x2);
                }
            }
            f1.min(f2) < -depth
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{Pose, Response};

    fn fixed(shape: Shape) -> Collider {
        Collider::fixed("c", shape, Pose::IDENTITY, Response::Slide, "collider[0]").unwrap()
    }

    #[test]
    fn an_edge_through_a_thin_rod_crosses_and_one_beside_it_does_not() {
        // A capsule of radius 4 mm along y, an edge of 3 cm across it.
        let rod = fixed(Shape::Capsule { radius: 0.004, half_height: 1.0 });
        assert!(edge_enters(&rod, Vec3::new(-0.015, 0.0, 0.0), Vec3::new(0.015, 0.0, 0.0)));
        assert!(!edge_enters(&rod, Vec3::new(-0.015, 0.0, 0.005), Vec3::new(0.015, 0.0, 0.005)));
        // Grazing by less than 1 % of its length: resting, not crossing.
        assert!(!edge_enters(&rod, Vec3::new(-0.015, 0.0, 0.0039), Vec3::new(0.015, 0.0, 0.0039)));
    }

    #[test]
    fn an_edge_through_a_thin_box_and_through_a_mesh_ring_crosses() {
        let plate = fixed(Shape::Box { half_extents: Vec3::new(0.5, 0.001, 0.5) });
        assert!(edge_enters(&plate, Vec3::new(0.1, -0.02, 0.0), Vec3::new(0.1, 0.02, 0.0)));
        assert!(!edge_enters(&plate, Vec3::new(0.1, 0.002, 0.0), Vec3::new(0.1, 0.02, 0.0)));
        let (p, t) = crate::collide::mesh::torus(0.5, 0.01, 48, 12, "t").unwrap();
        let ring = fixed(Shape::Mesh(std::sync::Arc::new(crate::collide::MeshShape::new(p, t, "m").unwrap())));
        // Down through the tube (radius 1 cm about the circle of radius 0.5 m in
        // the XZ plane), both ends outside it; and down through the hole.
        assert!(edge_enters(&ring, Vec3::new(0.5, 0.03, 0.0), Vec3::new(0.5, -0.03, 0.0)));
        assert!(!edge_enters(&ring, Vec3::new(0.3, 0.03, 0.0), Vec3::new(0.3, -0.03, 0.0)));
        assert!(edge_enters(&ring, Vec3::new(0.5, 0.0, 0.0), Vec3::new(0.5, -0.1, 0.0)), "an end inside");
    }
}
