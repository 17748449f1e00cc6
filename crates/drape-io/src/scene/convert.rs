//! From the scene file's structures to the core library's descriptions.
//! Checks what the core cannot (which of several alternatives was given,
//! names of integrators and corners); ranges of physical values are the
//! core's business, reported with the same field paths.

use super::SceneFiles;
use super::schema::*;
use crate::error::MeshError;
use crate::mesh::parse_obj;
use drape::{
    ClothSpec, Corner, Damping, ForceParams, GridSpec, Integrator, Keyframe, MassSpec, ModelBuilder, PinMotion, PinSelector,
    PinSpec, SolverSettings, Stiffness, StiffnessSet,
};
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
    /// Duration of a solver step [s].
    pub fn dt(&self) -> f32 {
        self.frame_dt() / self.substeps as f32
    }
}

pub struct Converted {
    pub builder: ModelBuilder,
    pub solver: SolverSettings,
    pub timing: Timing,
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
    for (i, c) in file.cloth.iter().enumerate() {
        builder = builder.cloth(cloth(c, i, files)?);
    }
    for (i, c) in file.collider.iter().enumerate() {
        builder = builder.collider(super::collider::collider(c, i, files)?);
    }
    builder = builder.self_collision(super::self_collision::settings(file.self_collision.as_ref())?);
    Ok(Converted { builder, solver, timing })
}

fn simulation(s: &SimulationSection) -> Result<(SolverSettings, Timing), Failure> {
    let mut solver = SolverSettings::default();
    if let Some(name) = &s.integrator {
        solver.integrator = Integrator::parse(name)
            .ok_or_else(|| field("simulation.integrator", format!("expected one of {}, got `{name}`", Integrator::NAMES)))?;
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

fn grid(g: &GridSection) -> GridSpec {
    let d = GridSpec::new(g.width, g.height, g.nx, g.ny);
    let (u, v) = (v3(g.u, d.u), v3(g.v, d.v));
    // Default placement: centred on the world origin, as the core's axes make it.
    let origin = match (u.try_normalize(), (v - u.normalize_or_zero() * u.normalize_or_zero().dot(v)).try_normalize()) {
        (Some(un), Some(vn)) => -0.5 * g.width * un - 0.5 * g.height * vn,
        _ => Vec3::ZERO,
    };
    GridSpec { origin: v3(g.origin, origin), u, v, ..d }
}

fn cloth(c: &ClothSection, i: usize, files: &dyn SceneFiles) -> Result<ClothSpec, Failure> {
    let p = format!("cloth[{i}]");
    let mut spec = match (&c.grid, &c.mesh) {
        (Some(g), None) => ClothSpec::grid(grid(g)),
        (None, Some(m)) => {
            let (label, text) = files
                .read(m)
                .map_err(|e| field(format!("{p}.mesh"), format!("cannot read the mesh file `{m}`: {e}")))?;
            let mesh = parse_obj(&label, &text).map_err(|error| Failure::Mesh { path: format!("{p}.mesh"), error })?;
            ClothSpec::mesh(mesh.positions, mesh.triangles)
        }
        (Some(_), Some(_)) => return Err(field(format!("{p}.mesh"), "expected either `grid` or `mesh`, not both")),
        (None, None) => return Err(field(p, "expected a `grid = {...}` or a `mesh = \"file.obj\"` for the cloth's rest shape")),
    };
    spec.name = c.name.clone().unwrap_or_else(|| if i == 0 { "cloth".into() } else { format!("cloth{i}") });
    spec.mass = match (c.mass, c.density) {
        (Some(_), Some(_)) => return Err(field(format!("{p}.density"), "expected either `mass` (kg) or `density` (kg/m²), not both")),
        (Some(kg), None) => MassSpec::Total(kg),
        (None, Some(d)) => MassSpec::AreaDensity(d),
        (None, None) => MassSpec::default(),
    };
    if let Some(s) = &c.stiffness {
        let d = StiffnessSet::default();
        let value = |x: Option<f32>, default: Stiffness| {
            let default = match default {
                Stiffness::Modulus(k) | Stiffness::PerSpring(k) => k,
            };
            let k = x.unwrap_or(default);
            match s.model {
                StiffnessModel::Modulus => Stiffness::Modulus(k),
                StiffnessModel::PerSpring => Stiffness::PerSpring(k),
            }
        };
        spec.stiffness = StiffnessSet { structural: value(s.structural, d.structural), shear: value(s.shear, d.shear), bend: value(s.bend, d.bend) };
    }
    if let Some(s) = &c.damping {
        let d = Damping::default();
        spec.damping = Damping { structural: s.structural.unwrap_or(d.structural), shear: s.shear.unwrap_or(d.shear), bend: s.bend.unwrap_or(d.bend) };
    }
    spec.initial_velocity = v3(c.velocity, Vec3::ZERO);
    spec.pins = c.pin.iter().enumerate().map(|(k, pin)| pin_spec(pin, &format!("{p}.pin[{k}]"))).collect::<Result<_, _>>()?;
    Ok(spec)
}

fn pin_spec(pin: &PinSection, p: &str) -> Result<PinSpec, Failure> {
    let given = [pin.vertices.is_some(), pin.grid.is_some(), pin.corners.is_some(), pin.box_.is_some()];
    if given.iter().filter(|&&g| g).count() != 1 {
        return Err(field(p, "expected exactly one of `vertices`, `grid`, `corners` or `box` to select the pinned vertices"));
    }
    let selector = if let Some(v) = &pin.vertices {
        PinSelector::Vertices(v.clone())
    } else if let Some(g) = &pin.grid {
        PinSelector::GridCoords(g.clone())
    } else if let Some(names) = &pin.corners {
        let corners = names
            .iter()
            .enumerate()
            .map(|(k, n)| Corner::parse(n).ok_or_else(|| field(format!("{p}.corners[{k}]"), format!("expected one of {}, got `{n}`", Corner::NAMES))))
            .collect::<Result<_, _>>()?;
        PinSelector::Corners(corners)
    } else {
        let b = pin.box_.as_ref().expect("exactly one selector is given");
        PinSelector::Box { min: Vec3::from(b.min), max: Vec3::from(b.max) }
    };
    let motion = match &pin.keyframes {
        None => {
            if pin.pivot.is_some() {
                return Err(field(format!("{p}.pivot"), "a pivot only applies to a pin with `keyframes`; add keyframes or remove it"));
            }
            PinMotion::Fixed
        }
        Some(keys) => PinMotion::Keyframes {
            keyframes: keys
                .iter()
                .map(|k| Keyframe {
                    time: k.time,
                    translation: v3(k.translation, Vec3::ZERO),
                    rotation: rotation_degrees(k.rotation),
                })
                .collect(),
            pivot: pin.pivot.map(Vec3::from),
        },
    };
    Ok(PinSpec { selector, motion })
}
