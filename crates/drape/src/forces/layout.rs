//! [`ForceLayout`]: the model's springs in the layouts the force kernels
//! read, derived once from the [`Model`] by whoever evaluates forces.

use super::gather::SpringGather;
use super::gather_blocks::GatherBlocks;
use super::grid_stencil::GridStencil;
use crate::model::Model;

/// The per-vertex gather of every spring, the vectorised stencil of each
/// grid cloth of at least 5 × 5 vertices, and the gather in blocks for the
/// vertices between them (the same values, bit for bit).
#[derive(Debug, Clone)]
pub(crate) struct ForceLayout {
    gather: SpringGather,
    stencils: Vec<GridStencil>,
    /// One per run of vertices that no stencil covers, in vertex order.
    blocks: Vec<GatherBlocks>,
}

impl ForceLayout {
    pub fn new(model: &Model) -> ForceLayout {
        let springs = &model.springs;
        let stencils: Vec<GridStencil> = model
            .cloths
            .iter()
            .filter_map(|c| {
                let (nx, ny) = c.grid?;
                GridStencil::build(springs, c.springs.start as usize..c.springs.end as usize, c.vertices.clone(), nx, ny)
            })
            .collect();
        let gather = SpringGather::build(model.vertex_count(), springs);
        let mut blocks = Vec::new();
        let mut next = 0;
        for (start, end) in stencils.iter().map(|s| (s.base as usize, (s.base + s.nx * s.ny) as usize)).chain(std::iter::once((model.vertex_count(), 0))) {
            if start > next {
                blocks.extend(GatherBlocks::build(&gather, next..start));
            }
            next = end;
        }
        ForceLayout { gather, stencils, blocks }
    }

    /// The gather alone, vertex by vertex, for every cloth: the oracle of
    /// the stencil and of the blocks.
    pub fn gather_only(model: &Model) -> ForceLayout {
        ForceLayout { stencils: Vec::new(), blocks: Vec::new(), ..ForceLayout::new(model) }
    }

    /// How many runs of vertices are laid out in blocks.
    #[cfg(test)]
    pub fn block_runs(&self) -> usize {
        self.blocks.len()
    }

    /// The blocks of the run of vertices from `first` of `len` vertices, if laid out.
    pub fn blocks_at(&self, first: usize, len: usize) -> Option<&GatherBlocks> {
        self.blocks.iter().find(|b| b.first == first && b.len == len)
    }

    pub fn gather(&self) -> &SpringGather {
        &self.gather
    }

    pub fn stencils(&self) -> &[GridStencil] {
        &self.stencils
    }
}
