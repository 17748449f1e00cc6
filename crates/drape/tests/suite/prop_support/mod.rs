//! Generators shared by the property tests (tests/suite/prop_*.rs): small random
//! cloths (grids, and jittered grids with random diagonals read as general
//! meshes), parameters in the ranges where the default step is stable, and
//! random start states.

use drape::*;
use proptest::prelude::*;

/// Few cases, no files written on failure (a failure is turned into a named
/// regression test instead): each property test stays well under a second.
pub fn config(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

/// A small cloth: a grid, or the same vertices jittered, with random
/// diagonals, as a general mesh.
#[derive(Debug, Clone)]
pub struct ClothCase {
    pub nx: u32,
    pub ny: u32,
    pub size: f32,
    /// A general mesh (else a grid) made with these jitters per vertex [cell
    /// sizes] and diagonal flips per quad.
    pub as_mesh: bool,
    pub jitter: Vec<[f32; 3]>,
    pub flips: Vec<bool>,
}

pub fn cloth_case() -> impl Strategy<Value = ClothCase> {
    (2u32..7, 2u32..7, 0.3f32..1.5, any::<bool>()).prop_flat_map(|(nx, ny, size, is_mesh)| {
        let n = (nx * ny) as usize;
        let quads = ((nx - 1) * (ny - 1)) as usize;
        (proptest::collection::vec(proptest::array::uniform3(-0.2f32..0.2), n), proptest::collection::vec(any::<bool>(), quads))
            .prop_map(move |(jitter, flips)| ClothCase { nx, ny, size, as_mesh: is_mesh, jitter, flips })
    })
}

impl ClothCase {
    /// The cloth, horizontal at height `y`, centred on the origin.
    pub fn spec(&self, y: f32) -> ClothSpec {
        let mut g = GridSpec::new(self.size, self.size, self.nx, self.ny);
        g.origin.y = y;
        if !self.as_mesh {
            return ClothSpec::grid(g);
        }
        let (jitter, flips) = (&self.jitter, &self.flips);
        let (hx, hz) = (self.size / (self.nx - 1) as f32, self.size / (self.ny - 1) as f32);
        let mut positions = Vec::new();
        for j in 0..self.ny {
            for i in 0..self.nx {
                let d = jitter[(j * self.nx + i) as usize];
                positions.push(g.origin + Vec3::new((i as f32 + d[0]) * hx, d[1] * hx, -(j as f32 + d[2]) * hz));
            }
        }
        let mut triangles = Vec::new();
        for j in 0..self.ny - 1 {
            for i in 0..self.nx - 1 {
                let a = j * self.nx + i;
                let (b, c, d) = (a + 1, a + self.nx, a + self.nx + 1);
                if flips[(j * (self.nx - 1) + i) as usize] {
                    triangles.extend([[a, b, c], [b, d, c]]);
                } else {
                    triangles.extend([[a, b, d], [a, d, c]]);
                }
            }
        }
        ClothSpec::mesh(positions, triangles)
    }
}

pub fn integrator() -> impl Strategy<Value = Integrator> {
    prop_oneof![Just(Integrator::EXPLICIT_EULER), Just(Integrator::SYMPLECTIC_EULER), Just(Integrator::POSITION_VERLET), Just(Integrator::RK4)]
}

/// Velocities to add to the start state [m/s], one per vertex (cycled).
pub fn kicks() -> impl Strategy<Value = Vec<[f32; 3]>> {
    proptest::collection::vec(proptest::array::uniform3(-1.5f32..1.5), 1..40)
}

pub fn kick(state: &mut State, kicks: &[[f32; 3]]) {
    for (i, v) in state.velocities.iter_mut().enumerate() {
        *v += Vec3::from(kicks[i % kicks.len()]);
    }
}

pub fn all_finite(state: &State) -> bool {
    state.positions.iter().chain(&state.velocities).all(|v| v.is_finite())
}
