//! [`ModelSimulation`]: a [`Simulation`] over a `drape::Model` with its solver.

use super::simulation::{Controls, FrameStats, Grab, Simulation};
use crate::error::RenderError;
use crate::scene::{Camera, SceneView};
use drape::self_collision::MarbleSettings;
use drape::{Clock, Control, MarbleControl, Model, Solver, SolverSettings, State};

/// A grabbed vertex moves at most this many mean edge lengths per step
/// towards the mouse, so a fast pull cannot stretch a spring past the solver's
/// blow-up guard in one step.
const GRAB_EDGES_PER_STEP: f32 = 0.2;

pub struct ModelSimulation {
    model: Model,
    settings: SolverSettings,
    solver: Solver,
    state: State,
    clock: Clock,
    /// Marble settings for the toggle: the model's, or the defaults.
    marbles: MarbleSettings,
    controls: Controls,
    /// The run-time inputs the toggles and the grab set; the model stays as built.
    control: Control,
    grab: Option<Grab>,
    max_grab_step: f32,
}

impl std::fmt::Debug for ModelSimulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ModelSimulation").field("time", &self.state.time).field("controls", &self.controls).finish()
    }
}

impl ModelSimulation {
    /// Steps `model` with `settings`, a frame of `clock` at a time.
    pub fn new(model: Model, settings: SolverSettings, clock: Clock) -> Result<ModelSimulation, RenderError> {
        let frame_dt = clock.frame_dt();
        if !(frame_dt.is_finite() && frame_dt > 0.0) {
            return Err(RenderError::Scene(format!("frame duration must be a positive number of seconds, got {frame_dt}")));
        }
        let marbles = match model.self_collision() {
            Some(s) => s.clone(),
            None => MarbleSettings::default().validated(&model).map_err(|e| RenderError::Scene(e.to_string()))?,
        };
        let controls = Controls { self_collision: model.self_collision().is_some(), response: None };
        let max_grab_step = model.mean_edge_length().max(1e-4) * GRAB_EDGES_PER_STEP;
        Ok(ModelSimulation {
            solver: Solver::new(&model, settings),
            state: State::new(&model),
            settings,
            clock,
            marbles,
            controls,
            control: Control::NONE,
            grab: None,
            max_grab_step,
            model,
        })
    }

    pub fn model(&self) -> &Model {
        &self.model
    }
    pub fn state(&self) -> &State {
        &self.state
    }
    /// The run-time inputs the next step gets.
    pub fn control(&self) -> &Control {
        &self.control
    }

    /// Where the grabbed vertex is at the end of the next step: one step
    /// towards the mouse. It is kinematic while held (the control holds it).
    fn pull(&mut self) {
        self.control.held.clear();
        let Some(g) = self.grab else { return };
        let x = self.state.positions[g.vertex as usize];
        let step = (g.target - x).clamp_length_max(self.max_grab_step);
        self.control.held.push((g.vertex, x + step));
    }
}

impl Simulation for ModelSimulation {
    fn scene(&self) -> SceneView<'_> {
        SceneView::of_model(&self.model, &self.state.positions, self.state.time, Camera::look_at(glam::Vec3::Z, glam::Vec3::ZERO, 35.0))
    }

    fn advance(&mut self) -> Result<FrameStats, String> {
        let dt = self.clock.step_dt();
        let mut stats = FrameStats::default();
        for _ in 0..self.clock.substeps() {
            self.pull();
            let r = self.solver.step(&self.model, &mut self.state, &self.control, dt).map_err(|e| e.to_string())?;
            stats.steps += 1;
            stats.contacts = r.contacts.contacts;
            stats.marble_overlaps = stats.marble_overlaps.max(r.marbles.overlapping_pairs);
        }
        if let Some(g) = self.grab {
            self.state.velocities[g.vertex as usize] = glam::Vec3::ZERO;
        }
        stats.time = self.state.time;
        Ok(stats)
    }

    fn reset(&mut self) {
        self.state = State::new(&self.model);
        self.solver = Solver::new(&self.model, self.settings);
        if let Some(g) = self.grab {
            self.state.velocities[g.vertex as usize] = glam::Vec3::ZERO;
        }
    }

    fn set_grab(&mut self, grab: Option<Grab>) {
        // The released vertex is free again, at rest.
        if let Some(old) = self.grab.take() {
            self.state.velocities[old.vertex as usize] = glam::Vec3::ZERO;
        }
        self.control.held.clear();
        self.grab = grab.filter(|g| self.can_grab(g.vertex));
    }

    fn can_grab(&self, v: u32) -> bool {
        (v as usize) < self.model.vertex_count() && !self.model.is_pinned(v as usize) || self.grab.is_some_and(|g| g.vertex == v)
    }

    fn controls(&self) -> Controls {
        self.controls
    }

    fn set_controls(&mut self, c: Controls) -> Result<(), String> {
        if let Some(r) = c.response {
            r.validated("response").map_err(|e| e.to_string())?;
        }
        self.control.marbles = if c.self_collision { MarbleControl::On(self.marbles.clone()) } else { MarbleControl::Off };
        self.control.response = c.response;
        self.controls = c;
        Ok(())
    }
}
