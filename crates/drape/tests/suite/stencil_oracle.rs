//! The vectorised grid stencil gives exactly the bits of the general gather.

use drape::*;

#[test]
fn grid_stencil_matches_the_gather_bit_for_bit() {
    for (nx, ny, modulus) in [(37u32, 23u32, true), (64, 64, false), (5, 9, true), (21, 40, false), (5, 5, true), (6, 40, false), (130, 7, true)] {
      for threads in [1usize, 2, 3] {
       let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
       pool.install(|| {
        let mut spec = ClothSpec::grid(GridSpec::new(1.0, 0.8, nx, ny));
        if !modulus {
            spec.stiffness = StiffnessSet { structural: Stiffness::PerSpring(1000.0), shear: Stiffness::PerSpring(900.0), bend: Stiffness::PerSpring(250.0) };
        }
        spec.pins = vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0]))];
        let mesh = ClothSpec::mesh(vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ONE], vec![[0, 1, 2], [1, 3, 2]]);
        let model = ModelBuilder::new().cloth(mesh).cloth(spec.clone()).cloth(spec).build().unwrap();
        assert_eq!(drape::testing::stencil_count(&model), 2, "{nx}x{ny}: both grids get a stencil");
        let (x, v) = drape::testing::perturbed(&model, nx * 1000 + ny);
        let n = model.vertex_count();
        let (a, b) = (drape::testing::forces(&model, &x, &v, false), drape::testing::forces(&model, &x, &v, true));
        assert!(a.iter().any(|f| f.length() > 1.0), "springs should be loaded");
        for i in 0..n {
            assert_eq!(a[i].to_array().map(f32::to_bits), b[i].to_array().map(f32::to_bits), "{nx}x{ny}, {threads} threads: vertex {i}: {} vs {}", a[i], b[i]);
        }
       });
      }
    }
}

/// The fused symplectic Euler step equals forces from the gather followed by
/// the textbook update, bit for bit.
#[test]
fn fused_symplectic_step_matches_the_reference_update() {
    let spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 33, 29)).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0]))]);
    let model = ModelBuilder::new().cloth(spec).build().unwrap();
    let (x, v) = drape::testing::perturbed(&model, 7);
    let mut state = State::new(&model);
    state.positions = x.clone();
    state.velocities = v.clone();
    for p in model.pins() {
        for &i in &p.vertices {
            state.velocities[i as usize] = Vec3::ZERO;
        }
    }
    let (x, v) = (state.positions.clone(), state.velocities.clone());
    let dt = 1e-4;
    let f = drape::testing::forces(&model, &x, &v, true);
    let mut sol = Solver::new(&model, SolverSettings::default());
    sol.step(&model, &mut state, &Control::NONE, dt).unwrap();
    for i in 0..model.vertex_count() {
        if model.is_pinned(i) {
            continue;
        }
        let vn = v[i] + (f[i] * model.inv_mass()[i]) * dt;
        let xn = x[i] + vn * dt;
        assert_eq!(state.velocities[i], vn, "vertex {i}");
        assert_eq!(state.positions[i], xn, "vertex {i}");
    }
}

