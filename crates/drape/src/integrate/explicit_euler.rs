//! Forward Euler: x' = x + v·dt, v' = v + a(x, v)·dt.

use super::{Accelerations, Advanced, Registration, Step, TimeStepper};
use crate::forces::ForceLayout;
use crate::state::State;
use glam::Vec3;

pub(super) const REGISTRATION: Registration =
    Registration { name: "explicit-euler", aliases: &["euler"], implicit: false, build: |m, _| Box::new(ExplicitEuler(Accelerations::new(m))) };

#[derive(Debug, Clone)]
struct ExplicitEuler(Accelerations);

impl TimeStepper for ExplicitEuler {
    fn advance(&mut self, step: &Step, state: &mut State, start: &mut Vec<Vec3>) -> Advanced {
        start.copy_from_slice(&state.positions);
        let a = self.0.at(step, &state.positions, &state.velocities);
        let dt = step.dt;
        for ((x, v), a) in state.positions.iter_mut().zip(state.velocities.iter_mut()).zip(a) {
            *x += *v * dt;
            *v += *a * dt;
        }
        Advanced::default()
    }
    fn layout(&self) -> &ForceLayout {
        self.0.layout()
    }
}
