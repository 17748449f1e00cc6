//! The [`Model`]: everything that is built once and never changes while
//! stepping — rest shape, topology, springs, masses, pins, forces, colliders.

mod builder;
mod grid_stencil;
mod mass;
mod pins;
mod spec;
mod springs;

pub use builder::ModelBuilder;
pub use grid_stencil::{BLOCK as STENCIL_BLOCK, GridStencil};
pub use pins::PinGroup;
pub use spec::*;
pub use springs::{SpringGather, Springs};

use crate::collide::Collider;
use crate::self_collision::MarbleSettings;
use crate::topology::Csr;
use glam::Vec3;
use std::ops::Range;

/// What the model remembers about one cloth.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothInfo {
    pub name: String,
    /// Its vertices in the model's arrays.
    pub vertices: Range<u32>,
    /// Its triangles in [`Model::triangles`].
    pub triangles: Range<u32>,
    /// Grid resolution (nx, ny) when the cloth was made from a grid.
    pub grid: Option<(u32, u32)>,
    /// Rest area [m²].
    pub area: f32,
    /// Total mass [kg].
    pub mass: f32,
}

/// An immutable cloth model: several cloths are concatenated into one set of
/// arrays (structure of arrays, in vertex order), so one solver steps them all
/// and marbles of different cloths collide with each other.
#[derive(Debug, Clone)]
pub struct Model {
    /// Rest (and initial) positions [m].
    pub rest_positions: Vec<Vec3>,
    /// Initial velocities [m/s].
    pub initial_velocities: Vec<Vec3>,
    /// Triangles, counter-clockwise around the front normal, global vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// Lumped vertex masses [kg].
    pub mass: Vec<f32>,
    /// 1/mass for free vertices, 0 for pinned ones [1/kg].
    pub inv_mass: Vec<f32>,
    /// Every spring once, in a fixed order (by cloth, then kind, then position).
    pub springs: Springs,
    /// The same springs seen from each vertex (each spring twice), for a
    /// race-free, fixed-order gather of spring forces.
    pub gather: SpringGather,
    /// Grid cloths' springs laid out for the vectorised stencil (same values
    /// as `gather`); one per grid cloth of at least 5 × 5 vertices.
    pub grid_stencils: Vec<GridStencil>,
    /// For each vertex, the triangles that use it.
    pub vertex_triangles: Csr,
    /// Pin groups; their vertices have `inv_mass == 0`.
    pub pins: Vec<PinGroup>,
    pub forces: ForceParams,
    pub cloths: Vec<ClothInfo>,
    /// Solid objects the cloth collides with (vertex only).
    pub colliders: Vec<Collider>,
    /// Cloth–cloth collisions with marbles; `None` turns them off.
    pub self_collision: Option<MarbleSettings>,
}

impl Model {
    pub fn vertex_count(&self) -> usize {
        self.rest_positions.len()
    }
    pub fn total_mass(&self) -> f32 {
        self.mass.iter().sum()
    }
    /// True when the vertex is held by a pin group.
    #[inline]
    pub fn is_pinned(&self, v: usize) -> bool {
        self.inv_mass[v] == 0.0
    }
    /// Moves every pinned vertex to where its group is at time `t` [s].
    pub fn place_pins(&self, t: f64, positions: &mut [Vec3]) {
        for g in &self.pins {
            g.place(&self.rest_positions, t, positions);
        }
    }
    /// Some spring is longer than `limit` times its rest length, or its length
    /// is not finite: what [`Springs::first_overstretched`] finds, without
    /// saying which. Grid cloths are checked in the stencil's layout (several
    /// times faster), the other springs one by one; the cloths in parallel.
    ///
    /// # Panics
    /// If `positions` has fewer entries than the model has vertices (as
    /// [`Springs::first_overstretched`] does): the solver always passes its
    /// state's.
    pub fn any_overstretched(&self, positions: &[Vec3], limit: f32) -> bool {
        let limit2 = limit * limit;
        let mut next = 0;
        let mut others = Vec::new();
        for st in &self.grid_stencils {
            others.push(next..st.springs.start);
            next = st.springs.end;
        }
        others.push(next..self.springs.len());
        let mut found = vec![false; self.grid_stencils.len() + 1];
        crate::parallel::for_each_chunk(&mut found, 1, |k, out| {
            out[0] = match self.grid_stencils.get(k) {
                Some(st) => st.any_overstretched(positions, limit2),
                None => others.iter().any(|r| self.springs.first_overstretched_among(positions, limit, r.clone()).is_some()),
            };
        });
        found.contains(&true)
    }
    /// Mean rest length of structural springs [m] (0 if there are none).
    pub fn mean_edge_length(&self) -> f32 {
        self.springs.mean_rest_length(crate::topology::SpringKind::Structural)
    }
}
