//! Cloth–object collisions, the notes' "easy-to-implement model": only
//! vertices, only their end-of-step positions. A vertex that ends a step
//! inside a [`Collider`] (grown by its thickness) is moved out by the
//! collider's [`Response`] — stick, slide or Coulomb friction — and its
//! velocity made to agree with the move.
//!
//! Every shape answers one query, [`Shape::project_local`] (closest surface
//! point, outward normal, inside flag, signed distance, in the collider's own
//! frame); detection and response are built on it. The analytic primitives
//! are hand-written, one file each; meshes go through parry3d's BVH and
//! pseudo-normals.

mod box_shape;
mod capsule;
mod collider;
mod cylinder;
mod frame;
pub mod mesh;
mod plane;
mod pose;
mod respond;
mod response;
mod shape;
mod sphere;
mod block_response;

pub use collider::Collider;
pub use mesh::MeshShape;
pub use pose::{ColliderMotion, Pose, PoseKeyframe};
pub(crate) use respond::{ContactQuery, Touch};
pub use response::Response;
pub use shape::{Projection, Shape};

use crate::error::ModelError;
use crate::model::Model;
use crate::state::State;
use glam::Vec3;

/// What the cloth–object response did in a step (or a frame, merged).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactStats {
    /// Vertices found inside a collider after integration.
    pub contacts: u32,
    /// Deepest penetration found before the response [m].
    pub max_penetration: f32,
    /// Vertices still inside a collider after the last pass (should be 0).
    pub still_inside: u32,
}

impl ContactStats {
    /// Combines the statistics of two disjoint sets of vertices of one step.
    pub fn add(&mut self, other: &ContactStats) {
        self.contacts += other.contacts;
        self.max_penetration = self.max_penetration.max(other.max_penetration);
        self.still_inside += other.still_inside;
    }
    /// Combines a step's statistics into a frame's: the later step's contact
    /// count, the largest penetration and the most vertices left inside.
    pub fn merge(&mut self, later: &ContactStats) {
        self.contacts = later.contacts;
        self.max_penetration = self.max_penetration.max(later.max_penetration);
        self.still_inside = self.still_inside.max(later.still_inside);
    }
}

/// Applies the response of every collider in force (`query`) to the free
/// vertices (`inv_mass` ≠ 0) of the end-of-step `state`; `start` holds the
/// positions at the start of the step. Each free vertex is tested against
/// every collider in the collider's frame at the end of the step, in model
/// order, for up to the query's number of sweeps (a vertex pushed from one
/// collider into another is resolved by the next sweep). `contacts` and
/// `max_penetration` describe the first sweep, before any response;
/// `still_inside` counts vertices left deeper than a rounding tolerance
/// after the last. Deterministic, allocation-free for up to 16 colliders.
pub(crate) fn respond_with(query: &ContactQuery, inv_mass: &[f32], start: &[Vec3], state: &mut State) -> ContactStats {
    respond::respond(query, inv_mass, start, state)
}

/// [`respond_with`] the model's colliders as described, posed at `t0` and
/// `t1` [s], with `passes` sweeps: the easy model applied to any state.
pub fn respond(model: &Model, start: &[Vec3], state: &mut State, t0: f64, t1: f64, passes: u32) -> ContactStats {
    match ContactQuery::new(model, &crate::Control::NONE, t0, t1, passes) {
        Some(q) => respond_with(&q, &model.inv_mass, start, state),
        None => ContactStats::default(),
    }
}

pub(crate) fn invalid(field: String, message: impl Into<String>) -> ModelError {
    ModelError::InvalidCollider { field, message: message.into() }
}
