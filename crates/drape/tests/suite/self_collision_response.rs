//! The marble responses on a head-on collision of two small parallel sheets:
//! every vertex of one meets the vertex straight across, and no other pair
//! comes within 2r, so each pair is a clean head-on collision.

use drape::self_collision::{self as sc, MarbleRadius, MarbleResponse, MarbleSettings, VelocityResponse};
use drape::*;

const R: f32 = 0.02;
const SPEED: f32 = 1.0;
const DT: f32 = 1e-3;

/// Two 3 x 3 sheets 0.2 m wide (h = 0.1 m), 0.1 m apart along Y, each
/// moving toward the other at `SPEED` (plus a common sideways `drift`), no forces.
fn sheets(response: MarbleResponse, velocity: VelocityResponse, drift: f32, pin_one: bool) -> Model {
    let sheet = |y: f32, vy: f32| {
        let mut g = GridSpec::new(0.2, 0.2, 3, 3);
        g.origin.y = y;
        let mut c = ClothSpec::grid(g);
        c.initial_velocity = Vec3::new(drift, vy, 0.0);
        c
    };
    let mut lower = sheet(0.0, SPEED);
    if pin_one {
        lower.pins = vec![PinSpec::fixed(PinSelector::Vertices(vec![4]))];
    }
    let marbles = MarbleSettings::default().with_radius(MarbleRadius::Absolute(R)).with_response(response).with_velocity(velocity);
    let forces = ForceParams { gravity: Vec3::ZERO, drag: 0.0, ..ForceParams::default() };
    ModelBuilder::new().cloth(lower).cloth(sheet(0.1, -SPEED)).forces(forces).self_collision(Some(marbles)).build().unwrap()
}

/// Steps until the marble response acts; returns the state before and after that step.
fn until_contact(model: &Model) -> (State, State, StepReport) {
    let mut state = State::new(model);
    let mut solver = Solver::new(model, SolverSettings::default());
    for _ in 0..200 {
        let before = state.clone();
        let report = solver.step(model, &mut state, &Control::NONE, DT).unwrap();
        if report.marbles.overlapping_pairs > 0 {
            return (before, state, report);
        }
    }
    panic!("the sheets never met");
}

/// Gap along Y between vertex k of the lower sheet and vertex k of the upper one.
fn gaps(s: &State) -> Vec<f32> {
    (0..9).map(|k| s.positions[9 + k].y - s.positions[k].y).collect()
}

#[test]
fn back_up_with_zero_velocity_stops_the_sheets_at_two_radii() {
    let model = sheets(MarbleResponse::default(), VelocityResponse::Zero, 0.0, false);
    let (before, after, report) = until_contact(&model);
    assert_eq!(report.marbles.overlapping_pairs, 9, "one head-on pair per vertex");
    assert_eq!(report.marbles.moved, 18);
    assert_eq!(report.marbles.remaining_pairs, 0);
    for (k, g) in gaps(&after).into_iter().enumerate() {
        assert!((2.0 * R..2.0 * R * 1.001).contains(&g), "pair {k}: gap {g}");
    }
    // Backed up along the path: between the start of the step and where it would have gone.
    for v in 0..18 {
        let (y0, y1) = (before.positions[v].y, after.positions[v].y);
        let dir = if v < 9 { 1.0 } else { -1.0 };
        assert!((y1 - y0) * dir >= 0.0 && (y1 - y0) * dir <= SPEED * DT * 1.0001, "vertex {v}: {y0} -> {y1}");
    }
    // Each pair moves on together; equal and opposite momenta leave it at
    // rest, up to the rounding of (end − backed-up position)/dt.
    for k in 0..9 {
        assert!((after.velocities[k] - after.velocities[9 + k]).length() < 1e-7, "pair {k}");
        assert!(after.velocities[k].length() < 1e-5, "pair {k}: {}", after.velocities[k]);
    }
    // At rest they stay at rest: nothing touches or moves in later steps.
    let mut state = after.clone();
    let mut solver = Solver::new(&model, SolverSettings::default());
    for _ in 0..50 {
        let r = solver.step(&model, &mut state, &Control::NONE, DT).unwrap();
        assert_eq!(r.marbles.overlapping_pairs, 0);
    }
    for (p, q) in state.positions.iter().zip(&after.positions) {
        assert!((*p - *q).length() < 1e-6, "{p} moved from {q}");
    }
}

