//! The scene file's `[camera]` (read by drape-io) as the renderer's camera.

use drape_io::scene::SceneCamera;
use drape_render::CameraSpec;

/// A camera set in the scene, or framing on the run when there is none.
pub fn spec(camera: Option<SceneCamera>) -> CameraSpec {
    match camera {
        Some(c) => CameraSpec::LookAt { position: c.position, target: c.target, fov_y_degrees: c.fov_degrees },
        None => CameraSpec::Auto,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn a_scene_camera_becomes_a_look_at_with_the_same_values() {
        let c = SceneCamera { position: Vec3::new(1.0, 2.0, 3.0), target: Vec3::new(0.0, 0.5, -1.0), fov_degrees: 50.0 };
        assert_eq!(spec(Some(c)), CameraSpec::LookAt { position: c.position, target: c.target, fov_y_degrees: 50.0 });
        assert_eq!(spec(None), CameraSpec::Auto);
    }
}
