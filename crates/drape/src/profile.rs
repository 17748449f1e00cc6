//! Where the time of a run's steps goes, phase by phase (opt-in:
//! [`crate::Solver::set_profiling`]), and the cost of each part of a step
//! measured on its own ([`parts`]), since the symplectic Euler step fuses
//! forces, integration and the cloth–object response into one pass.

use crate::model::Model;
use crate::state::State;
use crate::collide;
use crate::forces::{Forces, Inputs};
use glam::Vec3;
use std::time::{Duration, Instant};

/// Time spent per phase of the steps taken while profiling was on.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Profile {
    /// Steps profiled.
    pub steps: u64,
    /// Pin targets and collider poses for the step.
    pub setup: Duration,
    /// Spring, gravity, drag and wind forces and the integration; with
    /// symplectic Euler also the cloth–object response, fused into the same pass.
    pub forces_and_integration: Duration,
    /// The part of `forces_and_integration` an implicit integrator spends in
    /// its steps (forces, assembly, contacts and the linear solve).
    pub linear_solve: Duration,
    /// The cloth–object response, when it runs as a pass of its own (the
    /// integrators other than symplectic Euler, and after the marbles moved vertices).
    pub object_collisions: Duration,
    /// Cloth–cloth marbles: neighbour search and response.
    pub marbles: Duration,
    /// Guaranteed contact: proximity response and the fail-safe's rounds.
    pub guaranteed_contact: Duration,
    /// The blow-up guard's own passes (most checks ride along in the fused step).
    pub guard: Duration,
    /// The integrator resolved the cloth–object contacts in its own pass
    /// (so `forces_and_integration` includes them).
    pub fused_contacts: bool,
}

impl Profile {
    /// The sum of the phases.
    pub fn total(&self) -> Duration {
        self.setup + self.forces_and_integration + self.object_collisions + self.marbles + self.guaranteed_contact + self.guard
    }
}

/// Adds the time since the last lap to a phase.
pub(crate) struct Laps(Option<Instant>);

impl Laps {
    pub fn new(on: bool) -> Laps {
        Laps(on.then(Instant::now))
    }
    #[inline]
    pub fn lap(&mut self, phase: &mut Duration) {
        if let Some(t) = &mut self.0 {
            let now = Instant::now();
            *phase += now - *t;
            *t = now;
        }
    }
}

/// Median time of one evaluation of each part of a step, run apart.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Parts {
    /// All forces on every vertex (springs through the stencil or the gather).
    pub forces: Duration,
    /// v += a·dt, x += v·dt over all vertices, given the forces.
    pub integration: Duration,
    /// The cloth–object response of all vertices (one step's worth of passes).
    pub object_collisions: Duration,
}

/// Measures [`Parts`] on `state` (not changed): `reps` evaluations of each,
/// the median. Call it on a worker thread ([`crate::Solver::time_parts`]
/// does), or each parallel loop's hand-off to the workers is timed too.
pub fn parts(model: &Model, state: &State, dt: f32, collision_passes: u32, reps: usize) -> Parts {
    let n = state.positions.len();
    let mut evaluator = Forces::new(model);
    let mut force = vec![Vec3::ZERO; n];
    let at = Inputs { x: &state.positions, v: &state.velocities, inv_mass: &model.inv_mass, stretch2: None };
    let forces = median(reps, || evaluator.compute(model, at, &mut force));
    let mut free = state.clone();
    let integration = median(reps, || kick_drift(model, &force, dt, &mut free));
    // Each repetition starts from the state advanced without the response.
    let mut moved = state.clone();
    kick_drift(model, &force, dt, &mut moved);
    let mut work = moved.clone();
    let object_collisions = median(reps, || {
        work.positions.copy_from_slice(&moved.positions);
        work.velocities.copy_from_slice(&moved.velocities);
        collide::respond(model, &state.positions, &mut work, state.time, crate::Clock::advance(state.time, dt), collision_passes);
    });
    std::hint::black_box((&free, &work));
    Parts { forces, integration, object_collisions }
}

/// v += (f/m)·dt, x += v·dt for every vertex, given the forces.
fn kick_drift(model: &Model, force: &[Vec3], dt: f32, s: &mut State) {
    for (((x, v), f), w) in s.positions.iter_mut().zip(s.velocities.iter_mut()).zip(force).zip(&model.inv_mass) {
        *v += *f * *w * dt;
        *x += *v * dt;
    }
}

fn median(reps: usize, mut f: impl FnMut()) -> Duration {
    let mut t: Vec<Duration> = (0..reps.max(1))
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed()
        })
        .collect();
    t.sort();
    t[t.len() / 2]
}
