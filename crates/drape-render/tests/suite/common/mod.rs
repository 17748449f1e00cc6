//! Scenes and pixel helpers shared by the integration tests.

use drape::{Model, Vec3};
use drape_render::gpu::srgb_to_linear;
use drape_render::{RenderError, Renderer, Srgb};
use image::{Rgba, RgbaImage};

#[allow(unused_imports)]
pub use drape_render::demo::draped_positions;

/// The drape-on-sphere setup: a 1.6 m cloth of 40×40 vertices over a ball and a ground.
pub fn drape_on_sphere_model() -> Model {
    drape_render::demo::drape_on_sphere(40)
}

/// A renderer, or `None` (with a note) when this machine has no adapter and
/// this is not CI; on CI (CI=true) a missing adapter fails the test.
pub fn renderer(width: u32, height: u32) -> Option<Renderer> {
    match Renderer::new_offscreen(width, height, 4) {
        Ok(r) => Some(r),
        Err(e @ RenderError::NoAdapter { .. }) if std::env::var("CI").as_deref() != Ok("true") => {
            eprintln!("SKIPPED (no graphics adapter here; CI requires one): {e}");
            None
        }
        Err(e) => panic!("cannot make a renderer: {e}"),
    }
}

/// A pixel's linear RGB divided by its sum, or None for a pixel too dark to tell.
pub fn chromaticity(p: &Rgba<u8>) -> Option<[f32; 3]> {
    let l = [0, 1, 2].map(|i| srgb_to_linear(p.0[i]));
    let s = l[0] + l[1] + l[2];
    (s > 0.03).then(|| l.map(|c| c / s))
}

/// True when the pixel is the colour `c` under some white light (any brightness).
pub fn is_shade_of(p: &Rgba<u8>, c: Srgb) -> bool {
    let target = chromaticity(&Rgba([c[0], c[1], c[2], 255])).unwrap();
    chromaticity(p).is_some_and(|q| (0..3).map(|i| (q[i] - target[i]).abs()).sum::<f32>() < 0.06)
}

pub fn count(img: &RgbaImage, f: impl Fn(&Rgba<u8>) -> bool) -> usize {
    img.pixels().filter(|p| f(p)).count()
}

/// Pixels of a `w`×`h` picture whose centre falls inside one of the projected
/// triangles: a CPU oracle for how much of the picture the cloth covers.
pub fn projected_coverage(camera: &drape_render::Camera, positions: &[Vec3], triangles: &[[u32; 3]], w: u32, h: u32) -> Vec<bool> {
    let mut mask = vec![false; (w * h) as usize];
    for t in triangles {
        let Some(p) = t.iter().map(|&i| camera.project(positions[i as usize], w, h)).collect::<Option<Vec<_>>>() else { continue };
        let (lo, hi) = (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]));
        let area = (p[1] - p[0]).perp_dot(p[2] - p[0]);
        if area.abs() < 1e-9 {
            continue;
        }
        for y in (lo.y.floor().max(0.0) as u32)..(hi.y.ceil().min(h as f32) as u32) {
            for x in (lo.x.floor().max(0.0) as u32)..(hi.x.ceil().min(w as f32) as u32) {
                let q = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let e = [0, 1, 2].map(|i| (p[(i + 1) % 3] - p[i]).perp_dot(q - p[i]) * area.signum());
                if e.iter().all(|&v| v >= 0.0) {
                    mask[(y * w + x) as usize] = true;
                }
            }
        }
    }
    mask
}

/// Saves a test's picture under $DRAPE_TEST_PICTURES (when set) for a person to look at.
pub fn keep(img: &RgbaImage, name: &str) {
    if let Some(dir) = std::env::var_os("DRAPE_TEST_PICTURES") {
        let _ = std::fs::create_dir_all(&dir);
        img.save(std::path::Path::new(&dir).join(format!("{name}.png"))).unwrap();
    }
}
