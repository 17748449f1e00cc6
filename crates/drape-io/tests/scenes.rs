//! Every scene in `scenes/` loads and runs for a few frames with its
//! invariants checked after every step: finite state, pins exactly on their
//! targets, no free vertex deeper than 1e-6 m inside a `slide` or `friction`
//! collider, no marble overlap left by the back-up response; and each scene
//! does what its description promises.

use drape::collide::Response;
use drape::self_collision::MarbleResponse;
use drape::{Model, Solver, State, StepReport};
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

/// The bound on penetration after a step, for slide and friction [m].
const DEPTH: f32 = 1e-6;

/// Checks the invariants of every scene after a step.
fn check_step(name: &str, model: &Model, state: &State, report: &StepReport) {
    for (i, (x, v)) in state.positions.iter().zip(&state.velocities).enumerate() {
        assert!(x.is_finite() && v.is_finite(), "{name}: vertex {i} at t = {}", state.time);
    }
    for g in model.pins() {
        let pose = g.pose(state.time);
        for &v in &g.vertices {
            let target = g.target(model.rest_positions()[v as usize], pose);
            assert_eq!(state.positions[v as usize], target, "{name}: pinned vertex {v} at t = {}", state.time);
        }
    }
    for (c, collider) in model.colliders().iter().enumerate() {
        if collider.response() == Response::Stick {
            continue;
        }
        for (i, x) in state.positions.iter().enumerate() {
            let depth = collider.penetration(*x, state.time);
            assert!(model.is_pinned(i) || depth <= DEPTH, "{name}: vertex {i} is {depth} m inside collider {c} at t = {}", state.time);
        }
    }
    if model.contact().is_some() {
        let crossings = drape::intersect::count_collider_crossings(model, &state.positions, state.time);
        let pairs = drape::intersect::count_self_intersections(&state.positions, model.triangles());
        assert_eq!((crossings, pairs), (0, 0), "{name}: edges inside colliders and crossing triangle pairs at t = {} ({:?})", state.time, report.guaranteed);
        assert_eq!(report.guaranteed.unsaved, 0, "{name}: unsaved conditions at t = {} ({:?})", state.time, report.guaranteed);
    }
    if let Some(MarbleResponse::BackUp { .. }) = model.self_collision().as_ref().map(|s| s.response) {
        assert_eq!(report.marbles.remaining_pairs, 0, "{name}: overlapping marbles left at t = {}", state.time);
    }
}

/// Runs `frames` frames of a scene step by step, checking after each step;
/// returns the final state and the report of the last frame.
fn run(scene: &Scene, frames: u32) -> (State, StepReport) {
    let model = &scene.model;
    let mut state = State::new(model);
    check_step(&scene.name, model, &state, &StepReport::default());
    let mut solver = Solver::new(model, scene.solver);
    let mut last = StepReport::default();
    for _ in 0..frames {
        last = StepReport::default();
        for _ in 0..scene.timing.substeps {
            let r = solver.step(model, &mut state, &drape::Control::NONE, scene.timing.clock().step_dt()).unwrap_or_else(|e| panic!("{}: {e}", scene.name));
            check_step(&scene.name, model, &state, &r);
            last.merge(&r);
        }
    }
    (state, last)
}

fn mean(p: &[Vec3]) -> Vec3 {
    p.iter().sum::<Vec3>() / p.len() as f32
}

#[test]
fn every_scene_runs_with_its_invariants() {
    for path in scene_files() {
        let scene = load_scene_file(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!scene.description.is_empty(), "{}: a description for `drape scenes`", path.display());
        // Guaranteed-contact scenes are checked for crossings after every
        // step: a frame or two of them (one of the 128² cloth).
        let budget = match (scene.model.contact().is_some(), scene.model.vertex_count() > 10_000) {
            (false, _) => u32::MAX,
            (true, false) => 160,
            (true, true) => 8,
        };
        let frames = 6.min(scene.timing.frames).min((budget / scene.timing.substeps).max(1));
        let (state, _) = run(&scene, frames);
        let expected_time = frames as f64 * scene.timing.substeps as f64 * scene.timing.clock().step_dt() as f64;
        assert!((state.time - expected_time).abs() < 1e-6 * expected_time.max(1.0), "{}: time {}", scene.name, state.time);
        let moved = state.positions.iter().zip(scene.model.rest_positions()).map(|(a, b)| (*a - *b).length()).fold(0.0, f32::max);
        assert!(moved > 1e-3, "{}: the cloth moves (largest displacement {moved} m)", scene.name);
    }
}

fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"))
}

