//! Shared helpers for the core's integration tests.
#![allow(dead_code)]

use drape::model::{ClothInfo, SpringGather, Springs};
use drape::topology::{Csr, SpringKind};
use drape::*;

/// Forces with no gravity, drag or wind.
pub fn no_forces() -> ForceParams {
    ForceParams { gravity: Vec3::ZERO, drag: 0.0, ..ForceParams::default() }
}

/// Two point masses joined by one undamped spring along X — not a cloth, so
/// the model is assembled field by field (the model is plain data).
pub fn two_mass_spring(k: f32, m1: f32, m2: f32, rest: f32, stretch: f32) -> Model {
    let mut springs = Springs::default();
    springs.a.push(0);
    springs.b.push(1);
    springs.rest.push(rest);
    springs.stiffness.push(k);
    springs.damping.push(0.0);
    springs.kind.push(SpringKind::Structural);
    let gather = SpringGather::build(2, &springs);
    Model {
        rest_positions: vec![Vec3::ZERO, Vec3::new(rest + stretch, 0.0, 0.0)],
        initial_velocities: vec![Vec3::ZERO; 2],
        triangles: vec![],
        mass: vec![m1, m2],
        inv_mass: vec![1.0 / m1, 1.0 / m2],
        springs,
        gather,
        grid_stencils: vec![],
        vertex_triangles: Csr::from_pairs(2, std::iter::empty()),
        pins: vec![],
        forces: no_forces(),
        cloths: vec![ClothInfo { name: "pair".into(), vertices: 0..2, triangles: 0..0, grid: None, area: 0.0, mass: m1 + m2 }],
        colliders: vec![],
        self_collision: None,
    }
}

pub fn solver(model: &Model, integrator: Integrator) -> Solver {
    Solver::new(model, SolverSettings { integrator, ..SolverSettings::default() })
}

pub const ALL_INTEGRATORS: [Integrator; 4] =
    [Integrator::ExplicitEuler, Integrator::SymplecticEuler, Integrator::PositionVerlet, Integrator::Rk4];
