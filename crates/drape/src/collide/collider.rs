//! [`Collider`]: a validated shape with a motion, a response and a thickness.

use super::pose::{ColliderMotion, Pose};
use super::response::Response;
use super::shape::{Projection, Shape};
use super::invalid;
use crate::error::ModelError;
use glam::Vec3;

/// A solid object the cloth collides with (vertices only). Made by
/// [`Collider::new`], which checks every parameter; immutable afterwards.
#[derive(Debug, Clone, PartialEq)]
pub struct Collider {
    name: String,
    shape: Shape,
    motion: ColliderMotion,
    response: Response,
    thickness: f32,
}

impl Collider {
    /// Checks and assembles a collider.
    ///
    /// - `name`: for messages and exports.
    /// - `shape`: geometry in the collider's frame (sizes must be positive).
    /// - `motion`: its pose over time (finite; keyframe times increasing).
    /// - `response`: stick, slide or friction μ ≥ 0 (`Friction(0)` becomes `Slide`).
    /// - `thickness` [m], ≥ 0: the cloth rests this far outside the surface.
    ///   Scene default 0: the cloth lies on the surface itself.
    /// - `field`: this collider's path in errors, e.g. `collider[2]`; a bad
    ///   radius is reported as `collider[2].radius`.
    pub fn new(
        name: impl Into<String>,
        shape: Shape,
        motion: ColliderMotion,
        response: Response,
        thickness: f32,
        field: &str,
    ) -> Result<Collider, ModelError> {
        let shape = shape.validated(field)?;
        let motion = motion.validated(field)?;
        let response = response.validated(field)?;
        if !(thickness.is_finite() && thickness >= 0.0) {
            return Err(invalid(format!("{field}.thickness"), format!("expected a non-negative thickness in metres, got {thickness}")));
        }
        Ok(Collider { name: name.into(), shape, motion, response, thickness })
    }

    /// A static collider at `pose` with thickness 0.
    pub fn fixed(name: impl Into<String>, shape: Shape, pose: Pose, response: Response, field: &str) -> Result<Collider, ModelError> {
        Collider::new(name, shape, ColliderMotion::Static(pose), response, 0.0, field)
    }

    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn shape(&self) -> &Shape {
        &self.shape
    }
    pub fn motion(&self) -> &ColliderMotion {
        &self.motion
    }
    pub fn response(&self) -> Response {
        self.response
    }
    /// [m]
    pub fn thickness(&self) -> f32 {
        self.thickness
    }
    /// Where the collider is at simulated time `t` [s].
    pub fn pose_at(&self, t: f64) -> Pose {
        self.motion.pose_at(t)
    }

    /// The point query in world coordinates at time `t` [s]: closest surface
    /// point, outward normal, inside flag and signed distance (thickness not
    /// included).
    pub fn project(&self, x: Vec3, t: f64) -> Projection {
        let pose = self.pose_at(t);
        let p = self.shape.project_local(pose.inverse_transform_point(x));
        Projection { point: pose.transform_point(p.point), normal: pose.rotation * p.normal, ..p }
    }

    /// How deep `x` is inside the collider grown by its thickness at time `t`
    /// [m]: `thickness − signed distance`, positive when in contact.
    pub fn penetration(&self, x: Vec3, t: f64) -> f32 {
        self.thickness - self.project(x, t).distance
    }
}
