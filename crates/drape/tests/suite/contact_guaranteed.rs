//! Guaranteed contact under the twist, the standard stress test of robust
//! contact: every step is checked for crossing triangles and unmet
//! conditions. (The scenes with colliders are tested with the built-in
//! scenes, in drape-io's tests/scenes.rs.)

use drape::contact::ContactSettings;
use drape::*;

fn guaranteed(builder: ModelBuilder, thickness: f32) -> Model {
    builder.contact(Some(ContactSettings { thickness, ..ContactSettings::default() })).build().unwrap()
}

/// A strip held along both short edges, turned about its long axis: 3 turns
/// in all over 1.5 s (both edges turning, or one), backward Euler at 1/240 s.
fn twist(both: bool) -> Model {
    let mut g = GridSpec::new(0.6, 0.3, 24, 12);
    g.origin = Vec3::new(-0.3, 1.15, 0.0);
    g.u = Vec3::X;
    g.v = Vec3::NEG_Y;
    let edge = |x: f32| PinSelector::Box { min: Vec3::new(x - 0.01, 0.0, -0.01), max: Vec3::new(x + 0.01, 2.0, 0.01) };
    let turn = |total_deg: f32| {
        let n = (total_deg.abs() / 90.0) as u32;
        PinMotion::Keyframes {
            keyframes: (0..=n)
                .map(|k| Keyframe { time: 1.5 * k as f32 / n as f32, translation: Vec3::ZERO, rotation: Quat::from_rotation_x((total_deg * k as f32 / n as f32).to_radians()) })
                .collect(),
            pivot: None,
        }
    };
    let (left, right) = if both { (turn(540.0), turn(-540.0)) } else { (PinMotion::Fixed, turn(1080.0)) };
    let cloth = ClothSpec::grid(g).with_pins(vec![PinSpec { selector: edge(-0.3), motion: left }, PinSpec { selector: edge(0.3), motion: right }]);
    guaranteed(ModelBuilder::new().cloth(cloth), 1e-3)
}

fn run_twist(m: &Model, steps: u32, threads: usize) -> (State, StepReport) {
    let settings = SolverSettings { integrator: Integrator::parse("backward-euler").unwrap(), ..SolverSettings::default() };
    let (mut state, mut solver) = (State::new(m), Solver::new(m, settings).with_threads(threads).unwrap());
    let mut total = StepReport::default();
    for s in 0..steps {
        let r = solver.step(m, &mut state, &Control::NONE, 1.0 / 240.0).unwrap();
        total.merge(&r);
        let pairs = intersect::count_self_intersections(&state.positions, m.triangles());
        assert_eq!((pairs, r.guaranteed.unsaved), (0, 0), "step {s}: {pairs} crossing triangle pairs ({r:?})");
    }
    (state, total)
}

#[test]
fn a_strip_twisted_three_turns_from_both_ends_never_passes_through_itself() {
    let m = twist(true);
    let (state, report) = run_twist(&m, 400, 2);
    assert!(report.guaranteed.pushed_pairs > 50, "the layers pressed on each other: {:?}", report.guaranteed);
    // Wound up: the middle of the strip is narrower than it was.
    let mid: Vec<f32> = state.positions.iter().filter(|p| p.x.abs() < 0.02).map(|p| p.y).collect();
    let span = mid.iter().cloned().fold(f32::NEG_INFINITY, f32::max) - mid.iter().cloned().fold(f32::INFINITY, f32::min);
    assert!(span < 0.2, "the middle spans {span} m of its 0.3 m");
}

#[test]
fn a_strip_twisted_three_turns_from_one_end_never_passes_through_itself_and_threads_do_not_matter() {
    let m = twist(false);
    let (a, report) = run_twist(&m, 200, 1);
    let (b, _) = run_twist(&m, 200, 2);
    assert!(report.guaranteed.pushed_pairs > 0, "{:?}", report.guaranteed);
    assert_eq!(a.positions, b.positions, "the same bits on 1 and 2 threads");
    assert_eq!(a.velocities, b.velocities);
}

