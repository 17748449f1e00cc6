//! One call of `collide::respond` on hand-placed vertices: what each
//! response does to positions and velocities, what it reports, and that
//! pinned vertices are left alone.

use crate::collide_support;

use collide_support::*;
use drape::collide::{self, ColliderMotion, Pose, Response, Shape};
use drape::{Model, Quat, State, Vec3};

const DT: f64 = 0.01;

/// A 2 × 2 grid (four free vertices), far from everything, with `colliders`.
fn model_with(colliders: Vec<drape::collide::Collider>) -> Model {
    model(square(1.0, 2, Vec3::new(0.0, 50.0, 0.0)), colliders)
}

/// Vertex 0 goes from `start` to `end` with velocity `v`; the others stay far away.
fn respond_one(m: &Model, start: Vec3, end: Vec3, v: Vec3, t0: f64, passes: u32) -> (State, collide::ContactStats) {
    let mut state = State::new(m);
    let mut starts = state.positions.clone();
    starts[0] = start;
    state.positions[0] = end;
    state.velocities[0] = v;
    let stats = collide::respond(m, &starts, &mut state, t0, t0 + DT, passes);
    (state, stats)
}

fn sphere(response: Response) -> drape::collide::Collider {
    collider(Shape::Sphere { radius: 1.0 }, Pose::IDENTITY, response)
}

#[test]
fn slide_moves_to_the_closest_surface_point_and_removes_inward_velocity() {
    let m = model_with(vec![sphere(Response::Slide)]);
    let end = Vec3::new(0.3, 0.9, 0.0);
    let v = Vec3::new(2.0, -1.0, 0.5);
    let (s, stats) = respond_one(&m, Vec3::new(0.3, 1.2, 0.0), end, v, 0.0, 4);
    let x = s.positions[0];
    let n = end.normalize();
    assert!((x - n).length() < 1e-6, "{x} is not the closest surface point {n}");
    assert!(x.length() >= 1.0 - 1e-6, "left inside by {}", 1.0 - x.length());
    assert!(s.velocities[0].dot(n).abs() < 1e-6, "inward velocity left: {}", s.velocities[0]);
    let vt = v - n * v.dot(n);
    assert!((s.velocities[0] - vt).length() < 1e-6, "tangential velocity changed: {} vs {vt}", s.velocities[0]);
    assert_eq!(stats.contacts, 1);
    assert!((stats.max_penetration - (1.0 - end.length())).abs() < 1e-6, "{stats:?}");
    assert_eq!(stats.still_inside, 0);
    // The other vertices were not touched.
    assert_eq!(s.positions[1..], State::new(&m).positions[1..]);
}

#[test]
fn thickness_keeps_the_vertex_that_far_outside() {
    let th = 0.05;
    let c = moving(Shape::Sphere { radius: 1.0 }, ColliderMotion::Static(Pose::IDENTITY), Response::Slide, th);
    let m = model_with(vec![c]);
    // Outside the sphere but within the thickness: a contact.
    let (s, stats) = respond_one(&m, Vec3::new(0.0, 1.5, 0.0), Vec3::new(0.0, 1.02, 0.0), Vec3::ZERO, 0.0, 4);
    assert_eq!(stats.contacts, 1);
    assert!((stats.max_penetration - 0.03).abs() < 1e-6);
    assert!((s.positions[0].y - 1.05).abs() < 1e-6, "{}", s.positions[0]);
}

#[test]
fn stick_returns_exactly_to_the_start_on_a_static_collider() {
    let m = model_with(vec![sphere(Response::Stick)]);
    let start = Vec3::new(0.2, 1.0001, -0.1);
    let (s, stats) = respond_one(&m, start, Vec3::new(0.25, 0.95, -0.1), Vec3::new(5.0, -5.0, 0.0), 3.0, 4);
    assert_eq!(s.positions[0], start, "stick must restore the start bit for bit");
    assert_eq!(s.velocities[0], Vec3::ZERO);
    assert_eq!(stats.contacts, 1);
}

#[test]
fn stick_falls_back_to_the_surface_when_the_start_was_inside() {
    let m = model_with(vec![sphere(Response::Stick)]);
    let (s, _) = respond_one(&m, Vec3::new(0.0, 0.5, 0.0), Vec3::new(0.0, 0.6, 0.0), Vec3::ZERO, 0.0, 4);
    assert!((s.positions[0] - Vec3::Y).length() < 1e-6, "{}", s.positions[0]);
}

