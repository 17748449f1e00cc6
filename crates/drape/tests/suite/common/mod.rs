//! Shared helpers for the core's integration tests.

use drape::*;

/// Forces with no gravity, drag or wind.
pub fn no_forces() -> ForceParams {
    ForceParams { gravity: Vec3::ZERO, drag: 0.0, ..ForceParams::default() }
}

/// Two point masses joined by one undamped spring along X — not a cloth.
pub fn two_mass_spring(k: f32, m1: f32, m2: f32, rest: f32, stretch: f32) -> Model {
    drape::testing::spring_pair(k, m1, m2, rest, stretch)
}

pub fn solver(model: &Model, integrator: Integrator) -> Solver {
    Solver::new(model, SolverSettings { integrator, ..SolverSettings::default() })
}

/// Every registered integrator.
pub fn all_integrators() -> Vec<Integrator> {
    Integrator::all().collect()
}
