//! Cloth–cloth collisions with marbles: a virtual sphere of radius r on every
//! vertex; two marbles collide when their vertices are closer than 2r, unless
//! the pair is exempt (joined by a spring, or — by choice — close at rest).
//!
//! The response is still a placeholder in this revision: only the settings
//! are final.

mod settings;

pub use settings::{Exemption, MarbleRadius, MarbleResponse, MarbleSettings, VelocityResponse};

use crate::model::Model;
use crate::state::State;
use glam::Vec3;

/// What the marble response did in a step (or a frame, merged).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MarbleStats {
    /// Overlapping non-exempt marble pairs found after integration.
    pub overlapping_pairs: u32,
    /// Vertices moved by the response.
    pub moved: u32,
    /// Overlapping pairs left after the response (0 for the back-up response).
    pub remaining_pairs: u32,
}

impl MarbleStats {
    pub fn merge(&mut self, later: &MarbleStats) {
        self.overlapping_pairs = self.overlapping_pairs.max(later.overlapping_pairs);
        self.moved = self.moved.max(later.moved);
        self.remaining_pairs = later.remaining_pairs;
    }
}

/// Scratch buffers (spatial hash, pair lists).
#[derive(Debug, Clone, Default)]
pub struct Workspace {}

pub fn respond(_model: &Model, _s: &MarbleSettings, _start: &[Vec3], _state: &mut State, _dt: f32, _ws: &mut Workspace) -> MarbleStats {
    MarbleStats::default()
}
