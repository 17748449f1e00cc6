//! The backward Euler integrator against analytic solutions (its exact
//! discrete recurrence, and first-order convergence to the continuous
//! solution), against the explicit integrator at equilibrium, and its
//! stability, dissipation, determinism and convergence reports.

use crate::common;
use drape::collide::{Collider, Pose, Response, Shape};
use drape::*;

fn implicit(tolerance: f32) -> SolverSettings {
    SolverSettings { integrator: Integrator::BACKWARD_EULER, implicit: ImplicitSettings { tolerance, ..ImplicitSettings::default() }, ..SolverSettings::default() }
}

fn extension(s: &State) -> f64 {
    ((s.positions[1] - s.positions[0]).length() - 1.0) as f64
}

/// One damped spring between two free masses (relative motion μ·ë = −k·e − c·ė,
/// linear along its axis, so one linearisation is exact): the step is the
/// backward Euler recurrence to rounding, and the error against the
/// continuous solution is first order: at most ω₀²·h·t·e₀ (twice the
/// amplitude error ½·ω₀²·h·t·e₀ of the method's leading term), and halving
/// h halves it.
#[test]
fn a_damped_spring_follows_the_backward_euler_recurrence_and_converges_at_first_order() {
    let (k, c, m, e0) = (100.0f64, 0.5f64, 0.1f64, 0.05f64);
    let mu = m / 2.0;
    let (w0, zeta) = ((k / mu).sqrt(), c / (2.0 * (k * mu).sqrt()));
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let exact = |t: f64| e0 * (-zeta * w0 * t).exp() * ((wd * t).cos() + zeta * w0 / wd * (wd * t).sin());
    let t_end = 0.2;
    let mut errors = Vec::new();
    for h in [1e-4f64, 5e-5] {
        let model = drape::testing::spring_pair_in(k as f32, c as f32, m as f32, m as f32, 1.0, e0 as f32, Vec3::ZERO, false);
        let mut s = State::new(&model);
        let mut solver = Solver::new(&model, implicit(1e-6));
        let (mut e, mut de) = (e0, 0.0f64);
        let mut worst = 0.0f64;
        let steps = (t_end / h).round() as u32;
        for n in 1..=steps {
            solver.step(&model, &mut s, &Control::NONE, h as f32).unwrap();
            // [1, −h; h·k/μ, 1 + h·c/μ]·(e', ė') = (e, ė)
            let (a, b, cc, d) = (1.0, -h, h * k / mu, 1.0 + h * c / mu);
            let det = a * d - b * cc;
            (e, de) = ((d * e - b * de) / det, (-cc * e + a * de) / det);
            let got = extension(&s);
            assert!((got - e).abs() < 2e-3 * e0, "h = {h}, step {n}: {got} against the recurrence's {e}");
            worst = worst.max((got - exact(n as f64 * h)).abs());
        }
        assert!(worst <= w0 * w0 * h * t_end * e0, "h = {h}: error {worst} above the first-order bound");
        errors.push(worst);
    }
    let order = errors[0] / errors[1];
    assert!((1.7..2.3).contains(&order), "halving the step divided the error by {order}, not 2");
}

/// The angle [rad] of the pendulum from its rest direction `down`.
fn angle(s: &State, down: Vec3) -> f32 {
    let d = (s.positions[1] - s.positions[0]).normalize();
    down.cross(d).z.atan2(down.dot(d))
}

