//! From the scene file's structures to the core library's descriptions.
//! Checks what the core cannot (which of several alternatives was given,
//! names of integrators and corners); ranges of physical values are the
//! core's business, reported with the same field paths.

use super::SceneFiles;
use super::schema::*;
use crate::error::MeshError;
use drape::{ForceParams, Integrator, ModelBuilder, SolverSettings};
use glam::{Quat, Vec3};

/// Why a scene file could not be converted.
#[derive(Debug)]
pub enum Failure {
    /// A field (path as in the file) and what was expected.
    Field { path: String, message: String },
    /// The mesh file named at `path` is wrong.
    Mesh { path: String, error: MeshError },
}

pub(super) fn field(path: impl Into<String>, message: impl Into<String>) -> Failure {
    Failure::Field { path: path.into(), message: message.into() }
}

/// Timing of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Output frames per second [1/s]. Default 30.
    pub fps: f32,
    /// Solver steps per frame. Default 80 (a step of 1/2400 s at 30 fps).
    pub substeps: u32,
    /// Frames to simulate after the initial state. Default 90 (3 s at 30 fps).
    pub frames: u32,
}

impl Default for Timing {
    fn default() -> Self {
        Timing { fps: 30.0, substeps: 80, frames: 90 }
    }
}

impl Timing {
    /// Duration of a frame [s].
    pub fn frame_dt(&self) -> f32 {
        1.0 / self.fps
    }
    /// The frames of `1/fps` seconds in `substeps` steps, as the solver takes them.
    pub fn clock(&self) -> drape::Clock {
        drape::Clock::new(self.frame_dt(), self.substeps)
    }
}

/// How big a scene's model is, known before it is built.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SceneSize {
    pub vertices: u64,
    pub triangles: u64,
    /// Springs (exact for grids, an estimate of 3 per triangle for meshes).
    pub springs: u64,
    pub cloths: u64,
}

impl SceneSize {
    fn add(self, o: SceneSize) -> SceneSize {
        SceneSize {
            vertices: self.vertices.saturating_add(o.vertices),
            triangles: self.triangles.saturating_add(o.triangles),
            springs: self.springs.saturating_add(o.springs),
            cloths: self.cloths + o.cloths,
        }
    }
}

#[derive(Debug, Clone)]
pub struct Converted {
    pub builder: ModelBuilder,
    pub solver: SolverSettings,
    pub timing: Timing,
    pub size: SceneSize,
    /// What the mesh repair changed, one line each.
    pub warnings: Vec<String>,
}

pub(super) fn v3(v: Option<V3>, default: Vec3) -> Vec3 {
    v.map(Vec3::from).unwrap_or(default)
}

/// One degree [rad].
pub(super) const DEGREE: f32 = std::f32::consts::PI / 180.0;

/// A rotation written as a rotation vector in degrees (axis × angle); none is the identity.
pub(super) fn rotation_degrees(v: Option<V3>) -> Quat {
    Quat::from_scaled_axis(v3(v, Vec3::ZERO) * DEGREE)
}

pub fn convert(file: &SceneFile, files: &dyn SceneFiles) -> Result<Converted, Failure> {
    let (solver, timing) = simulation(&file.simulation)?;
    let mut builder = ModelBuilder::new().forces(forces(&file.forces));
    let (mut size, mut warnings) = (SceneSize::default(), Vec::new());
    for (i, c) in file.cloth.iter().enumerate() {
        let cloth = super::cloth::cloth(c, i, files)?;
        size = size.add(cloth.size);
        warnings.extend(cloth.warnings);
        builder = builder.cloth(cloth.spec);
    }
    for (i, c) in file.collider.iter().enumerate() {
        builder = builder.collider(super::collider::collider(c, i, files, &mut warnings)?);
    }
    builder = builder.self_collision(super::self_collision::settings(file.self_collision.as_ref())?);
    builder = builder.contact(super::contact::settings(file.contact.as_ref())?);
    Ok(Converted { builder, solver, timing, size, warnings })
}

/// The most conjugate gradient iterations per step a scene may ask for: far
/// beyond what a converging solve needs (tens, BENCHMARKS.md), short of a step that
/// seems to hang.
const MAX_ITERATIONS: u32 = 100_000;

fn simulation(s: &SimulationSection) -> Result<(SolverSettings, Timing), Failure> {
    let mut solver = SolverSettings::default();
    if let Some(name) = &s.integrator {
        solver.integrator = Integrator::parse(name)
            .ok_or_else(|| field("simulation.integrator", format!("expected one of {}, got `{name}`", Integrator::names())))?;
    }
    if let Some(x) = s.max_stretch {
        if x.is_nan() || x <= 1.0 {
            return Err(field("simulation.max_stretch", format!("expected a ratio greater than 1, got {x}")));
        }
        solver.max_stretch = x;
    }
    if let Some(n) = s.collision_passes {
        if n == 0 {
            return Err(field("simulation.collision_passes", "expected at least 1 pass, got 0"));
        }
        solver.collision_passes = n;
    }
    if let Some(x) = s.tolerance {
        if !(x > 0.0 && x < 1.0) {
            return Err(field("simulation.tolerance", format!("expected a relative residual between 0 and 1 (exclusive), such as 1e-3, got {x}")));
        }
        solver.implicit.tolerance = x;
    }
    if let Some(n) = s.max_iterations {
        if !(1..=MAX_ITERATIONS).contains(&n) {
            return Err(field("simulation.max_iterations", format!("expected 1 to {MAX_ITERATIONS} iterations per step, got {n}")));
        }
        solver.implicit.max_iterations = n;
    }
    let mut t = Timing::default();
    if let Some(fps) = s.fps {
        if fps.is_nan() || fps <= 0.0 {
            return Err(field("simulation.fps", format!("expected a positive number of frames per second, got {fps}")));
        }
        t.fps = fps;
    }
    if let Some(n) = s.substeps {
        if n == 0 {
            return Err(field("simulation.substeps", "expected at least 1 step per frame, got 0"));
        }
        t.substeps = n;
    }
    let dt = t.clock().step_dt();
    if !(dt.is_finite() && dt > 0.0) {
        let path = if s.substeps.is_some() { "simulation.substeps" } else { "simulation.fps" };
        return Err(field(path, format!("expected fps and substeps that give a positive, finite time step 1/(fps × substeps), got {dt} s")));
    }
    if let Some(n) = s.frames {
        if n == 0 {
            return Err(field("simulation.frames", "expected at least 1 frame, got 0"));
        }
        t.frames = n;
    }
    Ok((solver, t))
}

fn forces(f: &ForcesSection) -> ForceParams {
    let d = ForceParams::default();
    ForceParams {
        gravity: v3(f.gravity, d.gravity),
        drag: f.drag.unwrap_or(d.drag),
        wind: v3(f.wind, d.wind),
        aero_coefficient: f.aero.unwrap_or(d.aero_coefficient),
        air_density: f.air_density.unwrap_or(d.air_density),
    }
}
