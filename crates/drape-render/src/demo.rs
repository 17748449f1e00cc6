//! A built-in demonstration scene — a square cloth over a ball on a ground —
//! for the demo binary, the viewer test and benchmarks. Scene files live in
//! drape-io; this one is made in code so the crate can test itself.

use drape::collide::{Collider, Pose, Response, Shape};
use drape::{ClothSpec, GridSpec, Model, ModelBuilder, Vec3};

/// Radius of the ball [m].
pub const SPHERE_RADIUS: f32 = 0.4;
/// Height of the ground plane [m].
pub const GROUND_Y: f32 = -0.6;

/// A 1.6 m square cloth of `n`×`n` vertices, 0.5 m up, level, above a ball of
/// radius 0.4 m at the origin, over a ground plane at y = −0.6 m.
pub fn drape_on_sphere(n: u32) -> Model {
    let cloth = ClothSpec::grid(GridSpec { origin: Vec3::new(-0.8, 0.5, 0.8), u: Vec3::X, v: Vec3::NEG_Z, ..GridSpec::new(1.6, 1.6, n, n) });
    let ball = Shape::Sphere { radius: SPHERE_RADIUS };
    // Both are made from constants known to be valid.
    let sphere = Collider::fixed("ball", ball, Pose::IDENTITY, Response::Friction(0.3), "collider[0]").expect("valid ball");
    let ground = Collider::fixed("ground", Shape::Plane, Pose::at(Vec3::new(0.0, GROUND_Y, 0.0)), Response::Friction(0.5), "collider[1]").expect("valid ground");
    ModelBuilder::new().cloth(cloth).collider(sphere).collider(ground).build().expect("valid demonstration model")
}

/// The cloth laid over the ball by arc length from the top: the middle
/// follows the ball down to its equator, the rest hangs straight down. A
/// stand-in for a simulated drape, close enough to look at and instant to make.
pub fn draped_positions(model: &Model) -> Vec<Vec3> {
    let r = SPHERE_RADIUS * 1.02;
    model
        .rest_positions()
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
