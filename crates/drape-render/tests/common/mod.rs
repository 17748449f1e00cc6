//! Scenes and pixel helpers shared by the integration tests.
#![allow(dead_code)]

use drape::collide::{Collider, Pose, Response, Shape};
use drape::{ClothSpec, GridSpec, Model, ModelBuilder, Vec3};
use drape_render::gpu::srgb_to_linear;
use drape_render::{RenderError, Renderer, Srgb};
use image::{Rgba, RgbaImage};

pub const SPHERE_RADIUS: f32 = 0.4;
pub const GROUND_Y: f32 = -0.6;

/// A 1.6 m square cloth of 40×40 vertices above a sphere of radius 0.4 m at
/// the origin, over a ground plane at y = −0.6 m (the drape-on-sphere setup).
pub fn drape_on_sphere_model() -> Model {
    let cloth = ClothSpec::grid(GridSpec {
        origin: Vec3::new(-0.8, 0.5, 0.8),
        u: Vec3::X,
        v: Vec3::NEG_Z,
        ..GridSpec::new(1.6, 1.6, 40, 40)
    });
    let sphere = Collider::fixed("ball", Shape::Sphere { radius: SPHERE_RADIUS }, Pose::IDENTITY, Response::Slide, "collider[0]").unwrap();
    let ground = Collider::fixed("ground", Shape::Plane, Pose::at(Vec3::new(0.0, GROUND_Y, 0.0)), Response::Slide, "collider[1]").unwrap();
    ModelBuilder::new().cloth(cloth).collider(sphere).collider(ground).build().unwrap()
}

/// The cloth laid over the sphere by arc length from the top: the middle
/// follows the sphere down to its equator, the rest hangs straight down.
/// A stand-in for a simulated drape, close enough to look at.
pub fn draped_positions(model: &Model) -> Vec<Vec3> {
    let r = SPHERE_RADIUS * 1.02;
    model
        .rest_positions
        .iter()
        .map(|p| {
            let (d, phi) = ((p.x * p.x + p.z * p.z).sqrt(), p.z.atan2(p.x));
            let theta = d / r;
            let (c, s) = (phi.cos(), phi.sin());
            if theta <= std::f32::consts::FRAC_PI_2 {
                Vec3::new(r * theta.sin() * c, r * theta.cos(), r * theta.sin() * s)
            } else {
                Vec3::new(r * c, -(d - r * std::f32::consts::FRAC_PI_2), r * s)
            }
        })
        .collect()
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