/// With a collider, the fused step (response applied per vertex as it is
/// advanced) equals integrating everything, then running `collide::respond`.
#[test]
fn fused_step_with_collisions_matches_integrate_then_respond() {
    use drape::collide::{Collider, Pose, Response, Shape};
    let spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 30, 30)).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0]))]);
    for response in [Response::Slide, Response::Stick, Response::Friction(0.3)] {
        let ball = Collider::fixed("ball", Shape::Sphere { radius: 0.3 }, Pose::at(Vec3::new(0.1, -0.28, 0.0)), response, "collider[0]").unwrap();
        let ground = Collider::fixed("ground", Shape::Plane, Pose::at(Vec3::new(0.0, -0.05, 0.0)), response, "collider[1]").unwrap();
        let model = ModelBuilder::new().cloth(spec.clone()).collider(ball).collider(ground).build().unwrap();
        let mut state = State::new(&model);
        state.velocities.iter_mut().for_each(|v| *v = Vec3::new(0.0, -2.0, 0.3));
        state.velocities[0] = Vec3::ZERO;
        let (x, v) = (state.positions.clone(), state.velocities.clone());
        let dt = 1e-2;
        let mut sol = Solver::new(&model, SolverSettings::default());
        let report = sol.step(&model, &mut state, &Control::NONE, dt).unwrap();
        assert!(report.contacts.contacts > 10, "{response:?}: the step should hit the ball and the ground");
        let f = drape::testing::forces(&model, &x, &v, true);
        let mut reference = State::new(&model);
        for i in 0..model.vertex_count() {
            let vn = v[i] + (f[i] * model.inv_mass()[i]) * dt;
            reference.velocities[i] = if model.is_pinned(i) { Vec3::ZERO } else { vn };
            reference.positions[i] = if model.is_pinned(i) { x[i] } else { x[i] + vn * dt };
        }
        let stats = drape::collide::respond(&model, &x, &mut reference, 0.0, dt as f64, SolverSettings::default().collision_passes);
        assert_eq!(stats, report.contacts, "{response:?}");
        assert_eq!(reference.positions, state.positions, "{response:?}");
        assert_eq!(reference.velocities, state.velocities, "{response:?}");
    }
}

/// With one fixed sphere the fused step resolves whole blocks of vertices at
/// once; it must still equal integrating everything, then `collide::respond`
/// one vertex at a time — for every response, one pass or several, with the
/// cloth thrown deep into the ball (one vertex aimed at its centre).
#[test]
fn fused_step_with_one_fixed_sphere_matches_integrate_then_respond() {
    use drape::collide::{Collider, ColliderMotion, Pose, Response, Shape};
    let spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 40, 40)).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0]))]);
    for passes in [1, SolverSettings::default().collision_passes] {
        for response in [Response::Slide, Response::Stick, Response::Friction(0.3), Response::Friction(20.0)] {
            let centre = Vec3::new(0.05, -0.3, 0.02);
            let ball = Collider::new("ball", Shape::Sphere { radius: 0.35 }, ColliderMotion::Static(Pose::at(centre)), response, 0.004, "collider[0]").unwrap();
            let model = ModelBuilder::new().cloth(spec.clone()).collider(ball).build().unwrap();
            let mut state = State::new(&model);
            let n = model.vertex_count();
            for (i, v) in state.velocities.iter_mut().enumerate() {
                *v = Vec3::new(0.3 * ((i % 7) as f32 - 3.0), -6.0 - (i % 5) as f32, 0.2 * ((i % 3) as f32 - 1.0));
            }
            state.velocities[0] = Vec3::ZERO;
            // One vertex lands exactly on the centre: the per-vertex path's special case.
            let k = n / 2 + 7;
            let dt = 5e-2;
            state.velocities[k] = (centre - state.positions[k]) / dt;
            let settings = SolverSettings { collision_passes: passes, ..SolverSettings::default() };
            let (x, v) = (state.positions.clone(), state.velocities.clone());
            let mut sol = Solver::new(&model, settings);
            let Ok(report) = sol.step(&model, &mut state, &Control::NONE, dt) else { panic!("{response:?}: the step should not fail") };
            assert!(report.contacts.contacts > 200, "{response:?}, {passes} passes: most of the cloth should be inside the ball, {:?}", report.contacts);
            let f = drape::testing::forces(&model, &x, &v, true);
            let mut reference = State::new(&model);
            for i in 0..n {
                let vn = v[i] + (f[i] * model.inv_mass()[i]) * dt;
                reference.velocities[i] = if model.is_pinned(i) { Vec3::ZERO } else { vn };
                reference.positions[i] = if model.is_pinned(i) { x[i] } else { x[i] + vn * dt };
            }
            let stats = drape::collide::respond(&model, &x, &mut reference, 0.0, dt as f64, passes);
            assert_eq!(stats, report.contacts, "{response:?}, {passes} passes");
            let same = |a: &[Vec3], b: &[Vec3]| a.iter().zip(b).all(|(p, q)| p.to_array().map(f32::to_bits) == q.to_array().map(f32::to_bits));
            assert!(same(&reference.positions, &state.positions), "{response:?}, {passes} passes: positions differ");
            assert!(same(&reference.velocities, &state.velocities), "{response:?}, {passes} passes: velocities differ");
        }
    }
}
