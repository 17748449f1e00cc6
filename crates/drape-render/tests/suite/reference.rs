//! A known tiny scene — one triangle, a fixed camera — against a committed
//! reference picture, and against where the camera says its corners go.

use crate::common;

use common::*;
use drape::Vec3;
use drape_render::{Camera, ClothColours, RenderOptions, SceneView};
use image::RgbaImage;
use std::path::PathBuf;

const W: u32 = 64;
const H: u32 = 48;

fn triangle() -> [Vec3; 3] {
    [Vec3::new(-0.6, -0.4, 0.0), Vec3::new(0.7, -0.3, 0.0), Vec3::new(-0.1, 0.6, 0.0)]
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.2, 0.3, 2.5), Vec3::ZERO, 40.0)
}

fn reference_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference/one_triangle.png")
}

fn render() -> Option<RgbaImage> {
    let mut r = renderer(W, H)?;
    let positions = triangle();
    let scene = SceneView {
        positions: &positions,
        triangles: &[[0, 1, 2]],
        cloths: vec![],
        colliders: vec![],
        camera: camera(),
        options: RenderOptions { floor: false, ..RenderOptions::default() },
        stage: None,
    };
    Some(r.render(&scene).unwrap())
}

#[test]
fn one_triangle_matches_the_reference_picture() {
    let Some(img) = render() else { return };
    keep(&img, "one_triangle");
    if std::env::var_os("DRAPE_BLESS").is_some() {
        img.save(reference_path()).unwrap();
        eprintln!("wrote {}", reference_path().display());
    }
    let reference = image::open(reference_path())
        .unwrap_or_else(|e| panic!("{}: {e} (DRAPE_BLESS=1 writes it)", reference_path().display()))
        .to_rgba8();
    assert_eq!(reference.dimensions(), img.dimensions());
    // Drivers may place edge samples slightly differently: the interior must
    // match closely, and no pixel may be far off.
    let diffs: Vec<u8> = img.pixels().zip(reference.pixels()).map(|(a, b)| (0..3).map(|i| a.0[i].abs_diff(b.0[i])).max().unwrap()).collect();
    let close = diffs.iter().filter(|&&d| d <= 3).count();
    assert!(close as f64 >= 0.98 * diffs.len() as f64, "only {close} of {} pixels within 3 levels", diffs.len());
    let worst = *diffs.iter().max().unwrap();
    assert!(worst <= 96, "a pixel differs by {worst} levels");
}

#[test]
fn the_triangle_lands_where_the_camera_projects_it() {
    let Some(img) = render() else { return };
    let cam = camera();
    let corners = triangle().map(|p| cam.project(p, W, H).unwrap());
    let centroid = (corners[0] + corners[1] + corners[2]) / 3.0;
    let front = ClothColours::default().front;
    let at = |p: glam::Vec2| img.get_pixel(p.x as u32, p.y as u32);
    assert!(is_shade_of(at(centroid), front), "centroid pixel {:?}", at(centroid));
    // Points a little inside each corner are cloth; points beyond each corner are background.
    let bg = RenderOptions::default().background;
    for c in corners {
        let inside = c + (centroid - c) * 0.25;
        assert!(is_shade_of(at(inside), front), "near corner {c}: {:?}", at(inside));
        let outside = c + (c - centroid).normalize() * 3.0;
        if outside.x >= 0.0 && outside.y >= 0.0 && outside.x < W as f32 && outside.y < H as f32 {
            assert_eq!(at(outside).0[..3], bg, "beyond corner {c}");
        }
    }
    // The cloth's pixel count matches the projected area (pixel centres inside).
    let oracle = projected_coverage(&cam, &triangle(), &[[0, 1, 2]], W, H).iter().filter(|&&b| b).count() as f64;
    let cloth = count(&img, |p| is_shade_of(p, front)) as f64;
    assert!((cloth - oracle).abs() <= 0.08 * oracle, "{cloth} cloth pixels vs {oracle} projected");
}
