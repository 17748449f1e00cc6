//! An infinite half-space: the collider frame's plane y = 0, solid below
//! (y < 0), outward normal +Y.

use super::Projection;
use glam::Vec3;

#[inline]
pub fn project(p: Vec3) -> Projection {
    Projection { point: Vec3::new(p.x, 0.0, p.z), normal: Vec3::Y, inside: p.y < 0.0, distance: p.y }
}

#[inline]
pub fn culls(p: Vec3, margin: f32) -> bool {
    p.y > margin
}
