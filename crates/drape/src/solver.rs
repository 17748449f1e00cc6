//! The [`Solver`]: one step is integrate → cloth–object response →
//! marble (cloth–cloth) response → blow-up guard. The solver holds only
//! scratch buffers; everything persistent is in the [`Model`] and [`State`].

use crate::collide::{self, ContactStats};
use crate::error::{BLOWUP_HINT, StepError};
use crate::integrate::{self, Integrator, IntegratorScratch};
use crate::error::ThreadsError;
use crate::model::Model;
use crate::parallel::Pool;
use crate::profile::{Laps, Profile};
use crate::self_collision::{self, MarbleStats};
use crate::state::State;
use glam::Vec3;

/// Steps between two checks of the stretch limit.
const STRETCH_CHECK_INTERVAL: u64 = 8;

/// How the solver steps. Physical parameters live in the [`Model`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// Default [`Integrator::SymplecticEuler`].
    pub integrator: Integrator,
    /// Blow-up guard: a spring longer than this multiple of its rest length
    /// stops the simulation. Dimensionless; default 10 — no cloth stretches
    /// that far, while a diverging explicit step passes it within a few steps.
    pub max_stretch: f32,
    /// Passes of the cloth–object response, so a vertex pushed out of one
    /// collider into another is resolved too. Default 4.
    pub collision_passes: u32,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings { integrator: Integrator::SymplecticEuler, max_stretch: 10.0, collision_passes: 4 }
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepReport {
    pub contacts: ContactStats,
    pub marbles: MarbleStats,
}

impl StepReport {
    /// Combines the reports of the substeps of a frame (maxima and last values).
    pub fn merge(&mut self, later: &StepReport) {
        self.contacts.merge(&later.contacts);
        self.marbles.merge(&later.marbles);
    }
}

/// Steps a [`State`] of a [`Model`]. Holds scratch buffers only.
#[derive(Debug, Clone)]
pub struct Solver {
    settings: SolverSettings,
    integrator: IntegratorScratch,
    /// Positions at the start of the current step.
    start: Vec<Vec3>,
    marbles: self_collision::Workspace,
    pool: Pool,
    /// Phase times, when profiling is on.
    profile: Option<Profile>,
}

