use super::{accelerations, IntegratorScratch};
use crate::model::Model;
use crate::state::State;

/// x' = x + v·dt, v' = v + a(x, v)·dt.
pub fn step(model: &Model, state: &mut State, dt: f32, s: &mut IntegratorScratch) {
    accelerations(model, &state.positions, &state.velocities, s);
    for ((x, v), a) in state.positions.iter_mut().zip(state.velocities.iter_mut()).zip(&s.force) {
        *x += *v * dt;
        *v += *a * dt;
    }
}
