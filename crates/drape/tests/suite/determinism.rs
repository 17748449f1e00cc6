//! The same model gives the same bits whatever the number of threads.

use drape::*;

fn run(threads: usize, integ: Integrator) -> State {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        // 48 × 48 = 2304 vertices: more than one parallel chunk.
        let spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 48, 48))
            .with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0]))]);
        let model = ModelBuilder::new()
            .forces(ForceParams { aero_coefficient: 1.0, wind: Vec3::new(1.0, 0.0, 2.0), ..ForceParams::default() })
            .cloth(spec)
            .build()
            .unwrap();
        let mut s = State::new(&model);
        let mut sol = Solver::new(&model, SolverSettings { integrator: integ, ..SolverSettings::default() });
        for _ in 0..100 {
            sol.step(&model, &mut s, &Control::NONE, 2e-4).unwrap();
        }
        s
    })
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    for integ in [Integrator::SYMPLECTIC_EULER, Integrator::RK4] {
        let a = run(1, integ);
        let b = run(2, integ);
        assert!(a.positions.iter().any(|p| p.y < -1e-3), "the cloth should have moved");
        let bits = |s: &State| s.positions.iter().chain(&s.velocities).flat_map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b), "{integ:?}");
    }
}

/// The peer scene-1 cloth (32 × 32, pinned corners) stepped `count` times in batches.
fn batched(model: &Model, solver: &mut Solver, count: u32) -> State {
    let mut s = State::new(model);
    for _ in 0..count / 10 {
        solver.steps(model, &mut s, &Control::NONE, 2e-4, 10).unwrap();
    }
    s
}

fn corner_cloth() -> Model {
    let spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 32, 32)).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0]))]);
    ModelBuilder::new().cloth(spec).build().unwrap()
}

#[test]
fn own_thread_pools_and_the_global_pool_give_identical_bits() {
    let model = corner_cloth();
    let global = batched(&model, &mut Solver::new(&model, SolverSettings::default()), 200);
    for threads in [1, 2, 3] {
        let mut solver = Solver::new(&model, SolverSettings::default()).with_threads(threads).unwrap();
        let own = batched(&model, &mut solver, 200);
        assert_eq!(own.positions, global.positions, "{threads} threads");
        assert_eq!(own.velocities, global.velocities, "{threads} threads");
    }
}

/// Regression: helper workers spin while a solver steps; two solvers stepping
/// at once from two threads on one pool must both finish (each helper's
/// patience ends a wait on the other) with the bits of a lone run.
#[test]
fn spinning_helpers_two_solvers_stepping_at_once_on_one_pool_both_finish() {
    let model = corner_cloth();
    let alone = batched(&model, &mut Solver::new(&model, SolverSettings::default()), 300);
    let pool = Solver::new(&model, SolverSettings::default()).with_threads(2).unwrap();
    let results: Vec<State> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..3)
            .map(|_| {
                let (model, mut solver) = (&model, pool.clone());
                s.spawn(move || batched(model, &mut solver, 300))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for r in &results {
        assert_eq!(r.positions, alone.positions);
    }
}
