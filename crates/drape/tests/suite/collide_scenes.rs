//! Whole simulations: cloth falling onto every kind of collider never ends a
//! step inside one (slide and friction), settles without jitter, obeys the
//! Coulomb threshold on a slope, and is carried by a turning sticky sphere.

use crate::collide_support;

use collide_support::*;
use drape::collide::mesh::torus;
use drape::collide::{ColliderMotion, MeshShape, Pose, PoseKeyframe, Response, Shape};
use drape::*;
use std::sync::Arc;

const DT: f32 = 1.0 / 2000.0;
/// The bound on penetration after a step, for slide and friction [m].
const DEPTH: f32 = 1e-6;

/// A 1 m cloth of 17 × 17 vertices released 5 cm above `top` (the collider's
/// highest point under the cloth's centre), pinned at two corners when asked.
fn drop_onto(shape: Shape, pose: Pose, response: Response, top: f32, pinned: bool) -> u32 {
    let cloth = square(1.0, 17, Vec3::new(0.0, top + 0.05, 0.0));
    let cloth = if pinned { pinned_at_two_corners(cloth) } else { cloth };
    let m = model(cloth, vec![collider(shape, pose, response)]);
    let mut state = State::new(&m);
    let most = run_checked(&m, &mut state, DT, 1200, DEPTH);
    assert!(most > 20, "the cloth hardly touched the collider ({most} contacts at most)");
    most
}

fn for_slide_and_friction(f: impl Fn(Response)) {
    for r in [Response::Slide, Response::Friction(0.5)] {
        f(r);
    }
}

#[test]
fn cloth_pinned_at_two_corners_falling_onto_a_sphere_never_ends_inside() {
    for_slide_and_friction(|r| {
        drop_onto(Shape::Sphere { radius: 0.3 }, Pose::IDENTITY, r, 0.3, true);
    });
}

#[test]
fn cloth_falling_onto_a_box_never_ends_inside() {
    // A tilted table top, so faces, edges and a corner are hit.
    let pose = Pose::new(Vec3::new(0.1, -0.2, 0.0), Quat::from_rotation_z(0.3) * Quat::from_rotation_x(0.2));
    for_slide_and_friction(|r| {
        drop_onto(Shape::Box { half_extents: Vec3::new(0.3, 0.2, 0.25) }, pose, r, 0.1, false);
    });
}

#[test]
fn cloth_falling_onto_a_horizontal_cylinder_never_ends_inside() {
    // A pole along X, its caps under the cloth.
    let pose = Pose::new(Vec3::ZERO, Quat::from_rotation_z(std::f32::consts::FRAC_PI_2));
    for_slide_and_friction(|r| {
        drop_onto(Shape::Cylinder { radius: 0.15, half_height: 0.3 }, pose, r, 0.15, false);
    });
}

#[test]
fn cloth_falling_onto_a_capsule_never_ends_inside() {
    let pose = Pose::new(Vec3::ZERO, Quat::from_rotation_x(1.2));
    for_slide_and_friction(|r| {
        drop_onto(Shape::Capsule { radius: 0.12, half_height: 0.25 }, pose, r, 0.35, false);
    });
}

#[test]
fn cloth_falling_onto_a_plane_never_ends_inside() {
    let pose = Pose::new(Vec3::ZERO, Quat::from_rotation_x(0.1));
    for_slide_and_friction(|r| {
        drop_onto(Shape::Plane, pose, r, 0.05, false);
    });
}

#[test]
fn cloth_falling_onto_a_torus_mesh_never_ends_inside() {
    let (p, t) = torus(0.3, 0.1, 32, 16, "torus").unwrap();
    let mesh = Shape::Mesh(Arc::new(MeshShape::new(p, t, "mesh").unwrap()));
    // Tilted, so the cloth meets the ring off its axis.
    let pose = Pose::new(Vec3::ZERO, Quat::from_rotation_x(0.4));
    for_slide_and_friction(|r| {
        drop_onto(mesh.clone(), pose, r, 0.2, false);
    });
}

