//! What a user describes: cloth sources, masses, stiffnesses, pins and forces.
//! These are plain data; [`super::ModelBuilder`] validates them and builds a
//! [`super::Model`].

use glam::{Quat, Vec3};

/// How a cloth's springs resist deformation, for one spring kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stiffness {
    /// The same stiffness k [N/m] for every spring of the kind, as mass–spring
    /// papers and the peer benchmarks specify it. On a regular square grid this
    /// already stretches the same under a given load whatever the resolution
    /// (a sheet is two-dimensional: k [N/m] is a membrane modulus), but not on
    /// irregular meshes or on grids whose cells are not square.
    PerSpring(f32),
    /// A membrane modulus Y [N/m] (force per unit width per unit strain) from
    /// which each spring's k is derived: k_e = Y · A_e / L_e², where L_e is the
    /// rest length and A_e the spring's share of the cloth area (proportional to
    /// the lumped areas of its two ends, normalised so that the shares of one
    /// kind add up to the cloth's area). A uniform strain then stores the same
    /// energy, ½·Y·ε²·A, at every resolution and on any mesh, and springs
    /// along a direction keep the same stiffness when cells change shape. (The
    /// two shear diagonals of a non-square grid cell are not symmetric, so a
    /// uniaxial load sees slightly different shear stiffness there.)
    Modulus(f32),
}

/// Stiffness of the three spring kinds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessSet {
    /// Default `Modulus(500 N/m)`: a light woven fabric that stretches about 1 %
    /// when 1 m of 0.2 kg/m² cloth hangs from its top edge, while staying stable
    /// with the default 1/2400 s step at 32 × 32 vertices.
    pub structural: Stiffness,
    /// Default `Modulus(200 N/m)`: shear is softer than stretch in woven cloth.
    pub shear: Stiffness,
    /// Default `Modulus(20 N/m)`: bend springs only need to keep the cloth from
    /// crumpling at the vertex scale.
    pub bend: Stiffness,
}

impl Default for StiffnessSet {
    fn default() -> Self {
        StiffnessSet {
            structural: Stiffness::Modulus(500.0),
            shear: Stiffness::Modulus(200.0),
            bend: Stiffness::Modulus(20.0),
        }
    }
}

/// Dashpot damping along each spring, as a ratio ζ of the critical damping of
/// the spring with its two end masses: c = 2·ζ·sqrt(k·μ), μ = m_a·m_b/(m_a+m_b).
/// Dimensionless; 0 is undamped, 1 is critical.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// Default 0.1: enough to kill the vertex-scale ringing of explicit
    /// springs without making the cloth look like it moves through honey.
    pub structural: f32,
    /// Default 0.1, for the same reason.
    pub shear: f32,
    /// Default 0.1, for the same reason.
    pub bend: f32,
}

impl Default for Damping {
    fn default() -> Self {
        Damping { structural: 0.1, shear: 0.1, bend: 0.1 }
    }
}

/// How much the cloth weighs. Masses are lumped: each triangle gives a third
/// of its mass to each of its vertices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassSpec {
    /// Total mass of the cloth [kg].
    Total(f32),
    /// Mass per unit area [kg/m²]. Default 0.2 kg/m², a light cotton.
    AreaDensity(f32),
}

impl Default for MassSpec {
    fn default() -> Self {
        MassSpec::AreaDensity(0.2)
    }
}

/// A rectangular grid of vertices: `nx` along `u`, `ny` along `v`; vertex
/// (i, j) has index `j·nx + i` and rest position `origin + i·(width/(nx-1))·u + j·(height/(ny-1))·v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSpec {
    /// Extent along `u` [m].
    pub width: f32,
    /// Extent along `v` [m].
    pub height: f32,
    /// Vertices along `u` (at least 2).
    pub nx: u32,
    /// Vertices along `v` (at least 2).
    pub ny: u32,
    /// Position of vertex (0, 0) [m].
    pub origin: Vec3,
    /// Direction of increasing i (normalised by the builder). Default +X.
    pub u: Vec3,
    /// Direction of increasing j (normalised by the builder). Default −Z, so
    /// that the front face (normal u × v) looks up +Y.
    pub v: Vec3,
}

impl GridSpec {
    /// A horizontal grid in the XZ plane at y = 0, centred on the origin, front face up.
    pub fn new(width: f32, height: f32, nx: u32, ny: u32) -> Self {
        GridSpec {
            width,
            height,
            nx,
            ny,
            origin: Vec3::new(-0.5 * width, 0.0, 0.5 * height),
            u: Vec3::X,
            v: Vec3::NEG_Z,
        }
    }
}

/// Where a cloth's rest shape comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum ClothSource {
    Grid(GridSpec),
    /// Any triangle mesh (positions [m], counter-clockwise triangles).
    Mesh { positions: Vec<Vec3>, triangles: Vec<[u32; 3]> },
}

