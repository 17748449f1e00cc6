//! The optional `[camera]` section: where a picture of the scene is taken
//! from. drape-io only reads and checks it; the renderer is not its concern.

use glam::Vec3;
use serde::Deserialize;

/// `[camera]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSection {
    /// Eye position [m].
    pub position: [f32; 3],
    /// The point at the centre of the picture [m].
    pub target: [f32; 3],
    /// Vertical field of view [degrees].
    pub fov: Option<f32>,
}

/// A camera set in the scene file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneCamera {
    /// Eye position [m].
    pub position: Vec3,
    /// The point at the centre of the picture [m].
    pub target: Vec3,
    /// Vertical field of view [degrees], in (0, 180). Default
    /// [`SceneCamera::DEFAULT_FOV_DEGREES`]: a mild telephoto, as the
    /// renderer's automatic framing uses.
    pub fov_degrees: f32,
}

impl SceneCamera {
    pub const DEFAULT_FOV_DEGREES: f32 = 35.0;
}

/// Checks the section: a field path and what was expected on failure.
/// (Non-finite numbers are refused earlier, for the whole file.)
pub fn convert(section: Option<&CameraSection>) -> Result<Option<SceneCamera>, (String, String)> {
    let Some(s) = section else { return Ok(None) };
    let (position, target) = (Vec3::from_array(s.position), Vec3::from_array(s.target));
    if (target - position).length() < 1e-6 {
        return Err(("camera.target".into(), format!("expected a point other than the camera position {:?}", s.position)));
    }
    let fov_degrees = s.fov.unwrap_or(SceneCamera::DEFAULT_FOV_DEGREES);
    if !(fov_degrees > 0.0 && fov_degrees < 180.0) {
        return Err(("camera.fov".into(), format!("expected a field of view between 0 and 180 degrees (exclusive), got {fov_degrees}")));
    }
    Ok(Some(SceneCamera { position, target, fov_degrees }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(position: [f32; 3], target: [f32; 3], fov: Option<f32>) -> CameraSection {
        CameraSection { position, target, fov }
    }

    #[test]
    fn a_camera_keeps_its_values_and_defaults_the_fov() {
        let c = convert(Some(&section([1.0, 2.0, 3.0], [0.0, 0.5, 0.0], None))).unwrap().unwrap();
        assert_eq!(c, SceneCamera { position: Vec3::new(1.0, 2.0, 3.0), target: Vec3::new(0.0, 0.5, 0.0), fov_degrees: 35.0 });
        assert_eq!(convert(None).unwrap(), None);
    }

    #[test]
    fn a_camera_at_its_target_or_with_a_bad_fov_is_refused_at_its_field() {
        let (path, msg) = convert(Some(&section([1.0; 3], [1.0; 3], None))).unwrap_err();
        assert_eq!(path, "camera.target");
        assert!(msg.contains("other than the camera position"), "{msg}");
        for fov in [0.0, -5.0, 180.0, 200.0] {
            let (path, msg) = convert(Some(&section([0.0; 3], [1.0; 3], Some(fov)))).unwrap_err();
            assert_eq!(path, "camera.fov");
            assert!(msg.contains("between 0 and 180"), "{msg}");
        }
    }
}
