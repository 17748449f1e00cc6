//! A `Control` changes a step the way a model built that way would, and
//! never writes the model: held vertices are kinematic and end on target,
//! colliders switched off or posed by hand, a response override, marbles
//! off; bad controls are refused with one line.

use drape::collide::{Collider, Pose, Response, Shape};
use drape::self_collision::MarbleSettings;
use drape::*;

const DT: f32 = 1.0 / 2000.0;

/// A 24 × 24, 1 m cloth 0.3 m above a ball of radius 0.3 centred at `centre`.
fn draped(centre: Vec3, response: Response, marbles: bool) -> Model {
    let mut grid = GridSpec::new(1.0, 1.0, 24, 24);
    grid.origin.y = 0.3;
    let ball = Collider::fixed("ball", Shape::Sphere { radius: 0.3 }, Pose::at(centre), response, "collider[0]").unwrap();
    let marbles = marbles.then(MarbleSettings::default);
    ModelBuilder::new().cloth(ClothSpec::grid(grid)).collider(ball).self_collision(marbles).build().unwrap()
}

/// Positions and velocities as bits after `steps` steps under `control`, and the contacts seen.
fn run(model: &Model, control: &Control, steps: u32) -> (Vec<u32>, u32) {
    let mut state = State::new(model);
    let mut solver = Solver::new(model, SolverSettings::default());
    let mut contacts = 0;
    for _ in 0..steps {
        contacts += solver.step(model, &mut state, control, DT).unwrap().contacts.contacts;
    }
    let bits = state.positions.iter().chain(&state.velocities).flat_map(|v| v.to_array().map(f32::to_bits)).collect();
    (bits, contacts)
}

#[test]
fn a_held_vertex_ends_on_its_target_and_pulls_its_neighbours() {
    let model = draped(Vec3::new(0.0, -5.0, 0.0), Response::Slide, false);
    let before = model.clone();
    let mut state = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings::default());
    let v = 0u32;
    let start = state.positions[v as usize];
    let mut control = Control::NONE;
    for k in 1..=200 {
        let target = start + Vec3::new(0.0, 0.001 * k as f32, 0.0);
        control.held = vec![(v, target)];
        let x0 = state.positions[v as usize];
        solver.step(&model, &mut state, &control, DT).unwrap();
        assert_eq!(state.positions[v as usize], target, "step {k}: exactly on target");
        let expected = (target - x0) / DT;
        assert!((state.velocities[v as usize] - expected).length() < 1e-3, "step {k}: it moved at {}", state.velocities[v as usize]);
    }
    assert!(state.positions[1].y > start.y, "its neighbour was pulled up against gravity: {}", state.positions[1]);
    assert_eq!(model.inv_mass(), before.inv_mass(), "the model is not written");
    // Let go (moving up at 2 m/s): within a second it falls below where it was let go.
    let held = state.positions[v as usize];
    for _ in 0..2000 {
        solver.step(&model, &mut state, &Control::NONE, DT).unwrap();
    }
    assert!(state.positions[v as usize].y < held.y, "released, it falls");
}

#[test]
fn a_collider_switched_off_lets_the_cloth_through() {
    let model = draped(Vec3::ZERO, Response::Slide, false);
    let (_, on) = run(&model, &Control::NONE, 800);
    let off = Control { colliders: vec![ColliderControl { enabled: false, poses: None }], ..Control::NONE };
    let (bits_off, none) = run(&model, &off, 800);
    assert!(on > 0 && none == 0, "{on} contacts with the ball, {none} without");
    let far = draped(Vec3::new(0.0, -50.0, 0.0), Response::Slide, false);
    assert_eq!(bits_off, run(&far, &Control::NONE, 800).0, "as if the ball were not there");
}

#[test]
fn a_posed_collider_acts_as_one_built_there() {
    let here = Vec3::new(0.1, -0.05, 0.2);
    let moved = draped(Vec3::ZERO, Response::Friction(0.4), false);
    let pose = Pose::at(here);
    let control = Control { colliders: vec![ColliderControl { enabled: true, poses: Some((pose, pose)) }], ..Control::NONE };
    let (posed, contacts) = run(&moved, &control, 800);
    assert!(contacts > 0);
    assert_eq!(posed, run(&draped(here, Response::Friction(0.4), false), &Control::NONE, 800).0, "bit for bit");
}

