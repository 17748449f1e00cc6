//! [`ModelSimulation`]: a [`Simulation`] over a `drape::Model` with its solver.

use super::simulation::{Controls, FrameStats, Grab, Simulation};
use crate::error::RenderError;
use crate::scene::{Camera, SceneView};
use drape::collide::{Collider, Response};
use drape::self_collision::MarbleSettings;
use drape::{Model, Solver, SolverSettings, State};

/// A grabbed vertex moves at most this many mean edge lengths per step
/// towards the mouse, so a fast pull cannot stretch a spring past the solver's
/// blow-up guard in one step.
const GRAB_EDGES_PER_STEP: f32 = 0.2;

pub struct ModelSimulation {
    model: Model,
    settings: SolverSettings,
    solver: Solver,
    state: State,
    frame_dt: f32,
    substeps: u32,
    /// The model's own colliders and marble settings, restored by the toggles.
    own_colliders: Vec<Collider>,
    marbles: MarbleSettings,
    controls: Controls,
    grab: Option<(Grab, f32)>,
    max_grab_step: f32,
}

impl std::fmt::Debug for ModelSimulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ModelSimulation").field("time", &self.state.time).field("controls", &self.controls).finish()
    }
}

impl ModelSimulation {
    /// Steps `model` with `settings`, `substeps` solver steps per frame of
    /// `frame_dt` seconds (e.g. 1/60 s and 40).
    pub fn new(model: Model, settings: SolverSettings, frame_dt: f32, substeps: u32) -> Result<ModelSimulation, RenderError> {
        if !(frame_dt.is_finite() && frame_dt > 0.0) {
            return Err(RenderError::Scene(format!("frame duration must be a positive number of seconds, got {frame_dt}")));
        }
        if substeps == 0 {
            return Err(RenderError::Scene("substeps per frame must be at least 1".into()));
        }
        let marbles = match &model.self_collision {
            Some(s) => s.clone(),
            None => MarbleSettings::default().validated(&model).map_err(|e| RenderError::Scene(e.to_string()))?,
        };
        let controls = Controls { self_collision: model.self_collision.is_some(), response: None };
        let max_grab_step = model.mean_edge_length().max(1e-4) * GRAB_EDGES_PER_STEP;
        Ok(ModelSimulation {
            solver: Solver::new(&model, settings),
            state: State::new(&model),
            own_colliders: model.colliders.clone(),
            settings,
            frame_dt,
            substeps,
            marbles,
            controls,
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

    /// Moves the grabbed vertex one step towards its target.
    fn pull(&mut self, dt: f32) {
        let Some((g, _)) = self.grab else { return };
        let v = g.vertex as usize;
        let x = self.state.positions[v];
        let d = g.target - x;
        let step = d.clamp_length_max(self.max_grab_step);
        // The vertex is kinematic while held (inverse mass 0): the integrator
        // carries it along this velocity and no force pushes it back.
        self.state.velocities[v] = step / dt;
    }
}

impl Simulation for ModelSimulation {
    fn scene(&self) -> SceneView<'_> {
        SceneView::of_model(&self.model, &self.state.positions, self.state.time, Camera::look_at(glam::Vec3::Z, glam::Vec3::ZERO, 35.0))
    }

    fn advance(&mut self) -> Result<FrameStats, String> {
        let dt = self.frame_dt / self.substeps as f32;
        let mut stats = FrameStats::default();
        for _ in 0..self.substeps {
            self.pull(dt);
            let r = self.solver.step(&self.model, &mut self.state, dt).map_err(|e| e.to_string())?;
            stats.steps += 1;
            stats.contacts = r.contacts.contacts;
            stats.marble_overlaps = stats.marble_overlaps.max(r.marbles.overlapping_pairs);
        }
        if let Some((g, _)) = self.grab {
            self.state.velocities[g.vertex as usize] = glam::Vec3::ZERO;
        }
        stats.time = self.state.time;
        Ok(stats)
    }

    fn reset(&mut self) {
        self.state = State::new(&self.model);
        self.solver = Solver::new(&self.model, self.settings);
        if let Some((g, _)) = self.grab {
            self.state.velocities[g.vertex as usize] = glam::Vec3::ZERO;
        }
    }

    fn set_grab(&mut self, grab: Option<Grab>) {
        // Give the previous vertex its mass back.
        if let Some((old, inv_mass)) = self.grab.take() {
            self.model.inv_mass[old.vertex as usize] = inv_mass;
            self.state.velocities[old.vertex as usize] = glam::Vec3::ZERO;
        }
        if let Some(g) = grab.filter(|g| self.can_grab(g.vertex)) {
            let v = g.vertex as usize;
            self.grab = Some((g, self.model.inv_mass[v]));
            self.model.inv_mass[v] = 0.0;
        }
    }

    fn can_grab(&self, v: u32) -> bool {
        (v as usize) < self.model.vertex_count() && !self.model.is_pinned(v as usize) || self.grab.is_some_and(|(g, _)| g.vertex == v)
    }

    fn controls(&self) -> Controls {
        self.controls
    }

    fn set_controls(&mut self, c: Controls) -> Result<(), String> {
        self.model.self_collision = c.self_collision.then(|| self.marbles.clone());
        self.model.colliders = match c.response {
            None => self.own_colliders.clone(),
            Some(r) => self
                .own_colliders
                .iter()
                .enumerate()
                .map(|(i, col)| with_response(col, r, i))
                .collect::<Result<_, _>>()?,
        };
        self.controls = c;
        Ok(())
    }
}

fn with_response(c: &Collider, r: Response, i: usize) -> Result<Collider, String> {
    Collider::new(c.name(), c.shape().clone(), c.motion().clone(), r, c.thickness(), &format!("collider[{i}]")).map_err(|e| e.to_string())
}
