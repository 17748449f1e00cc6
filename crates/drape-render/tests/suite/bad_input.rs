//! Bad input gets a clear error, never a panic or a picture.

use crate::common;

use common::*;
use drape::Vec3;
use drape_render::encode::OutputKind;
use drape_render::{Camera, RenderError, RenderOptions, Renderer, SceneView};
use std::path::Path;

#[test]
fn zero_and_huge_sizes_are_refused_with_the_limit() {
    for (w, h) in [(0, 240), (320, 0), (100_000, 100), (64, 9000)] {
        let e = Renderer::new_offscreen(w, h, 4).unwrap_err();
        assert!(matches!(e, RenderError::Size { width, height, .. } if width == w && height == h), "{w}x{h}: {e}");
        let msg = e.to_string();
        assert!(msg.contains(&format!("{w}x{h}")) && msg.contains("from 1 to 8192"), "{msg}");
    }
}

#[test]
fn msaa_must_be_one_or_four() {
    let e = Renderer::new_offscreen(64, 64, 3).unwrap_err();
    assert_eq!(e.to_string(), "MSAA sample count 3 is not allowed: expected 1 or 4");
}

#[test]
fn unknown_extensions_are_named() {
    let e = OutputKind::from_path(Path::new("out/frame.bmp")).unwrap_err();
    assert_eq!(e.to_string(), "out/frame.bmp: unknown output extension \"bmp\"; expected .png, .gif or .mp4");
    assert!(OutputKind::from_path(Path::new("noext")).is_err());
    assert_eq!(OutputKind::from_path(Path::new("a.GIF")).unwrap(), OutputKind::Gif);
}

fn scene<'a>(positions: &'a [Vec3], triangles: &'a [[u32; 3]]) -> SceneView<'a> {
    SceneView {
        positions,
        triangles,
        cloths: vec![],
        colliders: vec![],
        camera: Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 40.0),
        options: RenderOptions::default(),
        stage: None,
    }
}

#[test]
#[allow(clippy::single_range_in_vec_init)]
fn inconsistent_scenes_are_explained() {
    let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
    let e = scene(&p, &[[0, 1, 3]]).validate().unwrap_err();
    assert_eq!(e.to_string(), "invalid scene: triangle 0 [0, 1, 3] uses a vertex past the 3 positions");
    let nan = [Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Y];
    assert!(scene(&nan, &[[0, 1, 2]]).validate().unwrap_err().to_string().contains("cloth vertex 1 has a non-finite position"));
    let mut s = scene(&p, &[[0, 1, 2]]);
    s.cloths = vec![0..2];
    assert!(s.validate().unwrap_err().to_string().contains("cloth triangle range 0..2 is not within the 1 triangles"));
    let mut s = scene(&p, &[[0, 1, 2]]);
    s.camera.target = s.camera.eye;
    assert!(s.validate().unwrap_err().to_string().contains("camera position and target are the same point"));
    s.camera = Camera::look_at(Vec3::Z, Vec3::ZERO, 180.0);
    assert!(s.validate().unwrap_err().to_string().contains("field of view"));
}

#[test]
fn the_renderer_refuses_a_bad_scene_and_keeps_working() {
    let Some(mut r) = renderer(32, 32) else { return };
    let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
    assert!(matches!(r.render(&scene(&p, &[[0, 1, 7]])), Err(RenderError::Scene(_))));
    assert_eq!(r.render(&scene(&p, &[[0, 1, 2]])).unwrap().dimensions(), (32, 32));
    let e = r.resize(0, 10).unwrap_err();
    assert!(matches!(e, RenderError::Size { .. }));
    r.resize(48, 16).unwrap();
    assert_eq!(r.render(&scene(&p, &[[0, 1, 2]])).unwrap().dimensions(), (48, 16));
}