#[test]
fn a_collider_moving_up_through_the_cloth_never_leaves_it_inside() {
    // A ball pushed up from below through a cloth held at two corners, and back.
    let key = |time, y| PoseKeyframe { time, pose: Pose::at(Vec3::new(0.0, y, 0.0)) };
    let motion = ColliderMotion::Keyframes(vec![key(0.0, -0.5), key(0.4, 0.2), key(0.6, -0.5)]);
    for_slide_and_friction(|r| {
        let c = moving(Shape::Sphere { radius: 0.25 }, motion.clone(), r, 0.01);
        let m = model(pinned_at_two_corners(square(1.0, 17, Vec3::ZERO)), vec![c]);
        let mut state = State::new(&m);
        let most = run_checked(&m, &mut state, DT, 1200, DEPTH);
        assert!(most > 20, "{most}");
    });
}

/// Centroid of all vertices [m].
fn centroid(s: &State) -> Vec3 {
    s.positions.iter().sum::<Vec3>() / s.positions.len() as f32
}

fn max_speed(s: &State) -> f32 {
    s.velocities.iter().map(|v| v.length()).fold(0.0, f32::max)
}

#[test]
fn cloth_resting_on_a_sphere_comes_to_rest_without_jitter() {
    // Dropped 1 cm onto a ball it is wider than, with friction so it stays.
    // Air drag of 2 /s damps the swinging of the hanging skirt (springs are
    // only 10 % damped), which is not what is tested here.
    let cloth = square(1.0, 17, Vec3::new(0.0, 0.51, 0.0));
    let ball = collider(Shape::Sphere { radius: 0.5 }, Pose::IDENTITY, Response::Friction(0.5));
    let forces = ForceParams { drag: 2.0, ..ForceParams::default() };
    let m = ModelBuilder::new().cloth(cloth).collider(ball).forces(forces).build().unwrap();
    let mut state = State::new(&m);
    let mut solver = Solver::new(&m, SolverSettings::default());
    let mut in_contact = 0;
    // 6 s: the vertices near the rim, where the slope is steeper than
    // atan μ, slide until the springs hold them, for about 5 s.
    for _ in 0..12000 {
        in_contact = solver.step(&m, &mut state, &Control::NONE, DT).unwrap().contacts.contacts;
    }
    // 0.1 µJ in a 0.2 kg cloth is 1 mm/s rms. A response that
    // left velocity into the surface, or pushed vertices out with a kick,
    // would keep the vertices on the ball buzzing; they are still.
    let ke = state.kinetic_energy(&m);
    assert!(ke < 1e-7, "kinetic energy {ke:e} J after settling");
    assert!(max_speed(&state) < 0.01, "a vertex still moves at {} m/s", max_speed(&state));
    let on_ball: Vec<usize> = (0..m.vertex_count()).filter(|&i| state.positions[i].length() < 0.5 + 1e-4).collect();
    let buzz = on_ball.iter().map(|&i| state.velocities[i].length()).fold(0.0, f32::max);
    assert!(buzz < 1e-4, "a vertex resting on the ball moves at {buzz} m/s");
    assert!(on_ball.len() > 100 && in_contact > 100, "only {} vertices rest on the sphere ({in_contact} in contact)", on_ball.len());
    assert!(deepest(&m, &state) <= DEPTH);
    // It rests on the ball, draped: the centre on top, the corners below it.
    let top = state.positions[8 * 17 + 8];
    assert!((top - Vec3::new(0.0, 0.5, 0.0)).length() < 0.01, "centre vertex at {top}");
    assert!(state.positions[0].y < 0.3, "corner at {}", state.positions[0]);
}

/// A 0.2 m patch lying 0.1 mm above a plane tilted by 30° about Z, released
/// for 0.5 s without air drag. Returns how far it moved down the slope and
/// its final mean speed.
fn slide_down_slope(response: Response) -> (f32, f32) {
    let rot = Quat::from_rotation_z(30f32.to_radians());
    let (normal, uphill) = (rot * Vec3::Y, rot * Vec3::X);
    let mut g = GridSpec::new(0.2, 0.2, 6, 6);
    g.u = uphill;
    g.v = Vec3::NEG_Z;
    g.origin = normal * 1e-4 - uphill * 0.1 + Vec3::Z * 0.1;
    let m = ModelBuilder::new()
        .cloth(ClothSpec::grid(g))
        .collider(collider(Shape::Plane, Pose::new(Vec3::ZERO, rot), response))
        .forces(ForceParams { drag: 0.0, ..ForceParams::default() })
        .build()
        .unwrap();
    let mut state = State::new(&m);
    let c0 = centroid(&state);
    run_checked(&m, &mut state, DT, 1000, DEPTH);
    let mean_v = state.velocities.iter().sum::<Vec3>() / state.velocities.len() as f32;
    (-(centroid(&state) - c0).dot(uphill), mean_v.length())
}

