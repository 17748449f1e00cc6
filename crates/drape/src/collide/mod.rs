//! Cloth–object collisions (vertex only). PLACEHOLDER: replaced by the collide module work.

use crate::model::Model;
use crate::state::State;
use glam::Vec3;

/// A solid object the cloth collides with.
#[derive(Debug, Clone, PartialEq)]
pub enum Collider {}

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
    pub fn merge(&mut self, later: &ContactStats) {
        self.contacts = later.contacts;
        self.max_penetration = self.max_penetration.max(later.max_penetration);
        self.still_inside = self.still_inside.max(later.still_inside);
    }
}

/// Applies every collider's response to the end-of-step state.
pub fn respond(model: &Model, _start: &[Vec3], _state: &mut State, _t0: f64, _t1: f64, _passes: u32) -> ContactStats {
    let _ = model;
    ContactStats::default()
}
