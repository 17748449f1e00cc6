//! The two scenes of the peer benchmarks (`shared/peers/common.py`), built
//! with exactly their parameters: a 1 m × 1 m, 1 kg cloth of N × N vertices,
//! flat at z = 0 over x, y ∈ [−0.5, 0.5], z up, g = −9.81; structural and
//! shear k = 1000 N/m, bend k = 250 N/m, dashpot ratio 0.05 of the vertex
//! mass (drape's ratio refers to the reduced mass of a spring's two ends, so
//! it is 0.05·√2 here to give the peers' dashpot coefficient), drag 0.2 /s,
//! symplectic Euler, dt = (1/6000)·min(1, 64/N).
//! Scene 1: pinned at (−0.5, −0.5, 0) and (0.5, −0.5, 0), sphere centre
//! (0, −0.35, −0.45), radius 0.3, vertex-only closest-point response.
//! Scene 2: pinned at grid (N/2 − N/8, N/2) and (N/2 + N/8, N/2), no sphere.
//!
//! Scene 3 ("stiff drape", not a peer scene): scene 1 with membrane,
//! shear and bend moduli [N/m] given (default 2e4, 2e3, 20: stiff woven
//! fabric), for the implicit integrator.
//!
//! Shared by `benches/step.rs` and `examples/peer_scene.rs` (through `#[path]`).
#![allow(dead_code)]

use drape::collide::{Collider, ColliderMotion, Pose, Response, Shape};
use drape::self_collision::{MarbleResponse, MarbleSettings};
use drape::*;

pub const SPHERE_CENTRE: Vec3 = Vec3::new(0.0, -0.35, -0.45);
pub const SPHERE_RADIUS: f32 = 0.3;

/// How scene 2 handles cloth–cloth contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marbles {
    Off,
    BackUp,
    Separate,
}

impl Marbles {
    pub fn parse(s: &str) -> Option<Marbles> {
        match s {
            "off" => Some(Marbles::Off),
            "back-up" | "backup" => Some(Marbles::BackUp),
            "separate" => Some(Marbles::Separate),
            _ => None,
        }
    }
}

/// The peers' time step for an N × N cloth [s].
pub fn dt(n: u32) -> f32 {
    (1.0 / 6000.0) * (64.0 / n as f32).min(1.0)
}

pub fn pinned(n: u32, scene: u32) -> Vec<u32> {
    if scene == 1 {
        vec![0, n - 1]
    } else {
        let (mid, d) = (n / 2, (n / 8).max(1));
        vec![mid * n + (mid - d), mid * n + (mid + d)]
    }
}

/// Scene 3: scene 1's cloth and sphere with the given moduli [N/m].
pub fn stiff_drape(n: u32, membrane: f32, shear: f32, bend: f32) -> Model {
    let mut m = scene_builder(1, n, Marbles::Off);
    m.0.stiffness = StiffnessSet { structural: Stiffness::Modulus(membrane), shear: Stiffness::Modulus(shear), bend: Stiffness::Modulus(bend) };
    m.0.damping = Damping::default();
    finish(m)
}

pub fn model(scene: u32, n: u32, marbles: Marbles) -> Model {
    finish(scene_builder(scene, n, marbles))
}

/// Scene 1 with its cloth given as a mesh (the grid's own triangles and
/// vertex order, as from an OBJ file): the general per-vertex path of mesh
/// cloths, whose springs the builder derives from the triangles.
pub fn scene1_mesh(n: u32) -> Model {
    let grid = model(1, n, Marbles::Off);
    let (mut spec, mut b) = cloth_and_forces(1, n);
    let pins = std::mem::take(&mut spec.pins);
    let mut mesh = ClothSpec::mesh(grid.rest_positions().to_vec(), grid.triangles().to_vec());
    (mesh.mass, mesh.stiffness, mesh.damping, mesh.pins) = (spec.mass, spec.stiffness, spec.damping, pins);
    b = b.collider(grid.colliders()[0].clone());
    finish((mesh, b, Marbles::Off))
}

