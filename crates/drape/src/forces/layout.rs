//! [`ForceLayout`]: the model's springs in the layouts the force kernels
//! read, derived once from the [`Model`] by whoever evaluates forces.

use super::gather::SpringGather;
use super::grid_stencil::GridStencil;
use crate::model::Model;

/// The per-vertex gather of every spring, and the vectorised stencil of each
/// grid cloth of at least 5 × 5 vertices (the same values, bit for bit).
#[derive(Debug, Clone)]
pub(crate) struct ForceLayout {
    gather: SpringGather,
    stencils: Vec<GridStencil>,
}

impl ForceLayout {
    pub fn new(model: &Model) -> ForceLayout {
        let springs = &model.springs;
        let stencils = model
            .cloths
            .iter()
            .filter_map(|c| {
                let (nx, ny) = c.grid?;
                GridStencil::build(springs, c.springs.start as usize..c.springs.end as usize, c.vertices.clone(), nx, ny)
            })
            .collect();
        ForceLayout { gather: SpringGather::build(model.vertex_count(), springs), stencils }
    }

    /// The gather alone, for every cloth: the stencil's oracle.
    pub fn gather_only(model: &Model) -> ForceLayout {
        ForceLayout { stencils: Vec::new(), ..ForceLayout::new(model) }
    }

    pub fn gather(&self) -> &SpringGather {
        &self.gather
    }

    pub fn stencils(&self) -> &[GridStencil] {
        &self.stencils
    }
}
