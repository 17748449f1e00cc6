//! Position (drift–kick–drift) Verlet: x½ = x + v·dt/2 (pins at t + dt/2),
//! v' = v + a(x½, v)·dt, x' = x½ + v'·dt/2.

use super::{Accelerations, Advanced, Registration, Step, TimeStepper};
use crate::forces::ForceLayout;
use crate::state::State;
use glam::Vec3;

pub(super) const REGISTRATION: Registration =
    Registration { name: "verlet", aliases: &["position-verlet"], implicit: false, build: |m, _| Box::new(PositionVerlet(Accelerations::new(m))) };

#[derive(Debug, Clone)]
struct PositionVerlet(Accelerations);

impl TimeStepper for PositionVerlet {
    fn advance(&mut self, step: &Step, state: &mut State, start: &mut Vec<Vec3>) -> Advanced {
        start.copy_from_slice(&state.positions);
        let (dt, h) = (step.dt, 0.5 * step.dt);
        for (x, v) in state.positions.iter_mut().zip(&state.velocities) {
            *x += *v * h;
        }
        step.model.place_pins(step.t0 + h as f64, &mut state.positions);
        let a = self.0.at(step, &state.positions, &state.velocities);
        for ((x, v), a) in state.positions.iter_mut().zip(state.velocities.iter_mut()).zip(a) {
            *v += *a * dt;
            *x += *v * h;
        }
        Advanced::default()
    }
    fn layout(&self) -> &ForceLayout {
        self.0.layout()
    }
}
