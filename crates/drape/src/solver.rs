//! The [`Solver`]: one step is a pipeline of stages — kinematic vertices
//! (pins, held vertices) → the integrator ([`crate::integrate`]) →
//! cloth–object response ([`crate::collide`], unless the integrator resolved
//! it on the way) → marbles ([`crate::self_collision`]) → the guard
//! ([`crate::guard`]). The solver owns time and the scratch of its stages;
//! everything persistent is in the [`Model`] and [`State`], the run-time
//! inputs in a [`Control`].

use crate::clock::Clock;
use crate::collide::{self, ContactQuery, ContactStats};
use crate::contact::{self, GuaranteeStats};
use crate::control::Control;
use crate::error::{StepError, ThreadsError};
use crate::guard::{Guard, StepDone};
use crate::integrate::{ImplicitSettings, Integrator, SolveStats, Step, TimeStepper};
use crate::model::Model;
use crate::parallel::Pool;
use crate::profile::{Laps, Profile};
use crate::self_collision::{self, MarbleStats};
use crate::state::State;
use glam::Vec3;

/// How the solver steps. Physical parameters live in the [`Model`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// Default [`Integrator::SYMPLECTIC_EULER`].
    pub integrator: Integrator,
    /// Blow-up guard: a spring longer than this multiple of its rest length
    /// stops the simulation. Dimensionless; default 10 — no cloth stretches
    /// that far, while a diverging explicit step passes it within a few steps.
    pub max_stretch: f32,
    /// Passes of the cloth–object response, so a vertex pushed out of one
    /// collider into another is resolved too. Default 4.
    pub collision_passes: u32,
    /// The linear solve of implicit integrators.
    pub implicit: ImplicitSettings,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings { integrator: Integrator::SYMPLECTIC_EULER, max_stretch: 10.0, collision_passes: 4, implicit: ImplicitSettings::default() }
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepReport {
    pub contacts: ContactStats,
    pub marbles: MarbleStats,
    /// Guaranteed contact, when the model asks for it.
    pub guaranteed: GuaranteeStats,
    /// The implicit integrators' linear solves.
    pub solve: SolveStats,
}

impl StepReport {
    /// Combines the reports of the substeps of a frame (maxima and last values).
    pub fn merge(&mut self, later: &StepReport) {
        self.contacts.merge(&later.contacts);
        self.marbles.merge(&later.marbles);
        self.guaranteed.merge(&later.guaranteed);
        self.solve.merge(&later.solve);
    }
}

/// Steps a [`State`] of a [`Model`]. Holds its stages' scratch only; a
/// clone shares its thread pool.
#[derive(Debug, Clone)]
pub struct Solver {
    settings: SolverSettings,
    stepper: Box<dyn TimeStepper>,
    guard: Guard,
    /// Positions at the start of the current step.
    start: Vec<Vec3>,
    /// Kinematic vertices and their positions at the end of the step.
    kinematic: Vec<(u32, Vec3)>,
    /// The model's inverse masses with the held vertices' set to 0, when the control holds some.
    held_inv_mass: Vec<f32>,
    marbles: self_collision::Workspace,
    guaranteed: contact::Workspace,
    pool: Pool,
    /// Phase times, when profiling is on.
    profile: Option<Profile>,
}

impl Solver {
    pub fn new(model: &Model, settings: SolverSettings) -> Solver {
        let n = model.vertex_count();
        Solver {
            settings,
            stepper: settings.integrator.build(model, &settings),
            guard: Guard { max_stretch: settings.max_stretch },
            start: vec![Vec3::ZERO; n],
            kinematic: Vec::new(),
            held_inv_mass: Vec::new(),
            marbles: self_collision::Workspace::default(),
            guaranteed: contact::Workspace::default(),
            pool: Pool::default(),
            profile: None,
        }
    }

    /// Starts (from zero) or stops timing the phases of every step.
    pub fn set_profiling(&mut self, on: bool) {
        self.profile = on.then(Profile::default);
    }

