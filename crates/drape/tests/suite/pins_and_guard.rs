//! Pins follow their keyframes exactly; the blow-up guard stops bad runs.

use crate::common;
use common::*;
use drape::*;

#[test]
fn pinned_vertices_stay_exactly_where_their_keyframes_say() {
    let keys = vec![
        Keyframe { time: 0.0, translation: Vec3::ZERO, rotation: Quat::IDENTITY },
        Keyframe { time: 0.05, translation: Vec3::new(0.2, 0.1, 0.0), rotation: Quat::from_rotation_y(0.8) },
        Keyframe { time: 0.1, translation: Vec3::new(0.0, 0.3, -0.1), rotation: Quat::from_rotation_x(-0.4) },
    ];
    let mut spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 8, 8));
    // Soft enough for explicit Euler to stay stable at this step.
    let soft = Stiffness::PerSpring(5.0);
    spec.stiffness = StiffnessSet { structural: soft, shear: soft, bend: soft };
    let spec = spec.with_pins(vec![
        PinSpec { selector: PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0]), motion: PinMotion::Keyframes { keyframes: keys, pivot: None } },
        PinSpec::fixed(PinSelector::GridCoords(vec![[3, 7]])),
    ]);
    let model = ModelBuilder::new().cloth(spec).build().unwrap();
    for integ in all_integrators() {
        let mut s = State::new(&model);
        let mut sol = solver(&model, integ);
        let fixed = 7 * 8 + 3;
        let fixed_rest = model.rest_positions()[fixed];
        for _ in 0..150 {
            sol.step(&model, &mut s, &Control::NONE, 1e-3).unwrap();
            let g = &model.pins()[0];
            let pose = g.pose(s.time);
            for &v in &g.vertices {
                let want = g.target(model.rest_positions()[v as usize], pose);
                assert_eq!(s.positions[v as usize], want, "{integ:?} vertex {v} at t = {}", s.time);
            }
            assert_eq!(s.positions[fixed], fixed_rest, "{integ:?}");
        }
        // After the last keyframe the group holds its final pose, and it did move.
        assert!((s.positions[0] - model.rest_positions()[0]).length() > 0.05);
    }
}

#[test]
fn the_guard_stops_a_diverging_run_with_step_time_and_hint() {
    // Stiff springs, a huge step: explicit Euler diverges within a few steps.
    let model = stiff_cloth();
    for integ in all_integrators().into_iter().filter(|i| !i.is_implicit()) {
        let mut s = State::new(&model);
        let mut sol = solver(&model, integ);
        let err = (0..1000).find_map(|_| sol.step(&model, &mut s, &Control::NONE, 0.01).err());
        let Some(StepError::BlowUp { step, cause, hint, .. }) = err else { panic!("{integ:?}: no blow-up: {err:?}") };
        assert!(step < 1000);
        assert!(cause.contains("stretched") || cause.contains("non-finite"), "{cause}");
        assert!(hint.contains("smaller time step"));
        let msg = err_text(&model, integ);
        assert!(msg.contains("at step") && msg.contains("hint"), "{msg}");
    }
}

/// The run that blows every explicit integrator up, implicit: 10 s of
/// 1/100 s steps with springs of 1e6 N/m, finite and within the guard.
#[test]
fn backward_euler_takes_the_diverging_run_without_a_blow_up() {
    let model = stiff_cloth();
    let mut s = State::new(&model);
    let mut sol = solver(&model, Integrator::BACKWARD_EULER);
    let r = sol.steps(&model, &mut s, &Control::NONE, 0.01, 1000).unwrap();
    assert!(s.positions.iter().chain(&s.velocities).all(|x| x.is_finite()));
    assert_eq!(r.solve.steps, 1000);
    assert!(s.max_strain(&model) < 0.05, "strain {}", s.max_strain(&model));
}

/// 8 × 8 vertices, structural springs of 1e6 N/m, one corner pinned.
fn stiff_cloth() -> Model {
    let mut spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 8, 8));
    spec.stiffness.structural = Stiffness::PerSpring(1e6);
    spec.pins = vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0]))];
    ModelBuilder::new().cloth(spec).build().unwrap()
}

fn err_text(model: &Model, integ: Integrator) -> String {
    let mut s = State::new(model);
    let mut sol = solver(model, integ);
    (0..1000).find_map(|_| sol.step(model, &mut s, &Control::NONE, 0.01).err()).map(|e| e.to_string()).unwrap_or_default()
}

#[test]
fn a_bad_time_step_is_refused() {
    let model = ModelBuilder::new().cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, 3, 3))).build().unwrap();
    let mut s = State::new(&model);
    let mut sol = solver(&model, Integrator::SYMPLECTIC_EULER);
    for dt in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        assert!(matches!(sol.step(&model, &mut s, &Control::NONE, dt), Err(StepError::InvalidTimeStep(_))));
    }
    assert_eq!(s.step, 0);
}