/// A pendulum of 1 m on a stiff rod, released 0.1 rad from the vertical:
/// its period is 2π·√(L/g)·(1 + θ₀²/16) within 1 %, and its amplitude
/// decays as backward Euler's (1 + ω²h²)^(−n/2) (the method's numerical
/// damping, first order in h) within 10 %.
#[test]
fn a_pendulum_swings_with_its_period_and_the_methods_damping() {
    let (theta0, g) = (0.1f32, 9.81f32);
    // Rest direction at θ₀ from +X, where the bob starts.
    let down = Vec3::new(theta0.cos(), theta0.sin(), 0.0);
    for h in [0.01f32, 0.005] {
        let model = drape::testing::spring_pair_in(1e4, 0.0, 1.0, 0.1, 1.0, 0.0, g * down, true);
        let mut s = State::new(&model);
        let mut solver = Solver::new(&model, implicit(1e-5));
        let mut crossings = Vec::new();
        let mut last = angle(&s, down);
        let t_end = 10.0f32;
        let steps = (t_end / h).round() as u32;
        let mut late_peak = 0.0f32;
        for n in 1..=steps {
            solver.step(&model, &mut s, &Control::NONE, h).unwrap();
            let a = angle(&s, down);
            if last < 0.0 && a >= 0.0 {
                crossings.push(n as f32 * h - h * a / (a - last));
            }
            if n as f32 * h > t_end - 2.1 {
                late_peak = late_peak.max(a.abs());
            }
            last = a;
        }
        let length = 1.0 + 0.1 * g / 1e4;
        let period = 2.0 * std::f32::consts::PI * (length / g).sqrt() * (1.0 + theta0 * theta0 / 16.0);
        let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f32;
        assert!((measured / period - 1.0).abs() < 0.01, "h = {h}: period {measured} s, expected {period} s");
        let w = (g / length).sqrt();
        let predicted = theta0 * (1.0 + w * w * h * h).powf(-0.5 * (t_end - 1.0) / h);
        assert!((late_peak / predicted - 1.0).abs() < 0.1, "h = {h}: amplitude {late_peak} near the end, the method's damping predicts {predicted}");
    }
}

/// A cloth hanging from its top edge comes to the explicit integrator's
/// equilibrium (run to rest with a small step) within 1 mm, at a step 80
/// times longer.
#[test]
fn a_hanging_cloth_rests_where_the_explicit_integrator_rests() {
    let mut grid = GridSpec::new(0.4, 0.4, 9, 9);
    (grid.origin, grid.u, grid.v) = (Vec3::new(-0.2, 0.0, 0.0), Vec3::X, Vec3::NEG_Y);
    let mut spec = ClothSpec::grid(grid);
    spec.stiffness = StiffnessSet { structural: Stiffness::Modulus(50.0), shear: Stiffness::Modulus(20.0), bend: Stiffness::Modulus(2.0) };
    spec.pins = vec![PinSpec::fixed(PinSelector::Box { min: Vec3::new(-1.0, -0.001, -1.0), max: Vec3::new(1.0, 0.001, 1.0) })];
    let model = ModelBuilder::new().forces(ForceParams { drag: 3.0, ..ForceParams::default() }).cloth(spec).build().unwrap();
    let rest = |settings: SolverSettings, dt: f32| {
        let mut s = State::new(&model);
        let mut solver = Solver::new(&model, settings);
        solver.steps(&model, &mut s, &Control::NONE, dt, (8.0 / dt).round() as u32).unwrap();
        s
    };
    let explicit = rest(SolverSettings::default(), 2e-4);
    let implicit = rest(implicit(1e-4), 1.0 / 60.0);
    let sag = explicit.positions.iter().zip(model.rest_positions()).map(|(x, r)| (*x - *r).length()).fold(0.0f32, f32::max);
    assert!(sag > 5e-3, "the cloth should stretch visibly under its weight: {sag} m");
    let worst = explicit.positions.iter().zip(&implicit.positions).map(|(a, b)| (*a - *b).length()).fold(0.0f32, f32::max);
    assert!(worst < 1e-3, "equilibria differ by {worst} m");
    assert!(implicit.kinetic_energy(&model) < 1e-6, "not at rest: {} J", implicit.kinetic_energy(&model));
}

/// No gravity, drag, pins or dashpots: a stretched denim cloth released at
/// 1/30 s steps for 10 s never gains energy (backward Euler only takes it away).
#[test]
fn a_closed_undamped_system_never_gains_energy() {
    let mut spec = ClothSpec::grid(GridSpec::new(0.5, 0.5, 12, 12)).with_material(Material::DENIM);
    spec.damping = Damping { structural: 0.0, shear: 0.0, bend: 0.0 };
    let model = ModelBuilder::new().forces(common::no_forces()).cloth(spec).build().unwrap();
    let mut s = State::new(&model);
    for x in &mut s.positions {
        *x = Vec3::new(x.x * 1.03, x.y, x.z * 0.99 + 0.02 * (7.0 * x.x).sin());
    }
    let energy = |s: &State| s.kinetic_energy(&model) + s.spring_energy(&model);
    let e0 = energy(&s);
    assert!(e0 > 1e-3, "{e0}");
    let mut solver = Solver::new(&model, implicit(1e-4));
    let mut last = e0;
    for step in 0..300 {
        solver.step(&model, &mut s, &Control::NONE, 1.0 / 30.0).unwrap();
        let e = energy(&s);
        assert!(e.is_finite() && e <= last * (1.0 + 1e-3) + 1e-9, "step {step}: energy went from {last} to {e} J");
        last = e;
    }
    assert!(last < e0, "{last} {e0}");
}