/// Scene 1's cloth with other colliders in place of its sphere: a
/// comma-separated list of `sphere` (the benchmark's), `moving-sphere` (it,
/// moving at 1 µm/s), `box` (a cube of the sphere's size at its place,
/// turned 30° about z), `plane` (a floor 2 m below, never touched). For the
/// speed of the general collider paths against the lone sphere's.
pub fn scene1_with(n: u32, colliders: &str) -> Result<Model, String> {
    let (spec, mut b) = cloth_and_forces(1, n);
    for (k, name) in colliders.split(',').enumerate() {
        let field = format!("collider[{k}]");
        let ball = Shape::Sphere { radius: SPHERE_RADIUS };
        let c = match name {
            "sphere" => Collider::fixed("ball", ball, Pose::at(SPHERE_CENTRE), Response::Slide, &field),
            "moving-sphere" => {
                Collider::new("ball", ball, ColliderMotion::Velocity { start: Pose::at(SPHERE_CENTRE), linear: Vec3::new(1e-6, 0.0, 0.0), angular: Vec3::ZERO }, Response::Slide, 0.0, &field)
            }
            "box" => Collider::fixed("box", Shape::Box { half_extents: Vec3::splat(SPHERE_RADIUS) }, Pose::new(SPHERE_CENTRE, Quat::from_rotation_z(30f32.to_radians())), Response::Slide, &field),
            // The plane's normal is its frame's +Y: turned onto +Z, the scene's up.
            "plane" => Collider::fixed("floor", Shape::Plane, Pose::new(Vec3::new(0.0, 0.0, -2.0), Quat::from_rotation_x(90f32.to_radians())), Response::Slide, &field),
            other => return Err(format!("--colliders: {other:?} is not one of sphere, moving-sphere, box, plane")),
        };
        b = b.collider(c.map_err(|e| e.to_string())?);
    }
    Ok(finish((spec, b, Marbles::Off)))
}

/// The cloth, the rest of the scene, and the marbles, to be built by [`finish`].
fn scene_builder(scene: u32, n: u32, marbles: Marbles) -> (ClothSpec, ModelBuilder, Marbles) {
    let (spec, mut b) = cloth_and_forces(scene, n);
    if scene == 1 {
        let ball = Collider::fixed("ball", Shape::Sphere { radius: SPHERE_RADIUS }, Pose::at(SPHERE_CENTRE), Response::Slide, "collider[0]").expect("the benchmark sphere is valid");
        b = b.collider(ball);
    }
    (spec, b, marbles)
}

/// The scene's cloth with its pins, and the forces.
fn cloth_and_forces(scene: u32, n: u32) -> (ClothSpec, ModelBuilder) {
    let mut grid = GridSpec::new(1.0, 1.0, n, n);
    grid.origin = Vec3::new(-0.5, -0.5, 0.0);
    grid.u = Vec3::X;
    grid.v = Vec3::Y;
    let mut spec = ClothSpec::grid(grid);
    spec.mass = MassSpec::Total(1.0);
    spec.stiffness = StiffnessSet { structural: Stiffness::PerSpring(1000.0), shear: Stiffness::PerSpring(1000.0), bend: Stiffness::PerSpring(250.0) };
    let z = 0.05 * std::f32::consts::SQRT_2;
    spec.damping = Damping { structural: z, shear: z, bend: z };
    spec.pins = vec![PinSpec::fixed(PinSelector::Vertices(pinned(n, scene)))];
    let b = ModelBuilder::new().forces(ForceParams { gravity: Vec3::new(0.0, 0.0, -9.81), drag: 0.2, ..ForceParams::default() });
    (spec, b)
}

fn finish((spec, b, marbles): (ClothSpec, ModelBuilder, Marbles)) -> Model {
    let settings = match marbles {
        Marbles::Off => None,
        Marbles::BackUp => Some(MarbleSettings::default()),
        Marbles::Separate => Some(MarbleSettings::default().with_response(MarbleResponse::Separate { iterations: MarbleResponse::DEFAULT_SEPARATE_ITERATIONS })),
    };
    b.cloth(spec).self_collision(settings).build().expect("the benchmark scenes are valid")
}
