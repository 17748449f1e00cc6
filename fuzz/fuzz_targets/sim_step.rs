//! A few simulation steps of a random small cloth (grid or mesh) with random
//! parameters, pins, one collider and marbles. Never panics; after every step
//! the guard accepted, every position and velocity is finite and every pinned
//! vertex is exactly on its target. Parameters are mostly drawn from wide but
//! meaningful ranges; `wild` replaces one of them with a raw float (NaN,
//! infinity, huge), which the model builder must refuse or survive.
#![no_main]

use arbitrary::Arbitrary;
use drape::collide::{Collider, ColliderMotion, MeshShape, Pose, Response, Shape};
use drape::self_collision::{Exemption, MarbleRadius, MarbleResponse, MarbleSettings, VelocityResponse};
use drape::*;
use glam::{Quat, Vec3};
use libfuzzer_sys::fuzz_target;
use std::sync::Arc;

#[derive(Arbitrary, Debug)]
enum Cloth {
    Grid { nx: u8, ny: u8, size: [u8; 2] },
    Mesh { points: Vec<[i8; 3]>, triangles: Vec<[u8; 3]> },
}

#[derive(Arbitrary, Debug)]
struct ColliderInput {
    kind: u8,
    size: [u8; 3],
    position: [i8; 3],
    rotation: [i8; 3],
    response: u8,
    mu: u8,
    thickness: u8,
    velocity: Option<([i8; 3], [i8; 3])>,
}

#[derive(Arbitrary, Debug)]
struct MarbleInput {
    radius: u8,
    exemption: u8,
    response: u8,
    iterations: u8,
    restitution: Option<u8>,
}

#[derive(Arbitrary, Debug)]
struct Input {
    cloth: Cloth,
    integrator: u8,
    stiffness: [u16; 3],
    per_spring: bool,
    damping: [u8; 3],
    mass: u16,
    gravity: [i8; 3],
    drag: u8,
    wind: [i8; 3],
    aero: u8,
    dt: u16,
    steps: u8,
    max_stretch: u8,
    passes: u8,
    pins: Vec<u8>,
    pin_motion: Option<([i8; 3], [i8; 3], u8)>,
    collider: Option<ColliderInput>,
    marbles: Option<MarbleInput>,
    velocities: Vec<[i8; 3]>,
    wild: Option<(u8, f32)>,
}

/// `lo · (hi/lo)^(x/max)`: log-uniform in [lo, hi].
fn log(x: u16, lo: f32, hi: f32) -> f32 {
    lo * (hi / lo).powf(x as f32 / u16::MAX as f32)
}

fn v(a: [i8; 3], scale: f32) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32) * scale
}

fn collider(c: &ColliderInput, wild: &dyn Fn(u8, f32) -> f32) -> Option<Collider> {
    let s = |k: usize| wild(20 + k as u8, 0.05 + c.size[k] as f32 / 64.0);
    let shape = match c.kind % 6 {
        0 => Shape::Sphere { radius: s(0) },
        1 => Shape::Plane,
        2 => Shape::Box { half_extents: Vec3::new(s(0), s(1), s(2)) },
        3 => Shape::Cylinder { radius: s(0), half_height: s(1) },
        4 => Shape::Capsule { radius: s(0), half_height: s(1) - 0.05 },
        _ => {
            let (p, t) = drape::collide::mesh::torus(s(0) + s(1), s(1), 8, 6, "torus").ok()?;
            Shape::Mesh(Arc::new(MeshShape::new(p, t, "torus").ok()?))
        }
    };
    let start = Pose::new(v(c.position, 0.02), Quat::from_scaled_axis(v(c.rotation, 0.025)));
    let motion = match c.velocity {
        None => ColliderMotion::Static(start),
        Some((lin, ang)) => ColliderMotion::Velocity { start, linear: v(lin, 0.02), angular: v(ang, 0.05) },
    };
    let response = match c.response % 3 {
        0 => Response::Stick,
        1 => Response::Slide,
        _ => Response::Friction(wild(24, c.mu as f32 / 100.0)),
    };
    Collider::new("c", shape, motion, response, wild(25, c.thickness as f32 / 2000.0), "collider[0]").ok()
}

fn marbles(m: &MarbleInput, wild: &dyn Fn(u8, f32) -> f32) -> MarbleSettings {
    let radius = if m.radius % 2 == 0 { MarbleRadius::RelativeToEdge(wild(26, 0.1 + m.radius as f32 / 200.0)) } else { MarbleRadius::Absolute(wild(26, 0.005 + m.radius as f32 / 1000.0)) };
    let exemption = [Exemption::Auto, Exemption::Springs, Exemption::SpringsAndRestDistance][m.exemption as usize % 3];
    let n = m.iterations as u32 % 20;
    let response = if m.response % 2 == 0 { MarbleResponse::BackUp { max_iterations: n } } else { MarbleResponse::Separate { iterations: n.max(1) } };
    let velocity = match m.restitution {
        None => VelocityResponse::Zero,
        Some(r) => VelocityResponse::Bounce { restitution: wild(27, r as f32 / 255.0) },
    };
    MarbleSettings::default().with_radius(radius).with_exemption(exemption).with_response(response).with_velocity(velocity)
}