/// A 0.5 m, 21 × 21 cloth held at its four corners at y = 0 and a ball of
/// radius 8 cm rising from below at 1.5 m/s through where it hangs; `pin_middle`
/// holds the middle vertex too, right in the ball's way. Explicit at
/// 1/2400 s, for 0.4 s (0.16 s with the middle held, while the ball is
/// still round it: later the cloth tied to it would tear); after every step,
/// the cloth is checked against the ball and itself. Returns the last state
/// and the merged report.
fn rising_ball(pin_middle: bool) -> (Model, State, StepReport) {
    use drape::collide::{Collider, ColliderMotion, Pose, Response, Shape};
    let mut g = GridSpec::new(0.5, 0.5, 21, 21);
    g.origin = Vec3::new(-0.25, 0.0, 0.25);
    let mut pins = vec![PinSpec { selector: PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0, Corner::I0JN, Corner::INJN]), motion: PinMotion::Fixed }];
    if pin_middle {
        pins.push(PinSpec { selector: PinSelector::GridCoords(vec![[10, 10]]), motion: PinMotion::Fixed });
    }
    let cloth = ClothSpec::grid(g).with_pins(pins);
    let motion = ColliderMotion::Velocity { start: Pose::at(Vec3::new(0.0, -0.2, 0.0)), linear: Vec3::new(0.0, 1.5, 0.0), angular: Vec3::new(0.0, 2.0, 0.0) };
    let ball = Collider::new("ball", Shape::Sphere { radius: 0.08 }, motion, Response::Friction(0.3), 0.0, "collider[0]").unwrap();
    let m = guaranteed(ModelBuilder::new().cloth(cloth).collider(ball), 1e-3);
    let (mut state, mut solver) = (State::new(&m), Solver::new(&m, SolverSettings::default()));
    let mut total = StepReport::default();
    for s in 0..if pin_middle { 384 } else { 960 } {
        let r = solver.step(&m, &mut state, &Control::NONE, 1.0 / 2400.0).unwrap();
        total.merge(&r);
        let crossings = intersect::count_collider_crossings(&m, &state.positions, state.time);
        let inside = state.positions.iter().filter(|x| m.colliders()[0].penetration(**x, state.time) > 0.0).count();
        let pairs = intersect::count_self_intersections(&state.positions, m.triangles());
        if !pin_middle {
            assert_eq!(r.guaranteed.unsaved, 0, "step {s}: {r:?}");
        }
        // A held vertex in the ball's way cannot be saved; it alone may end inside.
        let allowed = if pin_middle && r.guaranteed.unsaved > 0 { 6 } else { 0 };
        assert!(crossings <= allowed && inside <= allowed.min(1) && pairs == 0, "step {s}: {crossings} edges and {inside} vertices in the ball, {pairs} crossing pairs ({r:?})");
    }
    (m, state, total)
}

/// A moving collider pushes the cloth ahead of it: the ball lifts the
/// middle of the cloth over its top and never has cloth inside.
#[test]
fn a_ball_rising_through_a_held_cloth_lifts_it_and_never_has_cloth_inside() {
    let (m, state, report) = rising_ball(false);
    let top = -0.2 + 1.5 * state.time as f32 + 0.08;
    let middle = state.positions[10 * 21 + 10];
    assert!(middle.y > top - 0.01 && middle.y < top + 0.02, "the middle rides on the ball's top ({top} m): {middle}");
    assert!(report.guaranteed.pushed_triangles > 0 || report.contacts.contacts > 0, "{report:?}");
    assert_eq!(report.guaranteed.unsaved, 0);
    assert!(m.colliders()[0].penetration(middle, state.time) <= 0.0);
}

/// A held vertex in a moving collider's way is beyond saving: that is
/// reported with the vertex, and the run goes on.
#[test]
fn a_held_vertex_in_a_moving_colliders_way_is_reported_and_the_run_goes_on() {
    let (m, state, report) = rising_ball(true);
    assert!(report.guaranteed.unsaved > 0, "{:?}", report.guaranteed);
    let Some(drape::contact::Unsaved::Collider { vertex: v, collider: 0 }) = report.guaranteed.first_unsaved else { panic!("a vertex against the ball: {:?}", report.guaranteed) };
    assert!(m.rest_positions()[v as usize].length() < 0.04, "the named vertex is the held middle or next to it: {v}");
    assert_eq!(state.positions[10 * 21 + 10], Vec3::ZERO, "the held vertex stays held");
}

/// How a 0.4 m cloth dropped 3 mm onto a box (centre `box_at`, half
/// extents `half`) went over 2 s in steps of `dt` [s] by `integrator`, with
/// guaranteed contact, checked after every step for cloth edges and
/// vertices in the box. The grid is 0.4 of its 2.5 cm cell off the box's
/// edges, so they cross triangles.
struct OnABox {
    /// Largest strain over the second second.
    strain: f32,
    /// Elastic energy at 1 s and at 2 s [J].
    energy: [f64; 2],
    /// Vertices over the top at the start, and lying on it at the end.
    over_top: usize,
    on_top: usize,
}

/// The cloth of [`on_a_box`] and its box.
fn cloth_on_a_box(box_at: Vec3, half: Vec3) -> Model {
    use drape::collide::{Collider, Pose, Response, Shape};
    let mut g = GridSpec::new(0.4, 0.4, 17, 17);
    g.origin = Vec3::new(-0.19, box_at.y + half.y + 0.003, 0.19);
    let table = Collider::fixed("table", Shape::Box { half_extents: half }, Pose::at(box_at), Response::Friction(0.5), "collider[0]").unwrap();
    guaranteed(ModelBuilder::new().cloth(ClothSpec::grid(g)).collider(table), 1e-3)
}

