//! Coulomb friction is a law of velocities: on a plane tilted by θ a cloth
//! slides with g·(sin θ − μ·cos θ) when μ < tan θ and stays put when
//! μ > tan θ, whatever the step size, and the same in the frame of a plane
//! that moves.

use drape::collide::{Collider, ColliderMotion, Pose, Response, Shape};
use drape::*;

const G: f32 = 9.81;
/// Simulated time of each run [s].
const T: f32 = 2.0;

/// A 20 cm, 9 × 9 cloth lying on a plane tilted by `theta` about X (moving
/// at `plane_velocity`, the cloth with it), friction `mu`, no drag; stepped
/// `substeps` times per 1/30 s frame for `T`. Returns the centroid's
/// displacement relative to the plane, and the unit down-slope direction.
fn slide(theta: f32, mu: f32, substeps: u32, plane_velocity: Vec3) -> (Vec3, Vec3) {
    slide_with(Integrator::SYMPLECTIC_EULER, theta, mu, substeps, plane_velocity)
}

/// [`slide`] with `integrator`.
fn slide_with(integrator: Integrator, theta: f32, mu: f32, substeps: u32, plane_velocity: Vec3) -> (Vec3, Vec3) {
    let rot = Quat::from_rotation_x(theta);
    let (n, u, v) = (rot * Vec3::Y, rot * Vec3::X, rot * Vec3::NEG_Z);
    let mut grid = GridSpec::new(0.2, 0.2, 9, 9);
    (grid.u, grid.v, grid.origin) = (u, v, -u * 0.1 - v * 0.1);
    let mut cloth = ClothSpec::grid(grid);
    cloth.initial_velocity = plane_velocity;
    let motion = ColliderMotion::Velocity { start: Pose::new(Vec3::ZERO, rot), linear: plane_velocity, angular: Vec3::ZERO };
    let plane = Collider::new("slope", Shape::Plane, motion, Response::Friction(mu), 0.0, "collider[0]").unwrap();
    let forces = ForceParams { drag: 0.0, ..ForceParams::default() };
    let model = ModelBuilder::new().cloth(cloth).collider(plane).forces(forces).build().unwrap();
    let mut state = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings { integrator, ..SolverSettings::default() });
    let clock = Clock::new(1.0 / 30.0, substeps);
    let frames = (T * 30.0).round() as u32;
    for _ in 0..frames {
        solver.frame(&model, &mut state, &Control::NONE, clock).unwrap();
    }
    let centroid = |x: &[Vec3]| x.iter().sum::<Vec3>() / x.len() as f32;
    let moved = centroid(&state.positions) - centroid(model.rest_positions()) - plane_velocity * state.time as f32;
    let down = (Vec3::NEG_Y - n * n.dot(Vec3::NEG_Y)).normalize();
    (moved, down)
}

#[test]
fn sliding_accelerates_at_the_coulomb_rate_at_every_step_size() {
    for (theta_deg, mu) in [(25.0f32, 0.35f32), (25.0, 0.0), (35.0, 0.5), (25.0, 0.42)] {
        let theta = theta_deg.to_radians();
        assert!(mu < theta.tan());
        let exact = G * (theta.sin() - mu * theta.cos());
        for substeps in [100, 400, 1600] {
            let (moved, down) = slide(theta, mu, substeps, Vec3::ZERO);
            let a = 2.0 * moved.dot(down) / (T * T);
            assert!((a - exact).abs() <= 0.05 * exact, "θ {theta_deg}°, μ {mu}, {substeps} substeps: {a} m/s² against {exact}");
            assert!((moved - down * moved.dot(down)).length() < 1e-3, "it slides straight down: {moved}");
        }
    }
}

