//! Time integrators. Each advances positions and velocities from t to t + dt
//! under the model's forces, with pinned vertices following their groups.
//! Collisions are not their business: the solver applies them afterwards,
//! given the start-of-step positions.

mod explicit_euler;
mod position_verlet;
mod rk4;
mod symplectic_euler;

use crate::collide::{self, ContactStats, StepContacts};
use crate::forces::{self, ForceScratch};
use crate::model::Model;
use crate::profile::{Laps, Profile};
use crate::state::State;
use glam::Vec3;

/// Which integration scheme advances the state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Forward Euler: x += v·dt, v += a(x, v)·dt. First order; adds energy
    /// every step, so an undamped system grows. Mostly for comparison.
    ExplicitEuler,
    /// Semi-implicit Euler: v += a(x, v)·dt, then x += v·dt. First order,
    /// symplectic: the energy of an undamped system stays bounded. The default,
    /// and what the peer benchmarks use.
    #[default]
    SymplecticEuler,
    /// Position (drift–kick–drift) Verlet: x½ = x + v·dt/2, v += a(x½, v)·dt,
    /// x = x½ + v·dt/2. Second order, symplectic for conservative forces.
    PositionVerlet,
    /// Classical fourth-order Runge–Kutta: four force evaluations per step.
    Rk4,
}

impl Integrator {
    pub const NAMES: &'static str = "explicit-euler, symplectic-euler, verlet, rk4";
    pub fn parse(s: &str) -> Option<Integrator> {
        match s {
            "explicit-euler" | "euler" => Some(Integrator::ExplicitEuler),
            "symplectic-euler" | "semi-implicit-euler" => Some(Integrator::SymplecticEuler),
            "verlet" | "position-verlet" => Some(Integrator::PositionVerlet),
            "rk4" => Some(Integrator::Rk4),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Integrator::ExplicitEuler => "explicit-euler",
            Integrator::SymplecticEuler => "symplectic-euler",
            Integrator::PositionVerlet => "verlet",
            Integrator::Rk4 => "rk4",
        }
    }
    /// Force evaluations per step.
    pub fn stages(self) -> usize {
        if self == Integrator::Rk4 { 4 } else { 1 }
    }
}

/// Buffers the integrators reuse between steps.
#[derive(Debug, Clone, Default)]
pub struct IntegratorScratch {
    pub(crate) force: Vec<Vec3>,
    pub(crate) forces: ForceScratch,
    pub(crate) x: Vec<Vec3>,
    pub(crate) v: Vec<Vec3>,
    pub(crate) dx: Vec<Vec3>,
    pub(crate) dv: Vec<Vec3>,
    pub(crate) pins: Vec<(u32, Vec3)>,
    pub(crate) v_next: Vec<Vec3>,
}

impl IntegratorScratch {
    pub fn new(n: usize, integrator: Integrator) -> Self {
        let extra = if integrator == Integrator::Rk4 { n } else { 0 };
        IntegratorScratch {
            force: vec![Vec3::ZERO; n],
            forces: ForceScratch::default(),
            x: vec![Vec3::ZERO; extra],
            v: vec![Vec3::ZERO; extra],
            dx: vec![Vec3::ZERO; extra],
            dv: vec![Vec3::ZERO; extra],
            pins: Vec::new(),
            v_next: if integrator == Integrator::SymplecticEuler { vec![Vec3::ZERO; n] } else { Vec::new() },
        }
    }
}

/// What [`advance`] did besides advancing.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Advanced {
    pub contacts: ContactStats,
    /// The checks the fused symplectic Euler step made on the way, `None`
    /// for the other integrators (the solver's guard then checks everything).
    pub checked: Option<Checked>,
}

/// Checks made inside a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Checked {
    /// A new position or velocity (of a free vertex, before pins are set) is not finite.
    pub non_finite: bool,
    /// A spring of the start-of-step positions is longer than the stretch
    /// limit, or has a length that is not finite (looked for when a limit was given).
    pub overstretched_at_start: bool,
}