/// The stiffest preset at 1/30 s for 10 s: a flag in the wind and a drape
/// on a box, without a guard trip, with finite state and every vertex
/// outside the box. (Over the box's edges such steps stretch the cloth far
/// more than small ones: contacts are resolved after the solve, which does
/// not see them.)
#[test]
fn denim_at_frame_steps_is_stable_in_wind_and_on_a_box() {
    let mut flag = GridSpec::new(1.5, 1.0, 24, 16);
    (flag.origin, flag.u, flag.v) = (Vec3::new(0.0, 1.0, 0.0), Vec3::X, Vec3::Y);
    let flag = ClothSpec::grid(flag)
        .with_material(Material::DENIM)
        .with_pins(vec![PinSpec::fixed(PinSelector::Box { min: Vec3::new(-0.001, 0.9, -0.1), max: Vec3::new(0.001, 2.1, 0.1) })]);
    let wind = ForceParams { drag: 1.0, wind: Vec3::new(6.0, 0.0, 1.5), aero_coefficient: 1.0, ..ForceParams::default() };
    let table = ClothSpec::grid(GridSpec { origin: Vec3::new(-0.8, 0.85, 0.8), ..GridSpec::new(1.6, 1.6, 24, 24) }).with_material(Material::DENIM);
    let half = Vec3::new(0.5, 0.375, 0.5);
    let the_box = Collider::fixed("table", Shape::Box { half_extents: half }, Pose::at(Vec3::new(0.0, 0.375, 0.0)), Response::Friction(0.5), "collider[0]").unwrap();
    let scenes = [
        ("flag", ModelBuilder::new().forces(wind).cloth(flag).build().unwrap()),
        ("box", ModelBuilder::new().cloth(table).collider(the_box).build().unwrap()),
    ];
    for (name, model) in scenes {
        let mut s = State::new(&model);
        let mut solver = Solver::new(&model, SolverSettings { integrator: Integrator::BACKWARD_EULER, ..SolverSettings::default() });
        for frame in 0..300 {
            let r = solver.step(&model, &mut s, &Control::NONE, 1.0 / 30.0).unwrap_or_else(|e| panic!("{name}, frame {frame}: {e}"));
            assert_eq!(r.contacts.still_inside, 0, "{name}, frame {frame}");
        }
        assert!(s.positions.iter().chain(&s.velocities).all(|x| x.is_finite()), "{name}");
        assert!(s.total_energy(&model).is_finite(), "{name}");
        if name == "flag" {
            assert!(s.max_strain(&model) < 0.1, "{name}: strain {}", s.max_strain(&model));
        } else {
            let inside = s.positions.iter().filter(|p| (**p - Vec3::new(0.0, 0.375, 0.0)).abs().cmple(half - 1e-4).all()).count();
            assert_eq!(inside, 0, "vertices inside the box");
        }
    }
}

/// 1 and 2 threads give the same bits (the cloth spans several of the
/// solver's chunks; sums are made chunk by chunk in a fixed order).
#[test]
fn one_and_two_threads_give_the_same_bits() {
    let spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 41, 41)).with_material(Material::COTTON).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0]))]);
    let ball = Collider::fixed("ball", Shape::Sphere { radius: 0.3 }, Pose::at(Vec3::new(0.0, -0.4, 0.0)), Response::Friction(0.3), "collider[0]").unwrap();
    let model = ModelBuilder::new().cloth(spec).collider(ball).build().unwrap();
    let run = |threads: usize| {
        let mut s = State::new(&model);
        let mut solver = Solver::new(&model, implicit(1e-3)).with_threads(threads).unwrap();
        let r = solver.steps(&model, &mut s, &Control::NONE, 1.0 / 60.0, 40).unwrap();
        (s, r)
    };
    let (one, r1) = run(1);
    let (two, r2) = run(2);
    assert!(r1.contacts.contacts > 0, "the cloth should reach the ball");
    assert_eq!(r1, r2);
    let bits = |s: &State| s.positions.iter().chain(&s.velocities).flat_map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&one), bits(&two));
}

