//! Time integrators, one file (or folder) each behind the [`TimeStepper`]
//! trait. Each advances positions and velocities from t0 to t1 under the
//! model's forces; pinned and held vertices are kinematic (their velocities
//! over the step are set before, their positions after, by the solver). An
//! integrator may resolve the cloth–object contacts as it goes, through the
//! step's [`ContactQuery`]; if it does not, the solver runs the response
//! afterwards on the end-of-step state.
//!
//! Adding one: a file with a type that implements [`TimeStepper`] and a
//! `pub(super) const REGISTRATION: Registration`, its `mod` line, and its
//! line in [`REGISTRY`].

mod backward_euler;
mod explicit_euler;
mod position_verlet;
mod rk4;
mod symplectic_euler;

use crate::collide::{ContactQuery, ContactStats, Touch};
use crate::forces::{ForceLayout, Forces, Inputs};
use crate::guard::Checked;
use crate::model::Model;
use crate::solver::SolverSettings;
use crate::state::State;
use glam::Vec3;
use std::time::Duration;

/// Every integrator, in the order messages list them.
const REGISTRY: &[&Registration] = &[
    &explicit_euler::REGISTRATION,
    &symplectic_euler::REGISTRATION,
    &position_verlet::REGISTRATION,
    &rk4::REGISTRATION,
    &backward_euler::REGISTRATION,
];

/// What an integrator tells the registry about itself.
pub(crate) struct Registration {
    /// The name scenes and messages use.
    name: &'static str,
    /// Other names accepted when parsing.
    aliases: &'static [&'static str],
    /// It solves a linear system per step: reads [`ImplicitSettings`], reports [`SolveStats`].
    implicit: bool,
    /// Builds its stepper (and the layouts it derives) for a model.
    build: fn(&Model, &SolverSettings) -> Box<dyn TimeStepper>,
}

/// Which integration scheme advances the state: a handle to one registered
/// integrator. The built-in ones are the associated constants; any of them
/// can be looked up by name with [`Integrator::parse`].
#[derive(Clone, Copy)]
pub struct Integrator(&'static Registration);

impl Integrator {
    /// Forward Euler: x += v·dt, v += a(x, v)·dt. First order; adds energy
    /// every step, so an undamped system grows. Mostly for comparison.
    pub const EXPLICIT_EULER: Integrator = Integrator(&explicit_euler::REGISTRATION);
    /// Semi-implicit Euler: v += a(x, v)·dt, then x += v·dt. First order,
    /// symplectic: the energy of an undamped system stays bounded. The
    /// default, and what the peer benchmarks use.
    pub const SYMPLECTIC_EULER: Integrator = Integrator(&symplectic_euler::REGISTRATION);
    /// Position (drift–kick–drift) Verlet: x½ = x + v·dt/2, v += a(x½, v)·dt,
    /// x = x½ + v·dt/2. Second order, symplectic for conservative forces.
    pub const POSITION_VERLET: Integrator = Integrator(&position_verlet::REGISTRATION);
    /// Classical fourth-order Runge–Kutta: four force evaluations per step.
    pub const RK4: Integrator = Integrator(&rk4::REGISTRATION);
    /// Backward Euler, linearised once per step and solved by conjugate
    /// gradients ([`ImplicitSettings`]), with cloth resting on colliders held
    /// by the solve. First order; no spring stiffness makes its step grow
    /// (the aerodynamic force is explicit): steps of a frame at real fabric
    /// stiffness, at the price of numerical damping that grows with the step.
    pub const BACKWARD_EULER: Integrator = Integrator(&backward_euler::REGISTRATION);

    /// Every registered integrator.
    pub fn all() -> impl Iterator<Item = Integrator> {
        REGISTRY.iter().map(|r| Integrator(r))
    }

    /// The integrator called `s` (its name or an alias).
    pub fn parse(s: &str) -> Option<Integrator> {
        Integrator::all().find(|i| i.0.name == s || i.0.aliases.contains(&s))
    }

    /// The names [`Self::parse`] accepts first, comma-separated, for messages.
    pub fn names() -> String {
        Integrator::all().map(|i| i.name()).collect::<Vec<_>>().join(", ")
    }

    pub fn name(self) -> &'static str {
        self.0.name
    }

    pub(crate) fn build(self, model: &Model, settings: &SolverSettings) -> Box<dyn TimeStepper> {
        (self.0.build)(model, settings)
    }

    /// True when the integrator solves a linear system per step (and so
    /// reads [`ImplicitSettings`] and reports [`SolveStats`]).
    pub fn is_implicit(self) -> bool {
        self.0.implicit
    }
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::SYMPLECTIC_EULER
    }
}

impl PartialEq for Integrator {
    fn eq(&self, other: &Self) -> bool {
        // Names are unique in the registry; a constant's address need not be.
        self.0.name == other.0.name
    }
}

impl Eq for Integrator {}

impl std::fmt::Debug for Integrator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0.name)
    }
}

/// One integrator's stepping, with the scratch and layouts it owns.
pub(crate) trait TimeStepper: Send + Sync + std::fmt::Debug + BoxedClone {
    /// Advances the positions and velocities of `state` over `step` (not
    /// its time or step counter, which the solver owns); `start` receives
    /// the start-of-step positions.
    fn advance(&mut self, step: &Step, state: &mut State, start: &mut Vec<Vec3>) -> Advanced;
    /// Its force layout, which the guard's stretch test reads.
    fn layout(&self) -> &ForceLayout;
}