fn build(input: &Input) -> Option<(Model, SolverSettings, f32)> {
    let wild = |k: u8, value: f32| match input.wild {
        Some((w, raw)) if w % 32 == k => raw,
        _ => value,
    };
    let mut cloth = match &input.cloth {
        Cloth::Grid { nx, ny, size } => {
            let (w, h) = (wild(0, 0.05 + size[0] as f32 / 64.0), wild(1, 0.05 + size[1] as f32 / 64.0));
            ClothSpec::grid(GridSpec::new(w, h, 2 + *nx as u32 % 9, 2 + *ny as u32 % 9))
        }
        Cloth::Mesh { points, triangles } => {
            if points.is_empty() || points.len() > 64 || triangles.len() > 96 {
                return None;
            }
            let p = points.iter().map(|&a| v(a, wild(2, 0.01))).collect();
            let n = points.len() as u32;
            ClothSpec::mesh(p, triangles.iter().map(|t| t.map(|i| i as u32 % n)).collect())
        }
    };
    let k = |i: usize| wild(3 + i as u8, log(input.stiffness[i], 1e-2, 1e6));
    let model = |x: f32| if input.per_spring { Stiffness::PerSpring(x) } else { Stiffness::Modulus(x) };
    cloth.stiffness = StiffnessSet { structural: model(k(0)), shear: model(k(1)), bend: model(k(2)) };
    let d = |i: usize| wild(6 + i as u8, input.damping[i] as f32 / 100.0);
    cloth.damping = Damping { structural: d(0), shear: d(1), bend: d(2) };
    cloth.mass = MassSpec::Total(wild(9, log(input.mass, 1e-4, 10.0)));
    let selected: Vec<u32> = input.pins.iter().take(8).map(|&i| i as u32).collect();
    if !selected.is_empty() {
        let motion = match input.pin_motion {
            None => PinMotion::Fixed,
            Some((t, r, time)) => PinMotion::Keyframes {
                keyframes: vec![
                    Keyframe { time: 0.0, translation: Vec3::ZERO, rotation: Quat::IDENTITY },
                    Keyframe { time: wild(10, 0.001 + time as f32 / 1000.0), translation: v(t, wild(11, 0.01)), rotation: Quat::from_scaled_axis(v(r, 0.02)) },
                ],
                pivot: None,
            },
        };
        cloth.pins = vec![PinSpec { selector: PinSelector::Vertices(selected), motion }];
    }
    cloth.initial_velocity = v(input.wind, 0.01);
    let forces = ForceParams {
        gravity: v(input.gravity, wild(12, 0.2)),
        drag: wild(13, input.drag as f32 / 50.0),
        wind: v(input.wind, 0.1),
        aero_coefficient: wild(14, input.aero as f32 / 100.0),
        air_density: 1.225,
    };
    let mut b = ModelBuilder::new().cloth(cloth).forces(forces);
    if let Some(c) = &input.collider {
        b = b.collider(collider(c, &wild)?);
    }
    if let Some(m) = &input.marbles {
        b = b.self_collision(Some(marbles(m, &wild)));
    }
    let model = b.build().ok()?;
    let all: Vec<Integrator> = Integrator::all().collect();
    let integrator = all[input.integrator as usize % all.len()];
    let settings = SolverSettings { integrator, max_stretch: wild(15, 1.5 + input.max_stretch as f32 / 10.0), collision_passes: 1 + input.passes as u32 % 4 };
    Some((model, settings, wild(16, log(input.dt, 1e-6, 0.1))))
}

fn check(model: &Model, state: &State) {
    for (i, (x, v)) in state.positions.iter().zip(&state.velocities).enumerate() {
        assert!(x.is_finite() && v.is_finite(), "vertex {i} not finite after an accepted step: {x} {v}");
    }
    for g in model.pins() {
        let pose = g.pose(state.time);
        for &p in &g.vertices {
            assert_eq!(state.positions[p as usize], g.target(model.rest_positions()[p as usize], pose), "pinned vertex {p}");
        }
    }
}

fuzz_target!(|input: Input| {
    let Some((model, settings, dt)) = build(&input) else { return };
    let mut state = State::new(&model);
    for (v, dv) in state.velocities.iter_mut().zip(&input.velocities) {
        *v += self::v(*dv, 0.05);
    }
    let mut solver = Solver::new(&model, settings);
    for s in 0..1 + input.steps as u32 % 24 {
        let result = if s % 5 == 4 { solver.frame(&model, &mut state, &Control::NONE, Clock::new(dt * 3.0, 3)) } else { solver.step(&model, &mut state, &Control::NONE, dt) };
        match result {
            Ok(_) => check(&model, &state),
            Err(StepError::BlowUp { .. } | StepError::InvalidTimeStep(_)) => return,
            Err(e @ StepError::InvalidControl(_)) => panic!("Control::NONE refused: {e}"),
        }
    }
});
