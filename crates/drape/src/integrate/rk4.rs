//! Classical fourth-order Runge–Kutta on (x, v).

use super::{Accelerations, Advanced, Registration, Step, TimeStepper};
use crate::forces::ForceLayout;
use crate::model::Model;
use crate::state::State;
use glam::Vec3;

pub(super) const REGISTRATION: Registration = Registration { name: "rk4", aliases: &[], implicit: false, build: |m, _| Box::new(Rk4::new(m)) };

/// Stages at t, t + dt/2, t + dt/2, t + dt, pins placed at each stage's
/// time; `dx`/`dv` accumulate the weighted slopes.
#[derive(Debug, Clone)]
struct Rk4 {
    accelerations: Accelerations,
    x: Vec<Vec3>,
    v: Vec<Vec3>,
    dx: Vec<Vec3>,
    dv: Vec<Vec3>,
}

impl Rk4 {
    fn new(model: &Model) -> Self {
        let n = model.vertex_count();
        let z = || vec![Vec3::ZERO; n];
        Rk4 { accelerations: Accelerations::new(model), x: z(), v: z(), dx: z(), dv: z() }
    }
}

impl TimeStepper for Rk4 {
    fn advance(&mut self, step: &Step, state: &mut State, start: &mut Vec<Vec3>) -> Advanced {
        start.copy_from_slice(&state.positions);
        let (t, dt) = (step.t0, step.dt);
        let (x0, v0) = (&state.positions, &state.velocities);
        self.x.copy_from_slice(x0);
        self.v.copy_from_slice(v0);
        self.dx.fill(Vec3::ZERO);
        self.dv.fill(Vec3::ZERO);
        // (stage position offset along the previous slope, weight of this slope)
        let stages = [(0.0f32, 1.0f32), (0.5, 2.0), (0.5, 2.0), (1.0, 1.0)];
        let mut a: &[Vec3] = &[];
        for (k, &(c, w)) in stages.iter().enumerate() {
            if k > 0 {
                // Stage state y_k = y0 + c·dt·slope_{k−1}; the previous slope is (v, a).
                for i in 0..x0.len() {
                    let (kx, kv) = (self.v[i], a[i]);
                    self.x[i] = x0[i] + kx * (c * dt);
                    self.v[i] = v0[i] + kv * (c * dt);
                }
                step.model.place_pins(t + (c * dt) as f64, &mut self.x);
            }
            a = self.accelerations.at(step, &self.x, &self.v);
            for i in 0..x0.len() {
                self.dx[i] += self.v[i] * w;
                self.dv[i] += a[i] * w;
            }
        }
        let h = dt / 6.0;
        for i in 0..state.positions.len() {
            state.positions[i] += self.dx[i] * h;
            state.velocities[i] += self.dv[i] * h;
        }
        Advanced::default()
    }
    fn layout(&self) -> &ForceLayout {
        self.accelerations.layout()
    }
}