#[test]
fn coulomb_threshold_on_a_30_degree_slope() {
    let (t, g, th) = (0.5f32, 9.81f32, 30f32.to_radians());
    // tan 30° = 0.577: μ = 0.8 holds; it may only settle by the 0.1 mm it fell.
    let (d, v) = slide_down_slope(Response::Friction(0.8));
    assert!(d.abs() < 2e-4 && v < 1e-6, "μ = 0.8 moved {d} m, speed {v}");
    // μ = 0.4 slides with a = g (sin θ − μ cos θ).
    let (d, v) = slide_down_slope(Response::Friction(0.4));
    let a = g * (th.sin() - 0.4 * th.cos());
    assert!((d - 0.5 * a * t * t).abs() < 0.02 * 0.5 * a * t * t, "μ = 0.4 moved {d} m, expected {}", 0.5 * a * t * t);
    assert!((v - a * t).abs() < 0.02 * a * t, "μ = 0.4 speed {v}, expected {}", a * t);
    // Frictionless: a = g sin θ.
    let (d, _) = slide_down_slope(Response::Slide);
    let a = g * th.sin();
    assert!((d - 0.5 * a * t * t).abs() < 0.01 * 0.5 * a * t * t, "slide moved {d} m, expected {}", 0.5 * a * t * t);
    // Stick: not at all.
    let (d, v) = slide_down_slope(Response::Stick);
    assert!(d.abs() < 2e-4 && v == 0.0, "stick moved {d} m, speed {v}");
}

#[test]
fn a_turning_sphere_with_stick_carries_the_cloth_around_its_axis() {
    let w = 1.0f32;
    let motion = ColliderMotion::Velocity { start: Pose::IDENTITY, linear: Vec3::ZERO, angular: Vec3::new(0.0, w, 0.0) };
    let m = model(square(0.4, 9, Vec3::new(0.0, 0.51, 0.0)), vec![moving(Shape::Sphere { radius: 0.5 }, motion, Response::Stick, 0.0)]);
    let mut state = State::new(&m);
    let mut solver = Solver::new(&m, SolverSettings::default());
    let mut advance = |state: &mut State, steps| {
        for _ in 0..steps {
            solver.step(&m, state, &Control::NONE, DT).unwrap();
        }
        state.positions.clone()
    };
    let a = advance(&mut state, 1000);
    let b = advance(&mut state, 2000);
    let on_ball = |p: &Vec3| (p.length() - 0.5).abs() < 1e-3;
    let mut carried = 0;
    for (pa, pb) in a.iter().zip(&b) {
        if on_ball(pa) && on_ball(pb) && Vec3::new(pa.x, 0.0, pa.z).length() > 0.05 {
            // Azimuth about +Y, increasing the way the ball turns.
            let (fa, fb) = ((-pa.z).atan2(pa.x), (-pb.z).atan2(pb.x));
            let turned = (fb - fa).rem_euclid(std::f32::consts::TAU);
            assert!((turned - w * 1.0).abs() < 0.01, "vertex at {pa} turned {turned} rad in 1 s, the ball {w}");
            assert!((pb.y - pa.y).abs() < 1e-3, "vertex at {pa} moved vertically to {pb}");
            carried += 1;
        }
    }
    assert!(carried >= 40, "only {carried} vertices stayed on the ball");
}

#[test]
fn same_input_gives_the_same_bits() {
    let run = || {
        let m = model(
            pinned_at_two_corners(square(1.0, 13, Vec3::new(0.0, 0.35, 0.0))),
            vec![collider(Shape::Sphere { radius: 0.3 }, Pose::IDENTITY, Response::Friction(0.3)), collider(Shape::Plane, Pose::at(Vec3::new(0.0, -0.2, 0.0)), Response::Stick)],
        );
        let mut state = State::new(&m);
        let mut solver = Solver::new(&m, SolverSettings::default());
        let mut reports = Vec::new();
        for _ in 0..600 {
            reports.push(solver.step(&m, &mut state, &Control::NONE, DT).unwrap().contacts);
        }
        (state, reports)
    };
    let (a, b) = (run(), run());
    assert!(a.1.iter().any(|r| r.contacts > 0));
    assert_eq!(a, b);
}

