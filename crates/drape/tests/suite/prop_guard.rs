//! Property: the blow-up guard is the only way out of a bad state. With
//! parameters from tame to absurd (stiffness up to 1e7 N/m, steps up to
//! 1/30 s, explicit Euler), with or without a collider (each response) and
//! marbles (each response), every accepted step leaves finite positions and
//! velocities, every accepted frame leaves no spring past the stretch limit,
//! and a rejected one is reported as a blow-up.

use crate::prop_support;
use drape::collide::{Collider, Pose, Response, Shape};
use drape::self_collision::{MarbleResponse, MarbleSettings};
use drape::*;
use prop_support::*;
use proptest::prelude::*;

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn nothing_non_finite_or_overstretched_without_the_guard_saying_so(
        cloth in cloth_case(),
        integrator in integrator(),
        log_k in 0f32..7.0,
        damping in 0f32..2.0,
        substeps in 1u32..40,
        kicks in kicks(),
        gust in proptest::array::uniform3(-30f32..30.0),
        aero in 0f32..3.0,
        max_stretch in 1.2f32..12.0,
        ball in proptest::option::of((0.05f32..0.5, 0u8..3)),
        marbles in proptest::option::of(any::<bool>()),
    ) {
        let mut spec = cloth.spec(0.0);
        let k = 10f32.powf(log_k);
        spec.stiffness = StiffnessSet { structural: Stiffness::PerSpring(k), shear: Stiffness::PerSpring(k / 3.0), bend: Stiffness::PerSpring(k / 30.0) };
        spec.damping = Damping { structural: damping, shear: damping, bend: damping };
        let forces = ForceParams { wind: Vec3::from(gust), aero_coefficient: aero, ..ForceParams::default() };
        let mut b = ModelBuilder::new().cloth(spec).forces(forces);
        if let Some((radius, r)) = ball {
            let response = [Response::Stick, Response::Slide, Response::Friction(0.5)][r as usize];
            b = b.collider(Collider::fixed("ball", Shape::Sphere { radius }, Pose::at(Vec3::new(0.0, -radius, 0.0)), response, "collider[0]").unwrap());
        }
        if let Some(back_up) = marbles {
            let response = if back_up { MarbleResponse::default() } else { MarbleResponse::Separate { iterations: 4 } };
            // A quarter of the shorter cell side: apart at rest on any grid or jittered mesh.
            let cell = cloth.size / (cloth.nx.max(cloth.ny) - 1) as f32;
            let radius = drape::self_collision::MarbleRadius::Absolute(0.25 * cell);
            b = b.self_collision(Some(MarbleSettings::default().with_response(response).with_radius(radius)));
        }
        let model = b.build().unwrap();
        let mut state = State::new(&model);
        kick(&mut state, &kicks);
        let settings = SolverSettings { integrator, max_stretch, ..SolverSettings::default() };
        let mut solver = Solver::new(&model, settings);
        for _ in 0..12 {
            match solver.frame(&model, &mut state, &Control::NONE, Clock::new(1.0 / 30.0, substeps)) {
                Ok(_) => {
                    prop_assert!(all_finite(&state), "non-finite state accepted at t = {}", state.time);
                    let (ratio, s) = model.springs().max_stretch(&state.positions);
                    prop_assert!(ratio <= max_stretch, "spring {} at {}x after an accepted frame (limit {})", s, ratio, max_stretch);
                }
                Err(e) => {
                    prop_assert!(matches!(e, StepError::BlowUp { .. }), "{}", e);
                    break;
                }
            }
        }
    }
}
