//! [`Control`]: what a caller changes while stepping — grabbed vertices,
//! colliders switched off or moved by hand, a response override, marbles on
//! or off — passed to every step, so the [`crate::Model`] stays as built.

use crate::collide::{Pose, Response};
use crate::error::StepError;
use crate::model::Model;
use crate::self_collision::MarbleSettings;
use glam::Vec3;

/// The run-time inputs of a step. `Control::NONE` (the default) steps the
/// model exactly as described.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Control {
    /// Vertices held by the caller (a mouse grab) and where each is at the end
    /// of the step [m]: kinematic for the step, as a pinned vertex is, moving
    /// in a straight line from where it is. Free vertices only.
    pub held: Vec<(u32, Vec3)>,
    /// Per collider, by its index in [`Model::colliders`]: switched off, or
    /// placed by hand. Colliders past the end of the list behave as described.
    pub colliders: Vec<ColliderControl>,
    /// Every collider answers with this response instead of its own
    /// (`Friction(0)` is `Slide`, as for a collider's own).
    pub response: Option<Response>,
    /// Cloth–cloth collisions: as the model says, off, or with other settings.
    pub marbles: MarbleControl,
}

/// The run-time state of one collider.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColliderControl {
    /// False: the cloth passes through it. Default true.
    pub enabled: bool,
    /// Its poses at the start and the end of the step, instead of its
    /// motion's: a collider moved by hand (its surface velocity over the step
    /// follows from the two). `None`: as its motion says.
    pub poses: Option<(Pose, Pose)>,
}

impl Default for ColliderControl {
    fn default() -> Self {
        ColliderControl { enabled: true, poses: None }
    }
}

/// Whether and how the marbles run.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum MarbleControl {
    /// The model's settings (off if it has none).
    #[default]
    AsModel,
    Off,
    /// These settings, validated on the model ([`MarbleSettings::validated`]).
    On(MarbleSettings),
}

impl Control {
    /// No run-time input: the model as built.
    pub const NONE: Control = Control { held: Vec::new(), colliders: Vec::new(), response: None, marbles: MarbleControl::AsModel };

    /// The marble settings in force for `model`.
    pub(crate) fn marbles<'a>(&'a self, model: &'a Model) -> Option<&'a MarbleSettings> {
        match &self.marbles {
            MarbleControl::AsModel => model.self_collision.as_ref(),
            MarbleControl::Off => None,
            MarbleControl::On(s) => Some(s),
        }
    }

    /// The control of collider `i`.
    pub(crate) fn collider(&self, i: usize) -> ColliderControl {
        self.colliders.get(i).copied().unwrap_or_default()
    }

    /// Checks the inputs against `model`: held vertices exist, are free and
    /// have finite targets; colliders exist; poses and the response are valid.
    pub(crate) fn check(&self, model: &Model) -> Result<(), StepError> {
        let bad = |field: String, message: String| Err(StepError::InvalidControl(format!("{field}: {message}")));
        let n = model.vertex_count();
        for (k, &(v, target)) in self.held.iter().enumerate() {
            if v as usize >= n {
                return bad(format!("held[{k}]"), format!("vertex {v} is out of range: the model has {n} vertices"));
            }
            if model.is_pinned(v as usize) {
                return bad(format!("held[{k}]"), format!("vertex {v} is pinned; only free vertices can be held"));
            }
            if !target.is_finite() {
                return bad(format!("held[{k}]"), format!("expected a finite target in metres, got {target}"));
            }
        }
        if self.colliders.len() > model.colliders.len() {
            return bad("colliders".into(), format!("{} entries for a model with {} colliders", self.colliders.len(), model.colliders.len()));
        }
        for (i, c) in self.colliders.iter().enumerate() {
            for p in c.poses.iter().flat_map(|(a, b)| [a, b]) {
                if !(p.translation.is_finite() && p.rotation.is_finite() && (p.rotation.length() - 1.0).abs() < 1e-3) {
                    return bad(format!("colliders[{i}].poses"), format!("expected a finite position and a unit rotation, got {p:?}"));
                }
            }
        }
        if let Some(r) = self.response {
            r.validated("response").map_err(|e| StepError::InvalidControl(e.to_string()))?;
        }
        if let MarbleControl::On(s) = &self.marbles
            && !(s.radius_m().is_finite() && s.radius_m() > 0.0)
        {
            return bad("marbles".into(), "settings not validated on the model (MarbleSettings::validated)".into());
        }
        Ok(())
    }
}
