//! Property: with a `slide` (or `friction`) collider, no free vertex ends an
//! accepted step inside it, wherever the collider is and however the cloth
//! arrives — even starting half inside it.

use crate::prop_support;
use drape::collide::{Collider, ColliderMotion, Pose, Response, Shape};
use drape::*;
use prop_support::*;
use proptest::prelude::*;

/// Deepest a vertex may stay [m]: the scenes' bound, f32 rounding at 1 m.
const DEPTH: f32 = 1e-6;

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0.1f32..0.6).prop_map(|radius| Shape::Sphere { radius }),
        Just(Shape::Plane),
        proptest::array::uniform3(0.05f32..0.5).prop_map(|h| Shape::Box { half_extents: Vec3::from(h) }),
        (0.05f32..0.4, 0.05f32..0.5).prop_map(|(radius, half_height)| Shape::Cylinder { radius, half_height }),
        (0.05f32..0.4, 0.0f32..0.5).prop_map(|(radius, half_height)| Shape::Capsule { radius, half_height }),
    ]
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn no_free_vertex_is_left_inside_a_sliding_collider(
        cloth in cloth_case(),
        integrator in integrator(),
        shape in shape(),
        at in proptest::array::uniform2(-0.15f32..0.15),
        reach in 0.02f32..0.15,
        turn in proptest::array::uniform3(-3.2f32..3.2),
        moving in proptest::option::of(proptest::array::uniform3(-1f32..1.0)),
        mu in proptest::option::of(0f32..1.0),
        thickness in 0f32..0.02,
        kicks in kicks(),
    ) {
        // The collider's top near the cloth's height (0): some vertices start
        // inside it, the rest fall on it (kicked down at 3 m/s).
        let top = shape.bounding_ball().map_or(0.0, |(c, r)| c.length() + r);
        let start = Pose::new(Vec3::new(at[0], reach - top, at[1]), Quat::from_scaled_axis(Vec3::from(turn)));
        let motion = match moving {
            None => ColliderMotion::Static(start),
            Some(v) => ColliderMotion::Velocity { start, linear: Vec3::from(v), angular: Vec3::new(0.0, 1.0, 0.0) },
        };
        let response = mu.map_or(Response::Slide, Response::Friction);
        let collider = Collider::new("c", shape, motion, response, thickness, "collider[0]").unwrap();
        let model = ModelBuilder::new().cloth(cloth.spec(0.0)).collider(collider).build().unwrap();
        let mut state = State::new(&model);
        kick(&mut state, &kicks);
        state.velocities.iter_mut().for_each(|v| v.y -= 3.0);
        let mut solver = Solver::new(&model, SolverSettings { integrator, ..SolverSettings::default() });
        let c = &model.colliders()[0];
        for _ in 0..80 {
            let Ok(report) = solver.step(&model, &mut state, &Control::NONE, 1.0 / 1200.0) else { break };
            prop_assert_eq!(report.contacts.still_inside, 0);
            for (i, x) in state.positions.iter().enumerate() {
                let depth = c.penetration(*x, state.time);
                prop_assert!(model.is_pinned(i) || depth <= DEPTH, "vertex {} is {} m inside at t = {}", i, depth, state.time);
            }
        }
    }
}
