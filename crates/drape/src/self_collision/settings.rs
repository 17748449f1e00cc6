//! The user-facing parameters of the marble self-collision, their defaults,
//! and their validation against a built [`Model`].

use crate::error::ModelError;
use crate::model::Model;

/// How big the marbles are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MarbleRadius {
    /// A radius in metres.
    Absolute(f32),
    /// A multiple of the model's mean rest structural edge length h
    /// (dimensionless factor).
    RelativeToEdge(f32),
}

impl Default for MarbleRadius {
    /// `RelativeToEdge(0.7)`: radius r = 0.7·h. Why: a vertex of another layer
    /// is furthest from a square cell's corners at the cell centre, h/√2 away,
    /// so it cannot cross there when 2r > 0.71·h; an edge of another layer that
    /// pierces the cell centre has its end points h/2 above and below it, about
    /// √(h²/2 + h²/4) = 0.87·h from the corners, so it is caught when
    /// 2r > 0.87·h. Cells stretched s times make that 0.87·s·h: 2r = 1.4·h
    /// holds up to s = 1.6 (scene 1's cloth stretches 1.35× at its pins). The nearest pairs of a
    /// grid that no spring joins are a knight's move apart, √5·h = 2.24·h, so
    /// at rest they are 1.6× clear of 2r = 1.4·h and the cloth may compress
    /// to 62 % before they touch. The cloth reads as 2r = 1.4·h thick where
    /// it folds onto itself.
    fn default() -> Self {
        MarbleRadius::RelativeToEdge(0.7)
    }
}

/// Which pairs of vertices never collide.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Exemption {
    /// The default: [`Exemption::Springs`] for cloths made from a grid,
    /// [`Exemption::SpringsAndRestDistance`] for cloths made from a mesh (OBJ).
    /// A regular grid has no close pair that no spring joins (a knight's move,
    /// 2.24·h, is the nearest), while an irregular mesh can have two vertices
    /// closer than 2r that share no edge (thin triangles, fan centres), which
    /// would collide in the rest shape itself.
    #[default]
    Auto,
    /// Pairs joined by a spring of any kind (structural, shear or bend).
    Springs,
    /// Pairs joined by a spring, and pairs of the same cloth whose rest
    /// distance is below 2r. Pairs of different cloths are never exempted by
    /// distance: where two cloths start that close, validation refuses them.
    SpringsAndRestDistance,
}

impl Exemption {
    pub const NAMES: &'static str = "auto, springs, springs-and-rest-distance";
    pub fn parse(s: &str) -> Option<Exemption> {
        match s {
            "auto" => Some(Exemption::Auto),
            "springs" => Some(Exemption::Springs),
            "springs-and-rest-distance" | "rest-distance" => Some(Exemption::SpringsAndRestDistance),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Exemption::Auto => "auto",
            Exemption::Springs => "springs",
            Exemption::SpringsAndRestDistance => "springs-and-rest-distance",
        }
    }
}

/// How overlapping marbles are resolved after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarbleResponse {
    /// The notes' response: vertices whose marbles overlap are moved back along
    /// their straight path toward their start-of-step positions until no two
    /// marbles overlap (the time stays at the end of the step).
    /// `max_iterations` (count, default 16) bounds the refinement passes;
    /// after them, vertices still involved go all the way back to their start,
    /// which ends with no overlap. The falling pinned-middle cloth (24², dt
    /// 1/2000 s) never needs more than 3 passes in a step, so 16 leaves a wide
    /// margin at no cost (unused passes are not run); the full revert is
    /// stickier, so it should stay a rare fallback.
    BackUp { max_iterations: u32 },
    /// Push each overlapping pair apart along the line between them to exactly
    /// 2r, in proportion to inverse mass, in a fixed order; `iterations`
    /// (count, default 4) sweeps, each with a fresh search. Cheaper and less
    /// sticky than `BackUp`, but it can leave overlaps and does not stop a
    /// marble that moved through another within one step.
    Separate { iterations: u32 },
}