/// A named corner of a grid: `i0`/`iN` is the first/last column, `j0`/`jN` the first/last row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    I0J0,
    INJ0,
    I0JN,
    INJN,
}

impl Corner {
    pub fn parse(s: &str) -> Option<Corner> {
        match s {
            "i0j0" => Some(Corner::I0J0),
            "iNj0" | "inj0" => Some(Corner::INJ0),
            "i0jN" | "i0jn" => Some(Corner::I0JN),
            "iNjN" | "injn" => Some(Corner::INJN),
            _ => None,
        }
    }
    pub const NAMES: &'static str = "i0j0, iNj0, i0jN, iNjN";
}

/// Which vertices a pin group holds.
#[derive(Debug, Clone, PartialEq)]
pub enum PinSelector {
    /// Vertex indices within the cloth.
    Vertices(Vec<u32>),
    /// Grid coordinates (i, j); grid cloths only.
    GridCoords(Vec<[u32; 2]>),
    /// Named grid corners; grid cloths only.
    Corners(Vec<Corner>),
    /// Every vertex whose rest position lies in this axis-aligned box [m].
    Box { min: Vec3, max: Vec3 },
}

/// One pose of a keyframed pin group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Keyframe {
    /// Time [s].
    pub time: f32,
    /// Displacement of the group from its rest position [m].
    pub translation: Vec3,
    /// Rotation of the group about its pivot.
    pub rotation: Quat,
}

/// How a pin group moves.
#[derive(Debug, Clone, PartialEq)]
pub enum PinMotion {
    /// The vertices stay at their rest positions.
    Fixed,
    /// The group follows keyframes, interpolated linearly (slerp for rotation)
    /// and held constant before the first and after the last.
    Keyframes {
        keyframes: Vec<Keyframe>,
        /// Centre of rotation at rest [m]; default: the centroid of the group's rest positions.
        pivot: Option<Vec3>,
    },
}

/// A group of pinned vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct PinSpec {
    pub selector: PinSelector,
    pub motion: PinMotion,
}

impl PinSpec {
    pub fn fixed(selector: PinSelector) -> Self {
        PinSpec { selector, motion: PinMotion::Fixed }
    }
}

/// One cloth, before validation.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothSpec {
    /// A name for messages and exports. Default "cloth".
    pub name: String,
    pub source: ClothSource,
    pub mass: MassSpec,
    pub stiffness: StiffnessSet,
    pub damping: Damping,
    pub pins: Vec<PinSpec>,
    /// Velocity of every free vertex at t = 0 [m/s]. Default zero.
    pub initial_velocity: Vec3,
}

impl ClothSpec {
    pub fn grid(grid: GridSpec) -> Self {
        Self::from_source(ClothSource::Grid(grid))
    }
    pub fn mesh(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Self {
        Self::from_source(ClothSource::Mesh { positions, triangles })
    }
    fn from_source(source: ClothSource) -> Self {
        ClothSpec {
            name: "cloth".into(),
            source,
            mass: MassSpec::default(),
            stiffness: StiffnessSet::default(),
            damping: Damping::default(),
            pins: Vec::new(),
            initial_velocity: Vec3::ZERO,
        }
    }
    /// This cloth made of `m`: its density, stiffness and damping.
    pub fn with_material(mut self, m: super::Material) -> Self {
        (self.mass, self.stiffness, self.damping) = (m.mass(), m.stiffness, m.damping);
        self
    }
    pub fn with_pins(mut self, pins: Vec<PinSpec>) -> Self {
        self.pins = pins;
        self
    }
}

/// Forces acting on every cloth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceParams {
    /// Gravitational acceleration [m/s²]. Default (0, −9.81, 0): Y is up.
    pub gravity: Vec3,
    /// Linear air drag rate γ [1/s]: each vertex feels −m·γ·(v − wind).
    /// Default 0.1 /s, a gentle damping of the cloth's overall motion
    /// (a 1 m/s swing loses 10 % of its speed per second).
    pub drag: f32,
    /// Air velocity [m/s]. Default zero.
    pub wind: Vec3,
    /// Coefficient C (dimensionless) of the per-triangle aerodynamic normal
    /// force F = −½·ρ·C·A·(u·n)|u·n|·n, with u the triangle's velocity relative
    /// to the wind, n its normal and A its area, shared equally by its three
    /// vertices. Default 0 (off); about 1 for a flat plate.
    pub aero_coefficient: f32,
    /// Air density ρ [kg/m³] for the aerodynamic force. Default 1.225, air at sea level.
    pub air_density: f32,
}

impl Default for ForceParams {
    fn default() -> Self {
        ForceParams {
            gravity: Vec3::new(0.0, -9.81, 0.0),
            drag: 0.1,
            wind: Vec3::ZERO,
            aero_coefficient: 0.0,
            air_density: 1.225,
        }
    }
}
