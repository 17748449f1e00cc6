//! [`Response`]: what a collider does to a vertex it finds inside it.

use super::invalid;
use crate::error::ModelError;

/// How a collider answers a vertex that ends a step inside it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Response {
    /// Infinite friction: the vertex goes back to its start-of-step position,
    /// carried along with the collider's motion over the step, and moves with
    /// the surface.
    Stick,
    /// Frictionless: the vertex goes to the closest surface point. The default,
    /// the notes' "repelled" point.
    #[default]
    Slide,
    /// Coulomb friction with coefficient μ (dimensionless, ≥ 0): to the
    /// surface, and the tangential velocity relative to the surface slowed
    /// by μ × the inward normal speed the contact removes (sticking if that
    /// is at least all of it), the step's tangential displacement scaled
    /// alike. A law of velocities, so it holds at any step size and in a
    /// moving collider's frame (up to the rounding of its f32 poses, from
    /// which its surface velocity is taken): a cloth on a slope of angle θ
    /// slides with g·(sin θ − μ·cos θ) when μ < tan θ and stays put otherwise.
    /// μ = 0 is [`Response::Slide`].
    Friction(f32),
}

impl Response {
    pub fn name(self) -> &'static str {
        match self {
            Response::Stick => "stick",
            Response::Slide => "slide",
            Response::Friction(_) => "friction",
        }
    }

    /// Checks μ (finite, ≥ 0; an error names `{field}.mu`) and turns
    /// `Friction(0)` into `Slide`.
    pub fn validated(self, field: &str) -> Result<Response, ModelError> {
        if let Response::Friction(mu) = self {
            if !(mu.is_finite() && mu >= 0.0) {
                return Err(invalid(format!("{field}.mu"), format!("expected a non-negative friction coefficient, got {mu}")));
            }
            if mu == 0.0 {
                return Ok(Response::Slide);
            }
        }
        Ok(self)
    }
}
