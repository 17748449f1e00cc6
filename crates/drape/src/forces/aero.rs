//! A simple aerodynamic force: each triangle feels a pressure along its
//! normal, opposing its velocity relative to the wind.

use crate::model::Model;
use glam::Vec3;

/// Force on each triangle [N], already divided by three (one share per vertex).
pub fn triangle_forces(model: &Model, x: &[Vec3], v: &[Vec3], out: &mut [Vec3]) {
    let fp = &model.forces;
    let half_rho_c = 0.5 * fp.air_density * fp.aero_coefficient;
    for (t, f) in model.triangles.iter().zip(out.iter_mut()) {
        let [a, b, c] = t.map(|i| i as usize);
        let cross = (x[b] - x[a]).cross(x[c] - x[a]);
        let twice_area = cross.length();
        if twice_area <= 0.0 {
            *f = Vec3::ZERO;
            continue;
        }
        let n = cross / twice_area;
        let u = (v[a] + v[b] + v[c]) / 3.0 - fp.wind;
        let un = u.dot(n);
        // F = −½ ρ C A (u·n)|u·n| n, a third of it per vertex.
        *f = -(half_rho_c * 0.5 * twice_area * un * un.abs() / 3.0) * n;
    }
}
