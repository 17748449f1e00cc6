//! Forces on every vertex: gravity, air drag and wind, springs with dashpots,
//! and the optional per-triangle aerodynamic force.

mod aero;
mod springs;

use crate::model::Model;
use crate::parallel;
use glam::Vec3;

/// Scratch buffers of the force evaluation.
#[derive(Debug, Clone, Default)]
pub struct ForceScratch {
    triangle_force: Vec<Vec3>,
}

/// Vertices per parallel work item: large enough that scheduling costs little.
const CHUNK: usize = 1024;

/// Writes the total force [N] on each vertex into `out`.
pub fn compute(model: &Model, x: &[Vec3], v: &[Vec3], scratch: &mut ForceScratch, out: &mut [Vec3]) {
    let fp = &model.forces;
    let aero = fp.aero_coefficient > 0.0 && fp.air_density > 0.0;
    if aero {
        scratch.triangle_force.resize(model.triangles.len(), Vec3::ZERO);
        aero::triangle_forces(model, x, v, &mut scratch.triangle_force);
    }
    let tri_force = &scratch.triangle_force;
    parallel::for_each_chunk(out, CHUNK, |start, chunk| {
        for (k, f) in chunk.iter_mut().enumerate() {
            let i = start + k;
            let m = model.mass[i];
            let mut fi = m * fp.gravity - (m * fp.drag) * (v[i] - fp.wind);
            fi += springs::gather(&model.gather, x, v, i);
            if aero {
                for &t in model.vertex_triangles.row(i) {
                    fi += tri_force[t as usize];
                }
            }
            *f = fi;
        }
    });
}