/// Steps a falling cloth onto a sticky ball next to the same cloth without
/// the ball (same integration, bit for bit) and checks every vertex: the
/// ones the free step put inside end exactly at their start-of-step
/// position carried by the ball's motion; all others are untouched.
fn stick_ends_at_the_carried_start(motion: ColliderMotion, tolerance: f32) {
    let ball = moving(Shape::Sphere { radius: 0.3 }, motion, Response::Stick, 0.0);
    let cloth = || pinned_at_two_corners(square(1.0, 13, Vec3::new(0.0, 0.33, 0.0)));
    let (m, free_model) = (model(cloth(), vec![ball.clone()]), model(cloth(), vec![]));
    let mut state = State::new(&m);
    let (mut solver, mut free_solver) = (Solver::new(&m, SolverSettings::default()), Solver::new(&free_model, SolverSettings::default()));
    let mut stuck = 0;
    for _ in 0..600 {
        let (start, t0) = (state.positions.clone(), state.time);
        let mut free = state.clone();
        free_solver.step(&free_model, &mut free, &Control::NONE, DT).unwrap();
        solver.step(&m, &mut state, &Control::NONE, DT).unwrap();
        let t1 = state.time;
        let (p0, p1) = (ball.pose_at(t0), ball.pose_at(t1));
        for i in 0..m.vertex_count() {
            let carried = p1.transform_point(p0.inverse_transform_point(start[i]));
            let hit = !m.is_pinned(i) && ball.penetration(free.positions[i], t1) > 0.0;
            if hit && ball.penetration(carried, t1) < 0.0 {
                let off = (state.positions[i] - carried).length();
                assert!(off <= tolerance, "vertex {i} ended {off:e} m from its carried start");
                stuck += 1;
            } else if !hit {
                assert_eq!(state.positions[i], free.positions[i], "vertex {i} was moved without a contact");
            }
        }
    }
    assert!(stuck > 1000, "only {stuck} stuck vertex-steps");
}

#[test]
fn stick_on_a_static_ball_ends_exactly_at_the_start() {
    stick_ends_at_the_carried_start(ColliderMotion::Static(Pose::IDENTITY), 0.0);
}

#[test]
fn stick_on_a_moving_ball_ends_at_the_start_moved_with_it() {
    let start = Pose::new(Vec3::new(0.0, -0.05, 0.0), Quat::from_rotation_x(0.3));
    stick_ends_at_the_carried_start(ColliderMotion::Velocity { start, linear: Vec3::new(0.1, 0.1, 0.0), angular: Vec3::new(0.5, 2.0, 0.0) }, 1e-6);
}

/// More colliders than the per-step frames kept on the stack (16): the one
/// that touches, listed last, acts exactly as it does alone, and the 19 far
/// away change nothing.
#[test]
fn many_colliders_act_as_the_one_that_touches() {
    let ball = || collider(Shape::Sphere { radius: 0.3 }, Pose::at(Vec3::new(0.05, -0.35, 0.0)), Response::Friction(0.4));
    let far = (0..19).map(|k| collider(Shape::Sphere { radius: 0.1 }, Pose::at(Vec3::new(10.0 + k as f32, 5.0, 0.0)), Response::Slide));
    let run = |colliders: Vec<drape::collide::Collider>| {
        let m = model(square(1.0, 17, Vec3::ZERO), colliders);
        let mut state = State::new(&m);
        let contacts = run_checked(&m, &mut state, DT, 600, DEPTH);
        (state, contacts)
    };
    let (alone, touched) = run(vec![ball()]);
    let (crowd, touched_too) = run(far.chain(std::iter::once(ball())).collect());
    assert!(touched > 0 && touched == touched_too, "{touched} and {touched_too} contacts");
    assert_eq!(alone.positions, crowd.positions);
    assert_eq!(alone.velocities, crowd.velocities);
}

