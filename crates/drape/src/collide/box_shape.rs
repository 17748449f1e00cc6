//! An oriented box: |x| ≤ h.x, |y| ≤ h.y, |z| ≤ h.z in the collider frame.

use super::Projection;
use glam::Vec3;

/// Closest surface point of the box of half extents `h` to `p`.
pub fn project(h: Vec3, p: Vec3) -> Projection {
    let q = p.abs();
    if q.cmpgt(h).any() {
        // Outside: the clamped point is the closest, on a face, edge or corner.
        let point = p.clamp(-h, h);
        let diff = p - point;
        let d = diff.length();
        let normal = diff.try_normalize().unwrap_or_else(|| face_normal(p, largest_axis(q / h)));
        return Projection { point, normal, inside: false, distance: d };
    }
    // Inside (or on the surface): the nearest face.
    let gap = h - q;
    let axis = smallest_axis(gap);
    let normal = face_normal(p, axis);
    let mut point = p;
    point[axis] = normal[axis] * h[axis];
    Projection { point, normal, inside: gap[axis] > 0.0, distance: -gap[axis] }
}

#[inline]
pub fn culls(h: Vec3, p: Vec3, margin: f32) -> bool {
    p.abs().cmpgt(h + Vec3::splat(margin)).any()
}

/// ±e_axis, on the side of `p` (+ when p is on the plane).
fn face_normal(p: Vec3, axis: usize) -> Vec3 {
    let mut n = Vec3::ZERO;
    n[axis] = if p[axis] < 0.0 { -1.0 } else { 1.0 };
    n
}

/// First axis of the smallest component (x before y before z on ties).
fn smallest_axis(v: Vec3) -> usize {
    if v.x <= v.y && v.x <= v.z {
        0
    } else if v.y <= v.z {
        1
    } else {
        2
    }
}

fn largest_axis(v: Vec3) -> usize {
    smallest_axis(-v)
}
