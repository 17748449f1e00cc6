//! A capsule: the points within `r` of the segment from (0, −hh, 0) to
//! (0, hh, 0) of the collider frame.

use super::Projection;
use glam::Vec3;

/// Closest surface point of the capsule of radius `r`, half height `hh`, to `p`.
#[inline]
pub fn project(r: f32, hh: f32, p: Vec3) -> Projection {
    let c = Vec3::new(0.0, p.y.clamp(-hh, hh), 0.0);
    let off = p - c;
    let d2 = off.length_squared();
    // On the axis every sideways direction is nearest; pick +X.
    let (normal, d) = if d2 > 0.0 {
        let d = d2.sqrt();
        (off / d, d)
    } else {
        (Vec3::X, 0.0)
    };
    Projection { point: c + normal * r, normal, inside: d < r, distance: d - r }
}

#[inline]
pub fn culls(r: f32, hh: f32, p: Vec3, margin: f32) -> bool {
    let reach = r + margin;
    p.y.abs() > hh + reach || p.x * p.x + p.z * p.z > reach * reach
}