/// With a few colliders (the per-step frames on the stack), the block path
/// takes the lanes near the unmoving sphere or the floor and no other
/// collider, the per-vertex path the rest. The oracle is the per-vertex path alone, which
/// more than 16 colliders force: a ball sunk into a floor, a tilted plane
/// and a box the cloth also reaches, and far colliders, give the same bits
/// both ways; and a floor and a box the cloth never reaches change nothing.
#[test]
fn a_sphere_among_other_colliders_gives_the_bits_of_the_per_vertex_path() {
    let ball = || collider(Shape::Sphere { radius: 0.3 }, Pose::at(Vec3::new(0.05, -0.35, 0.0)), Response::Friction(0.4));
    let floor = |y: f32| collider(Shape::Plane, Pose::at(Vec3::new(0.0, y, 0.0)), Response::Friction(0.6));
    let tilted = || collider(Shape::Plane, Pose::new(Vec3::new(0.0, -0.55, -0.4), Quat::from_rotation_x(0.4)), Response::Slide);
    let block = |x: f32| collider(Shape::Box { half_extents: Vec3::new(0.1, 0.2, 0.1) }, Pose::new(Vec3::new(x, -0.5, 0.2), Quat::from_rotation_y(0.5)), Response::Stick);
    let far = |k: usize| collider(Shape::Sphere { radius: 0.1 }, Pose::at(Vec3::new(10.0 + k as f32, 5.0, 0.0)), Response::Slide);
    let run = |colliders: Vec<drape::collide::Collider>| {
        let m = model(square(1.0, 17, Vec3::ZERO), colliders);
        let mut state = State::new(&m);
        let contacts = run_checked(&m, &mut state, DT, 900, DEPTH);
        (state, contacts)
    };
    let touching = || vec![floor(-0.3), ball(), tilted(), block(0.45)];
    let (mixed, c_mixed) = run(touching());
    let (plain, c_plain) = run(touching().into_iter().chain((0..14).map(far)).collect());
    assert!(c_mixed > 20 && c_mixed == c_plain, "{c_mixed} and {c_plain} contacts");
    assert!(mixed.positions.iter().any(|p| p.y < -0.29), "the cloth never reached the floor: the test would not mix the paths");
    let bits = |s: &State| s.positions.iter().chain(&s.velocities).flat_map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&mixed), bits(&plain));

    let (alone, c_alone) = run(vec![ball()]);
    let (untouched, c_untouched) = run(vec![floor(-5.0), block(30.0), ball()]);
    assert!(c_alone > 20 && c_alone == c_untouched, "{c_alone} and {c_untouched} contacts");
    assert_eq!(bits(&alone), bits(&untouched));
}

/// A vertex that ends just inside one fixed sphere, in the crease where a
/// second one overlaps it: moved out onto the first, it lands inside the
/// second. The block path must see that and leave the vertex to the
/// per-vertex path, which tests every collider after each move: the same
/// bits and the same "still inside" count as the per-vertex path alone.
#[test]
fn a_vertex_pushed_out_of_one_sphere_into_another_is_seen() {
    let (r, other) = (0.3f32, Vec3::new(0.59, 0.0, 0.0));
    // A direction where a point just inside the first sphere is outside the
    // second but its projection onto the first lies inside the second.
    let (u, depth) = (0..2000)
        .map(|k| 0.25 - k as f32 * 1e-4)
        .map(|phi| Vec3::new(phi.cos(), phi.sin(), 0.0))
        .find_map(|u| [0.0005f32, 0.001, 0.002, 0.004].into_iter().find(|&d| (u * (r - d) - other).length() > r + 1e-4 && (u * r - other).length() < r - 1e-4).map(|d| (u, d)))
        .expect("the spheres make a crease");
    let dt = 1.0 / 2000.0;
    let start = u * (r + 0.002);
    let velocity = (u * (r - depth) - start) / dt - Vec3::new(0.0, -9.81, 0.0) * dt;
    let far = |k: usize| collider(Shape::Sphere { radius: 0.1 }, Pose::at(Vec3::new(10.0 + k as f32, 5.0, 0.0)), Response::Slide);
    for response in [Response::Slide, Response::Friction(0.3)] {
        let step = |colliders: Vec<drape::collide::Collider>| {
            let cloth = ClothSpec::mesh(vec![start, start + Vec3::Y, start + Vec3::new(0.5, 1.0, 0.0)], vec![[0, 1, 2]]);
            let forces = ForceParams { drag: 0.0, ..ForceParams::default() };
            let m = colliders.into_iter().fold(ModelBuilder::new().cloth(cloth).forces(forces), |b, c| b.collider(c)).build().unwrap();
            let mut state = State::new(&m);
            state.velocities.iter_mut().for_each(|v| *v = velocity);
            let report = Solver::new(&m, SolverSettings::default()).step(&m, &mut state, &Control::NONE, dt).unwrap();
            (state.positions[0].to_array().map(f32::to_bits), state.velocities[0].to_array().map(f32::to_bits), report.contacts)
        };
        let pair = || vec![collider(Shape::Sphere { radius: r }, Pose::IDENTITY, response), collider(Shape::Sphere { radius: r }, Pose::at(other), response)];
        let block = step(pair());
        let plain = step(pair().into_iter().chain((0..15).map(far)).collect());
        assert!(plain.2.contacts > 0, "{response:?}: the vertex should land in a sphere");
        assert_eq!(block, plain, "{response:?}");
    }
}

