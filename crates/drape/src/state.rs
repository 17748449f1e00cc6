//! The [`State`]: what changes from step to step.

use crate::model::Model;
use crate::topology::SpringKind;
use glam::Vec3;

/// Positions, velocities and time of every vertex of a [`Model`].
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Positions [m].
    pub positions: Vec<Vec3>,
    /// Velocities [m/s].
    pub velocities: Vec<Vec3>,
    /// Simulated time [s]. Kept in f64 so long runs do not lose steps to rounding.
    pub time: f64,
    /// Number of steps taken so far.
    pub step: u64,
}

impl State {
    /// The model's rest shape with its initial velocities (zero for pinned vertices), at t = 0.
    pub fn new(model: &Model) -> State {
        let mut velocities = model.initial_velocities.clone();
        for g in &model.pins {
            for &v in &g.vertices {
                velocities[v as usize] = Vec3::ZERO;
            }
        }
        let mut positions = model.rest_positions.clone();
        model.place_pins(0.0, &mut positions);
        State { positions, velocities, time: 0.0, step: 0 }
    }

    /// Kinetic energy ½ Σ m v² [J].
    pub fn kinetic_energy(&self, model: &Model) -> f64 {
        self.velocities.iter().zip(&model.mass).map(|(v, &m)| 0.5 * m as f64 * v.length_squared() as f64).sum()
    }

    /// Gravitational potential energy −Σ m g·x [J] (zero at the origin).
    pub fn gravity_energy(&self, model: &Model) -> f64 {
        let g = model.forces.gravity;
        self.positions.iter().zip(&model.mass).map(|(x, &m)| -(m as f64) * g.dot(*x) as f64).sum()
    }

    /// Elastic energy ½ Σ k (l − l₀)² of all springs [J].
    pub fn spring_energy(&self, model: &Model) -> f64 {
        let s = &model.springs;
        (0..s.len())
            .map(|i| {
                let l = (self.positions[s.a[i] as usize] - self.positions[s.b[i] as usize]).length();
                0.5 * s.stiffness[i] as f64 * ((l - s.rest[i]) as f64).powi(2)
            })
            .sum()
    }

    /// Kinetic + gravitational + elastic energy [J].
    pub fn total_energy(&self, model: &Model) -> f64 {
        self.kinetic_energy(model) + self.gravity_energy(model) + self.spring_energy(model)
    }

    /// Largest structural strain l/l₀ − 1 (0 when no structural spring is stretched).
    pub fn max_strain(&self, model: &Model) -> f32 {
        let s = &model.springs;
        (0..s.len())
            .filter(|&i| s.kind[i] == SpringKind::Structural)
            .map(|i| (self.positions[s.a[i] as usize] - self.positions[s.b[i] as usize]).length() / s.rest[i] - 1.0)
            .fold(0.0f32, f32::max)
    }
}
