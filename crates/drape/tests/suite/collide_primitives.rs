//! The analytic primitives' one query against two oracles: signed distance
//! functions written here, and parry3d's own point projections. Random
//! points everywhere, and many near box edges and corners, cylinder rims and
//! caps, and the axes where the nearest direction is not unique.

use crate::collide_support;

use collide_support::*;
use drape::collide::{Collider, Pose, Response, Shape};
use drape::{Quat, Vec3};
use parry3d::query::PointQuery;

const TOL: f32 = 2e-5;

fn check(shape: &Shape, sdf: impl Fn(Vec3) -> f32, oracle: &dyn PointQuery, points: &[Vec3]) {
    let mut inside = 0;
    for &p in points {
        let q = shape.project_local(p);
        let s = sdf(p);
        let ctx = format!("{} at {p}: {q:?}, sdf {s}", shape.kind_name());
        assert!((q.distance - s).abs() <= TOL, "distance: {ctx}");
        if s.abs() > TOL {
            assert_eq!(q.inside, s < 0.0, "inside: {ctx}");
        }
        inside += q.inside as u32;
        assert!(((p - q.point).length() - q.distance.abs()).abs() <= TOL, "|p - point| != |distance|: {ctx}");
        assert!(sdf(q.point).abs() <= TOL, "point is not on the surface: {ctx}");
        assert!((q.normal.length() - 1.0).abs() <= 1e-5, "normal not unit: {ctx}");
        if q.distance.abs() > 1e-3 {
            let away = (p - q.point).normalize() * if q.inside { -1.0 } else { 1.0 };
            assert!((q.normal - away).length() <= 1e-4, "normal: {ctx}");
        }
        // The outward normal points out: a small step along it leaves the solid.
        assert!(sdf(q.point + q.normal * 1e-3) > 0.0, "normal points inwards: {ctx}");
        let o = oracle.project_local_point(p, false);
        if !o.point.is_finite() {
            // parry3d answers NaN at a ball's centre; the library answers +Y.
            continue;
        }
        if s.abs() > TOL {
            assert_eq!(o.is_inside, q.inside, "parry's inside: {ctx}, parry {o:?}");
        }
        assert!(((o.point - p).length() - q.distance.abs()).abs() <= TOL, "parry's distance: {ctx}, parry {o:?}");
        if !q.inside && q.distance > TOL {
            // Outside, the closest point of a convex solid is unique.
            assert!((o.point - q.point).length() <= TOL, "parry's closest point: {ctx}, parry {o:?}");
        }
    }
    // The samples hit both sides, so each branch was checked.
    assert!(inside > points.len() as u32 / 10 && inside < points.len() as u32 * 9 / 10, "{inside} of {} inside", points.len());
}

/// `count` points at `base` plus a random offset of up to `spread` in each coordinate.
fn around(rng: &mut Rng, base: Vec3, spread: f32, count: usize) -> Vec<Vec3> {
    (0..count).map(|_| base + rng.vec(-spread, spread)).collect()
}

#[test]
fn sphere_matches_the_oracles() {
    let r = 0.7;
    let mut rng = Rng::new(1);
    let mut pts: Vec<Vec3> = (0..3000).map(|_| rng.vec(-1.2, 1.2)).collect();
    pts.extend((0..2000).map(|_| rng.dir() * (r + rng.range(-0.01, 0.01))));
    pts.extend(around(&mut rng, Vec3::ZERO, 1e-3, 200));
    pts.push(Vec3::ZERO);
    check(&Shape::Sphere { radius: r }, |p| p.length() - r, &parry3d::shape::Ball::new(r), &pts);
}

#[test]
fn plane_matches_the_oracles() {
    let mut rng = Rng::new(2);
    let pts: Vec<Vec3> = (0..3000).map(|_| rng.vec(-3.0, 3.0)).collect();
    check(&Shape::Plane, |p| p.y, &parry3d::shape::HalfSpace::new(Vec3::Y), &pts);
}