#[test]
fn a_response_override_acts_as_colliders_built_with_it() {
    let model = draped(Vec3::ZERO, Response::Friction(0.4), false);
    for r in [Response::Stick, Response::Slide, Response::Friction(0.9)] {
        let control = Control { response: Some(r), ..Control::NONE };
        assert_eq!(run(&model, &control, 800).0, run(&draped(Vec3::ZERO, r, false), &Control::NONE, 800).0, "{r:?}");
    }
    // Friction(0) is Slide, as for a collider's own response.
    let zero = Control { response: Some(Response::Friction(0.0)), ..Control::NONE };
    assert_eq!(run(&model, &zero, 400).0, run(&draped(Vec3::ZERO, Response::Slide, false), &Control::NONE, 400).0);
}

#[test]
fn marbles_switched_off_or_on_act_as_models_built_so() {
    let with = draped(Vec3::ZERO, Response::Slide, true);
    let without = draped(Vec3::ZERO, Response::Slide, false);
    let off = Control { marbles: MarbleControl::Off, ..Control::NONE };
    assert_eq!(run(&with, &off, 600).0, run(&without, &Control::NONE, 600).0);
    let settings = with.self_collision().cloned().unwrap();
    let on = Control { marbles: MarbleControl::On(settings), ..Control::NONE };
    assert_eq!(run(&without, &on, 600).0, run(&with, &Control::NONE, 600).0);
}

#[test]
fn bad_controls_are_refused_with_one_line() {
    let model = {
        let cloth = ClothSpec::grid(GridSpec::new(1.0, 1.0, 8, 8)).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0]))]);
        let ball = Collider::fixed("ball", Shape::Sphere { radius: 0.3 }, Pose::at(Vec3::new(0.0, -1.0, 0.0)), Response::Slide, "collider[0]").unwrap();
        ModelBuilder::new().cloth(cloth).collider(ball).build().unwrap()
    };
    let refused = |c: Control, words: &[&str]| {
        let mut state = State::new(&model);
        let before = state.clone();
        let e = Solver::new(&model, SolverSettings::default()).steps(&model, &mut state, &c, DT, 3).unwrap_err();
        assert!(matches!(e, StepError::InvalidControl(_)), "{e}");
        let text = e.to_string();
        assert!(!text.contains('\n') && words.iter().all(|w| text.contains(w)), "{text}");
        assert_eq!(state, before, "nothing stepped");
    };
    refused(Control { held: vec![(64, Vec3::ZERO)], ..Control::NONE }, &["held[0]", "out of range", "64 vertices"]);
    refused(Control { held: vec![(0, Vec3::ONE)], ..Control::NONE }, &["held[0]", "pinned"]);
    refused(Control { held: vec![(5, Vec3::new(f32::NAN, 0.0, 0.0))], ..Control::NONE }, &["held[0]", "finite"]);
    refused(Control { colliders: vec![ColliderControl::default(); 2], ..Control::NONE }, &["colliders", "1 colliders"]);
    let skewed = Pose::new(Vec3::ZERO, Quat::from_xyzw(0.0, 0.0, 0.0, 2.0));
    refused(Control { colliders: vec![ColliderControl { enabled: true, poses: Some((skewed, skewed)) }], ..Control::NONE }, &["colliders[0].poses", "unit rotation"]);
    refused(Control { response: Some(Response::Friction(-1.0)), ..Control::NONE }, &["response.mu", "non-negative"]);
    refused(Control { marbles: MarbleControl::On(MarbleSettings::default()), ..Control::NONE }, &["marbles", "validated"]);
}

#[test]
fn a_held_vertex_of_a_mesh_cloth_ends_on_its_target() {
    // The same grid as a mesh: its forces go through the per-vertex gather, not the stencil.
    let grid = ModelBuilder::new().cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, 12, 12))).build().unwrap();
    let model = ModelBuilder::new().cloth(ClothSpec::mesh(grid.rest_positions().to_vec(), grid.triangles().to_vec())).build().unwrap();
    assert_eq!(drape::testing::stencil_count(&model), 0);
    let mut state = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings::default());
    let v = 77u32;
    let start = state.positions[v as usize];
    for k in 1..=100 {
        let target = start + Vec3::new(0.0, 0.002 * k as f32, 0.0);
        let control = Control { held: vec![(v, target)], ..Control::NONE };
        solver.steps(&model, &mut state, &control, DT, 1).unwrap();
        assert_eq!(state.positions[v as usize], target, "step {k}");
    }
    let others = state.positions.iter().enumerate().filter(|&(i, _)| i != v as usize);
    assert!(others.clone().all(|(_, p)| p.y < start.y + 0.2), "only the held vertex is lifted that far");
    assert!(state.positions[v as usize + 1].y > state.positions[0].y, "its neighbour hangs from it, above the free corner");
}
