//! Offscreen rendering: a cloth draped over a sphere, and the two sides of a cloth.

use crate::common;

use common::*;
use drape::{ClothSpec, GridSpec, ModelBuilder, Vec3};
use drape_render::{Bounds, Camera, ClothColours, RenderOptions, SceneView};

#[test]
fn cloth_draped_over_a_sphere_shows_its_front_over_a_plausible_area() {
    let (w, h) = (320, 240);
    let Some(mut r) = renderer(w, h) else { return };
    let model = drape_on_sphere_model();
    let positions = draped_positions(&model);
    let mut bounds = Bounds::EMPTY;
    bounds.include_points(&positions);
    let camera = Camera::framing(&bounds, w as f32 / h as f32);
    let scene = SceneView::of_model(&model, &positions, 0.0, camera);
    assert_eq!(scene.colliders.len(), 2);
    let img = r.render(&scene).unwrap();
    keep(&img, "drape_on_sphere");
    assert_eq!(img.dimensions(), (w, h));

    let o = RenderOptions::default();
    let bg = image::Rgba([o.background[0], o.background[1], o.background[2], 255]);
    let not_background = count(&img, |p| *p != bg);
    assert!(not_background > (w * h / 4) as usize, "only {not_background} pixels are not background");

    let colours = ClothColours::default();
    let front = count(&img, |p| is_shade_of(p, colours.front));
    let back = count(&img, |p| is_shade_of(p, colours.back));
    assert!(front > (w * h / 20) as usize, "the front colour covers only {front} pixels");

    // The cloth is framed to fill the picture, and nothing stands in front of
    // it: what shows as cloth must match the projected triangles (less the
    // anti-aliased rim and parts of the skirt hidden behind the sphere).
    let oracle = projected_coverage(&camera, &positions, &model.triangles(), w, h).iter().filter(|&&b| b).count();
    let cloth = front + back;
    let ratio = cloth as f64 / oracle as f64;
    assert!(oracle > (w * h / 6) as usize, "the oracle covers only {oracle} pixels: the framing is off");
    assert!((0.85..=1.01).contains(&ratio), "cloth pixels {cloth} vs projected area {oracle} (ratio {ratio:.3})");
}

/// A flat cloth with its front (+Y, counter-clockwise seen from above) up.
fn flat_cloth() -> drape::Model {
    let grid = GridSpec { origin: Vec3::new(-0.5, 0.0, 0.5), u: Vec3::X, v: Vec3::NEG_Z, ..GridSpec::new(1.0, 1.0, 8, 8) };
    ModelBuilder::new().cloth(ClothSpec::grid(grid)).build().unwrap()
}

#[test]
fn the_front_shows_from_above_and_the_back_from_below() {
    let (w, h) = (96, 64);
    let Some(mut r) = renderer(w, h) else { return };
    let model = flat_cloth();
    // Which side is the front: the triangles wind counter-clockwise around it.
    let [a, b, c] = model.triangles()[0].map(|i| model.rest_positions()[i as usize]);
    let up = (b - a).cross(c - a).y > 0.0;
    let colours = ClothColours::default();
    for (eye_y, looks_at_front) in [(2.0f32, up), (-2.0, !up)] {
        let camera = Camera::look_at(Vec3::new(0.3, eye_y, 1.2), Vec3::ZERO, 45.0);
        let mut scene = SceneView::of_model(&model, &model.rest_positions(), 0.0, camera);
        // No floor: from below it would hide the cloth.
        scene.options.floor = false;
        let img = r.render(&scene).unwrap();
        keep(&img, &format!("flat_from_y{eye_y}"));
        let front = count(&img, |p| is_shade_of(p, colours.front));
        let back = count(&img, |p| is_shade_of(p, colours.back));
        let (seen, unseen) = if looks_at_front { (front, back) } else { (back, front) };
        assert!(seen > (w * h / 10) as usize, "eye y {eye_y}: the side facing the camera covers {seen} pixels");
        assert_eq!(unseen, 0, "eye y {eye_y}: the far side shows through");
    }
}

#[test]
fn wireframe_draws_dark_lines_over_the_cloth() {
    let (w, h) = (96, 64);
    let Some(mut r) = renderer(w, h) else { return };
    let model = flat_cloth();
    let camera = Camera::look_at(Vec3::new(0.0, 1.6, 0.4), Vec3::ZERO, 45.0);
    let mut scene = SceneView::of_model(&model, &model.rest_positions(), 0.0, camera);
    let plain = r.render(&scene).unwrap();
    scene.options.wireframe = true;
    let wired = r.render(&scene).unwrap();
    keep(&wired, "wireframe");
    let dark = |img: &image::RgbaImage| count(img, |p| p.0[0] < 90 && p.0[1] < 90 && p.0[2] < 90);
    assert_eq!(dark(&plain), 0);
    // 7 cells a side, 16 grid lines and 7 diagonals, each tens of pixels long.
    assert!(dark(&wired) > 200, "only {} dark pixels", dark(&wired));
}
