//! [`Camera`]: a perspective camera, set by hand or framed on [`Bounds`].

use super::Bounds;
use crate::error::RenderError;
use glam::{Mat4, Vec2, Vec3, Vec4Swizzles};

/// A pinhole camera at `eye` looking at `target`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Position [m].
    pub eye: Vec3,
    /// The point at the centre of the picture [m].
    pub target: Vec3,
    /// Which way is up in the picture. Default +Y (the direction opposite to default gravity).
    pub up: Vec3,
    /// Vertical field of view [degrees], in (0, 180). Default 35°: a mild telephoto that flattens little.
    pub fov_y_degrees: f32,
}

/// How the camera is chosen: framed automatically on the scene's bounds, or given.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CameraSpec {
    /// Framed on the bounds (over the whole run) from [`Camera::DEFAULT_DIRECTION`].
    #[default]
    Auto,
    /// Set explicitly (e.g. in a scene file).
    LookAt { position: Vec3, target: Vec3, fov_y_degrees: f32 },
}

impl CameraSpec {
    /// The camera for a picture of aspect ratio `aspect` (width / height).
    pub fn resolve(&self, bounds: &Bounds, aspect: f32) -> Camera {
        match *self {
            CameraSpec::Auto => Camera::framing(bounds, aspect),
            CameraSpec::LookAt { position, target, fov_y_degrees } => Camera::look_at(position, target, fov_y_degrees),
        }
    }
}

impl Camera {
    pub const DEFAULT_FOV_Y_DEGREES: f32 = 35.0;
    /// From the front (+Z), a little to the right (+X) and above (+Y): about
    /// 25° of elevation, so both a draped top and a hanging skirt show.
    pub const DEFAULT_DIRECTION: Vec3 = Vec3::new(0.45, 0.5, 1.0);

    pub fn look_at(eye: Vec3, target: Vec3, fov_y_degrees: f32) -> Camera {
        Camera { eye, target, up: Vec3::Y, fov_y_degrees }
    }

    /// Frames `bounds` from the default direction with the default field of view.
    pub fn framing(bounds: &Bounds, aspect: f32) -> Camera {
        Camera::framing_along(bounds, aspect, Camera::DEFAULT_DIRECTION, Camera::DEFAULT_FOV_Y_DEGREES)
    }

    /// The camera looking at the centre of `bounds` from `direction` (from
    /// the target towards the eye), just far enough that every corner of the
    /// box is in the picture with a 6 % margin. An empty box frames the unit
    /// box around the origin.
    pub fn framing_along(bounds: &Bounds, aspect: f32, direction: Vec3, fov_y_degrees: f32) -> Camera {
        let b = if bounds.is_empty() { Bounds { min: Vec3::splat(-0.5), max: Vec3::splat(0.5) } } else { *bounds };
        let c = b.centre();
        let d = direction.try_normalize().unwrap_or(Vec3::Z);
        let probe = Camera { eye: c + d, target: c, up: Vec3::Y, fov_y_degrees };
        let (right, up) = probe.basis();
        let tan_y = (fov_y_degrees.to_radians() * 0.5).tan() / 1.06;
        let tan_x = tan_y * aspect.max(1e-3);
        let mut dist = 1e-3f32;
        for p in b.corners() {
            let q = p - c;
            let along = q.dot(d);
            dist = dist.max(along + q.dot(right).abs() / tan_x).max(along + q.dot(up).abs() / tan_y);
        }
        // Keep the nearest corner in front of the near plane.
        dist = dist.max(b.radius() * 1.05);
        Camera { eye: c + d * dist, ..probe }
    }

    /// Right and up unit vectors of the picture.
    pub fn basis(&self) -> (Vec3, Vec3) {
        let fwd = (self.target - self.eye).normalize_or_zero();
        let mut right = fwd.cross(self.up);
        if right.length_squared() < 1e-10 {
            // Looking along `up`: pick another up so the picture still has one.
            right = fwd.cross(if fwd.z.abs() < 0.9 { Vec3::Z } else { Vec3::X });
        }
        let right = right.normalize();
        (right, right.cross(fwd))
    }

    pub fn view(&self) -> Mat4 {
        let (_, up) = self.basis();
        glam::camera::rh::view::look_at_mat4(self.eye, self.target, up)
    }