/// A solve cut short by its iteration cap is reported with its residual.
#[test]
fn a_solve_that_does_not_converge_is_reported() {
    let spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 16, 16)).with_material(Material::DENIM).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0]))]);
    let model = ModelBuilder::new().cloth(spec).build().unwrap();
    let mut s = State::new(&model);
    let settings = SolverSettings { integrator: Integrator::BACKWARD_EULER, implicit: ImplicitSettings { tolerance: 1e-6, max_iterations: 3 }, ..SolverSettings::default() };
    let mut solver = Solver::new(&model, settings);
    // Past the first step from rest (a uniform fall, which the solve may get exactly).
    solver.step(&model, &mut s, &Control::NONE, 1.0 / 30.0).unwrap();
    let r = solver.steps(&model, &mut s, &Control::NONE, 1.0 / 30.0, 10).unwrap();
    assert_eq!((r.solve.steps, r.solve.max_iterations, r.solve.iterations), (10, 3, 30));
    assert_eq!(r.solve.unconverged, 10);
    assert!(r.solve.max_residual > 1e-6, "{:?}", r.solve);
    // And with room to converge, none is.
    let mut s = State::new(&model);
    let r = Solver::new(&model, implicit(1e-3)).steps(&model, &mut s, &Control::NONE, 1.0 / 30.0, 10).unwrap();
    assert!(r.solve.unconverged == 0 && r.solve.max_residual <= 1e-3, "{:?}", r.solve);
}

/// A cloth dropped flat on the ground at 1/30 s steps comes to rest on it:
/// held up by the solve's contact constraints, unstretched, none below it.
#[test]
fn a_cloth_dropped_on_the_ground_at_frame_steps_rests_on_it_unstretched() {
    let grid = GridSpec { origin: Vec3::new(-0.5, 0.2, 0.5), ..GridSpec::new(1.0, 1.0, 20, 20) };
    let cloth = ClothSpec::grid(grid).with_material(Material::COTTON);
    let ground = Collider::fixed("ground", Shape::Plane, Pose::IDENTITY, Response::Friction(0.5), "collider[0]").unwrap();
    let model = ModelBuilder::new().cloth(cloth).collider(ground).build().unwrap();
    let mut s = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings { integrator: Integrator::BACKWARD_EULER, ..SolverSettings::default() });
    let mut last = StepReport::default();
    for _ in 0..90 {
        last = solver.step(&model, &mut s, &Control::NONE, 1.0 / 30.0).unwrap();
        assert!(s.positions.iter().all(|p| p.y >= -1e-6), "a vertex below the ground");
    }
    assert_eq!(last.solve.contacts as usize, model.vertex_count(), "every vertex rests on the ground, held by the solve");
    assert!(s.max_strain(&model) < 1e-3, "strain {}", s.max_strain(&model));
    assert!(s.kinetic_energy(&model) < 1e-8, "kinetic {}", s.kinetic_energy(&model));
    // With the ground switched off by the control, nothing holds the cloth up any more.
    let off = Control { colliders: vec![ColliderControl { enabled: false, poses: None }], ..Control::NONE };
    let r = solver.steps(&model, &mut s, &off, 1.0 / 30.0, 6).unwrap();
    assert_eq!(r.solve.contacts, 0);
    let fall = 0.5 * 9.81 * 0.2f32 * 0.2;
    assert!(s.positions.iter().all(|p| p.y < -0.5 * fall), "the cloth should fall freely once the ground is off");
}

