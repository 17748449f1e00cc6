//! [`ForceLayout`]: the model's springs in the layouts the force kernels
//! read, derived once from the [`Model`] by whoever evaluates forces.

use super::gather::SpringGather;
use super::grid_stencil::GridStencil;
use crate::model::Model;
use glam::Vec3;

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

    /// Some spring is longer than `limit` times its rest length, or its
    /// length is not finite: what [`crate::guard::first_overstretched`]
    /// finds, without saying which. Grid cloths are checked in the stencil's
    /// layout (several times faster), the other springs one by one; the
    /// cloths in parallel.
    ///
    /// # Panics
    /// If `positions` has fewer entries than the model has vertices.
    pub fn any_overstretched(&self, model: &Model, positions: &[Vec3], limit: f32) -> bool {
        let limit2 = limit * limit;
        let mut next = 0;
        let mut others = Vec::new();
        for st in &self.stencils {
            others.push(next..st.springs.start);
            next = st.springs.end;
        }
        others.push(next..model.springs.len());
        let mut found = vec![false; self.stencils.len() + 1];
        crate::parallel::for_each_chunk(&mut found, 1, |k, out| {
            out[0] = match self.stencils.get(k) {
                Some(st) => st.any_overstretched(positions, limit2),
                None => others.iter().any(|r| crate::guard::first_overstretched_among(&model.springs, positions, limit, r.clone()).is_some()),
            };
        });
        found.contains(&true)
    }
}
