//! [`Simulation`]: what the viewer steps and draws. The viewer knows no scene
//! file: whoever opens it (the CLI) hands it a simulation — usually a
//! [`super::ModelSimulation`] over a `drape::Model` — or its own type.

use crate::scene::SceneView;
use drape::collide::Response;
use glam::Vec3;

/// What one frame of stepping did, for the panel.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameStats {
    /// Solver steps taken in this frame.
    pub steps: u32,
    /// Cloth vertices in contact with colliders (last step of the frame).
    pub contacts: u32,
    /// Overlapping marble pairs found (largest over the frame's steps).
    pub marble_overlaps: u32,
    /// Simulated time after the frame [s].
    pub time: f64,
}

/// A cloth vertex held by the mouse: it is moved towards `target` [m] and
/// follows it until released.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grab {
    pub vertex: u32,
    pub target: Vec3,
}

/// The toggles of the panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controls {
    /// Cloth–cloth (marble) collisions on.
    pub self_collision: bool,
    /// One response for every collider, or `None` for each collider's own.
    pub response: Option<Response>,
}

/// A live simulation the viewer can step, draw, reset and pull on.
pub trait Simulation {
    /// The cloth and colliders now (camera and options are the viewer's).
    fn scene(&self) -> SceneView<'_>;
    /// Advances one frame.
    fn advance(&mut self) -> Result<FrameStats, String>;
    /// Back to the initial state (controls and grab are kept).
    fn reset(&mut self);
    /// Holds a vertex (or lets go with `None`).
    fn set_grab(&mut self, grab: Option<Grab>);
    /// Whether vertex `v` may be grabbed (pinned vertices may not).
    fn can_grab(&self, v: u32) -> bool;
    fn controls(&self) -> Controls;
    /// Applies new toggles; an error says why they cannot be applied.
    fn set_controls(&mut self, controls: Controls) -> Result<(), String>;
}
