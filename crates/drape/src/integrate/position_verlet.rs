use super::{accelerations, IntegratorScratch};
use crate::model::Model;
use crate::state::State;

/// Drift–kick–drift: x½ = x + v·dt/2 (pins at t + dt/2), v' = v + a(x½, v)·dt, x' = x½ + v'·dt/2.
pub fn step(model: &Model, state: &mut State, dt: f32, s: &mut IntegratorScratch) {
    let h = 0.5 * dt;
    for (x, v) in state.positions.iter_mut().zip(&state.velocities) {
        *x += *v * h;
    }
    model.place_pins(state.time + h as f64, &mut state.positions);
    accelerations(model, &state.positions, &state.velocities, s);
    for ((x, v), a) in state.positions.iter_mut().zip(state.velocities.iter_mut()).zip(&s.force) {
        *v += *a * dt;
        *x += *v * h;
    }
}