impl MarbleResponse {
    pub const NAMES: &'static str = "back-up, separate";
    /// Default passes of [`MarbleResponse::BackUp`].
    pub const DEFAULT_BACKUP_ITERATIONS: u32 = 16;
    /// Default sweeps of [`MarbleResponse::Separate`].
    pub const DEFAULT_SEPARATE_ITERATIONS: u32 = 4;

    /// The response called `name` with its default iteration count; an error
    /// for field `self_collision.response` that lists the valid names otherwise.
    pub fn from_name(name: &str) -> Result<MarbleResponse, ModelError> {
        match name {
            "back-up" | "backup" => Ok(MarbleResponse::BackUp { max_iterations: Self::DEFAULT_BACKUP_ITERATIONS }),
            "separate" => Ok(MarbleResponse::Separate { iterations: Self::DEFAULT_SEPARATE_ITERATIONS }),
            _ => Err(ModelError::param("self_collision.response", format!("one of {}", Self::NAMES), format!("{name:?}"))),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            MarbleResponse::BackUp { .. } => "back-up",
            MarbleResponse::Separate { .. } => "separate",
        }
    }
}

impl Default for MarbleResponse {
    fn default() -> Self {
        MarbleResponse::BackUp { max_iterations: Self::DEFAULT_BACKUP_ITERATIONS }
    }
}

/// What happens to the velocities of the colliding pairs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum VelocityResponse {
    /// The default, the notes' simplest choice: backed-up vertices stop
    /// relative to each other. Each moved vertex first loses the velocity of
    /// the displacement the response took back ((end − moved)/dt), then each
    /// colliding pair's relative velocity goes to zero, its momentum kept: the
    /// pair moves on with its common velocity. Folds settle, and a cloth that
    /// falls onto itself keeps falling (stopping in the world's frame made
    /// crumpled cloths hover in mid-air).
    #[default]
    Zero,
    /// For each colliding pair, the relative velocity along the line between
    /// the two vertices, if they approach, is reversed and scaled by
    /// `restitution` (dimensionless, in [0, 1]: 0 stops the approach, 1 is an
    /// elastic bounce), shared in proportion to inverse mass. Tangential
    /// velocity is kept: layers slide freely over each other.
    Bounce { restitution: f32 },
}

impl VelocityResponse {
    pub const NAMES: &'static str = "zero, bounce";
    /// The velocity response called `name` (`restitution` is used by
    /// `bounce` only); an error for field `self_collision.velocity` otherwise.
    pub fn from_name(name: &str, restitution: f32) -> Result<VelocityResponse, ModelError> {
        match name {
            "zero" => Ok(VelocityResponse::Zero),
            "bounce" => Ok(VelocityResponse::Bounce { restitution }),
            _ => Err(ModelError::param("self_collision.velocity", format!("one of {}", Self::NAMES), format!("{name:?}"))),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            VelocityResponse::Zero => "zero",
            VelocityResponse::Bounce { .. } => "bounce",
        }
    }
}

/// Marble self-collision parameters. Start from `MarbleSettings::default()`
/// and assign the public fields or chain the `with_*` methods (a private
/// field keeps what validation derives, so the struct-literal form is not
/// available); the model validates them and resolves the radius in metres
/// ([`MarbleSettings::radius_m`]).
///
/// ```
/// use drape::self_collision::{MarbleRadius, MarbleResponse, MarbleSettings};
/// let s = MarbleSettings::default()
///     .with_radius(MarbleRadius::Absolute(0.01))
///     .with_response(MarbleResponse::Separate { iterations: 2 });
/// assert_eq!(s.radius, MarbleRadius::Absolute(0.01));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MarbleSettings {
    /// Marble radius. Default `RelativeToEdge(0.7)` (see [`MarbleRadius`]).
    pub radius: MarbleRadius,
    /// Which pairs never collide. Default [`Exemption::Auto`].
    pub exemption: Exemption,
    /// Default `BackUp { max_iterations: 16 }`.
    pub response: MarbleResponse,
    /// Default [`VelocityResponse::Zero`].
    pub velocity: VelocityResponse,
    /// Filled by validation.
    pub(crate) resolved: Resolved,
}

