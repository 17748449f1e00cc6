//! Property: whatever the cloth, integrator, parameters and start state,
//! after every accepted step each pinned vertex is exactly (bit for bit)
//! where its group's keyframes put it.

use crate::prop_support;
use drape::*;
use prop_support::*;
use proptest::prelude::*;

proptest! {
    #![proptest_config(config(128))]

    #[test]
    fn pinned_vertices_are_exactly_on_their_targets(
        cloth in cloth_case(),
        integrator in integrator(),
        picks in proptest::collection::vec(any::<u16>(), 1..6),
        moving in proptest::option::of((proptest::array::uniform3(-0.5f32..0.5), proptest::array::uniform3(-60f32..60.0), 0.01f32..0.2)),
        kicks in kicks(),
        stiffness in 50f32..2000.0,
    ) {
        let mut spec = cloth.spec(1.0);
        let n = (cloth.nx * cloth.ny) as u32;
        let mut vertices: Vec<u32> = picks.iter().map(|&p| p as u32 % n).collect();
        vertices.sort_unstable();
        vertices.dedup();
        let motion = match moving {
            None => PinMotion::Fixed,
            Some((t, r, end)) => PinMotion::Keyframes {
                keyframes: vec![
                    Keyframe { time: 0.0, translation: Vec3::ZERO, rotation: Quat::IDENTITY },
                    Keyframe { time: end, translation: Vec3::from(t), rotation: Quat::from_scaled_axis(Vec3::from(r) * std::f32::consts::PI / 180.0) },
                ],
                pivot: None,
            },
        };
        spec.pins = vec![PinSpec { selector: PinSelector::Vertices(vertices), motion }];
        spec.stiffness = StiffnessSet { structural: Stiffness::Modulus(stiffness), ..StiffnessSet::default() };
        let model = ModelBuilder::new().cloth(spec).build().unwrap();
        let mut state = State::new(&model);
        kick(&mut state, &kicks);
        let mut solver = Solver::new(&model, SolverSettings { integrator, ..SolverSettings::default() });
        for _ in 0..40 {
            if solver.step(&model, &mut state, &Control::NONE, 1.0 / 2400.0).is_err() {
                break;
            }
            for g in model.pins() {
                let pose = g.pose(state.time);
                for &v in &g.vertices {
                    let target = g.target(model.rest_positions()[v as usize], pose);
                    prop_assert_eq!(state.positions[v as usize], target, "vertex {} at t = {}", v, state.time);
                }
            }
        }
    }
}
