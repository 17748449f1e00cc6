//! Which pairs never collide, and the check that the starting shape has no
//! overlapping marbles.

use super::settings::MarbleSettings;
use super::spatial_hash::SpatialHash;
use crate::error::ModelError;
use crate::model::Model;

/// The exemption rule of a validated model, ready to filter candidate pairs.
#[derive(Clone, Copy)]
pub(crate) struct Exempt<'a> {
    model: &'a Model,
    settings: &'a MarbleSettings,
    /// (2r)² [m²].
    d2: f32,
}

impl<'a> Exempt<'a> {
    pub fn new(model: &'a Model, settings: &'a MarbleSettings) -> Self {
        let d = 2.0 * settings.radius_m();
        Exempt { model, settings, d2: d * d }
    }

    /// Index of the cloth that owns vertex `v`.
    #[inline]
    fn cloth_of(&self, v: u32) -> usize {
        self.model.cloths.partition_point(|c| c.vertices.end <= v)
    }

    /// True when the pair (a, b) never collides: joined by a spring, or — where
    /// the rule applies — of the same cloth and closer than 2r at rest.
    #[inline]
    pub fn is_exempt(&self, a: u32, b: u32) -> bool {
        if self.model.connected(a, b) {
            return true;
        }
        let ca = self.cloth_of(a);
        if !self.settings.rest_exempt(ca) || ca != self.cloth_of(b) {
            return false;
        }
        let rest = &self.model.rest_positions;
        (rest[b as usize] - rest[a as usize]).length_squared() < self.d2
    }

    /// The filter for the broad phase: keeps the pairs that do collide.
    #[inline]
    pub fn collides(&self, a: u32, b: u32) -> bool {
        !self.is_exempt(a, b)
    }
}

/// Refuses settings under which two non-exempt marbles already overlap in the
/// shape the simulation starts from (rest positions, pins placed at t = 0):
/// the back-up response relies on a start without overlap.
pub(crate) fn no_overlap_at_start(model: &Model, settings: &MarbleSettings) -> Result<(), ModelError> {
    let mut positions = model.rest_positions.clone();
    model.place_pins(0.0, &mut positions);
    let r = settings.radius_m();
    let mut hash = SpatialHash::default();
    hash.build(&positions, 2.0 * r);
    let exempt = Exempt::new(model, settings);
    let mut pairs = Vec::new();
    hash.pairs(&positions, 2.0 * r, |a, b| exempt.collides(a, b), &mut pairs);
    let Some(&(a, b)) = pairs.first() else { return Ok(()) };
    let dist = (positions[b as usize] - positions[a as usize]).length();
    let (ca, cb) = (exempt.cloth_of(a), exempt.cloth_of(b));
    let name = |c: usize| model.cloths[c].name.as_str();
    let hint = if ca == cb {
        "a smaller radius, or exemption springs-and-rest-distance"
    } else {
        "a smaller radius, or cloths placed further apart"
    };
    Err(ModelError::param(
        "self_collision.radius",
        format!(
            "marbles that do not overlap at the start, but {} pairs do, first vertices {a} (cloth {:?}) and {b} (cloth {:?}), {dist:.4} m apart, closer than 2r = {:.4} m; use {hint}",
            pairs.len(),
            name(ca),
            name(cb),
            2.0 * r
        ),
        format!("a radius of {r} m"),
    ))
}
