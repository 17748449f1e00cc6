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
