//! The `[contact]` section to the core's [`ContactSettings`].

use super::convert::{Failure, field};
use super::schema::ContactSection;
use drape::contact::ContactSettings;

const P: &str = "contact";

/// `None` for the easy model: the section absent or `mode = "easy"`.
pub fn settings(s: Option<&ContactSection>) -> Result<Option<ContactSettings>, Failure> {
    let Some(s) = s else { return Ok(None) };
    let guaranteed = match s.mode.as_deref().unwrap_or("easy") {
        "easy" => false,
        "guaranteed" => true,
        other => return Err(field(format!("{P}.mode"), format!("expected one of easy, guaranteed, got \"{other}\""))),
    };
    if !guaranteed {
        let given = [("thickness", s.thickness.is_some()), ("friction", s.friction.is_some()), ("max_rounds", s.max_rounds.is_some()), ("iterations", s.iterations.is_some())];
        if let Some((name, _)) = given.iter().find(|(_, g)| *g) {
            return Err(field(format!("{P}.{name}"), "applies to `mode = \"guaranteed\"`; the easy model keeps each collider's own thickness and response"));
        }
        return Ok(None);
    }
    let d = ContactSettings::default();
    Ok(Some(ContactSettings {
        thickness: s.thickness.unwrap_or(d.thickness),
        friction: s.friction.unwrap_or(d.friction),
        max_rounds: s.max_rounds.unwrap_or(d.max_rounds),
        iterations: s.iterations.unwrap_or(d.iterations),
    }))
}
