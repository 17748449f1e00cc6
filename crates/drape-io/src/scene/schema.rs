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
    pub output: OutputSection,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// explicit-euler | symplectic-euler | verlet | rk4.
    pub integrator: Option<String>,
    /// Output frames per second [1/s].
    pub fps: Option<f32>,
    /// Solver steps per output frame.
    pub substeps: Option<u32>,
    /// Number of frames to simulate.
    pub frames: Option<u32>,
    /// Blow-up guard: largest spring length / rest length.
    pub max_stretch: Option<f32>,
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