#[test]
fn stick_on_a_moving_collider_carries_the_start_with_it() {
    let motion = ColliderMotion::Velocity {
        start: Pose::new(Vec3::new(0.0, 0.0, 0.0), Quat::from_rotation_x(0.2)),
        linear: Vec3::new(1.0, 0.5, 0.0),
        angular: Vec3::new(0.0, 3.0, 1.0),
    };
    let c = moving(Shape::Sphere { radius: 1.0 }, motion.clone(), Response::Stick, 0.0);
    let m = model_with(vec![c]);
    let t0 = 2.0;
    let (p0, p1) = (motion.pose_at(t0), motion.pose_at(t0 + DT));
    // Just outside the sphere at t0, and deep inside at t1.
    let start = p0.translation + Vec3::new(0.6, 0.8, 0.0) * 1.001;
    let end = p1.translation + Vec3::new(0.0, 0.5, 0.0);
    let (s, _) = respond_one(&m, start, end, Vec3::ZERO, t0, 4);
    let expect = p1.transform_point(p0.inverse_transform_point(start));
    assert!((s.positions[0] - expect).length() < 1e-6, "{} vs carried {expect}", s.positions[0]);
    // Moving with the surface: the material point's displacement over the step.
    let v = (expect - start) / DT as f32;
    assert!((s.velocities[0] - v).length() < 1e-3, "{} vs {v}", s.velocities[0]);
}

#[test]
fn friction_slows_the_tangential_velocity_by_mu_times_the_normal_speed_removed() {
    let plane = |mu| collider(Shape::Plane, Pose::IDENTITY, Response::Friction(mu));
    let start = Vec3::new(0.0, 0.0, 0.0);
    let end = Vec3::new(0.1, -0.01, 0.0);
    let v = Vec3::new(10.0, -1.0, 0.0);
    // The contact removes 1 m/s of normal speed; μ·1 m/s = 2 < 10 m/s: keeps
    // 80 % of the tangential velocity, and of the displacement (slips 0.08).
    let (s, _) = respond_one(&model_with(vec![plane(2.0)]), start, end, v, 0.0, 4);
    assert!((s.positions[0] - Vec3::new(0.08, 0.0, 0.0)).length() < 1e-6, "{}", s.positions[0]);
    assert!(s.positions[0].y >= 0.0);
    assert!((s.velocities[0] - Vec3::new(8.0, 0.0, 0.0)).length() < 1e-5, "{}", s.velocities[0]);
    // μ·1 m/s = 20 > 10 m/s: sticks, no tangential velocity left.
    let (s, _) = respond_one(&model_with(vec![plane(20.0)]), start, end, v, 0.0, 4);
    assert!((s.positions[0] - start).length() < 1e-6, "{}", s.positions[0]);
    assert!(s.velocities[0].length() < 1e-6, "{}", s.velocities[0]);
}

#[test]
fn friction_zero_is_slide() {
    let plane = |r| collider(Shape::Plane, Pose::new(Vec3::ZERO, Quat::from_rotation_z(0.4)), r);
    let a = respond_one(&model_with(vec![plane(Response::Friction(0.0))]), Vec3::new(0.0, 0.1, 0.0), Vec3::new(0.3, -0.2, 0.1), Vec3::new(1.0, -2.0, 0.3), 0.0, 4);
    let b = respond_one(&model_with(vec![plane(Response::Slide)]), Vec3::new(0.0, 0.1, 0.0), Vec3::new(0.3, -0.2, 0.1), Vec3::new(1.0, -2.0, 0.3), 0.0, 4);
    assert_eq!(a.0, b.0);
}

#[test]
fn pinned_vertices_are_never_moved() {
    let cloth = square(1.0, 2, Vec3::ZERO).with_pins(vec![drape::PinSpec::fixed(drape::PinSelector::Vertices(vec![0]))]);
    let m = model(cloth, vec![collider(Shape::Sphere { radius: 2.0 }, Pose::IDENTITY, Response::Slide)]);
    let mut state = State::new(&m);
    let before = state.clone();
    let starts = state.positions.clone();
    let stats = collide::respond(&m, &starts, &mut state, 0.0, DT, 4);
    assert_eq!(state.positions[0], before.positions[0]);
    assert_eq!(state.velocities[0], before.velocities[0]);
    // The three free ones (all inside the sphere) were pushed out.
    assert_eq!(stats.contacts, 3);
    assert!(state.positions[1..].iter().all(|x| x.length() >= 2.0 - 1e-6), "{:?}", state.positions);
}