/// Out-of-range implicit settings are refused by the step, not run silently.
#[test]
fn bad_implicit_settings_are_refused() {
    let model = ModelBuilder::new().cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, 4, 4))).build().unwrap();
    for (tolerance, max_iterations) in [(f32::NAN, 10), (0.0, 10), (1.0, 10), (-1e-3, 10), (1e-3, 0)] {
        let settings = SolverSettings { integrator: Integrator::BACKWARD_EULER, implicit: ImplicitSettings { tolerance, max_iterations }, ..SolverSettings::default() };
        let mut s = State::new(&model);
        let e = Solver::new(&model, settings).step(&model, &mut s, &Control::NONE, 0.01).unwrap_err();
        assert!(matches!(e, StepError::InvalidSettings(_)), "{tolerance}, {max_iterations}: {e}");
        assert_eq!(s, State::new(&model), "nothing stepped");
    }
}

/// A cloth come to rest over a ball with friction at one step per frame
/// stays at rest: the contacts friction holds are solved as held, so their
/// neighbours do not pull away from them step after step (which stored
/// energy in the springs without end before).
#[test]
fn a_cloth_resting_on_a_ball_with_friction_at_frame_steps_stores_no_energy() {
    let grid = GridSpec { origin: Vec3::new(-0.5, 0.4, 0.5), ..GridSpec::new(1.0, 1.0, 24, 24) };
    let cloth = ClothSpec::grid(grid).with_material(Material::COTTON).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0]))]);
    let ball = Collider::new("ball", Shape::Sphere { radius: 0.3 }, drape::collide::ColliderMotion::Static(Pose::IDENTITY), Response::Friction(0.4), 0.005, "collider[0]").unwrap();
    let model = ModelBuilder::new().forces(ForceParams { drag: 0.3, ..ForceParams::default() }).cloth(cloth).collider(ball).build().unwrap();
    let mut s = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings { integrator: Integrator::BACKWARD_EULER, ..SolverSettings::default() });
    let r = solver.steps(&model, &mut s, &Control::NONE, 1.0 / 30.0, 90).unwrap();
    assert!(r.solve.contacts > 20, "the cloth should rest on the ball: {:?}", r.solve);
    // Then 6 s at rest: the energy stays in a band of 1 mJ (it had grown by
    // about 100 J over such a rest, friction applied after the solve alone).
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for _ in 0..18 {
        solver.steps(&model, &mut s, &Control::NONE, 1.0 / 30.0, 10).unwrap();
        let e = s.total_energy(&model);
        (low, high) = (low.min(e), high.max(e));
    }
    assert!(high - low < 1e-3, "energy at rest between {low} and {high} J");
    assert!(s.kinetic_energy(&model) < 1e-3);
}

/// Two mesh cloths in one model (so the multigrid's graph has two pieces and
/// the forces go through the gather), one vertex held by the control and
/// lifted: the held vertex ends exactly on its target every step, its
/// neighbours hang from it, and 1 and 3 threads give the same bits.
#[test]
fn mesh_cloths_with_a_held_vertex_step_the_same_on_any_thread_count() {
    let grid = ModelBuilder::new().cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, 30, 30))).build().unwrap();
    let (x, t) = (grid.rest_positions().to_vec(), grid.triangles().to_vec());
    let moved: Vec<Vec3> = x.iter().map(|p| *p + Vec3::new(1.5, 0.0, 0.0)).collect();
    let model = ModelBuilder::new()
        .cloth(ClothSpec::mesh(x, t.clone()).with_material(Material::COTTON))
        .cloth(ClothSpec::mesh(moved, t).with_material(Material::DENIM))
        .build()
        .unwrap();
    assert_eq!(drape::testing::stencil_count(&model), 0);
    let v = 465u32;
    let start = model.rest_positions()[v as usize];
    let run = |threads: usize| {
        let mut s = State::new(&model);
        let mut solver = Solver::new(&model, implicit(1e-3)).with_threads(threads).unwrap();
        for k in 1..=30 {
            let target = start + Vec3::new(0.0, 0.01 * k as f32, 0.0);
            let control = Control { held: vec![(v, target)], ..Control::NONE };
            solver.step(&model, &mut s, &control, 1.0 / 60.0).unwrap();
            assert_eq!(s.positions[v as usize], target, "step {k}: on target");
        }
        s
    };
    let (one, three) = (run(1), run(3));
    let bits = |s: &State| s.positions.iter().chain(&s.velocities).flat_map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&one), bits(&three));
    assert!(one.positions[v as usize + 1].y > one.positions[0].y, "its neighbour hangs from it, above a free corner");
}