#[test]
fn back_up_with_zero_velocity_keeps_the_common_sideways_motion() {
    let drift = 0.3;
    let model = sheets(MarbleResponse::default(), VelocityResponse::Zero, drift, false);
    let (_, after, report) = until_contact(&model);
    assert_eq!(report.marbles.overlapping_pairs, 9);
    for g in gaps(&after) {
        assert!((2.0 * R..2.0 * R * 1.001).contains(&g), "gap {g}");
    }
    // The approach stops, the sideways motion both share goes on.
    for (v, vel) in after.velocities.iter().enumerate() {
        assert!((vel.x - drift).abs() < 1e-5 && vel.y.abs() < 1e-5 && vel.z.abs() < 1e-5, "vertex {v}: {vel}");
    }
}

#[test]
fn bounce_with_restitution_one_reverses_the_relative_normal_velocity() {
    for e in [1.0f32, 0.5, 0.0] {
        let drift = 0.3;
        let model = sheets(MarbleResponse::default(), VelocityResponse::Bounce { restitution: e }, drift, false);
        let (before, after, _) = until_contact(&model);
        for k in 0..9 {
            let u_before = before.velocities[9 + k].y - before.velocities[k].y;
            let u_after = after.velocities[9 + k].y - after.velocities[k].y;
            assert!((u_before + 2.0 * SPEED).abs() < 1e-5, "approach speed {u_before}");
            assert!((u_after + e * u_before).abs() < 1e-4, "e = {e}, pair {k}: {u_before} -> {u_after}");
            // Tangential velocity is kept.
            for v in [k, 9 + k] {
                assert!((after.velocities[v].x - drift).abs() < 1e-4 && after.velocities[v].z.abs() < 1e-4, "{}", after.velocities[v]);
            }
        }
        for g in gaps(&after) {
            assert!(g >= 2.0 * R, "gap {g}");
        }
    }
}

#[test]
fn separate_pushes_each_pair_to_exactly_two_radii() {
    let model = sheets(MarbleResponse::Separate { iterations: 4 }, VelocityResponse::Zero, 0.0, false);
    let (before, after, report) = until_contact(&model);
    assert_eq!(report.marbles.remaining_pairs, 0);
    assert_eq!(report.marbles.overlapping_pairs, 9);
    for (k, g) in gaps(&after).into_iter().enumerate() {
        assert!((g - 2.0 * R).abs() < 2.0 * R * 1e-3, "pair {k}: gap {g}");
    }
    // Equal masses: each side moved by the same amount, the pair's centre stays.
    for k in 0..9 {
        let mid0 = 0.5 * (before.positions[k].y + before.positions[9 + k].y);
        let mid1 = 0.5 * (after.positions[k].y + after.positions[9 + k].y);
        assert!((mid1 - mid0).abs() < 1e-6, "pair {k}: centre {mid0} -> {mid1}");
    }
}

#[test]
fn a_pinned_vertex_is_never_moved_and_its_partner_takes_the_whole_correction() {
    for response in [MarbleResponse::default(), MarbleResponse::Separate { iterations: 4 }] {
        let model = sheets(response, VelocityResponse::Zero, 0.0, true);
        let (_, after, report) = until_contact(&model);
        assert_eq!(after.positions[4], model.rest_positions()[4], "{response:?}");
        assert_eq!(report.marbles.remaining_pairs, 0, "{response:?}");
        assert!(gaps(&after)[4] >= 2.0 * R * (1.0 - 1e-4), "{response:?}: {}", gaps(&after)[4]);
    }
}

#[test]
fn a_full_revert_cap_still_ends_without_overlap() {
    // No refinement passes at all: every involved vertex goes back to its start.
    let model = sheets(MarbleResponse::BackUp { max_iterations: 0 }, VelocityResponse::Zero, 0.0, false);
    let (before, after, report) = until_contact(&model);
    assert_eq!(report.marbles.remaining_pairs, 0);
    assert_eq!(after.positions, before.positions);
    let settings = model.self_collision().cloned().unwrap();
    let mut pairs = Vec::new();
    sc::overlapping_pairs(&model, &settings, &after.positions, &mut sc::Workspace::default(), &mut pairs);
    assert!(pairs.is_empty());
}
