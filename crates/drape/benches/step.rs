//! `cargo bench -p drape --bench step`: solver steps of the peer benchmark
//! scenes at several resolutions, with and without marbles, and the
//! collision response and self-intersection check alone. Steps are timed in
//! batches of [`BATCH`] through `Solver::steps`, as `drape run` steps a frame
//! (one hand-off to the worker threads per batch); the counter is
//! vertex-steps, so divan's throughput is vertex-substeps per second.

#[path = "common/peer_scenes.rs"]
mod peer_scenes;

use divan::Bencher;
use drape::*;
use peer_scenes::Marbles;

fn main() {
    divan::main();
}

/// Steps per timed iteration.
const BATCH: u32 = 10;

/// A solver and a state of scene `scene`, advanced `warm` steps so the cloth is in contact.
fn setup(scene: u32, n: u32, marbles: Marbles, warm: u32) -> (Model, State, Solver) {
    let model = peer_scenes::model(scene, n, marbles);
    let mut state = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings::default());
    solver.steps(&model, &mut state, &Control::NONE, peer_scenes::dt(n), warm).expect("stable");
    (model, state, solver)
}

#[divan::bench(args = [32, 64, 128, 256, 512], sample_count = 20)]
fn scene1_step(b: Bencher, n: u32) {
    let (model, mut state, mut solver) = setup(1, n, Marbles::Off, 200);
    let dt = peer_scenes::dt(n);
    b.counter(divan::counter::ItemsCount::new(n * n * BATCH)).bench_local(|| solver.steps(&model, &mut state, &Control::NONE, dt, BATCH).expect("stable"));
}

#[divan::bench(args = [32, 64, 128, 256, 512], sample_count = 10)]
fn scene2_step_back_up(b: Bencher, n: u32) {
    let (model, mut state, mut solver) = setup(2, n, Marbles::BackUp, 200);
    let dt = peer_scenes::dt(n);
    b.counter(divan::counter::ItemsCount::new(n * n * BATCH)).bench_local(|| solver.steps(&model, &mut state, &Control::NONE, dt, BATCH).expect("stable"));
}

#[divan::bench(args = [64, 128, 256], sample_count = 10)]
fn scene2_step_separate(b: Bencher, n: u32) {
    let (model, mut state, mut solver) = setup(2, n, Marbles::Separate, 200);
    let dt = peer_scenes::dt(n);
    b.counter(divan::counter::ItemsCount::new(n * n * BATCH)).bench_local(|| solver.steps(&model, &mut state, &Control::NONE, dt, BATCH).expect("stable"));
}

/// The cloth–object response alone, on a cloth lying on the sphere.
#[divan::bench(args = [128, 512], sample_count = 20)]
fn collision_response(b: Bencher, n: u32) {
    let (model, state, _) = setup(1, n, Marbles::Off, 2000);
    let start = state.positions.clone();
    // Sink every vertex 1 mm so a good share are inside the sphere.
    let sunk: Vec<Vec3> = state.positions.iter().map(|p| *p - Vec3::new(0.0, 0.0, 1e-3)).collect();
    b.counter(divan::counter::ItemsCount::new(n * n)).bench_local(|| {
        let mut s = state.clone();
        s.positions.copy_from_slice(&sunk);
        collide::respond(&model, &start, &mut s, 0.0, peer_scenes::dt(n) as f64, 4)
    });
}

/// The exact self-intersection check on the final mesh of scene 2 without marbles.
#[divan::bench(args = [64, 128], sample_count = 10)]
fn self_intersection_check(b: Bencher, n: u32) {
    let (model, state, _) = setup(2, n, Marbles::Off, 3000);
    b.counter(divan::counter::ItemsCount::new(model.triangles().len())).bench_local(|| intersect::count_self_intersections(&state.positions, &model.triangles()));
}

/// Building the marbles' spatial hash (the parallel counting sort) over the
/// cloth of scene 2 after 200 steps, for a reach of 1.5 grid spacings.
#[divan::bench(args = [128, 512], sample_count = 20)]
fn spatial_hash_build(b: Bencher, n: u32) {
    let (_, state, _) = setup(2, n, Marbles::Off, 200);
    let reach = 1.5 / (n - 1) as f32;
    let mut hash = self_collision::spatial_hash::SpatialHash::default();
    // On a worker of the pool, as the solver's steps run.
    b.counter(divan::counter::ItemsCount::new(n * n)).bench_local(|| drape::testing::on_worker(|| hash.build(&state.positions, reach)));
}
