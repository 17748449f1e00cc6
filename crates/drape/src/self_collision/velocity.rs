//! Velocities of the vertices the marble response moved.

use super::Workspace;
use super::settings::VelocityResponse;
use glam::Vec3;

/// `Zero`: every moved vertex comes to rest. `Bounce { e }`: for every pair
/// that collided in the step (sorted, once each, in order), if the two
/// approach along n = (x_j − x_i)/|x_j − x_i|, the impulse that turns their
/// relative normal velocity u into −e·u is shared in proportion to inverse
/// mass; tangential velocity is untouched.
pub(crate) fn apply(response: VelocityResponse, inv_mass: &[f32], positions: &[Vec3], velocities: &mut [Vec3], ws: &mut Workspace) {
    match response {
        VelocityResponse::Zero => {
            for &v in &ws.moved_list {
                velocities[v as usize] = Vec3::ZERO;
            }
        }
        VelocityResponse::Bounce { restitution } => {
            ws.contacts.sort_unstable();
            ws.contacts.dedup();
            for &(i, j) in &ws.contacts {
                let (i, j) = (i as usize, j as usize);
                let (wi, wj) = (inv_mass[i], inv_mass[j]);
                let Some(n) = (positions[j] - positions[i]).try_normalize() else { continue };
                let u = (velocities[j] - velocities[i]).dot(n);
                if u >= 0.0 || wi + wj == 0.0 {
                    continue;
                }
                let impulse = n * ((1.0 + restitution) * u / (wi + wj));
                velocities[i] += impulse * wi;
                velocities[j] -= impulse * wj;
            }
        }
    }
}