#[test]
fn a_vertex_pushed_from_one_collider_into_another_is_resolved_by_passes() {
    let ball = collider(Shape::Sphere { radius: 1.0 }, Pose::IDENTITY, Response::Slide);
    let floor = collider(Shape::Plane, Pose::at(Vec3::new(0.0, 0.9, 0.0)), Response::Slide);
    let m = model_with(vec![ball, floor]);
    let (s, stats) = respond_one(&m, Vec3::new(0.3, 2.0, 0.0), Vec3::new(0.3, 0.5, 0.0), Vec3::ZERO, 0.0, 4);
    let x = s.positions[0];
    assert!(x.length() >= 1.0 - 1e-6 && x.y >= 0.9 - 1e-6, "{x} is inside one of them");
    assert_eq!((stats.contacts, stats.still_inside), (1, 0), "{stats:?}");
}

#[test]
fn a_vertex_that_cannot_be_resolved_is_reported_still_inside() {
    // On the axis of two overlapping balls, pushing out of one pushes into the other.
    let a = collider(Shape::Sphere { radius: 1.0 }, Pose::IDENTITY, Response::Slide);
    let b = collider(Shape::Sphere { radius: 1.0 }, Pose::at(Vec3::new(1.5, 0.0, 0.0)), Response::Slide);
    let m = model_with(vec![a, b]);
    let (_, stats) = respond_one(&m, Vec3::new(0.9, 3.0, 0.0), Vec3::new(0.9, 0.0, 0.0), Vec3::ZERO, 0.0, 4);
    assert_eq!((stats.contacts, stats.still_inside), (1, 1), "{stats:?}");
}

#[test]
fn a_moving_surface_gives_its_velocity_to_the_vertex_it_pushes() {
    // A floor rising at 2 m/s, frictionless.
    let motion = ColliderMotion::Velocity { start: Pose::IDENTITY, linear: Vec3::new(0.0, 2.0, 0.0), angular: Vec3::ZERO };
    let m = model_with(vec![moving(Shape::Plane, motion, Response::Slide, 0.0)]);
    let t0 = 1.0;
    let floor = 2.0 * (t0 + DT) as f32;
    let (s, _) = respond_one(&m, Vec3::new(0.0, floor, 0.0), Vec3::new(0.5, floor - 0.001, 0.0), Vec3::new(3.0, 0.0, 0.0), t0, 4);
    assert!((s.positions[0].y - floor).abs() < 1e-5);
    assert!((s.velocities[0] - Vec3::new(3.0, 2.0, 0.0)).length() < 1e-3, "{}", s.velocities[0]);
}

#[test]
fn a_non_finite_vertex_does_not_panic_any_shape() {
    // The blow-up guard reports it after the response; the response must survive it.
    let (p, t) = drape::collide::mesh::torus(0.5, 0.2, 8, 6, "t").unwrap();
    let mesh = Shape::Mesh(std::sync::Arc::new(drape::collide::MeshShape::new(p, t, "m").unwrap()));
    let shapes = [
        Shape::Sphere { radius: 1.0 },
        Shape::Plane,
        Shape::Box { half_extents: Vec3::ONE },
        Shape::Cylinder { radius: 1.0, half_height: 1.0 },
        Shape::Capsule { radius: 1.0, half_height: 1.0 },
        mesh,
    ];
    for shape in shapes {
        for r in [Response::Stick, Response::Slide, Response::Friction(0.5)] {
            let m = model_with(vec![collider(shape.clone(), Pose::IDENTITY, r)]);
            for bad in [Vec3::NAN, Vec3::new(f32::INFINITY, 0.0, 0.0)] {
                let (s, stats) = respond_one(&m, Vec3::ZERO, bad, bad, 0.0, 4);
                assert!(!s.positions[0].is_finite() || stats.contacts == 1, "{shape:?}");
            }
        }
    }
}
