//! The marble responses do not depend on the frame of reference: they act on
//! relative positions and velocities, so a common motion of the touching
//! vertices passes through them, and a folded cloth in free fall keeps
//! falling at g.

use drape::self_collision::{MarbleResponse, MarbleSettings, VelocityResponse};
use drape::*;

const G: f32 = 9.81;
const DT: f32 = 1.0 / 10000.0;

/// A 0.4 × 0.2 m, 32 × 16 cloth folded in half about its middle: columns 16
/// to 31 lie mirrored 1.05 marble diameters above columns 15 to 0. The fold's
/// springs, stretched by the gap, pull the layers together, and the upper
/// layer starts toward the lower one at 0.2 m/s, so they press on each other
/// while everything falls. No drag, no wind: nothing but gravity acts from outside.
fn folded(velocity: VelocityResponse, response: MarbleResponse) -> (Model, State) {
    let (nx, ny) = (32u32, 16u32);
    let marbles = MarbleSettings::default().with_response(response).with_velocity(velocity);
    let cloth = ClothSpec::grid(GridSpec::new(0.4, 0.2, nx, ny));
    let forces = ForceParams { drag: 0.0, ..ForceParams::default() };
    let model = ModelBuilder::new().cloth(cloth).forces(forces).self_collision(Some(marbles)).build().unwrap();
    let gap = 2.0 * model.self_collision().unwrap().radius_m() * 1.05;
    let mut state = State::new(&model);
    let rest = model.rest_positions();
    for j in 0..ny {
        for i in nx / 2..nx {
            let v = (j * nx + i) as usize;
            let mirror = (j * nx + (nx - 1 - i)) as usize;
            state.positions[v] = rest[mirror] + Vec3::new(0.0, gap, 0.0);
            state.velocities[v] = Vec3::new(0.0, -0.2, 0.0);
        }
    }
    (model, state)
}

fn centroid(model: &Model, s: &State) -> (Vec3, Vec3) {
    let m = model.mass();
    let total: f32 = m.iter().sum();
    let x = s.positions.iter().zip(m).map(|(p, &m)| *p * m).sum::<Vec3>() / total;
    let v = s.velocities.iter().zip(m).map(|(p, &m)| *p * m).sum::<Vec3>() / total;
    (x, v)
}

#[test]
fn a_folded_cloth_in_free_fall_keeps_falling_at_g() {
    for velocity in [VelocityResponse::Zero, VelocityResponse::Bounce { restitution: 0.0 }] {
        for response in [MarbleResponse::default(), MarbleResponse::Separate { iterations: 4 }] {
            let (model, mut state) = folded(velocity, response);
            let mut solver = Solver::new(&model, SolverSettings::default());
            let (x0, v0) = centroid(&model, &state);
            let (steps, mut contacts, mut touching_steps) = (4000u32, 0u64, 0u32);
            for _ in 0..steps {
                let report = solver.step(&model, &mut state, &Control::NONE, DT).unwrap();
                contacts += report.marbles.overlapping_pairs as u64;
                touching_steps += (report.marbles.overlapping_pairs > 0) as u32;
                // The back-up's guarantee holds in the moving frame too.
                if matches!(response, MarbleResponse::BackUp { .. }) {
                    assert_eq!(report.marbles.remaining_pairs, 0, "{velocity:?}: overlap left after a step");
                }
            }
            let t = steps as f32 * DT;
            let (x1, _) = centroid(&model, &state);
            let a = -2.0 * ((x1.y - x0.y) - v0.y * t) / (t * t);
            println!("{velocity:?} {response:?}: centroid acceleration {a:.4} m/s² over {t} s, {contacts} marble contacts in {touching_steps} steps");
            assert!(touching_steps > steps / 10, "{velocity:?} {response:?}: the layers touched in only {touching_steps} steps: the test would prove little");
            assert!((a - G).abs() < 0.01 * G, "{velocity:?} {response:?}: the centroid falls at {a} m/s², not g");
        }
    }
}

/// The same folded cloth, once as it is and once with a common velocity U
/// added to every vertex: seen from a frame moving at U the second run is
/// the first, up to f32 rounding, for every response.
#[test]
fn the_responses_give_the_same_motion_in_a_moving_frame() {
    let u = Vec3::new(0.7, 0.5, -0.3);
    for velocity in [VelocityResponse::Zero, VelocityResponse::Bounce { restitution: 0.0 }, VelocityResponse::Bounce { restitution: 1.0 }] {
        for response in [MarbleResponse::default(), MarbleResponse::Separate { iterations: 4 }] {
            let (model, still) = folded(velocity, response);
            let mut moving = still.clone();
            moving.velocities.iter_mut().for_each(|v| *v += u);
            let (mut a, mut b) = (still, moving);
            let (mut sa, mut sb) = (Solver::new(&model, SolverSettings::default()), Solver::new(&model, SolverSettings::default()));
            let mut contacts = 0u64;
            for _ in 0..400 {
                contacts += sa.step(&model, &mut a, &Control::NONE, DT).unwrap().marbles.overlapping_pairs as u64;
                sb.step(&model, &mut b, &Control::NONE, DT).unwrap();
            }
            // Rounding differs between the runs, so a pair can touch in one
            // and not the other: compare the mean offset, not the worst.
            let t = 400.0 * DT;
            let offsets: Vec<Vec3> = a.positions.iter().zip(&b.positions).map(|(pa, pb)| *pb - u * t - *pa).collect();
            let rms = (offsets.iter().map(|d| d.length_squared()).sum::<f32>() / offsets.len() as f32).sqrt();
            let (ca, cb) = (centroid(&model, &a).0, centroid(&model, &b).0);
            let drift = (cb - u * t - ca).length();
            println!("{velocity:?} {response:?}: {contacts} contacts; in the moving frame the runs differ by {rms:.2e} m (rms), the centroids by {drift:.2e} m");
            assert!(contacts > 100, "{velocity:?} {response:?}: only {contacts} contacts");
            assert!(rms < 5e-4 && drift < 1e-5, "{velocity:?} {response:?}: the moving run differs by {rms} m (rms), its centroid by {drift} m");
        }
    }
}
