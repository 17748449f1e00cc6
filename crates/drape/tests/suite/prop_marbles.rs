//! Property: with the back-up marble response, cloth that starts without
//! overlapping marbles never ends an accepted step with two of them
//! overlapping: here two sheets thrown at each other from random offsets,
//! turns and speeds. Checked by brute force over all vertex pairs not joined
//! by a spring (the exemption of grid cloths), not only by the response's
//! own count.

use crate::prop_support;
use drape::self_collision::{MarbleResponse, MarbleSettings};
use drape::*;
use prop_support::*;
use proptest::prelude::*;
use std::collections::BTreeSet;

proptest! {
    #![proptest_config(config(128))]

    #[test]
    fn back_up_leaves_no_overlapping_marbles(
        n in 3u32..7,
        m in 3u32..7,
        integrator in integrator(),
        offset in proptest::array::uniform2(-0.2f32..0.2),
        turn in -1.6f32..1.6,
        radius in 0.01f32..0.035,
        clearance in 0.005f32..0.1,
        speed in 1f32..4.0,
        kicks in proptest::collection::vec(proptest::array::uniform3(-1f32..1.0), 4..40),
        iterations in 0u32..20,
    ) {
        // The sheets start apart (the core refuses marbles that overlap at rest).
        let gap = 2.0 * radius + clearance;
        let lower = ClothSpec::grid(GridSpec::new(0.5, 0.5, n, n));
        let mut g = GridSpec::new(0.4, 0.4, m, m);
        let (s, c) = turn.sin_cos();
        g.u = Vec3::new(c, 0.0, -s);
        g.v = Vec3::new(-s, 0.0, -c);
        g.origin = Vec3::new(offset[0], gap, offset[1]) - 0.2 * (g.u + g.v);
        let mut upper = ClothSpec::grid(g);
        upper.initial_velocity = Vec3::new(0.0, -speed, 0.0);
        let marbles = MarbleSettings::default()
            .with_radius(drape::self_collision::MarbleRadius::Absolute(radius))
            .with_response(MarbleResponse::BackUp { max_iterations: iterations });
        let forces = ForceParams { gravity: Vec3::ZERO, ..ForceParams::default() };
        let model = ModelBuilder::new().cloth(lower).cloth(upper).forces(forces).self_collision(Some(marbles)).build().unwrap();
        let joined: BTreeSet<(u32, u32)> = (0..model.springs().len()).map(|s| (model.springs().a[s].min(model.springs().b[s]), model.springs().a[s].max(model.springs().b[s]))).collect();
        let mut state = State::new(&model);
        kick(&mut state, &kicks);
        let mut solver = Solver::new(&model, SolverSettings { integrator, ..SolverSettings::default() });
        for _ in 0..60 {
            let Ok(report) = solver.step(&model, &mut state, &Control::NONE, 1.0 / 600.0) else { break };
            prop_assert_eq!(report.marbles.remaining_pairs, 0);
            let p = &state.positions;
            for i in 0..p.len() as u32 {
                for j in i + 1..p.len() as u32 {
                    let d = (p[i as usize] - p[j as usize]).length();
                    prop_assert!(joined.contains(&(i, j)) || d >= 2.0 * radius * (1.0 - 1e-5), "marbles {} and {} overlap: {} < {} at t = {}", i, j, d, 2.0 * radius, state.time);
                }
            }
        }
    }
}