/// What validation derives from the settings and the model.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Resolved {
    /// Marble radius [m]; 0 before validation.
    pub radius: f32,
    /// Per cloth (model order): whether pairs closer than 2r at rest are exempt.
    pub rest_exempt: Vec<bool>,
}

/// Largest accepted iteration count: more never helps and only costs time.
const MAX_ITERATIONS: u32 = 1000;

impl MarbleSettings {
    pub fn with_radius(mut self, radius: MarbleRadius) -> Self {
        self.radius = radius;
        self
    }
    pub fn with_exemption(mut self, exemption: Exemption) -> Self {
        self.exemption = exemption;
        self
    }
    pub fn with_response(mut self, response: MarbleResponse) -> Self {
        self.response = response;
        self
    }
    pub fn with_velocity(mut self, velocity: VelocityResponse) -> Self {
        self.velocity = velocity;
        self
    }

    /// Marble radius in metres, resolved against the model by validation
    /// (0 for settings that have not been through [`MarbleSettings::validated`]).
    pub fn radius_m(&self) -> f32 {
        self.resolved.radius
    }

    /// The radius in metres these settings give on `model`.
    pub fn resolve_radius(&self, model: &Model) -> f32 {
        match self.radius {
            MarbleRadius::Absolute(r) => r,
            MarbleRadius::RelativeToEdge(f) => f * model.mean_edge_length(),
        }
    }

    /// Whether pairs of cloth `cloth` closer than 2r at rest are exempt.
    pub(crate) fn rest_exempt(&self, cloth: usize) -> bool {
        self.resolved.rest_exempt.get(cloth).copied().unwrap_or(false)
    }

    /// Checks every parameter and resolves the radius on `model`. Errors name
    /// the field (`self_collision.radius`, `self_collision.restitution`,
    /// `self_collision.max_iterations`, `self_collision.iterations`).
    pub fn validated(mut self, model: &Model) -> Result<Self, ModelError> {
        let (value, what) = match self.radius {
            MarbleRadius::Absolute(r) => (r, "a positive radius in metres"),
            MarbleRadius::RelativeToEdge(f) => (f, "a positive multiple of the mean edge length"),
        };
        if !(value.is_finite() && value > 0.0) {
            return Err(ModelError::param("self_collision.radius", what, value));
        }
        let r = self.resolve_radius(model);
        if !(r.is_finite() && r > 0.0) {
            return Err(ModelError::param("self_collision.radius", "a radius that resolves to a positive number of metres", r));
        }
        if let VelocityResponse::Bounce { restitution } = self.velocity
            && !(restitution.is_finite() && (0.0..=1.0).contains(&restitution))
        {
            return Err(ModelError::param("self_collision.restitution", "a coefficient in [0, 1]", restitution));
        }
        let (field, n, low) = match self.response {
            MarbleResponse::BackUp { max_iterations } => ("self_collision.max_iterations", max_iterations, 0),
            MarbleResponse::Separate { iterations } => ("self_collision.iterations", iterations, 1),
        };
        if !(low..=MAX_ITERATIONS).contains(&n) {
            return Err(ModelError::param(field, format!("an iteration count from {low} to {MAX_ITERATIONS}"), n));
        }
        let rest_exempt = model
            .cloths
            .iter()
            .map(|c| match self.exemption {
                Exemption::Auto => c.grid.is_none(),
                Exemption::Springs => false,
                Exemption::SpringsAndRestDistance => true,
            })
            .collect();
        self.resolved = Resolved { radius: r, rest_exempt };
        super::no_overlap_at_start(model, &self)?;
        Ok(self)
    }
}