#[test]
fn box_matches_the_oracles_near_faces_edges_and_corners() {
    let h = Vec3::new(0.5, 0.3, 0.8);
    let mut rng = Rng::new(3);
    let mut pts: Vec<Vec3> = (0..3000).map(|_| rng.in_box(h * 1.5)).collect();
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                let corner = h * Vec3::new(sx, sy, sz);
                pts.extend(around(&mut rng, corner, 0.02, 150));
                // Along the three edges that meet at this corner.
                for axis in 0..3 {
                    let mut on_edge = corner;
                    on_edge[axis] *= rng.range(-1.0, 1.0);
                    pts.extend(around(&mut rng, on_edge, 0.02, 40));
                }
            }
        }
    }
    // Inside, near the planes where two faces are equally near.
    pts.extend((0..500).map(|_| {
        let mut p = rng.in_box(h);
        p.y = p.y.signum() * (h.y - (h.x - p.x.abs())) + rng.range(-1e-3, 1e-3);
        p.clamp(-h, h)
    }));
    pts.push(Vec3::ZERO);
    check(&Shape::Box { half_extents: h }, |p| sdf_box(h, p), &parry3d::shape::Cuboid::new(h), &pts);
}

#[test]
fn cylinder_matches_the_oracles_near_caps_rims_and_axis() {
    let (r, hh) = (0.4, 0.6);
    let mut rng = Rng::new(4);
    let mut pts: Vec<Vec3> = (0..3000).map(|_| rng.in_box(Vec3::new(0.7, 0.9, 0.7))).collect();
    for sy in [-1.0, 1.0] {
        for _ in 0..400 {
            let a = rng.range(0.0, std::f32::consts::TAU);
            // Near the rim circle.
            pts.push(Vec3::new(r * a.cos(), sy * hh, r * a.sin()) + rng.vec(-0.02, 0.02));
            // Near the cap, inside and outside.
            let rho = rng.range(0.0, r);
            pts.push(Vec3::new(rho * a.cos(), sy * hh + rng.range(-0.02, 0.02), rho * a.sin()));
        }
    }
    // On and near the axis, where the side's direction is arbitrary.
    pts.extend((0..300).map(|_| Vec3::new(rng.range(-1e-4, 1e-4), rng.range(-0.9, 0.9), rng.range(-1e-4, 1e-4))));
    pts.extend([Vec3::ZERO, Vec3::new(0.0, 0.3, 0.0), Vec3::new(0.0, -0.59, 0.0)]);
    check(
        &Shape::Cylinder { radius: r, half_height: hh },
        |p| sdf_cylinder(r, hh, p),
        &parry3d::shape::Cylinder::new(hh, r),
        &pts,
    );
}

#[test]
fn capsule_matches_the_oracles_near_ends_and_axis() {
    let (r, hh) = (0.3, 0.5);
    let mut rng = Rng::new(5);
    let mut pts: Vec<Vec3> = (0..3000).map(|_| rng.in_box(Vec3::new(0.5, 1.0, 0.5))).collect();
    for sy in [-1.0, 1.0] {
        pts.extend(around(&mut rng, Vec3::new(0.0, sy * hh, 0.0), 0.35, 500));
    }
    pts.extend((0..300).map(|_| Vec3::new(0.0, rng.range(-0.9, 0.9), 0.0)));
    check(&Shape::Capsule { radius: r, half_height: hh }, |p| sdf_capsule(r, hh, p), &parry3d::shape::Capsule::new_y(hh, r), &pts);
}

#[test]
fn world_queries_apply_the_pose_and_thickness() {
    let h = Vec3::new(0.5, 0.2, 0.3);
    let pose = Pose::new(Vec3::new(1.0, 2.0, -0.5), Quat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 0.7));
    let c = Collider::new("b", Shape::Box { half_extents: h }, drape::collide::ColliderMotion::Static(pose), Response::Slide, 0.05, "c").unwrap();
    let mut rng = Rng::new(6);
    for _ in 0..2000 {
        let x = pose.translation + rng.vec(-1.0, 1.0);
        let local = pose.rotation.inverse() * (x - pose.translation);
        let w = c.project(x, 0.0);
        let s = sdf_box(h, local);
        assert!((w.distance - s).abs() <= TOL, "{x}: {w:?} vs sdf {s}");
        assert!((c.penetration(x, 0.0) - (0.05 - s)).abs() <= TOL);
        let back = pose.rotation.inverse() * (w.point - pose.translation);
        assert!(sdf_box(h, back).abs() <= TOL, "world point is not on the posed box");
        assert!((w.normal.length() - 1.0).abs() < 1e-5);
    }
}
