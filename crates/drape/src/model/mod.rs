//! The [`Model`]: the description of what is simulated, built once and
//! never written afterwards — rest shape, topology, springs, masses, pins,
//! forces, colliders, marble settings. Solvers derive the layouts they need
//! from it (the force kernels' gather and stencils live with the forces);
//! what a caller changes while stepping goes through a [`crate::Control`].

mod builder;
mod mass;
mod material;
mod pins;
mod spec;
mod springs;

pub use builder::ModelBuilder;
pub use material::Material;
pub use pins::PinGroup;
pub use spec::*;
pub use springs::Springs;
pub use crate::topology::{SpringKind, grid_triangles};

use crate::collide::Collider;
use crate::contact::ContactSettings;
use crate::self_collision::MarbleSettings;
pub use crate::topology::Csr;
use crate::topology::Edges;
use glam::Vec3;
use std::ops::Range;
use std::sync::OnceLock;

/// What the model remembers about one cloth.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothInfo {
    pub name: String,
    /// Its vertices in the model's arrays.
    pub vertices: Range<u32>,
    /// Its triangles in [`Model::triangles`].
    pub triangles: Range<u32>,
    /// Its springs in [`Model::springs`].
    pub springs: Range<u32>,
    /// Grid resolution (nx, ny) when the cloth was made from a grid.
    pub grid: Option<(u32, u32)>,
    /// Rest area [m²].
    pub area: f32,
    /// Total mass [kg].
    pub mass: f32,
}

/// An immutable cloth model: several cloths are concatenated into one set of
/// arrays (structure of arrays, in vertex order), so one solver steps them all
/// and marbles of different cloths collide with each other. Made by
/// [`ModelBuilder`], which checks every parameter; read through accessors.
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) rest_positions: Vec<Vec3>,
    pub(crate) initial_velocities: Vec<Vec3>,
    pub(crate) triangles: Vec<[u32; 3]>,
    pub(crate) mass: Vec<f32>,
    pub(crate) inv_mass: Vec<f32>,
    pub(crate) springs: Springs,
    /// For each vertex, the vertices it shares a spring with, sorted.
    pub(crate) neighbours: Csr,
    pub(crate) vertex_triangles: Csr,
    /// The triangles' unique edges, derived on first use (only guaranteed
    /// contact and the crossing check walk them).
    pub(crate) edges: OnceLock<Edges>,
    pub(crate) pins: Vec<PinGroup>,
    pub(crate) forces: ForceParams,
    pub(crate) cloths: Vec<ClothInfo>,
    pub(crate) colliders: Vec<Collider>,
    pub(crate) self_collision: Option<MarbleSettings>,
    pub(crate) contact: Option<ContactSettings>,
}

impl Model {
    /// Rest (and initial) positions [m].
    pub fn rest_positions(&self) -> &[Vec3] {
        &self.rest_positions
    }
    /// Initial velocities [m/s].
    pub fn initial_velocities(&self) -> &[Vec3] {
        &self.initial_velocities
    }
    /// Triangles, counter-clockwise around the front normal, global vertex indices.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
    /// Lumped vertex masses [kg].
    pub fn mass(&self) -> &[f32] {
        &self.mass
    }
    /// 1/mass for free vertices, 0 for pinned ones [1/kg].
    pub fn inv_mass(&self) -> &[f32] {
        &self.inv_mass
    }
    /// Every spring once, in a fixed order (by cloth, then kind, then position).
    pub fn springs(&self) -> &Springs {
        &self.springs
    }
    /// For each vertex, the triangles that use it.
    pub fn vertex_triangles(&self) -> &Csr {
        &self.vertex_triangles
    }
    /// Pin groups; their vertices have `inv_mass == 0`.
    pub fn pins(&self) -> &[PinGroup] {
        &self.pins
    }
    pub fn forces(&self) -> &ForceParams {
        &self.forces
    }
    pub fn cloths(&self) -> &[ClothInfo] {
        &self.cloths
    }
    /// Solid objects the cloth collides with (vertex only).
    pub fn colliders(&self) -> &[Collider] {
        &self.colliders
    }
    /// Cloth–cloth collisions with marbles; `None` when they are off.
    pub fn self_collision(&self) -> Option<&MarbleSettings> {
        self.self_collision.as_ref()
    }
    /// Guaranteed contact; `None` for the notes' easy model (the default).
    pub fn contact(&self) -> Option<&ContactSettings> {
        self.contact.as_ref()
    }
    pub(crate) fn edges(&self) -> &Edges {
        self.edges.get_or_init(|| Edges::new(&self.triangles))
    }
    /// The cloth a model vertex belongs to, and its index within that cloth
    /// (the numbering of the cloth's own mesh or grid); `None` past the last.
    pub fn cloth_of_vertex(&self, v: u32) -> Option<(usize, u32)> {
        let c = self.cloths.iter().position(|c| c.vertices.contains(&v))?;
        Some((c, v - self.cloths[c].vertices.start))
    }
    /// True when `a` and `b` are joined by a spring of any kind.
    pub fn connected(&self, a: u32, b: u32) -> bool {
        self.neighbours.row(a as usize).binary_search(&b).is_ok()
    }
    pub fn vertex_count(&self) -> usize {
        self.rest_positions.len()
    }
    pub fn total_mass(&self) -> f32 {
        self.mass.iter().sum()
    }
    /// True when the vertex belongs to a pin group.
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
    /// Mean rest length of structural springs [m] (0 if there are none).
    pub fn mean_edge_length(&self) -> f32 {
        self.springs.mean_rest_length(crate::topology::SpringKind::Structural)
    }
}
