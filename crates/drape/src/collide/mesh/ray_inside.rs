//! Inside test for points far from the surface, where a closest-point query
//! would have to visit many nearly equidistant triangles (the centre of a
//! torus's hole is equally far from its whole inner rim). A ray from the
//! point leaves the solid through the first triangle it meets if the point
//! is inside: that triangle faces along the ray.

use glam::Vec3;
use parry3d::query::{Ray, RayCast};
use parry3d::shape::TriMesh;

/// Directions tried in turn; a hit too close to a triangle's edge, or too
/// grazing, to tell which side the ray crossed moves on to the next one.
const DIRECTIONS: [Vec3; 4] = [
    Vec3::new(0.267_261_24, 0.534_522_5, 0.801_783_7),
    Vec3::new(-0.615_457_4, 0.492_365_9, -0.615_457_4),
    Vec3::new(0.707_106_77, -0.565_685_4, -0.424_264_07),
    Vec3::new(-0.301_511_34, -0.904_534_03, 0.301_511_34),
];

/// Whether `p` is inside the closed, outward-wound `mesh`, for a point that
/// is not close to its surface.
pub fn is_inside(mesh: &TriMesh, p: Vec3) -> bool {
    let mut votes = 0i32;
    for dir in DIRECTIONS {
        let Some(hit) = mesh.cast_local_ray_and_get_normal(&Ray::new(p, dir), f32::MAX, false) else {
            // Escapes to infinity without crossing: outside.
            return false;
        };
        let tri = mesh.triangle(hit.subshape);
        let n = tri.scaled_normal();
        let facing = n.dot(dir) / n.length();
        let x = p + dir * hit.time_of_impact;
        if facing.abs() > 1e-3 && well_inside(tri.a, tri.b, tri.c, n, x) {
            return facing > 0.0;
        }
        votes += if facing > 0.0 { 1 } else { -1 };
    }
    // Every ray was ambiguous (a pathological mesh): go with the majority.
    votes > 0
}

/// True when `x` (on the triangle's plane) is inside the triangle by a margin,
/// not on or near one of its edges.
fn well_inside(a: Vec3, b: Vec3, c: Vec3, n: Vec3, x: Vec3) -> bool {
    let area = n.length_squared();
    let w = [(c - b).cross(x - b).dot(n), (a - c).cross(x - c).dot(n), (b - a).cross(x - a).dot(n)];
    w.iter().all(|&wi| wi > 1e-4 * area)
}