fn load(name: &str) -> Scene {
    load_scene_file(&scene_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// A scene file's text with `edit` applied, loaded as if it were in `scenes/`.
fn load_edited(name: &str, edit: impl Fn(&str) -> String) -> Scene {
    let text = std::fs::read_to_string(scene_path(name)).unwrap();
    let edited = edit(&text);
    assert_ne!(edited, text);
    let base = scene_path(name).parent().unwrap().to_path_buf();
    drape_io::parse_scene(name, &format!("{name}.toml (edited)"), &edited, &drape_io::scene::DirFiles::new(base)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn hanging_falls_from_its_two_corners() {
    let scene = load("hanging");
    assert_eq!(scene.model.pins().len(), 1);
    assert_eq!(scene.model.pins()[0].vertices, vec![0, 31]);
    // After 0.2 s the free far edge has fallen nearly freely (½ g t² = 0.196 m,
    // and ½ g t h more with a first-order step of h), held back a little by
    // the springs; nothing rises above the start plane.
    let (state, _) = run(&scene, 6);
    let lowest = state.positions.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    let highest = state.positions.iter().map(|p| p.y).fold(f32::NEG_INFINITY, f32::max);
    let (t, h) = (0.2f32, scene.timing.clock().step_dt());
    let free_fall = 0.5 * 9.81 * t * (t + h);
    assert!((1.5 - free_fall - 1e-3..1.5 - 0.12).contains(&lowest), "lowest {lowest}, free fall {free_fall} m");
    assert!(highest <= 1.5 + 1e-3, "highest {highest}");
}

#[test]
fn flag_is_pinned_along_its_pole_and_blown_downwind() {
    let scene = load("flag");
    let pinned = &scene.model.pins()[0].vertices;
    assert_eq!(pinned.len(), 24, "the whole i = 0 column");
    assert!(pinned.iter().all(|&v| scene.model.rest_positions()[v as usize].x == 0.0));
    // The wind blows along +x and +z: the cloth drifts towards +z.
    let (state, _) = run(&scene, 15);
    let drift = mean(&state.positions) - mean(&scene.model.rest_positions());
    assert!(drift.z > 0.02, "drift {drift}");
}

/// Vertices within `margin` [m] of a collider's surface (or inside it).
fn touching(model: &Model, state: &State, collider: usize, margin: f32) -> usize {
    let c = &model.colliders()[collider];
    state.positions.iter().filter(|x| c.penetration(**x, state.time) > -margin).count()
}

#[test]
fn drape_on_sphere_settles_over_the_sphere() {
    let scene = load("drape-on-sphere");
    let (state, last) = run(&scene, scene.timing.frames);
    let model = &scene.model;
    // Resting: a lot of the cloth lies on the ball, and it has stopped moving.
    let on = touching(model, &state, 0, 1e-3);
    assert!(on > 100, "{on} vertices on the sphere");
    assert!(last.contacts.contacts > 50, "{:?}", last.contacts);
    let kinetic = state.kinetic_energy(model);
    assert!(kinetic < 1e-3, "kinetic energy {kinetic} J after {} s", state.time);
    // Over it, not beside it: the free far corners hang below the sphere's equator.
    let lowest = state.positions.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    assert!(lowest < 0.0, "lowest point {lowest}");
}

#[test]
fn drape_on_sphere_still_works_with_marbles_on() {
    let scene = load_edited("drape-on-sphere", |t| t.replace("[output]", "[self_collision]\n\n[output]"));
    assert!(scene.model.self_collision().is_some());
    // Through the contact (it starts at frame 5) with every invariant checked after every step.
    let (state, last) = run(&scene, 20);
    assert!(last.contacts.contacts > 50, "{:?}", last.contacts);
    assert_eq!(last.contacts.still_inside, 0);
    assert!(touching(&scene.model, &state, 0, 1e-3) > 50);
}

#[test]
fn table_cloth_lies_on_the_top_and_hangs_over_the_edges() {
    let scene = load("table");
    let (state, _) = run(&scene, 45);
    let top = 0.75 + 0.004;
    let on_top: Vec<f32> = state.positions.iter().filter(|p| p.x.abs() < 0.4 && p.z.abs() < 0.4).map(|p| p.y).collect();
    assert!(!on_top.is_empty());
    for y in &on_top {
        assert!((top - DEPTH..top + 0.03).contains(y), "a vertex over the table top at y = {y}");
    }
    let lowest = state.positions.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    assert!(lowest < 0.6, "the sides hang down: lowest {lowest}");
}

#[test]
fn pole_towel_hangs_down_both_sides() {
    let scene = load("pole");
    let (state, last) = run(&scene, 60);
    assert!(last.contacts.contacts > 30, "{:?}", last.contacts);
    let hanging = |side: f32| state.positions.iter().filter(|p| p.z * side > 0.0).map(|p| p.y).fold(f32::INFINITY, f32::min);
    for side in [-1.0, 1.0] {
        assert!(hanging(side) < 0.7, "side {side}: lowest {}", hanging(side));
    }
}

#[test]
fn mesh_drape_rests_on_the_torus_mesh() {
    let scene = load("mesh-drape");
    let drape::collide::Shape::Mesh(mesh) = scene.model.colliders()[0].shape() else { panic!("a mesh collider") };
    assert_eq!((mesh.positions().len(), mesh.triangles().len()), (48 * 24, 2 * 48 * 24));
    let (state, last) = run(&scene, 12);
    assert!(last.contacts.contacts > 50, "{:?}", last.contacts);
    assert!(touching(&scene.model, &state, 0, 1e-3) > 50);
}

#[test]
fn pinned_middle_folds_without_passing_through_itself_and_no_self_does_not() {
    let with = load("pinned-middle");
    let without = load("pinned-middle-no-self");
    assert!(with.model.self_collision().is_some() && without.model.self_collision().is_none());
    assert_eq!(with.model.rest_positions(), without.model.rest_positions(), "the same cloth");
    // The notes' demo, 3 s simulated: every step of `run` checked that the
    // back-up response left no overlapping marbles.
    let frames = (3.0 * with.timing.fps).round() as u32;
    let (a, _) = run(&with, frames);
    let (b, _) = run(&without, frames);
    let crossings = |s: &State, m: &Model| drape::intersect::count_self_intersections(&s.positions, &m.triangles());
    let (ca, cb) = (crossings(&a, &with.model), crossings(&b, &without.model));
    println!("pinned-middle at 3 s: {ca} intersecting triangle pairs with marbles, {cb} without");
    assert_eq!(ca, 0);
    assert!(cb > 0);
}

/// The stress scenes of guaranteed contact: `run` checks after every step
/// that no cloth edge is inside a collider, no two cloth triangles that share
/// no vertex intersect and no condition went unmet; each then does what its
/// description says.
#[test]
fn thin_board_catches_a_cloth_thrown_at_it() {
    let scene = load("thin-board");
    let (state, report) = run(&scene, 2);
    // Well inside the board: the 10 cm flaps beyond its edges hang and swing under it.
    let over = |p: &&Vec3| p.x.abs() < 0.15 && p.z.abs() < 0.15;
    let above = state.positions.iter().filter(over).filter(|p| p.y > 0.001).count();
    let below = state.positions.iter().filter(over).filter(|p| p.y < -0.001).count();
    assert!(above > 100 && below == 0, "{above} vertices over the middle of the board, {below} under it");
    assert!(report.guaranteed.pushed_triangles > 0, "{:?}", report.guaranteed);
}

#[test]
fn thin_rod_holds_the_cloth_up() {
    // Released 1.5 cm above the rod instead of 5 cm, to reach it sooner.
    let scene = load_edited("thin-rod", |t| t.replace("origin = [-0.5, 0.05, 0.5]", "origin = [-0.5, 0.015, 0.5]"));
    let (state, report) = run(&scene, 3);
    let on_rod = state.positions.iter().filter(|p| p.z.abs() < 0.02 && p.y > 0.0).count();
    assert!(on_rod >= 16, "{on_rod} vertices rest over the rod");
    assert!(state.positions.iter().any(|p| p.y < -0.01), "the sides fall past it");
    // Its triangles rest on the rod: pushed off it, or held on it by the implicit solve.
    assert!(report.guaranteed.pushed_triangles > 0 || report.solve.contacts > 0, "{report:?}");
}

#[test]
fn ring_pull_squeezes_the_cloth_through_the_ring() {
    // Coarser, pulled from the start, twice as fast, from closer below the ring.
    let scene = load_edited("ring-pull", |t| {
        t.replace("origin = [-0.3, -0.35, 0.3]", "origin = [-0.3, -0.16, 0.3]")
            .replace("nx = 25, ny = 25", "nx = 13, ny = 13")
            .replace("grid = [[12, 12]]", "grid = [[6, 6]]")
            .replace("{ time = 0.2 }, { time = 1.2, translation = [0.0, 1.0, 0.0] }", "{ time = 0.0 }, { time = 0.5, translation = [0.0, 1.0, 0.0] }")
    });
    let (state, report) = run(&scene, 7);
    let through = state.positions.iter().filter(|p| p.y > 0.12).count();
    assert!(through > 20, "{through} vertices pulled through the ring");
    assert!(report.guaranteed.pushed_triangles > 0 || report.contacts.contacts > 0, "it touched the ring: {report:?}");
}