fn on_a_box(integrator: &str, dt: f32, box_at: Vec3, half: Vec3) -> OnABox {
    let top = box_at.y + half.y;
    let m = cloth_on_a_box(box_at, half);
    let settings = SolverSettings { integrator: Integrator::parse(integrator).unwrap(), ..SolverSettings::default() };
    let (mut state, mut solver) = (State::new(&m), Solver::new(&m, settings));
    let over = |p: &Vec3| (p.x - box_at.x).abs() < half.x - 0.02 && (p.z - box_at.z).abs() < half.z - 0.02;
    let over_top = state.positions.iter().filter(|p| over(p)).count();
    let (steps, mut out) = ((2.0 / dt).round() as u32, OnABox { strain: 0.0, energy: [0.0; 2], over_top, on_top: 0 });
    for s in 1..=steps {
        solver.step(&m, &mut state, &Control::NONE, dt).unwrap();
        let crossings = intersect::count_collider_crossings(&m, &state.positions, state.time);
        let inside = state.positions.iter().filter(|x| m.colliders()[0].penetration(**x, state.time) > 0.0).count();
        assert_eq!((crossings, inside), (0, 0), "{integrator}, step {s}: edges and vertices in the box");
        if 2 * s > steps {
            out.strain = out.strain.max(state.max_strain(&m));
        }
        if s % (steps / 2) == 0 {
            out.energy[(2 * s / steps - 1) as usize] = state.spring_energy(&m);
        }
    }
    out.on_top = state.positions.iter().filter(|p| over(p) && (top..top + 0.01).contains(&p.y)).count();
    out
}

/// Backward Euler at 1/240 s holds the cloth on the box's edges in its
/// solve, so a cloth lying over a box with its edges hanging settles as the
/// explicit step does at 1/2400 s (were the solve to pull it into the box
/// for the push to throw it back out, it would hang stretched), and stores
/// no more elastic energy as it lies there.
#[test]
fn a_cloth_over_a_boxs_edges_at_frame_steps_settles_as_with_short_explicit_steps() {
    let (at, half) = (Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.15, 0.1, 0.15));
    let implicit = on_a_box("backward-euler", 1.0 / 240.0, at, half);
    let explicit = on_a_box("symplectic-euler", 1.0 / 2400.0, at, half);
    assert!(implicit.strain < explicit.strain + 0.02, "largest strain over the second second {}, explicitly {}", implicit.strain, explicit.strain);
    let [at_1s, at_2s] = implicit.energy;
    assert!(at_2s <= 1.2 * at_1s, "elastic energy {at_1s} J at 1 s, {at_2s} J at 2 s");
    assert!(implicit.over_top > 50, "{} vertices over the top", implicit.over_top);
    assert_eq!((implicit.on_top, explicit.on_top), (implicit.over_top, implicit.over_top), "every vertex over the top stays on it");
}

/// The hold does not stick: a cloth with three quarters of it hanging over a
/// box's corner pulls the rest off the top (more than the friction on the top
/// and around the edges holds) at frame steps as at short explicit ones.
#[test]
fn a_cloth_hanging_mostly_off_a_box_corner_slides_off_as_with_short_explicit_steps() {
    let (at, half) = (Vec3::new(-0.2, 0.0, -0.2), Vec3::new(0.2, 0.1, 0.2));
    let implicit = on_a_box("backward-euler", 1.0 / 240.0, at, half);
    let explicit = on_a_box("symplectic-euler", 1.0 / 2400.0, at, half);
    assert!(implicit.over_top > 50, "{} vertices over the top", implicit.over_top);
    assert_eq!((implicit.on_top, explicit.on_top), (0, 0), "vertices left on the top");
}

/// The solve's resting contacts give the same bits on 1 and 2 threads.
#[test]
fn resting_contacts_at_frame_steps_do_not_depend_on_the_thread_count() {
    let m = cloth_on_a_box(Vec3::ZERO, Vec3::new(0.15, 0.1, 0.15));
    let settings = SolverSettings { integrator: Integrator::parse("backward-euler").unwrap(), ..SolverSettings::default() };
    let run = |threads: usize| {
        let (mut state, mut solver) = (State::new(&m), Solver::new(&m, settings).with_threads(threads).unwrap());
        let mut held = 0;
        for _ in 0..72 {
            held = held.max(solver.step(&m, &mut state, &Control::NONE, 1.0 / 240.0).unwrap().solve.contacts);
        }
        (state, held)
    };
    let ((a, held), (b, _)) = (run(1), run(2));
    assert!(held > 0, "the solve held the cloth on the box");
    assert_eq!((a.positions, a.velocities), (b.positions, b.velocities));
}
