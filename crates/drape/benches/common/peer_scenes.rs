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
//! Scene 4 ("garment", not a peer scene): a skirt-like tube of 28 800
//! vertices, irregularly triangulated, hung by its waist around a body-like
//! closed mesh (an ellipsoid) that it settles onto, above a floor, y up;
//! see [`garment`].
//!
//! Shared by `benches/step.rs` and `examples/peer_scene.rs` (through `#[path]`).
#![allow(dead_code)]

use drape::collide::{Collider, ColliderMotion, MeshShape, Pose, Response, Shape};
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
/// turned 30° about z), `mesh-sphere` (the sphere as a closed mesh of 5120
/// triangles), `plane` (a floor 2 m below, never touched). For the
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
            "mesh-sphere" => {
                let (positions, triangles) = ellipsoid(Vec3::splat(SPHERE_RADIUS), 64, 41);
                let mesh = MeshShape::new(positions, triangles, &field).map_err(|e| e.to_string())?;
                Collider::fixed("ball", Shape::Mesh(std::sync::Arc::new(mesh)), Pose::at(SPHERE_CENTRE), Response::Slide, &field)
            }
            // The plane's normal is its frame's +Y: turned onto +Z, the scene's up.
            "plane" => Collider::fixed("floor", Shape::Plane, Pose::new(Vec3::new(0.0, 0.0, -2.0), Quat::from_rotation_x(90f32.to_radians())), Response::Slide, &field),
            other => return Err(format!("--colliders: {other:?} is not one of sphere, moving-sphere, box, mesh-sphere, plane")),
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

/// Scene 4: a skirt-like tube of 180 vertices around and 160 rows, 0.7 m
/// long, hung by its waist around an ellipsoid body (semi-axes 0.2, 0.45,
/// 0.15 m about y = 0.9 m; a closed mesh of 1106 vertices) with friction
/// 0.4, above a floor at y = 0. The tube starts 1 cm outside the body's
/// widest section at or above each row, so it clears the body at first and
/// settles onto the hips as it falls. Each row is turned by half a step from
/// the last, every vertex moved by up to a tenth of a step either way, and
/// each quad split along a diagonal picked at random, so vertex degrees vary
/// from 4 to 8, as in a garment from a pattern tool. 0.5 kg; per-spring
/// k = 300 / 300 / 75 N/m and the peers' dashpots: with vertices 3.5× lighter
/// and springs 3.3× softer than scene 1's at 128², the peers' step of
/// 1/12000 s is stable.
pub fn garment() -> Model {
    let (around, rows) = (180u32, 160u32);
    let mut r = drape::testing::Xorshift32::new(0x9E37_79B9);
    let mut rnd = move || r.centred();
    let (axes, centre) = (Vec3::new(0.2, 0.45, 0.15), 0.9f32);
    let (top, length, clearance) = (1.2f32, 0.7f32, 0.01f32);
    // The body's semi-axes in x and z at height y.
    let section = |y: f32| (1.0 - ((y - centre) / axes.y).powi(2)).max(0.0).sqrt();
    let step = std::f32::consts::TAU / around as f32;
    let mut positions = Vec::with_capacity((around * rows) as usize);
    let mut widest = 0.0f32;
    for j in 0..rows {
        let y = top - length * j as f32 / (rows - 1) as f32;
        widest = widest.max(section(y));
        let (rx, rz) = (axes.x * widest + clearance, axes.z * widest + clearance);
        for i in 0..around {
            let jitter = if j == 0 { 0.0 } else { 0.2 * rnd() };
            let a = step * (i as f32 + 0.5 * (j % 2) as f32 + jitter);
            let dy = if j == 0 || j == rows - 1 { 0.0 } else { 0.2 * rnd() * length / rows as f32 };
            positions.push(Vec3::new(rx * a.cos(), y + dy, rz * a.sin()));
        }
    }
    let id = |i: u32, j: u32| j * around + i % around;
    let mut triangles = Vec::with_capacity((2 * around * rows) as usize);
    for j in 0..rows - 1 {
        for i in 0..around {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if rnd() < 0.0 {
                triangles.extend([[a, b, c], [a, c, d]]);
            } else {
                triangles.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
    let mut cloth = ClothSpec::mesh(positions, triangles);
    cloth.mass = MassSpec::Total(0.5);
    cloth.stiffness = StiffnessSet { structural: Stiffness::PerSpring(300.0), shear: Stiffness::PerSpring(300.0), bend: Stiffness::PerSpring(75.0) };
    let z = 0.05 * std::f32::consts::SQRT_2;
    cloth.damping = Damping { structural: z, shear: z, bend: z };
    cloth.pins = vec![PinSpec::fixed(PinSelector::Vertices((0..around).collect()))];
    let (body_positions, body_triangles) = ellipsoid(axes, 48, 24);
    let body = MeshShape::new(body_positions, body_triangles, "collider[0]").expect("the ellipsoid is a closed mesh");
    let body = Collider::fixed("body", Shape::Mesh(std::sync::Arc::new(body)), Pose::at(Vec3::new(0.0, centre, 0.0)), Response::Friction(0.4), "collider[0]").expect("the body is valid");
    let floor = Collider::fixed("floor", Shape::Plane, Pose::IDENTITY, Response::Friction(0.5), "collider[1]").expect("the floor is valid");
    let forces = ForceParams { gravity: Vec3::new(0.0, -9.81, 0.0), drag: 0.2, ..ForceParams::default() };
    ModelBuilder::new().forces(forces).cloth(cloth).collider(body).collider(floor).build().expect("the garment scene is valid")
}

/// A closed ellipsoid mesh about the origin with the given semi-axes [m]:
/// `around` segments about Y, `rings` rings of latitude between the poles.
fn ellipsoid(axes: Vec3, around: u32, rings: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut positions = vec![Vec3::new(0.0, axes.y, 0.0)];
    for k in 1..rings {
        let theta = std::f32::consts::PI * k as f32 / rings as f32;
        for i in 0..around {
            let phi = std::f32::consts::TAU * i as f32 / around as f32;
            positions.push(Vec3::new(axes.x * theta.sin() * phi.cos(), axes.y * theta.cos(), axes.z * theta.sin() * phi.sin()));
        }
    }
    positions.push(Vec3::new(0.0, -axes.y, 0.0));
    let bottom = positions.len() as u32 - 1;
    let ring = |k: u32, i: u32| 1 + (k - 1) * around + i % around;
    let mut triangles = Vec::new();
    for i in 0..around {
        triangles.push([0, ring(1, i + 1), ring(1, i)]);
        triangles.push([bottom, ring(rings - 1, i), ring(rings - 1, i + 1)]);
    }
    for k in 1..rings - 1 {
        for i in 0..around {
            let (a, b, c, d) = (ring(k, i), ring(k, i + 1), ring(k + 1, i + 1), ring(k + 1, i));
            triangles.extend([[a, b, c], [a, c, d]]);
        }
    }
    (positions, triangles)
}
