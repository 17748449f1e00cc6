//! Quick throughput probe: scene 1 of the peer benchmarks (two-corner drape,
//! symplectic Euler, peers' parameters) without the sphere.
//! `cargo run --release -p drape --example throughput -- 128 2000`
use drape::*;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u32 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(128);
    let steps: u32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let mut grid = GridSpec::new(1.0, 1.0, n, n);
    grid.origin = Vec3::new(-0.5, -0.5, 0.0);
    grid.u = Vec3::X;
    grid.v = Vec3::Y;
    let mut spec = ClothSpec::grid(grid);
    spec.mass = MassSpec::Total(1.0);
    spec.stiffness = StiffnessSet { structural: Stiffness::PerSpring(1000.0), shear: Stiffness::PerSpring(1000.0), bend: Stiffness::PerSpring(250.0) };
    let z = 0.05 * std::f32::consts::SQRT_2;
    spec.damping = Damping { structural: z, shear: z, bend: z };
    spec.pins = vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0]))];
    let sphere = drape::collide::Collider::fixed(
        "ball",
        drape::collide::Shape::Sphere { radius: 0.3 },
        drape::collide::Pose::at(Vec3::new(0.0, -0.35, -0.45)),
        drape::collide::Response::Slide,
        "collider[0]",
    )
    .unwrap();
    let model = ModelBuilder::new()
        .forces(ForceParams { gravity: Vec3::new(0.0, 0.0, -9.81), drag: 0.2, ..ForceParams::default() })
        .cloth(spec)
        .collider(sphere)
        .build()
        .unwrap();
    let dt = (1.0 / 6000.0) * (64.0 / n as f32).min(1.0);
    let mut state = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings::default());
    for _ in 0..20 {
        solver.step(&model, &mut state, dt).unwrap();
    }
    let t = Instant::now();
    for _ in 0..steps {
        solver.step(&model, &mut state, dt).unwrap();
    }
    let secs = t.elapsed().as_secs_f64();
    if std::env::var("PHASES").is_ok() { phases(&model, &state); }
    let vps = (n * n) as f64 * steps as f64 / secs;
    println!("n={n} steps={steps} wall={secs:.3}s substeps/s={:.0} vertex-substeps/s={vps:.3e}", steps as f64 / secs);
}

#[allow(dead_code)]
pub fn phases(model: &Model, state: &State) {
    use drape::forces::{compute_with, ForceScratch, SpringPath};
    let n = model.vertex_count();
    let mut out = vec![Vec3::ZERO; n];
    let mut sc = ForceScratch::default();
    for path in [SpringPath::Auto, SpringPath::GatherOnly] {
        let t = Instant::now();
        for _ in 0..1000 {
            compute_with(model, &state.positions, &state.velocities, &mut sc, &mut out, path);
        }
        println!("forces {path:?}: {:.1} us", t.elapsed().as_secs_f64() * 1e3);
    }
    let t = Instant::now();
    for _ in 0..1000 {
        let _ = model.springs.max_stretch(&state.positions);
    }
    println!("max_stretch: {:.1} us", t.elapsed().as_secs_f64() * 1e3);
}
