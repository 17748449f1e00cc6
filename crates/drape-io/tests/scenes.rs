//! Every scene in `scenes/` loads and runs for a few frames with its
//! invariants checked after every frame: finite state, pins exactly on their
//! targets, motion where the scene promises it.

use drape::{Model, Solver, State};
use drape_io::{Scene, load_scene_file};
use glam::Vec3;
use std::path::PathBuf;

fn scene_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 2, "scenes found in {}", dir.display());
    files
}

/// Checks the invariants of every scene after a frame.
fn check_frame(name: &str, model: &Model, state: &State) {
    for (i, (x, v)) in state.positions.iter().zip(&state.velocities).enumerate() {
        assert!(x.is_finite() && v.is_finite(), "{name}: vertex {i} at t = {}", state.time);
    }
    for g in &model.pins {
        let pose = g.pose(state.time);
        for &v in &g.vertices {
            let target = g.target(model.rest_positions[v as usize], pose);
            assert_eq!(state.positions[v as usize], target, "{name}: pinned vertex {v} at t = {}", state.time);
        }
    }
}

/// Runs `frames` frames of a scene, checking after each one.
fn run(scene: &Scene, frames: u32) -> State {
    let model = &scene.model;
    let mut state = State::new(model);
    check_frame(&scene.name, model, &state);
    let mut solver = Solver::new(model, scene.solver);
    for _ in 0..frames {
        solver
            .frame(model, &mut state, scene.timing.frame_dt(), scene.timing.substeps)
            .unwrap_or_else(|e| panic!("{}: {e}", scene.name));
        check_frame(&scene.name, model, &state);
    }
    state
}

fn mean(p: &[Vec3]) -> Vec3 {
    p.iter().sum::<Vec3>() / p.len() as f32
}

#[test]
fn every_scene_runs_with_its_invariants() {
    for path in scene_files() {
        let scene = load_scene_file(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!scene.description.is_empty(), "{}: a description for `drape scenes`", path.display());
        let frames = 6.min(scene.timing.frames);
        let state = run(&scene, frames);
        let expected_time = frames as f64 * scene.timing.substeps as f64 * scene.timing.dt() as f64;
        assert!((state.time - expected_time).abs() < 1e-6 * expected_time.max(1.0), "{}: time {}", scene.name, state.time);
        let moved = state.positions.iter().zip(&scene.model.rest_positions).map(|(a, b)| (*a - *b).length()).fold(0.0, f32::max);
        assert!(moved > 1e-3, "{}: the cloth moves (largest displacement {moved} m)", scene.name);
    }
}

fn load(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"));
    load_scene_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn hanging_falls_from_its_two_corners() {
    let scene = load("hanging");
    assert_eq!(scene.model.pins.len(), 1);
    assert_eq!(scene.model.pins[0].vertices, vec![0, 31]);
    // After 0.2 s the free far edge has fallen nearly freely (½ g t² = 0.196 m),
    // held back a little by the springs; nothing rises above the start plane.
    let state = run(&scene, 6);
    let lowest = state.positions.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    let highest = state.positions.iter().map(|p| p.y).fold(f32::NEG_INFINITY, f32::max);
    assert!((1.5 - 0.2..1.5 - 0.12).contains(&lowest), "lowest {lowest}");
    assert!(highest <= 1.5 + 1e-3, "highest {highest}");
}

#[test]
fn flag_is_pinned_along_its_pole_and_blown_downwind() {
    let scene = load("flag");
    let pinned = &scene.model.pins[0].vertices;
    assert_eq!(pinned.len(), 24, "the whole i = 0 column");
    assert!(pinned.iter().all(|&v| scene.model.rest_positions[v as usize].x == 0.0));
    // The wind blows along +x and +z: the cloth drifts towards +z.
    let state = run(&scene, 15);
    let drift = mean(&state.positions) - mean(&scene.model.rest_positions);
    assert!(drift.z > 0.02, "drift {drift}");
}
