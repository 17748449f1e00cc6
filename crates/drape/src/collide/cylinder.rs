//! A finite capped cylinder about the collider frame's Y axis:
//! x² + z² ≤ r², |y| ≤ half_height.

use super::Projection;
use glam::{Vec2, Vec3};

/// Closest surface point of the cylinder of radius `r`, half height `hh`, to `p`.
pub fn project(r: f32, hh: f32, p: Vec3) -> Projection {
    let xz = Vec2::new(p.x, p.z);
    let rho = xz.length();
    // Unit radial direction; on the axis any will do, pick +X.
    let radial = if rho > 0.0 { xz / rho } else { Vec2::X };
    let ay = p.y.abs();
    let cap_sign = if p.y < 0.0 { -1.0 } else { 1.0 };
    if rho > r || ay > hh {
        // Outside: clamp radially and axially (side, cap, or rim circle).
        let rim = if rho > r { radial * r } else { xz };
        let point = Vec3::new(rim.x, p.y.clamp(-hh, hh), rim.y);
        let diff = p - point;
        let d = diff.length();
        let normal = diff.try_normalize().unwrap_or_else(|| {
            if ay - hh >= rho - r { Vec3::new(0.0, cap_sign, 0.0) } else { Vec3::new(radial.x, 0.0, radial.y) }
        });
        return Projection { point, normal, inside: false, distance: d };
    }
    // Inside (or on the surface): the nearer of the side and the cap.
    let side_gap = r - rho;
    let cap_gap = hh - ay;
    if side_gap < cap_gap {
        let point = Vec3::new(radial.x * r, p.y, radial.y * r);
        let normal = Vec3::new(radial.x, 0.0, radial.y);
        Projection { point, normal, inside: side_gap > 0.0, distance: -side_gap }
    } else {
        let point = Vec3::new(p.x, cap_sign * hh, p.z);
        Projection { point, normal: Vec3::new(0.0, cap_sign, 0.0), inside: cap_gap > 0.0, distance: -cap_gap }
    }
}

#[inline]
pub fn culls(r: f32, hh: f32, p: Vec3, margin: f32) -> bool {
    let reach = r + margin;
    p.y.abs() > hh + margin || p.x * p.x + p.z * p.z > reach * reach
}
