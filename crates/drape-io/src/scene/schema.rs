//! The scene file as written: plain serde structures that refuse unknown
//! fields. Every optional field falls back to the core library's default
//! (see `scenes/README.md` for the reference of every field, with units).
//! Field names here are the names of the field paths in error messages.

use serde::Deserialize;

/// A 3-vector written as `[x, y, z]`.
pub type V3 = [f32; 3];

/// The whole scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// One line that `drape scenes` shows.
    pub description: Option<String>,
    #[serde(default)]
    pub simulation: SimulationSection,
    #[serde(default)]
    pub forces: ForcesSection,
    #[serde(default)]
    pub cloth: Vec<ClothSection>,
    #[serde(default)]
    pub collider: Vec<ColliderSection>,
    pub self_collision: Option<SelfCollisionSection>,
    pub contact: Option<ContactSection>,
    #[serde(default)]
    pub output: OutputSection,
    /// Where pictures are taken from (optional).
    pub camera: Option<super::camera::CameraSection>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// explicit-euler | symplectic-euler | verlet | rk4 | backward-euler.
    pub integrator: Option<String>,
    /// Output frames per second [1/s].
    pub fps: Option<f32>,
    /// Solver steps per output frame.
    pub substeps: Option<u32>,
    /// Number of frames to simulate.
    pub frames: Option<u32>,
    /// Blow-up guard: largest spring length / rest length.
    pub max_stretch: Option<f32>,
    /// Sweeps of the cloth–object response per step.
    pub collision_passes: Option<u32>,
    /// Implicit integrators: relative residual at which the linear solve stops.
    pub tolerance: Option<f32>,
    /// Implicit integrators: conjugate gradient iterations per step at most.
    pub max_iterations: Option<u32>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcesSection {
    /// [m/s²]
    pub gravity: Option<V3>,
    /// [1/s]
    pub drag: Option<f32>,
    /// [m/s]
    pub wind: Option<V3>,
    /// Aerodynamic coefficient (dimensionless).
    pub aero: Option<f32>,
    /// [kg/m³]
    pub air_density: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClothSection {
    pub name: Option<String>,
    pub grid: Option<GridSection>,
    /// Path of an OBJ file, relative to the scene file.
    pub mesh: Option<String>,
    /// Total mass [kg].
    pub mass: Option<f32>,
    /// Area density [kg/m²].
    pub density: Option<f32>,
    /// A fabric preset (cotton | silk | denim | jersey): density, stiffness
    /// and damping, each overridden by the fields given.
    pub material: Option<String>,
    pub stiffness: Option<StiffnessSection>,
    pub damping: Option<DampingSection>,
    /// Initial velocity [m/s].
    pub velocity: Option<V3>,
    #[serde(default)]
    pub pin: Vec<PinSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSection {
    /// [m]
    pub width: f32,
    /// [m]
    pub height: f32,
    pub nx: u32,
    pub ny: u32,
    /// Position of vertex (0, 0) [m].
    pub origin: Option<V3>,
    pub u: Option<V3>,
    pub v: Option<V3>,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StiffnessModel {
    #[default]
    Modulus,
    PerSpring,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessSection {
    #[serde(default)]
    pub model: StiffnessModel,
    /// [N/m]
    pub structural: Option<f32>,
    /// [N/m]
    pub shear: Option<f32>,
    /// [N/m]
    pub bend: Option<f32>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSection {
    /// Damping ratios (dimensionless).
    pub structural: Option<f32>,
    pub shear: Option<f32>,
    pub bend: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinSection {
    pub vertices: Option<Vec<u32>>,
    pub grid: Option<Vec<[u32; 2]>>,
    pub corners: Option<Vec<String>>,
    #[serde(rename = "box")]
    pub box_: Option<BoxSection>,
    pub keyframes: Option<Vec<KeyframeSection>>,
    /// Centre of rotation [m].
    pub pivot: Option<V3>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSection {
    pub min: V3,
    pub max: V3,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeyframeSection {
    /// [s]
    pub time: f32,
    /// [m]
    pub translation: Option<V3>,
    /// Rotation vector in degrees: axis × angle.
    pub rotation: Option<V3>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    pub format: Option<crate::export::Format>,
    /// Output folder, relative to the current directory.
    pub dir: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShapeName {
    Sphere,
    Plane,
    Box,
    Cylinder,
    Capsule,
    Mesh,
}

impl ShapeName {
    pub fn name(self) -> &'static str {
        match self {
            ShapeName::Sphere => "sphere",
            ShapeName::Plane => "plane",
            ShapeName::Box => "box",
            ShapeName::Cylinder => "cylinder",
            ShapeName::Capsule => "capsule",
            ShapeName::Mesh => "mesh",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResponseName {
    Stick,
    #[default]
    Slide,
    Friction,
}

/// A solid object (`[[collider]]`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColliderSection {
    pub name: Option<String>,
    pub shape: ShapeName,
    /// [m]: sphere, cylinder, capsule.
    pub radius: Option<f32>,
    /// [m]: cylinder, capsule.
    pub half_height: Option<f32>,
    /// [m]: box.
    pub half_extents: Option<V3>,
    /// OBJ file relative to the scene: mesh.
    pub mesh: Option<String>,
    pub pose: Option<PoseSection>,
    /// [m/s]
    pub velocity: Option<V3>,
    /// [degrees/s], a rotation-rate vector.
    pub angular_velocity: Option<V3>,
    pub keyframes: Option<Vec<PoseKeyframeSection>>,
    pub response: Option<ResponseName>,
    /// Coulomb friction coefficient (dimensionless).
    pub mu: Option<f32>,
    /// [m]
    pub thickness: Option<f32>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSection {
    /// [m]
    pub translation: Option<V3>,
    /// Rotation vector in degrees.
    pub rotation: Option<V3>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseKeyframeSection {
    /// [s]
    pub time: f32,
    /// [m]
    pub translation: Option<V3>,
    /// Rotation vector in degrees.
    pub rotation: Option<V3>,
}

/// How contact is handled (`[contact]`).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSection {
    /// easy (the notes' model, default) | guaranteed.
    pub mode: Option<String>,
    /// Gap kept between layers and outside colliders [m] (default 1 mm).
    pub thickness: Option<f32>,
    /// Coulomb coefficient between cloth layers (default 0.3).
    pub friction: Option<f32>,
    /// Most rounds of the fail-safe per step (count, default 8).
    pub max_rounds: Option<u32>,
    /// Sweeps of the proximity response per step (count, default 4).
    pub iterations: Option<u32>,
}

/// Marble cloth–cloth collisions (`[self_collision]`).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SelfCollisionSection {
    pub enabled: Option<bool>,
    /// Marble radius [m].
    pub radius: Option<f32>,
    /// Marble radius as a multiple of the mean rest edge length.
    pub radius_factor: Option<f32>,
    pub exemption: Option<String>,
    pub response: Option<String>,
    pub max_iterations: Option<u32>,
    pub iterations: Option<u32>,
    pub velocity: Option<String>,
    pub restitution: Option<f32>,
}