    /// The phase times of the steps since profiling was turned on.
    pub fn profile(&self) -> Option<&Profile> {
        self.profile.as_ref()
    }

    /// The parts of a step (forces, integration, the cloth–object response)
    /// timed apart on `state`, `reps` times each, the median, on this
    /// solver's worker threads as its steps run.
    pub fn time_parts(&self, model: &Model, state: &State, dt: f32, reps: usize) -> crate::profile::Parts {
        let passes = self.settings.collision_passes;
        self.pool.run(|| crate::profile::parts(model, state, dt, passes, reps))
    }

    /// Runs this solver's parallel loops on `threads` worker threads of its
    /// own instead of rayon's global pool (by default one per core). Results
    /// are the same bits for every thread count.
    pub fn with_threads(mut self, threads: usize) -> Result<Solver, ThreadsError> {
        self.pool = Pool::with_threads(threads)?;
        Ok(self)
    }

    /// Threads this solver's parallel loops run on.
    pub fn threads(&self) -> usize {
        self.pool.run(crate::parallel::threads)
    }

    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// Advances `state` by `dt` seconds under `control` ([`Control::NONE`]:
    /// the model as built).
    pub fn step(&mut self, model: &Model, state: &mut State, control: &Control, dt: f32) -> Result<StepReport, StepError> {
        let pool = self.pool.clone();
        pool.run(|| {
            self.check(model, control)?;
            self.step_on_worker(model, state, control, dt)
        })
    }

    /// Advances by one frame of `clock`: its substeps, each of its step length.
    pub fn frame(&mut self, model: &Model, state: &mut State, control: &Control, clock: Clock) -> Result<StepReport, StepError> {
        self.steps(model, state, control, clock.step_dt(), clock.substeps())
    }

    /// Takes `count` steps of `dt` seconds, all on one worker thread while
    /// the others stand by (much cheaper than `count` calls of [`Self::step`]
    /// for a small cloth), and checks the whole guard at the end.
    pub fn steps(&mut self, model: &Model, state: &mut State, control: &Control, dt: f32, count: u32) -> Result<StepReport, StepError> {
        let pool = self.pool.clone();
        pool.run(|| {
            self.check(model, control)?;
            let mut total = StepReport::default();
            for _ in 0..count {
                let r = self.step_on_worker(model, state, control, dt)?;
                total.merge(&r);
            }
            if count > 0 {
                self.guard.full(self.stepper.layout(), model, state, state.step - 1)?;
            }
            Ok(total)
        })
    }

    /// The control fits the model, and the settings the integrator reads are in range.
    fn check(&self, model: &Model, control: &Control) -> Result<(), StepError> {
        control.check(model)?;
        if self.settings.integrator.is_implicit() {
            self.settings.implicit.check().map_err(StepError::InvalidSettings)?;
        }
        Ok(())
    }