/// A cloth dropped onto a floor, with each response: the block path (the
/// floor alone) gives the bits of the per-vertex path (the floor among 16
/// far colliders), and the cloth lies on the floor, not in it.
#[test]
fn a_cloth_on_a_floor_gives_the_bits_of_the_per_vertex_path() {
    let far = |k: usize| collider(Shape::Sphere { radius: 0.1 }, Pose::at(Vec3::new(10.0 + k as f32, 5.0, 0.0)), Response::Slide);
    for response in [Response::Slide, Response::Friction(0.5), Response::Stick] {
        let floor = || collider(Shape::Plane, Pose::at(Vec3::new(0.0, -0.1, 0.0)), response);
        let run = |colliders: Vec<drape::collide::Collider>| {
            let m = model(square(1.0, 21, Vec3::ZERO), colliders);
            let mut state = State::new(&m);
            let contacts = run_checked(&m, &mut state, DT, 1200, DEPTH);
            (state.positions.iter().chain(&state.velocities).flat_map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>(), contacts)
        };
        let (block, c_block) = run(vec![floor()]);
        let (plain, c_plain) = run(std::iter::once(floor()).chain((0..16).map(far)).collect());
        assert!(c_block > 300 && c_block == c_plain, "{response:?}: {c_block} and {c_plain} contacts");
        assert!(block == plain, "{response:?}: the block path differs from the per-vertex path");
    }
}

/// The easy model's known hole, seen by the crossing check: a cloth
/// falling onto a rod thinner than its cells keeps every vertex outside it,
/// while its edges pass through. A fine cloth draped on a sphere has no
/// edge inside it.
#[test]
fn the_crossing_check_sees_edges_through_a_thin_rod_and_none_on_a_sphere() {
    // A capsule of radius 4 mm along x (its axis turned from y), under a 32² cloth with 3.2 cm cells.
    let rod = collider(Shape::Capsule { radius: 0.004, half_height: 1.0 }, Pose::new(Vec3::ZERO, Quat::from_rotation_z(std::f32::consts::FRAC_PI_2)), Response::Slide);
    let m = model(square(1.0, 32, Vec3::new(0.0, 0.05, 0.0)), vec![rod]);
    let (mut state, mut solver) = (State::new(&m), Solver::new(&m, SolverSettings::default()));
    let mut counts = Vec::new();
    for _ in 0..60 {
        solver.steps(&m, &mut state, &Control::NONE, DT, 10).unwrap();
        counts.push(intersect::count_collider_crossings(&m, &state.positions, state.time));
    }
    assert_eq!(counts[0], 0, "{counts:?}");
    assert!(counts.iter().max().unwrap() >= &32, "a row of edges per column passes the rod: {counts:?}");
    assert_eq!(*counts.last().unwrap(), 0, "and the cloth ends below it: {counts:?}");
    assert!(state.positions.iter().all(|p| p.y < -0.05), "it fell through");

    let ball = collider(Shape::Sphere { radius: 0.3 }, Pose::IDENTITY, Response::Slide);
    let m = model(pinned_at_two_corners(square(1.0, 64, Vec3::new(0.0, 0.35, 0.0))), vec![ball]);
    let (mut state, mut solver) = (State::new(&m), Solver::new(&m, SolverSettings::default()));
    for _ in 0..40 {
        solver.steps(&m, &mut state, &Control::NONE, DT / 2.0, 30).unwrap();
        assert_eq!(intersect::count_collider_crossings(&m, &state.positions, state.time), 0, "at t = {}", state.time);
    }
}