/// A copy of a stepper, scratch included (for [`Clone`] of the solver);
/// every `Clone` stepper has it.
pub(crate) trait BoxedClone {
    fn boxed_clone(&self) -> Box<dyn TimeStepper>;
}

impl<T: TimeStepper + Clone + 'static> BoxedClone for T {
    fn boxed_clone(&self) -> Box<dyn TimeStepper> {
        Box::new(self.clone())
    }
}

impl Clone for Box<dyn TimeStepper> {
    fn clone(&self) -> Self {
        self.boxed_clone()
    }
}

/// What a stepper reads about the step it takes.
pub(crate) struct Step<'a> {
    pub model: &'a Model,
    /// The model's inverse masses [1/kg], 0 for the vertices the control holds.
    pub inv_mass: &'a [f32],
    /// Start time [s].
    pub t0: f64,
    /// Step length [s].
    pub dt: f32,
    /// The cloth–object collisions of the step, `None` when none is in force.
    pub contacts: Option<&'a ContactQuery<'a>>,
    /// Per vertex, the collider surface a cloth triangle of it rests on
    /// (guaranteed contact, for an implicit step), `None` when not computed.
    pub resting: Option<&'a [Option<Touch>]>,
    /// Given when the guard is due to check the springs of the start-of-step
    /// positions: the stretch limit, for a stepper that checks them on the way.
    pub max_stretch: Option<f32>,
}

/// What a stepper did besides advancing.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Advanced {
    /// The contacts it resolved on the way; `None` leaves the response to the solver.
    pub contacts: Option<ContactStats>,
    /// The guard's checks it made on the way; `None` leaves them all to the guard.
    pub checked: Option<Checked>,
    /// How its linear solve went, for an implicit integrator.
    pub solve: Option<SolveStats>,
    /// Wall time of its step (forces, assembly and solve), for the profile.
    pub solve_time: Duration,
}

/// How an implicit integrator solves the linear system of each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplicitSettings {
    /// Conjugate gradients stop when the residual's norm is at most this
    /// fraction of the larger of the right-hand side's norm and the weight's
    /// impulse over the step (so that a cloth at rest, whose right-hand side
    /// is near 0, does not chase rounding). Dimensionless; default 1e-3.
    pub tolerance: f32,
    /// At most this many iterations per step; a step that stops here above
    /// the tolerance is counted in [`SolveStats::unconverged`]. Default 1000:
    /// far above the tens a stiff 128 × 128 cloth takes at frame-sized steps
    /// (BENCHMARKS.md), short of a step that seems to hang.
    pub max_iterations: u32,
}

impl ImplicitSettings {
    /// The settings a solver accepts: a tolerance in (0, 1) and at least one iteration.
    pub fn check(&self) -> Result<(), String> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(format!("implicit tolerance must be between 0 and 1 (exclusive), got {}", self.tolerance));
        }
        if self.max_iterations == 0 {
            return Err("implicit max_iterations must be at least 1, got 0".into());
        }
        Ok(())
    }
}

impl Default for ImplicitSettings {
    fn default() -> Self {
        ImplicitSettings { tolerance: 1e-3, max_iterations: 1000 }
    }
}

/// How the linear solves of implicit steps went (all zero for explicit integrators).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolveStats {
    /// Steps solved.
    pub steps: u32,
    /// Conjugate gradient iterations over those steps.
    pub iterations: u64,
    /// Most iterations of one step.
    pub max_iterations: u32,
    /// Largest relative residual at the end of a step's solve (see [`ImplicitSettings::tolerance`]).
    pub max_residual: f32,
    /// Steps whose solve stopped at the iteration cap above the tolerance.
    pub unconverged: u32,
    /// Most vertices of a step held on a collider's surface by the solve
    /// (resting contacts, as constraints of the linear system).
    pub contacts: u32,
}

impl SolveStats {
    /// Combines the solves of later steps into these.
    pub fn merge(&mut self, later: &SolveStats) {
        // Saturating: a resumed run's sums come from a file.
        self.steps = self.steps.saturating_add(later.steps);
        self.iterations = self.iterations.saturating_add(later.iterations);
        self.max_iterations = self.max_iterations.max(later.max_iterations);
        self.max_residual = self.max_residual.max(later.max_residual);
        self.unconverged = self.unconverged.saturating_add(later.unconverged);
        self.contacts = self.contacts.max(later.contacts);
    }
    /// Mean iterations per step (0 without steps).
    pub fn mean_iterations(&self) -> f64 {
        if self.steps == 0 { 0.0 } else { self.iterations as f64 / self.steps as f64 }
    }
}

/// The force evaluator of an explicit integrator and the accelerations it
/// last computed.
#[derive(Debug, Clone)]
pub(crate) struct Accelerations {
    forces: Forces,
    a: Vec<Vec3>,
}

impl Accelerations {
    pub fn new(model: &Model) -> Self {
        Accelerations { forces: Forces::new(model), a: vec![Vec3::ZERO; model.vertex_count()] }
    }

    /// a = F/m at `x`, `v` (0 for kinematic vertices) [m/s²].
    pub fn at(&mut self, step: &Step, x: &[Vec3], v: &[Vec3]) -> &[Vec3] {
        let at = Inputs { x, v, inv_mass: step.inv_mass, stretch2: None };
        self.forces.compute(step.model, at, &mut self.a);
        for (f, &w) in self.a.iter_mut().zip(step.inv_mass) {
            *f *= w;
        }
        &self.a
    }

    pub fn layout(&self) -> &ForceLayout {
        self.forces.layout()
    }
}
