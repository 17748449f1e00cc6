//! The same model gives the same bits whatever the number of threads.

mod common;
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
            sol.step(&model, &mut s, 2e-4).unwrap();
        }
        s
    })
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    for integ in [Integrator::SymplecticEuler, Integrator::Rk4] {
        let a = run(1, integ);
        let b = run(2, integ);
        assert!(a.positions.iter().any(|p| p.y < -1e-3), "the cloth should have moved");
        let bits = |s: &State| s.positions.iter().chain(&s.velocities).flat_map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b), "{integ:?}");
    }
}
