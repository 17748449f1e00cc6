use super::{accelerations, IntegratorScratch};
use crate::model::Model;
use crate::state::State;
use glam::Vec3;

/// Classical RK4 on (x, v): stages at t, t + dt/2, t + dt/2, t + dt, pins
/// placed at each stage's time. `s.dx`/`s.dv` accumulate the weighted slopes.
pub fn step(model: &Model, state: &mut State, dt: f32, s: &mut IntegratorScratch) {
    let t = state.time;
    let (x0, v0) = (&state.positions, &state.velocities);
    s.x.copy_from_slice(x0);
    s.v.copy_from_slice(v0);
    s.dx.fill(Vec3::ZERO);
    s.dv.fill(Vec3::ZERO);
    // (stage position offset along the previous slope, weight of this slope)
    let stages = [(0.0f32, 1.0f32), (0.5, 2.0), (0.5, 2.0), (1.0, 1.0)];
    for (k, &(c, w)) in stages.iter().enumerate() {
        if k > 0 {
            // Stage state y_k = y0 + c·dt·slope_{k−1}; the previous slope is (s.v, s.force).
            for i in 0..x0.len() {
                let (kx, kv) = (s.v[i], s.force[i]);
                s.x[i] = x0[i] + kx * (c * dt);
                s.v[i] = v0[i] + kv * (c * dt);
            }
            model.place_pins(t + (c * dt) as f64, &mut s.x);
        }
        let xs = std::mem::take(&mut s.x);
        let vs = std::mem::take(&mut s.v);
        accelerations(model, &xs, &vs, s);
        for i in 0..x0.len() {
            s.dx[i] += vs[i] * w;
            s.dv[i] += s.force[i] * w;
        }
        s.x = xs;
        s.v = vs;
    }
    let h = dt / 6.0;
    for i in 0..state.positions.len() {
        state.positions[i] += s.dx[i] * h;
        state.velocities[i] += s.dv[i] * h;
    }
}
