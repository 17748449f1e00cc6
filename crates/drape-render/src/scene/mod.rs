//! What one picture shows: a [`SceneView`] borrows the cloth and the
//! colliders at one instant and says how to look at them ([`Camera`],
//! [`RenderOptions`]).

mod bounds;
mod camera;
mod options;

pub use bounds::Bounds;
pub use camera::{Camera, CameraSpec};
pub use options::{ClothColours, RenderOptions, Srgb};

use crate::error::RenderError;
use drape::Model;
use drape::collide::{Pose, Shape};
use glam::Vec3;
use std::ops::Range;

/// A collider as it is at the frame's time: its shape (in its own frame) and where it is.
#[derive(Debug, Clone, Copy)]
pub struct ColliderView<'a> {
    pub shape: &'a Shape,
    pub pose: Pose,
}

/// One frame to draw. Cheap to make: it borrows the positions and topology.
#[derive(Debug, Clone)]
pub struct SceneView<'a> {
    /// Cloth vertex positions [m] (every cloth, concatenated as in [`Model`]).
    pub positions: &'a [Vec3],
    /// Cloth triangles into `positions`, counter-clockwise around the front.
    pub triangles: &'a [[u32; 3]],
    /// The triangles of each cloth, in order, so each cloth can get its own
    /// colours (`options.cloths[i % len]`). Empty: all triangles are cloth 0.
    pub cloths: Vec<Range<u32>>,
    /// Colliders at this frame's time.
    pub colliders: Vec<ColliderView<'a>>,
    pub camera: Camera,
    pub options: RenderOptions,
    /// The region the whole run occupies (see [`Bounds`]): sizes the ground
    /// and the shadow so they do not change from frame to frame. `None`: this
    /// frame's own bounds.
    pub stage: Option<Bounds>,
}

impl<'a> SceneView<'a> {
    /// The model's cloths at `positions` and its colliders at simulated time
    /// `time` [s], seen by `camera` with default options.
    pub fn of_model(model: &'a Model, positions: &'a [Vec3], time: f64, camera: Camera) -> SceneView<'a> {
        SceneView {
            positions,
            triangles: &model.triangles(),
            cloths: model.cloths().iter().map(|c| c.triangles.clone()).collect(),
            colliders: model.colliders().iter().map(|c| ColliderView { shape: c.shape(), pose: c.pose_at(time) }).collect(),
            camera,
            options: RenderOptions::default(),
            stage: None,
        }
    }

    /// Bounds of the cloth and of every bounded collider (planes excluded).
    pub fn bounds(&self) -> Bounds {
        let mut b = Bounds::EMPTY;
        b.include_points(self.positions);
        for c in &self.colliders {
            b.include_collider(c.shape, &c.pose);
        }
        b
    }

    /// The colour pair of the cloth that owns triangle `t`.
    pub(crate) fn colours_of_triangle(&self, t: u32) -> ClothColours {
        let palette = &self.options.cloths;
        if palette.is_empty() {
            return ClothColours::default();
        }
        let cloth = self.cloths.iter().position(|r| r.contains(&t)).unwrap_or(0);
        palette[cloth % palette.len()]
    }

    /// Checks indices, ranges and numbers before anything is drawn.
    pub fn validate(&self) -> Result<(), RenderError> {
        let n = self.positions.len();
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(RenderError::Scene(format!("cloth vertex {i} has a non-finite position {}", self.positions[i])));
        }
        if let Some((t, tri)) = self.triangles.iter().enumerate().find(|(_, tri)| tri.iter().any(|&v| v as usize >= n)) {
            return Err(RenderError::Scene(format!("triangle {t} {tri:?} uses a vertex past the {n} positions")));
        }
        let nt = self.triangles.len() as u32;
        if let Some(r) = self.cloths.iter().find(|r| r.start > r.end || r.end > nt) {
            return Err(RenderError::Scene(format!("cloth triangle range {r:?} is not within the {nt} triangles")));
        }
        for (i, c) in self.colliders.iter().enumerate() {
            if !(c.pose.translation.is_finite() && c.pose.rotation.is_finite()) {
                return Err(RenderError::Scene(format!("collider {i} has a non-finite pose")));
            }
        }
        self.camera.validate()
    }
}
