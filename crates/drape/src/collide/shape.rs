//! [`Shape`]: the geometry of a collider in its own frame, and the one query
//! everything else is built on, [`Shape::project_local`].

use super::mesh::MeshShape;
use super::{box_shape, capsule, cylinder, invalid, plane, sphere};
use crate::error::ModelError;
use glam::Vec3;
use std::sync::Arc;

/// The answer of a point query, in the frame the query was made in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Closest point of the surface [m].
    pub point: Vec3,
    /// Unit outward surface normal there (for a point off the surface, the
    /// direction from `point` towards the query point if it is outside, away
    /// from it if it is inside).
    pub normal: Vec3,
    /// The query point is strictly inside the solid.
    pub inside: bool,
    /// Signed distance from the surface [m]: negative inside.
    pub distance: f32,
}

/// A solid, described in the collider's own frame (centred on its origin).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A ball. `radius` [m], > 0.
    Sphere { radius: f32 },
    /// The half-space y < 0 of the collider frame (outward normal +Y); pose
    /// it to tilt or raise it. No parameters.
    Plane,
    /// An oriented box, `half_extents` [m] along the frame's axes, each > 0.
    Box { half_extents: Vec3 },
    /// A capped cylinder about the frame's Y axis: `radius` [m] > 0, and
    /// `half_height` [m] > 0 (it spans y ∈ [−half_height, half_height]).
    Cylinder { radius: f32, half_height: f32 },
    /// A capsule about the frame's Y axis: the points within `radius` [m] > 0
    /// of the segment y ∈ [−half_height, half_height] (`half_height` [m] ≥ 0;
    /// 0 is a sphere).
    Capsule { radius: f32, half_height: f32 },
    /// A closed, consistently wound triangle mesh; its interior is the solid.
    Mesh(Arc<MeshShape>),
}

impl Shape {
    /// Closest surface point, outward normal, inside flag and signed distance
    /// of a point `p` given in the collider frame.
    #[inline]
    pub fn project_local(&self, p: Vec3) -> Projection {
        match self {
            Shape::Sphere { radius } => sphere::project(*radius, p),
            Shape::Plane => plane::project(p),
            Shape::Box { half_extents } => box_shape::project(*half_extents, p),
            Shape::Cylinder { radius, half_height } => cylinder::project(*radius, *half_height, p),
            Shape::Capsule { radius, half_height } => capsule::project(*radius, *half_height, p),
            Shape::Mesh(m) => m.project(p),
        }
    }

    /// The projection of `p` (collider frame), or `None` when `p` is
    /// certainly farther than `margin` [m] outside the solid — decided
    /// cheaply, so the contact test of far vertices costs little.
    #[inline]
    pub fn contact_local(&self, p: Vec3, margin: f32) -> Option<Projection> {
        let culled = match self {
            Shape::Sphere { radius } => sphere::culls(*radius, p, margin),
            Shape::Plane => plane::culls(p, margin),
            Shape::Box { half_extents } => box_shape::culls(*half_extents, p, margin),
            Shape::Cylinder { radius, half_height } => cylinder::culls(*radius, *half_height, p, margin),
            Shape::Capsule { radius, half_height } => capsule::culls(*radius, *half_height, p, margin),
            Shape::Mesh(m) => return m.contact(p, margin),
        };
        if culled { None } else { Some(self.project_local(p)) }
    }

    /// A ball (collider-frame centre, radius [m]) that contains the solid;
    /// `None` for the unbounded plane.
    pub fn bounding_ball(&self) -> Option<(Vec3, f32)> {
        match self {
            Shape::Sphere { radius } => Some((Vec3::ZERO, *radius)),
            Shape::Plane => None,
            Shape::Box { half_extents } => Some((Vec3::ZERO, half_extents.length())),
            Shape::Cylinder { radius, half_height } => Some((Vec3::ZERO, (radius * radius + half_height * half_height).sqrt())),
            Shape::Capsule { radius, half_height } => Some((Vec3::ZERO, radius + half_height)),
            Shape::Mesh(m) => {
                let (lo, hi) = m.bounds();
                Some((0.5 * (lo + hi), 0.5 * (hi - lo).length()))
            }
        }
    }

    /// The shape's name as scene files spell it.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "sphere",
            Shape::Plane => "plane",
            Shape::Box { .. } => "box",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Capsule { .. } => "capsule",
            Shape::Mesh(_) => "mesh",
        }
    }

    /// Checks every size (meshes were checked when they were made).
    pub(crate) fn validated(self, field: &str) -> Result<Shape, ModelError> {
        let positive = |name: &str, x: f32| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(invalid(format!("{field}.{name}"), format!("expected a positive {name} in metres, got {x}")))
            }
        };
        match &self {
            Shape::Sphere { radius } => positive("radius", *radius)?,
            Shape::Plane | Shape::Mesh(_) => {}
            Shape::Box { half_extents: h } => {
                if !(h.is_finite() && h.cmpgt(Vec3::ZERO).all()) {
                    return Err(invalid(format!("{field}.half_extents"), format!("expected three positive half extents in metres, got {h}")));
                }
            }
            Shape::Cylinder { radius, half_height } => {
                positive("radius", *radius)?;
                positive("half_height", *half_height)?;
            }
            Shape::Capsule { radius, half_height } => {
                positive("radius", *radius)?;
                if !(half_height.is_finite() && *half_height >= 0.0) {
                    return Err(invalid(format!("{field}.half_height"), format!("expected a non-negative half_height in metres, got {half_height}")));
                }
            }
        }
        Ok(self)
    }
}
