//! Velocities of the pairs that collided in the marble response.

use super::Workspace;
use super::settings::VelocityResponse;
use glam::Vec3;

/// Every pair that collided in the step, sorted, once each, in order, gets an
/// impulse shared in proportion to inverse mass (a pinned vertex keeps its
/// velocity), so the pair's momentum is kept. Both responses depend only on
/// relative positions and velocities: adding a common velocity to the scene
/// adds it to the result.
///
/// `Zero`: first every moved vertex loses the velocity of the displacement
/// the response took back, (end − moved)/dt, so velocity and motion agree (a
/// vertex held back step after step does not gather speed it never uses);
/// then each pair's relative velocity goes to zero, the two move on together.
/// `Bounce { e }`: if the two approach along n = (x_j − x_i)/|x_j − x_i|,
/// their relative normal velocity u becomes −e·u; tangential velocity is
/// untouched.
pub(crate) fn apply(response: VelocityResponse, inv_mass: &[f32], dt: f32, positions: &[Vec3], velocities: &mut [Vec3], ws: &mut Workspace) {
    if response == VelocityResponse::Zero && dt > 0.0 {
        for (&v, &end) in ws.moved_list.iter().zip(&ws.ends) {
            let v = v as usize;
            velocities[v] -= (end - positions[v]) / dt;
        }
    }
    ws.contacts.sort_unstable();
    ws.contacts.dedup();
    for &(i, j) in &ws.contacts {
        let (i, j) = (i as usize, j as usize);
        let (wi, wj) = (inv_mass[i], inv_mass[j]);
        if wi + wj == 0.0 {
            continue;
        }
        let relative = velocities[j] - velocities[i];
        let impulse = match response {
            VelocityResponse::Zero => relative / (wi + wj),
            VelocityResponse::Bounce { restitution } => {
                let Some(n) = (positions[j] - positions[i]).try_normalize() else {
                    continue;
                };
                let u = relative.dot(n);
                if u >= 0.0 {
                    continue;
                }
                n * ((1.0 + restitution) * u / (wi + wj))
            }
        };
        velocities[i] += impulse * wi;
        velocities[j] -= impulse * wj;
    }
}
