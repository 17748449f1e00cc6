//! The `[self_collision]` section to the core's [`MarbleSettings`].

use super::convert::{Failure, field};
use super::schema::SelfCollisionSection;
use drape::self_collision::{Exemption, MarbleRadius, MarbleResponse, MarbleSettings, VelocityResponse};

const P: &str = "self_collision";

/// `None` when the section is absent or `enabled = false`.
pub fn settings(s: Option<&SelfCollisionSection>) -> Result<Option<MarbleSettings>, Failure> {
    let Some(s) = s else { return Ok(None) };
    if s.enabled == Some(false) {
        return Ok(None);
    }
    let core = |e: drape::ModelError| field(e.field(), super::model_error_message(&e));
    let mut m = MarbleSettings::default();
    m.radius = match (s.radius, s.radius_factor) {
        (Some(_), Some(_)) => return Err(field(format!("{P}.radius_factor"), "expected either `radius` (m) or `radius_factor` (× edge length), not both")),
        (Some(r), None) if r.is_nan() || r <= 0.0 => return Err(field(format!("{P}.radius"), format!("expected a positive radius in metres, got {r}"))),
        (Some(r), None) => MarbleRadius::Absolute(r),
        (None, Some(f)) if f.is_nan() || f <= 0.0 => {
            return Err(field(format!("{P}.radius_factor"), format!("expected a positive multiple of the mean edge length, got {f}")));
        }
        (None, Some(f)) => MarbleRadius::RelativeToEdge(f),
        (None, None) => MarbleRadius::default(),
    };
    if let Some(name) = &s.exemption {
        m.exemption = Exemption::parse(name).ok_or_else(|| field(format!("{P}.exemption"), format!("expected one of {}, got \"{name}\"", Exemption::NAMES)))?;
    }
    if let Some(name) = &s.response {
        m.response = MarbleResponse::from_name(name).map_err(core)?;
    }
    match (m.response, s.max_iterations, s.iterations) {
        (MarbleResponse::BackUp { .. }, _, Some(_)) => return Err(field(format!("{P}.iterations"), "`iterations` applies to `response = \"separate\"`; the back-up response takes `max_iterations`")),
        (MarbleResponse::Separate { .. }, Some(_), _) => return Err(field(format!("{P}.max_iterations"), "`max_iterations` applies to `response = \"back-up\"`; the separate response takes `iterations`")),
        (MarbleResponse::BackUp { .. }, Some(n), _) => m.response = MarbleResponse::BackUp { max_iterations: n },
        (MarbleResponse::Separate { .. }, _, Some(n)) => m.response = MarbleResponse::Separate { iterations: n },
        _ => {}
    }
    let velocity = s.velocity.as_deref().unwrap_or("zero");
    m.velocity = VelocityResponse::from_name(velocity, s.restitution.unwrap_or(0.0)).map_err(core)?;
    match (m.velocity, s.restitution) {
        (VelocityResponse::Bounce { .. }, None) => return Err(field(P, "`velocity = \"bounce\"` needs `restitution`, in [0, 1]")),
        (VelocityResponse::Zero, Some(_)) => return Err(field(format!("{P}.restitution"), "`restitution` only applies to `velocity = \"bounce\"`")),
        _ => {}
    }
    Ok(Some(m))
}
