//! [`Bounds`]: an axis-aligned box grown over cloth positions and colliders,
//! for framing the camera on a whole run.

use crate::tessellate::shape_surface;
use drape::collide::{Pose, Shape};
use glam::Vec3;

/// An axis-aligned bounding box [m]; [`Bounds::EMPTY`] contains nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds::EMPTY
    }
}

impl Bounds {
    pub const EMPTY: Bounds = Bounds { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };

    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    pub fn include_point(&mut self, p: Vec3) {
        if p.is_finite() {
            self.min = self.min.min(p);
            self.max = self.max.max(p);
        }
    }

    /// Grows the box over every finite point.
    pub fn include_points(&mut self, points: &[Vec3]) {
        for &p in points {
            self.include_point(p);
        }
    }

    /// Grows the box over a collider's surface at `pose`. Planes are infinite
    /// and add nothing (the ground is drawn to fit the rest of the scene).
    pub fn include_collider(&mut self, shape: &Shape, pose: &Pose) {
        match shape {
            Shape::Plane => {}
            Shape::Mesh(m) => {
                for p in m.positions() {
                    self.include_point(pose.transform_point(*p));
                }
            }
            _ => {
                if let Some(s) = shape_surface(shape) {
                    self.include_points(&s.posed(pose).positions);
                }
            }
        }
    }

    pub fn union(&self, other: &Bounds) -> Bounds {
        Bounds { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    pub fn centre(&self) -> Vec3 {
        if self.is_empty() { Vec3::ZERO } else { (self.min + self.max) * 0.5 }
    }

    /// Half the diagonal [m]; 0 for a point, 0 for an empty box.
    pub fn radius(&self) -> f32 {
        if self.is_empty() { 0.0 } else { (self.max - self.min).length() * 0.5 }
    }

    /// The eight corners.
    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [0, 1, 2, 3, 4, 5, 6, 7].map(|i| Vec3::new(if i & 1 == 0 { a.x } else { b.x }, if i & 2 == 0 { a.y } else { b.y }, if i & 4 == 0 { a.z } else { b.z }))
    }
}
