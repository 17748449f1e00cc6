//! Exact intersection of two triangles as closed point sets, built on the
//! exact orientation predicates: touching (a shared point on an edge or a
//! vertex) counts as intersecting, and so does any overlap of two coplanar
//! triangles.
//!
//! Two triangles that are not coplanar meet exactly when an edge of one meets
//! the other (their intersection is a segment on the line where the planes
//! meet, and its end points lie on edges), so the test is three
//! segment–triangle tests each way. A segment that lies in the other
//! triangle's plane, and two coplanar triangles, are tested in 2D, in a
//! coordinate plane onto which the triangle projects with non-zero area.
//! A degenerate triangle (collinear corners) is tested as the segment it is,
//! against the other; two degenerate triangles never count.

use super::predicates::{orient2d, orient3d};
use glam::Vec3;

/// A triangle's three corners.
pub type Triangle = [Vec3; 3];

/// The coordinate plane (dropped axis) in which `t` has non-zero area, if
/// any; the axis of the largest normal component is tried first, where the
/// exact test is decided by its fast filter.
fn projection_axis(t: &Triangle) -> Option<usize> {
    let n = (t[1] - t[0]).cross(t[2] - t[0]).abs();
    let first = if n.x >= n.y && n.x >= n.z { 0 } else if n.y >= n.z { 1 } else { 2 };
    [first, (first + 1) % 3, (first + 2) % 3]
        .into_iter()
        .find(|&axis| orient2d(project(t[0], axis), project(t[1], axis), project(t[2], axis)) != 0)
}

#[inline]
fn project(p: Vec3, drop: usize) -> [f32; 2] {
    match drop {
        0 => [p.y, p.z],
        1 => [p.z, p.x],
        _ => [p.x, p.y],
    }
}

/// Closed 2D segment–segment test.
fn segments_meet_2d(p: [f32; 2], q: [f32; 2], r: [f32; 2], s: [f32; 2]) -> bool {
    let (o1, o2) = (orient2d(p, q, r), orient2d(p, q, s));
    let (o3, o4) = (orient2d(r, s, p), orient2d(r, s, q));
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    let within = |a: [f32; 2], b: [f32; 2], x: [f32; 2]| {
        (0..2).all(|k| a[k].min(b[k]) <= x[k] && x[k] <= a[k].max(b[k]))
    };
    (o1 == 0 && within(p, q, r)) || (o2 == 0 && within(p, q, s)) || (o3 == 0 && within(r, s, p)) || (o4 == 0 && within(r, s, q))
}

/// Closed 2D point-in-triangle test for a triangle of non-zero area.
fn point_in_triangle_2d(t: [[f32; 2]; 3], p: [f32; 2]) -> bool {
    let s = [orient2d(t[0], t[1], p), orient2d(t[1], t[2], p), orient2d(t[2], t[0], p)];
    s.iter().all(|&x| x >= 0) || s.iter().all(|&x| x <= 0)
}

/// Segment pq against triangle t (non-zero area), both in t's plane.
fn segment_triangle_coplanar(p: Vec3, q: Vec3, t: &Triangle, axis: usize) -> bool {
    let (p, q) = (project(p, axis), project(q, axis));
    let t2 = t.map(|v| project(v, axis));
    point_in_triangle_2d(t2, p) || (0..3).any(|k| segments_meet_2d(p, q, t2[k], t2[(k + 1) % 3]))
}

/// True when the closed segment pq and the closed triangle `t` share a point;
/// false for a degenerate triangle (collinear corners).
pub fn segment_intersects_triangle(p: Vec3, q: Vec3, t: &Triangle) -> bool {
    projection_axis(t).is_some_and(|axis| segment_meets_triangle(p, q, t, axis))
}

/// Closed segment–triangle test; `t` has non-zero area, projecting with
/// non-zero area when dropping `axis`.
pub(crate) fn segment_meets_triangle(p: Vec3, q: Vec3, t: &Triangle, axis: usize) -> bool {
    let (sp, sq) = (orient3d(t[0], t[1], t[2], p), orient3d(t[0], t[1], t[2], q));
    if sp == sq {
        return sp == 0 && segment_triangle_coplanar(p, q, t, axis);
    }
    if sp * sq > 0 {
        return false;
    }
    // The segment reaches the plane; the point where its line does lies in the
    // (closed) triangle when the line passes on the same side of all three edges.
    let s = [orient3d(p, q, t[0], t[1]), orient3d(p, q, t[1], t[2]), orient3d(p, q, t[2], t[0])];
    s.iter().all(|&x| x >= 0) || s.iter().all(|&x| x <= 0)
}

/// True when the closed triangles `a` and `b` share at least one point.
pub fn triangles_intersect(a: &Triangle, b: &Triangle) -> bool {
    // Each triangle wholly on one side of the other's plane: apart. (A
    // degenerate triangle gives only zeros, so this never misfires.)
    let one_side = |s: [i8; 3]| s.iter().all(|&x| x > 0) || s.iter().all(|&x| x < 0);
    let sb = b.map(|p| orient3d(a[0], a[1], a[2], p));
    if one_side(sb) {
        return false;
    }
    let sa = a.map(|p| orient3d(b[0], b[1], b[2], p));
    if one_side(sa) {
        return false;
    }
    match (projection_axis(a), projection_axis(b)) {
        (Some(ax), Some(bx)) => {
            if sb.iter().all(|&s| s == 0) {
                return coplanar_intersect(a, b, ax);
            }
            (0..3).any(|k| segment_meets_triangle(b[k], b[(k + 1) % 3], a, ax))
                || (0..3).any(|k| segment_meets_triangle(a[k], a[(k + 1) % 3], b, bx))
        }
        (Some(ax), None) => degenerate_against(b, a, ax),
        (None, Some(bx)) => degenerate_against(a, b, bx),
        (None, None) => false,
    }
}

/// A degenerate triangle `d` (its corners on a line) against a proper one.
fn degenerate_against(d: &Triangle, t: &Triangle, axis: usize) -> bool {
    (0..3).any(|k| segment_meets_triangle(d[k], d[(k + 1) % 3], t, axis))
}

/// Two triangles in one plane; `a` projects with non-zero area dropping `axis`.
fn coplanar_intersect(a: &Triangle, b: &Triangle, axis: usize) -> bool {
    let (a2, b2) = (a.map(|p| project(p, axis)), b.map(|p| project(p, axis)));
    let b_proper = orient2d(b2[0], b2[1], b2[2]) != 0;
    (0..3).any(|i| (0..3).any(|j| segments_meet_2d(a2[i], a2[(i + 1) % 3], b2[j], b2[(j + 1) % 3])))
        || point_in_triangle_2d(a2, b2[0])
        || (b_proper && point_in_triangle_2d(b2, a2[0]))
}
