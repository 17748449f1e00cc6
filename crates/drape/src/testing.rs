//! Hooks for the workspace's tests and benchmarks (hidden from the docs):
//! oracles of the fast paths and models no builder makes. Not part of the
//! API users should rely on.

use crate::ForceParams;
use crate::forces::{ForceLayout, Forces, Inputs};
use crate::model::{ClothInfo, Model, Springs};
use crate::topology::{Csr, SpringKind};
use glam::Vec3;

/// Two point masses [kg] joined by one undamped spring of stiffness `k`
/// [N/m] along X, `stretch` [m] past its rest length `rest` [m]: not a
/// cloth, so assembled here; no gravity, drag or wind.
pub fn spring_pair(k: f32, m1: f32, m2: f32, rest: f32, stretch: f32) -> Model {
    spring_pair_in(k, 0.0, m1, m2, rest, stretch, Vec3::ZERO, false)
}

/// [`spring_pair`] with a dashpot `c` [N·s/m] and gravity `g` [m/s²], the
/// first mass fixed (inverse mass 0, as a pin's) when `fixed_first`.
#[allow(clippy::too_many_arguments)]
pub fn spring_pair_in(k: f32, c: f32, m1: f32, m2: f32, rest: f32, stretch: f32, g: Vec3, fixed_first: bool) -> Model {
    let mut springs = Springs::default();
    springs.push(0, 1, rest, k, c, SpringKind::Structural);
    let mut neighbours = Csr::from_pairs(2, [(0, 1), (1, 0)].into_iter());
    neighbours.sort_rows();
    Model {
        rest_positions: vec![Vec3::ZERO, Vec3::new(rest + stretch, 0.0, 0.0)],
        initial_velocities: vec![Vec3::ZERO; 2],
        triangles: vec![],
        mass: vec![m1, m2],
        inv_mass: vec![if fixed_first { 0.0 } else { 1.0 / m1 }, 1.0 / m2],
        springs,
        neighbours,
        vertex_triangles: Csr::from_pairs(2, std::iter::empty()),
        edges: Default::default(),
        pins: vec![],
        forces: ForceParams { gravity: g, drag: 0.0, ..ForceParams::default() },
        cloths: vec![ClothInfo { name: "pair".into(), vertices: 0..2, triangles: 0..0, springs: 0..1, grid: None, area: 0.0, mass: m1 + m2 }],
        colliders: vec![],
        self_collision: None,
        contact: None,
    }
}

/// The total force [N] on every vertex at `x`, `v`: through the stencil
/// where it applies, or (`gather_only`) through the general gather, its oracle.
pub fn forces(model: &Model, x: &[Vec3], v: &[Vec3], gather_only: bool) -> Vec<Vec3> {
    let layout = if gather_only { ForceLayout::gather_only(model) } else { ForceLayout::new(model) };
    let mut out = vec![Vec3::ZERO; x.len()];
    Forces::with_layout(layout).compute(model, Inputs { x, v, inv_mass: &model.inv_mass, stretch2: None }, &mut out);
    out
}

/// How many cloths take the vectorised stencil.
pub fn stencil_count(model: &Model) -> usize {
    ForceLayout::new(model).stencils().len()
}

/// The guard's quick stretch test.
pub fn any_overstretched(model: &Model, x: &[Vec3], limit: f32) -> bool {
    crate::guard::any_overstretched(&ForceLayout::new(model), model, x, limit)
}

/// The guard's spring-by-spring search, the quick test's oracle.
pub fn first_overstretched(model: &Model, x: &[Vec3], limit: f32) -> Option<usize> {
    crate::guard::first_overstretched(&model.springs, x, limit)
}

/// Runs `f` on a worker of the global pool with the others standing by, as
/// the solver runs its steps.
pub fn on_worker<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    crate::parallel::Pool::default().run(f)
}

/// A tiny deterministic generator (xorshift32) for tests and benchmark
/// scenes: the same numbers on every machine and every run.
#[derive(Debug, Clone)]
pub struct Xorshift32(u32);

impl Xorshift32 {
    /// A generator from `seed`; 0 is moved to 1 (xorshift stays at 0).
    pub fn new(seed: u32) -> Xorshift32 {
        Xorshift32(seed.max(1))
    }
    pub fn next_u32(&mut self) -> u32 {
        let mut h = self.0;
        h ^= h << 13;
        h ^= h >> 17;
        h ^= h << 5;
        self.0 = h;
        h
    }
    /// Uniform in [−0.5, 0.5].
    pub fn centred(&mut self) -> f32 {
        self.next_u32() as f32 / u32::MAX as f32 - 0.5
    }
}

/// The model's rest positions moved by up to 5 mm per axis, and velocities
/// up to 0.5 m/s per axis, drawn from `seed`: a loaded state for oracles.
pub fn perturbed(model: &Model, seed: u32) -> (Vec<Vec3>, Vec<Vec3>) {
    let mut r = Xorshift32::new(seed.wrapping_mul(0x9E37_79B9) | 1);
    let x = model.rest_positions().iter().map(|p| *p + 0.01 * Vec3::new(r.centred(), r.centred(), r.centred())).collect();
    let v = model.rest_positions().iter().map(|_| Vec3::new(r.centred(), r.centred(), r.centred())).collect();
    (x, v)
}