    fn step_on_worker(&mut self, model: &Model, state: &mut State, control: &Control, dt: f32) -> Result<StepReport, StepError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::InvalidTimeStep(dt));
        }
        let (t0, t1) = (state.time, Clock::advance(state.time, dt));
        let passes = self.settings.collision_passes;
        let profiling = self.profile.is_some();
        let mut profile = self.profile.take().unwrap_or_default();
        let mut laps = Laps::new(profiling);
        let stretch_due = Guard::stretch_due(state.step);

        // Kinematic vertices: their velocities over the step are known in
        // advance (the dashpots of springs touching them see them).
        kinematic_targets(model, control, t0, t1, state, &mut self.kinematic);
        let inv_mass: &[f32] = if control.held.is_empty() {
            &model.inv_mass
        } else {
            self.held_inv_mass.clone_from(&model.inv_mass);
            for &(v, _) in &control.held {
                self.held_inv_mass[v as usize] = 0.0;
            }
            &self.held_inv_mass
        };
        let contacts = ContactQuery::new(model, control, t0, t1, passes);
        laps.lap(&mut profile.setup);

        // An implicit step holds the triangles resting on colliders (guaranteed contact) in its solve.
        let resting = match (model.contact(), &contacts) {
            (Some(settings), Some(q)) if self.settings.integrator.is_implicit() => Some(self.guaranteed.resting(model, settings, q, inv_mass, state, dt)),
            _ => None,
        };
        if resting.is_some() {
            laps.lap(&mut profile.guaranteed_contact);
        }
        let step = Step { model, inv_mass, t0, dt, contacts: contacts.as_ref(), resting, max_stretch: stretch_due.then_some(self.settings.max_stretch) };
        let mut advanced = self.stepper.advance(&step, state, &mut self.start);
        // Written back after integrating, so every integrator leaves them exactly on target.
        let mut kinematic_finite = true;
        for &(v, p) in &self.kinematic {
            state.positions[v as usize] = p;
            kinematic_finite &= p.is_finite();
        }
        if let Some(c) = &mut advanced.checked {
            c.non_finite |= !kinematic_finite;
        }
        laps.lap(&mut profile.forces_and_integration);
        profile.fused_contacts = advanced.contacts.is_some();

        profile.linear_solve += advanced.solve_time;
        let mut report = StepReport { solve: advanced.solve.unwrap_or_default(), ..StepReport::default() };
        if let Some(q) = &contacts {
            report.contacts = match advanced.contacts {
                Some(c) => c,
                None => {
                    let c = collide::respond_with(q, inv_mass, &self.start, state);
                    laps.lap(&mut profile.object_collisions);
                    c
                }
            };
        }
        if let Some(settings) = control.marbles(model) {
            report.marbles = self_collision::respond(model, settings, inv_mass, &self.start, dt, state, &mut self.marbles);
            laps.lap(&mut profile.marbles);
            if let Some(q) = &contacts
                && report.marbles.moved > 0
            {
                // Backing up must not leave a vertex inside an object.
                let again = collide::respond_with(q, inv_mass, &self.start, state);
                report.contacts.still_inside = again.still_inside;
                laps.lap(&mut profile.object_collisions);
            }
        }
        let mut moved = report.marbles.moved > 0;
        if let Some(settings) = model.contact() {
            report.guaranteed = contact::respond(model, settings, contacts.as_ref(), inv_mass, &self.start, dt, state, &mut self.guaranteed);
            let g = &report.guaranteed;
            moved |= g.pushed_pairs > 0 || g.pushed_triangles > 0 || g.limited > 0;
            laps.lap(&mut profile.guaranteed_contact);
        }
        state.time = t1;
        let step = state.step;
        state.step += 1;
        let done = StepDone { start: &self.start, checked: advanced.checked, moved, stretch_due, step, t0 };
        let guarded = self.guard.after_step(self.stepper.layout(), model, state, &done);
        laps.lap(&mut profile.guard);
        if profiling {
            profile.steps += 1;
            self.profile = Some(profile);
        }
        guarded?;
        Ok(report)
    }
}

/// The kinematic vertices' positions at `t1` into `out` — pinned ones where
/// their group is, held ones at the control's target — and their velocities
/// in `state` set to their mean over `[t0, t1]`.
fn kinematic_targets(model: &Model, control: &Control, t0: f64, t1: f64, state: &mut State, out: &mut Vec<(u32, Vec3)>) {
    out.clear();
    let inv_dt = (1.0 / (t1 - t0)) as f32;
    for g in &model.pins {
        let (p0, p1) = (g.pose(t0), g.pose(t1));
        for &v in &g.vertices {
            let r = model.rest_positions[v as usize];
            let (a, b) = (g.target(r, p0), g.target(r, p1));
            state.velocities[v as usize] = (b - a) * inv_dt;
            out.push((v, b));
        }
    }
    for &(v, target) in &control.held {
        state.velocities[v as usize] = (target - state.positions[v as usize]) * inv_dt;
        out.push((v, target));
    }
}
