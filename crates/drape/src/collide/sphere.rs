//! A ball of radius `r` centred on the collider's origin.

use super::Projection;
use glam::Vec3;

/// Closest surface point of the sphere of radius `r` to `p` (collider frame).
#[inline]
pub fn project(r: f32, p: Vec3) -> Projection {
    let d2 = p.length_squared();
    if d2 > 0.0 {
        let d = d2.sqrt();
        let normal = p / d;
        Projection { point: normal * r, normal, inside: d < r, distance: d - r }
    } else {
        // The centre: every direction is as good; pick +Y (up).
        Projection { point: Vec3::new(0.0, r, 0.0), normal: Vec3::Y, inside: true, distance: -r }
    }
}

/// True when `p` is certainly farther than `margin` from the sphere.
#[inline]
pub fn culls(r: f32, p: Vec3, margin: f32) -> bool {
    let reach = r + margin;
    p.length_squared() > reach * reach
}