#[test]
fn sticking_holds_at_every_step_size() {
    for (theta_deg, extra) in [(25.0f32, 0.05f32), (20.0, 0.3)] {
        let theta = theta_deg.to_radians();
        let mu = theta.tan() + extra;
        for substeps in [100, 400, 1600] {
            let (moved, _) = slide(theta, mu, substeps, Vec3::ZERO);
            assert!(moved.length() < 1e-3, "θ {theta_deg}°, μ {mu}, {substeps} substeps: moved {} m", moved.length());
        }
    }
}

#[test]
fn friction_acts_in_the_frame_of_a_moving_plane() {
    let (theta, mu) = (25.0f32.to_radians(), 0.35);
    let rot = Quat::from_rotation_x(theta);
    // The plane glides along its own surface, across the slope and up it.
    let along = rot * Vec3::X * 0.7 + rot * Vec3::NEG_Z * 0.4;
    let (still, down) = slide(theta, mu, 400, Vec3::ZERO);
    let (moving, _) = slide(theta, mu, 400, along);
    let exact = G * (theta.sin() - mu * theta.cos());
    let a = 2.0 * moving.dot(down) / (T * T);
    assert!((a - exact).abs() <= 0.05 * exact, "in the plane's frame: {a} m/s² against {exact}");
    // Within 5 %: the plane's velocity comes from its f32 poses a step
    // apart, whose rounding (~1e-7 m at 1 m) is felt in every step.
    assert!((moving - still).length() < 0.05 * still.length(), "relative to the plane, the same slide: {moving} vs {still}");
    // Stuck on a moving plane, the cloth rides along with it.
    let (stuck, _) = slide(theta, theta.tan() + 0.1, 400, along);
    assert!(stuck.length() < 1e-3, "stuck relative to the moving plane: {stuck}");
}

/// Backward Euler holds a resting cloth on the plane as a constraint of its
/// solve and applies the friction bounded by the constraint's impulse: the
/// same Coulomb rates at frame-sized steps (1, 2 and 8 per 1/30 s frame),
/// where the explicit integrators blow up with this cloth.
#[test]
fn backward_euler_slides_and_sticks_by_coulomb_at_frame_steps() {
    let be = Integrator::BACKWARD_EULER;
    for (theta_deg, mu) in [(25.0f32, 0.35f32), (25.0, 0.0), (35.0, 0.5)] {
        let theta = theta_deg.to_radians();
        let exact = G * (theta.sin() - mu * theta.cos());
        for substeps in [1, 2, 8] {
            let (moved, down) = slide_with(be, theta, mu, substeps, Vec3::ZERO);
            let a = 2.0 * moved.dot(down) / (T * T);
            assert!((a - exact).abs() <= 0.05 * exact, "θ {theta_deg}°, μ {mu}, {substeps} substeps: {a} m/s² against {exact}");
        }
    }
    for substeps in [1, 2, 8] {
        let theta = 25.0f32.to_radians();
        let (moved, _) = slide_with(be, theta, theta.tan() + 0.05, substeps, Vec3::ZERO);
        assert!(moved.length() < 1e-3, "{substeps} substeps: the sticking cloth moved {} m", moved.length());
    }
}

/// The same in the frame of a moving plane with backward Euler at two steps
/// per frame: the resting constraint moves with the surface, and friction
/// acts on the velocity relative to it.
#[test]
fn backward_euler_friction_acts_in_the_frame_of_a_moving_plane() {
    let be = Integrator::BACKWARD_EULER;
    let (theta, mu) = (25.0f32.to_radians(), 0.35);
    let rot = Quat::from_rotation_x(theta);
    let along = rot * Vec3::X * 0.7 + rot * Vec3::NEG_Z * 0.4;
    let (still, _) = slide_with(be, theta, mu, 2, Vec3::ZERO);
    let (moving, _) = slide_with(be, theta, mu, 2, along);
    assert!((moving - still).length() < 0.05 * still.length(), "relative to the plane, the same slide: {moving} vs {still}");
    let (stuck, _) = slide_with(be, theta, theta.tan() + 0.1, 2, along);
    assert!(stuck.length() < 1e-3, "stuck relative to the moving plane: {stuck}");
}
