//! [`Orbit`]: the viewer's camera, turned, panned and zoomed with the mouse.

use crate::scene::Camera;
use glam::{Vec2, Vec3};

/// A camera on a sphere around `target`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    pub target: Vec3,
    /// Angle about +Y [rad], 0 looking from +Z.
    pub yaw: f32,
    /// Elevation [rad], limited to just short of straight up or down.
    pub pitch: f32,
    /// Distance from the target [m].
    pub distance: f32,
    pub fov_y_degrees: f32,
}

const PITCH_LIMIT: f32 = 1.55;
/// Radians of turn per pixel of mouse drag.
const TURN_PER_PIXEL: f32 = 0.008;

impl Orbit {
    pub fn from_camera(c: &Camera) -> Orbit {
        let d = c.eye - c.target;
        let distance = d.length().max(1e-4);
        Orbit {
            target: c.target,
            yaw: d.x.atan2(d.z),
            pitch: (d.y / distance).clamp(-1.0, 1.0).asin().clamp(-PITCH_LIMIT, PITCH_LIMIT),
            distance,
            fov_y_degrees: c.fov_y_degrees,
        }
    }

    pub fn camera(&self) -> Camera {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let dir = Vec3::new(sy * cp, sp, cy * cp);
        Camera::look_at(self.target + dir * self.distance, self.target, self.fov_y_degrees)
    }

    /// Turns by a mouse drag of `delta` pixels.
    pub fn rotate(&mut self, delta: Vec2) {
        self.yaw -= delta.x * TURN_PER_PIXEL;
        self.pitch = (self.pitch + delta.y * TURN_PER_PIXEL).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Moves the target so the scene follows a drag of `delta` pixels in a
    /// window `height` pixels tall.
    pub fn pan(&mut self, delta: Vec2, height: f32) {
        let cam = self.camera();
        let (right, up) = cam.basis();
        let metres_per_pixel = 2.0 * self.distance * (self.fov_y_degrees.to_radians() * 0.5).tan() / height.max(1.0);
        self.target += (-right * delta.x + up * delta.y) * metres_per_pixel;
    }

    /// Zooms by `steps` wheel steps (positive: closer), 10 % each.
    pub fn zoom(&mut self, steps: f32) {
        self.distance = (self.distance * 0.9f32.powf(steps)).clamp(1e-3, 1e5);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_orbit_reproduces_the_camera_it_was_made_from() {
        let c = Camera::look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.5, 0.0), 35.0);
        let o = Orbit::from_camera(&c).camera();
        assert!((o.eye - c.eye).length() < 1e-5 && o.target == c.target);
    }

    #[test]
    fn turning_keeps_the_distance_and_zoom_changes_only_it() {
        let mut o = Orbit::from_camera(&Camera::look_at(Vec3::new(0.0, 1.0, 3.0), Vec3::ZERO, 35.0));
        let d = o.distance;
        o.rotate(Vec2::new(120.0, -400.0));
        assert!(((o.camera().eye - o.target).length() - d).abs() < 1e-5);
        assert!(o.pitch.abs() <= PITCH_LIMIT);
        let t = o.target;
        o.zoom(1.0);
        assert!((o.distance - 0.9 * d).abs() < 1e-5 && o.target == t);
    }

    #[test]
    fn panning_moves_the_target_across_the_view() {
        let mut o = Orbit::from_camera(&Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 35.0));
        o.pan(Vec2::new(100.0, 0.0), 600.0);
        // Dragging right moves the scene right: the target moves left (−X).
        assert!(o.target.x < 0.0 && o.target.y.abs() < 1e-6 && o.target.z.abs() < 1e-6);
    }
}