/// Advances `state` by `dt` (positions, velocities; not the time or step
/// counter, which the solver owns). Pinned vertices end at their group's
/// position at t + dt with the group's mean velocity over the step.
///
/// `start` receives the start-of-step positions. Then the cloth–object
/// response (`passes` sweeps) moves free vertices out of colliders; the
/// symplectic Euler step does that for each vertex as soon as it is advanced,
/// and checks finiteness on the way, and stretch against `max_stretch` when given.
#[allow(clippy::too_many_arguments)]
pub fn advance(integrator: Integrator, model: &Model, state: &mut State, dt: f32, max_stretch: Option<f32>, s: &mut IntegratorScratch, start: &mut Vec<Vec3>, passes: u32) -> Advanced {
    advance_timed(integrator, model, state, dt, max_stretch, s, start, passes, &mut Laps::new(false), &mut Profile::default())
}

/// [`advance`], adding the time of its phases to `profile` when `laps` runs.
#[allow(clippy::too_many_arguments)]
pub(crate) fn advance_timed(
    integrator: Integrator,
    model: &Model,
    state: &mut State,
    dt: f32,
    max_stretch: Option<f32>,
    s: &mut IntegratorScratch,
    start: &mut Vec<Vec3>,
    passes: u32,
    laps: &mut Laps,
    profile: &mut Profile,
) -> Advanced {
    let t0 = state.time;
    let t1 = t0 + dt as f64;
    // Pinned velocities over the step are known in advance; the dashpots of
    // springs touching pins see them at every stage.
    let mut targets = std::mem::take(&mut s.pins);
    pin_targets(model, t0, t1, &mut state.velocities, &mut targets);
    // The fused step returns its contact statistics; the others leave the response for later.
    let fused = match integrator {
        Integrator::SymplecticEuler => {
            let contacts = StepContacts::new(model, t0, t1, passes);
            laps.lap(&mut profile.setup);
            Some(symplectic_euler::step(model, state, dt, max_stretch, s, start, contacts.as_ref()))
        }
        other => {
            laps.lap(&mut profile.setup);
            start.copy_from_slice(&state.positions);
            match other {
                Integrator::ExplicitEuler => explicit_euler::step(model, state, dt, s),
                Integrator::PositionVerlet => position_verlet::step(model, state, dt, s),
                _ => rk4::step(model, state, dt, s),
            }
            None
        }
    };
    // Written back after integrating, so every integrator leaves pins exactly on target.
    let mut pins_finite = true;
    for &(v, p) in &targets {
        state.positions[v as usize] = p;
        pins_finite &= p.is_finite();
    }
    s.pins = targets;
    laps.lap(&mut profile.forces_and_integration);
    match fused {
        Some(t) => Advanced {
            contacts: t.contacts,
            checked: Some(Checked { non_finite: t.non_finite || !pins_finite, overstretched_at_start: t.overstretched }),
        },
        None => {
            let contacts = collide::respond(model, start, state, t0, t1, passes);
            laps.lap(&mut profile.object_collisions);
            Advanced { contacts, checked: None }
        }
    }
}

/// Pinned vertices' positions at `t1`; sets their velocities to the group's mean over `[t0, t1]`.
fn pin_targets(model: &Model, t0: f64, t1: f64, velocities: &mut [Vec3], out: &mut Vec<(u32, Vec3)>) {
    out.clear();
    for g in &model.pins {
        let (p0, p1) = (g.pose(t0), g.pose(t1));
        let inv_dt = (1.0 / (t1 - t0)) as f32;
        for &v in &g.vertices {
            let r = model.rest_positions[v as usize];
            let (a, b) = (g.target(r, p0), g.target(r, p1));
            velocities[v as usize] = (b - a) * inv_dt;
            out.push((v, b));
        }
    }
}

/// Acceleration a = F/m (0 for pinned vertices) into `s.force`.
pub(crate) fn accelerations(model: &Model, x: &[Vec3], v: &[Vec3], s: &mut IntegratorScratch) {
    forces::compute(model, x, v, &mut s.forces, &mut s.force);
    for (f, &w) in s.force.iter_mut().zip(&model.inv_mass) {
        *f *= w;
    }
}