    /// Distance to the near plane [m]: 1 % of the distance to the target,
    /// which keeps everything around the target sharp in depth. The far plane
    /// is at infinity (reversed depth: 1 at the near plane, 0 at infinity).
    pub fn near(&self) -> f32 {
        ((self.target - self.eye).length() * 0.01).max(1e-4)
    }

    pub fn projection(&self, aspect: f32) -> Mat4 {
        glam::camera::rh::proj::directx::perspective_infinite_reverse(self.fov_y_degrees.to_radians(), aspect, self.near())
    }

    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Where a world point lands in a `width`×`height` picture, in pixels
    /// from the top-left corner; `None` behind the camera.
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<Vec2> {
        let clip = self.view_projection(width as f32 / height as f32) * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.xy() / clip.w;
        Some(Vec2::new((ndc.x + 1.0) * 0.5 * width as f32, (1.0 - ndc.y) * 0.5 * height as f32))
    }

    /// The ray through a pixel position (from the top-left corner): origin and unit direction.
    pub fn ray(&self, pixel: Vec2, width: u32, height: u32) -> (Vec3, Vec3) {
        let (right, up) = self.basis();
        let fwd = (self.target - self.eye).normalize_or_zero();
        let tan_y = (self.fov_y_degrees.to_radians() * 0.5).tan();
        let tan_x = tan_y * width as f32 / height as f32;
        let sx = (pixel.x / width as f32) * 2.0 - 1.0;
        let sy = 1.0 - (pixel.y / height as f32) * 2.0;
        (self.eye, (fwd + right * sx * tan_x + up * sy * tan_y).normalize())
    }

    pub fn validate(&self) -> Result<(), RenderError> {
        if !(self.eye.is_finite() && self.target.is_finite() && self.up.is_finite()) {
            return Err(RenderError::Scene(format!("camera position {} and target {} must be finite", self.eye, self.target)));
        }
        if (self.target - self.eye).length() < 1e-6 {
            return Err(RenderError::Scene(format!("camera position and target are the same point {}", self.eye)));
        }
        if !(self.fov_y_degrees > 0.0 && self.fov_y_degrees < 180.0) {
            return Err(RenderError::Scene(format!("camera field of view {}° must be between 0 and 180 degrees", self.fov_y_degrees)));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framing_keeps_every_corner_inside_the_picture() {
        let b = Bounds { min: Vec3::new(-1.0, 0.0, -0.5), max: Vec3::new(1.0, 2.0, 0.5) };
        for aspect in [0.5f32, 1.0, 16.0 / 9.0] {
            let (w, h) = ((400.0 * aspect) as u32, 400);
            let cam = Camera::framing(&b, w as f32 / h as f32);
            let mut touches = false;
            for p in b.corners() {
                let s = cam.project(p, w, h).unwrap();
                assert!(s.x >= 0.0 && s.x <= w as f32 && s.y >= 0.0 && s.y <= h as f32, "{p} -> {s} in {w}x{h}");
                // The margin is 6 %, so some corner comes within 10 % of an edge: the fit is tight.
                touches |= s.x < 0.1 * w as f32 || s.x > 0.9 * w as f32 || s.y < 0.1 * h as f32 || s.y > 0.9 * h as f32;
            }
            assert!(touches, "framing at aspect {aspect} is loose");
        }
    }

    #[test]
    fn the_target_projects_to_the_centre_and_rays_go_back_through_pixels() {
        let cam = Camera::look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.5, 0.0), 40.0);
        let c = cam.project(cam.target, 320, 200).unwrap();
        assert!((c - Vec2::new(160.0, 100.0)).length() < 1e-3);
        let p = Vec3::new(0.3, 0.2, -0.4);
        let s = cam.project(p, 320, 200).unwrap();
        let (o, d) = cam.ray(s, 320, 200);
        let along = (p - o).dot(d);
        assert!(((o + d * along) - p).length() < 1e-4);
    }

    #[test]
    fn looking_straight_down_still_has_an_up() {
        let cam = Camera::look_at(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO, 35.0);
        let (r, u) = cam.basis();
        assert!(r.is_finite() && u.is_finite() && r.dot(u).abs() < 1e-6);
    }
}