impl Solver {
    pub fn new(model: &Model, settings: SolverSettings) -> Solver {
        let n = model.vertex_count();
        Solver {
            settings,
            integrator: IntegratorScratch::new(n, settings.integrator),
            start: vec![Vec3::ZERO; n],
            marbles: self_collision::Workspace::default(),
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

    /// [`crate::profile::parts`] on this solver's worker threads, as its steps run.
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

    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// Advances `state` by `dt` seconds.
    pub fn step(&mut self, model: &Model, state: &mut State, dt: f32) -> Result<StepReport, StepError> {
        let pool = self.pool.clone();
        pool.run(|| self.step_on_worker(model, state, dt))
    }

    /// Advances by one frame of `frame_dt` seconds in `substeps` equal steps.
    pub fn frame(&mut self, model: &Model, state: &mut State, frame_dt: f32, substeps: u32) -> Result<StepReport, StepError> {
        self.steps(model, state, frame_dt / substeps.max(1) as f32, substeps.max(1))
    }

    /// Takes `count` steps of `dt` seconds, all on one worker thread (see
    /// [`crate::parallel::Pool::run`]: much cheaper than `count` calls of
    /// [`Self::step`] for a small cloth), and checks the whole guard at the end.
    pub fn steps(&mut self, model: &Model, state: &mut State, dt: f32, count: u32) -> Result<StepReport, StepError> {
        let pool = self.pool.clone();
        pool.run(|| {
            let mut total = StepReport::default();
            for _ in 0..count {
                let r = self.step_on_worker(model, state, dt)?;
                total.merge(&r);
            }
            if count > 0 {
                self.guard(model, state, state.step - 1, true)?;
            }
            Ok(total)
        })
    }

    fn step_on_worker(&mut self, model: &Model, state: &mut State, dt: f32) -> Result<StepReport, StepError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::InvalidTimeStep(dt));
        }
        let t0 = state.time;
        let passes = self.settings.collision_passes;
        let profiling = self.profile.is_some();
        let mut profile = self.profile.take().unwrap_or_default();
        let mut laps = Laps::new(profiling);
        // Runaway stretch persists, so it is enough to look every few steps
        // (and at the end of every frame); non-finite values are looked for
        // after every step.
        let stretch_due = state.step.is_multiple_of(STRETCH_CHECK_INTERVAL);
        let adv = integrate::advance_timed(
            self.settings.integrator,
            model,
            state,
            dt,
            stretch_due.then_some(self.settings.max_stretch),
            &mut self.integrator,
            &mut self.start,
            passes,
            &mut laps,
            &mut profile,
        );
        let t1 = t0 + dt as f64;
        let mut report = StepReport { contacts: adv.contacts, ..StepReport::default() };
        if let Some(settings) = &model.self_collision {
            report.marbles = self_collision::respond(model, settings, &self.start, state, dt, &mut self.marbles);
            laps.lap(&mut profile.marbles);
            if report.marbles.moved > 0 && !model.colliders.is_empty() {
                // Backing up must not leave a vertex inside an object.
                let again = collide::respond(model, &self.start, state, t0, t1, passes);
                report.contacts.still_inside = again.still_inside;
                laps.lap(&mut profile.object_collisions);
            }
        }
        state.time = t1;
        let step = state.step;
        state.step += 1;
        let guarded = match adv.checked {
            Some(c) => self.guard_after_fused(model, state, c, report.marbles.moved > 0, step, t0),
            None => self.guard(model, state, step, stretch_due),
        };
        laps.lap(&mut profile.guard);
        if profiling {
            profile.steps += 1;
            self.profile = Some(profile);
        }
        guarded?;
        Ok(report)
    }

    /// The guard after a fused step, which checked every new value (and,
    /// when due, every spring of the start-of-step positions, at `t0`) on the
    /// way, nearly for free: what is left is to find the culprit when it
    /// found one, and to look again at values the marbles `moved` afterwards.
    fn guard_after_fused(&self, model: &Model, state: &State, c: integrate::Checked, moved: bool, step: u64, t0: f64) -> Result<(), StepError> {
        if c.overstretched_at_start {
            self.check_stretch(model, &self.start, step.saturating_sub(1), t0)?;
        }
        if c.non_finite || moved {
            self.check_finite(state, step)?;
        }
        Ok(())
    }

    /// The blow-up guard: every value finite, no spring past the stretch limit.
    fn guard(&self, model: &Model, state: &State, step: u64, stretch: bool) -> Result<(), StepError> {
        self.check_finite(state, step)?;
        if stretch { self.check_stretch(model, &state.positions, step, state.time) } else { Ok(()) }
    }

    fn check_finite(&self, state: &State, step: u64) -> Result<(), StepError> {
        if all_finite(&state.positions) && all_finite(&state.velocities) {
            return Ok(());
        }
        let fail = |vertex: usize, cause: String| StepError::BlowUp { step, time: state.time, vertex: vertex as u32, cause, hint: BLOWUP_HINT };
        for (i, (x, v)) in state.positions.iter().zip(&state.velocities).enumerate() {
            if !x.is_finite() {
                return Err(fail(i, format!("non-finite position {x}")));
            }
            if !v.is_finite() {
                return Err(fail(i, format!("non-finite velocity {v}")));
            }
        }
        Ok(())
    }

    /// No spring of `positions` (the state after `step`, at `time`) past the stretch limit.
    fn check_stretch(&self, model: &Model, positions: &[Vec3], step: u64, time: f64) -> Result<(), StepError> {
        // The quick test first; which spring, only when there is one.
        if !model.any_overstretched(positions, self.settings.max_stretch) {
            return Ok(());
        }
        let Some(s) = model.springs.first_overstretched(positions, self.settings.max_stretch) else { return Ok(()) };
        let sp = &model.springs;
        let ratio = (positions[sp.a[s] as usize] - positions[sp.b[s] as usize]).length() / sp.rest[s];
        Err(StepError::BlowUp {
            step,
            time,
            vertex: sp.a[s],
            cause: format!("a {} spring stretched to {ratio:.1}x its rest length (limit {}x)", sp.kind[s].name(), self.settings.max_stretch),
            hint: BLOWUP_HINT,
        })
    }
}

/// True when no component is NaN or infinite: a branch-free pass over the
/// raw floats, cheap enough for every step.
fn all_finite(values: &[Vec3]) -> bool {
    finite_floats(bytemuck::cast_slice(values))
}

crate::simd::multiversion! {
    fn finite_floats(flat: &[f32]) -> bool => finite_floats_body
}

#[inline(always)]
fn finite_floats_body(_: impl crate::simd::Isa, flat: &[f32]) -> bool {
    flat.chunks(1024).all(|c| c.iter().fold(true, |ok, x| ok & x.is_finite()))
}
