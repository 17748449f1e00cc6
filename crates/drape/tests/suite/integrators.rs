//! Analytic checks of the four integrators: free fall, a spring's period,
//! energy behaviour.

use crate::common;
use common::*;
use drape::*;

/// A free cloth (no pins, no drag) falls as a rigid body: every vertex
/// follows x(t) = x0 + v0 t + ½ g t².
#[test]
fn free_fall_matches_the_parabola() {
    let g = Vec3::new(0.3, -9.81, 0.1);
    let v0 = Vec3::new(1.0, 2.0, -0.5);
    let mut spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 6, 6));
    spec.initial_velocity = v0;
    // Soft springs: explicit Euler amplifies rounding noise in stiff springs
    // by (1 + ω²dt²)^(n/2); here that stays below 1.2 over the run.
    let soft = Stiffness::PerSpring(1.0);
    spec.stiffness = StiffnessSet { structural: soft, shear: soft, bend: soft };
    let model = ModelBuilder::new()
        .forces(ForceParams { gravity: g, drag: 0.0, ..ForceParams::default() })
        .cloth(spec)
        .build()
        .unwrap();
    let dt = 1e-3f32;
    let n = 500u32;
    for integ in all_integrators() {
        let mut s = State::new(&model);
        let mut sol = solver(&model, integ);
        for _ in 0..n {
            sol.step(&model, &mut s, &Control::NONE, dt).unwrap();
        }
        let t = (n as f32) * dt;
        // The discrete solutions for a constant acceleration: the schemes'
        // known truncation terms, ±½·g·t·dt for the first-order ones.
        let offset = match integ.name() {
            "symplectic-euler" | "backward-euler" => 0.5 * g * t * dt, // g dt² n(n+1)/2
            "explicit-euler" => -0.5 * g * t * dt,  // g dt² n(n−1)/2
            _ => Vec3::ZERO,                        // verlet, rk4
        };
        // An implicit step's velocity change is exact to its solve's relative
        // tolerance: at most that fraction of g·dt per step, ½·tol·g·t² in position.
        let solve = if integ.is_implicit() { ImplicitSettings::default().tolerance * 0.5 * g.length() * t * t } else { 0.0 };
        for (x, x0) in s.positions.iter().zip(model.rest_positions()) {
            let exact = *x0 + v0 * t + 0.5 * g * t * t;
            let err = (*x - (exact + offset)).length();
            // f32 rounding over 500 steps of positions of size ~1 m.
            assert!(err < 2e-4 + solve, "{integ:?}: error {err} m at t = {t}");
            let analytic_err = (*x - exact).length();
            assert!(analytic_err <= 0.5 * g.length() * t * dt + 2e-4 + solve, "{integ:?}: {analytic_err}");
        }
        for v in &s.velocities {
            assert!((*v - (v0 + g * t)).length() < 1e-3 + 2.0 * solve / t, "{integ:?}: velocity {v}");
        }
    }
}

/// Measures the oscillation period from upward zero crossings of the spring's extension.
fn measured_period(integ: Integrator, k: f32, m1: f32, m2: f32, dt: f32, t_end: f32) -> f32 {
    let model = two_mass_spring(k, m1, m2, 1.0, 0.05);
    let mut s = State::new(&model);
    let mut sol = solver(&model, integ);
    let ext = |s: &State| (s.positions[1] - s.positions[0]).length() - 1.0;
    let mut crossings = Vec::new();
    let mut prev = ext(&s);
    while s.time < t_end as f64 {
        sol.step(&model, &mut s, &Control::NONE, dt).unwrap();
        let e = ext(&s);
        if prev < 0.0 && e >= 0.0 {
            // Linear interpolation of the crossing time.
            let frac = prev / (prev - e);
            crossings.push(s.time as f32 - dt + frac * dt);
        }
        prev = e;
    }
    assert!(crossings.len() >= 3, "{integ:?}: only {} crossings", crossings.len());
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f32
}

#[test]
fn spring_period_is_two_pi_sqrt_reduced_mass_over_k() {
    let (k, m1, m2) = (50.0f32, 0.3f32, 0.7f32);
    let mu = m1 * m2 / (m1 + m2);
    let expected = 2.0 * std::f32::consts::PI * (mu / k).sqrt();
    for integ in [Integrator::RK4, Integrator::SYMPLECTIC_EULER, Integrator::POSITION_VERLET] {
        let p = measured_period(integ, k, m1, m2, expected / 400.0, 10.0 * expected);
        let rel = (p - expected).abs() / expected;
        assert!(rel < 0.01, "{integ:?}: period {p} vs {expected} ({:.3} %)", rel * 100.0);
    }
}

/// Explicit Euler multiplies the energy of an undamped oscillator by
/// (1 + ω²dt²) every step: it grows, and the test documents by how much.
#[test]
fn explicit_euler_energy_grows_as_predicted() {
    let (k, m1, m2) = (50.0f32, 0.5f32, 0.5f32);
    let mu = m1 * m2 / (m1 + m2);
    let omega = (k / mu).sqrt();
    let dt = 1e-3f32;
    let model = two_mass_spring(k, m1, m2, 1.0, 0.05);
    let mut s = State::new(&model);
    let e0 = s.total_energy(&model);
    let mut sol = solver(&model, Integrator::EXPLICIT_EULER);
    let steps = 2000;
    for _ in 0..steps {
        sol.step(&model, &mut s, &Control::NONE, dt).unwrap();
    }
    let growth = s.total_energy(&model) / e0;
    let predicted = (1.0 + (omega * dt) as f64 * (omega * dt) as f64).powi(steps);
    assert!(growth > 1.05, "explicit Euler should gain energy, got x{growth}");
    assert!((growth / predicted - 1.0).abs() < 0.02, "growth x{growth} vs predicted x{predicted}");
    // The symplectic scheme on the same system stays within 1 %.
    let mut s = State::new(&model);
    let mut sol = solver(&model, Integrator::SYMPLECTIC_EULER);
    let mut worst = 0.0f64;
    for _ in 0..steps {
        sol.step(&model, &mut s, &Control::NONE, dt).unwrap();
        worst = worst.max((s.total_energy(&model) / e0 - 1.0).abs());
    }
    assert!(worst < 0.01, "symplectic Euler energy drift {worst}");
}

/// An undamped cloth swinging from two pins: symplectic Euler keeps the total
/// energy (kinetic + gravity + springs) within 2 % of the energy released by
/// the fall, m·g·(fall height), over 10 s of simulated time.
#[test]
fn symplectic_euler_conserves_cloth_energy_over_ten_seconds() {
    let mut spec = ClothSpec::grid(GridSpec::new(1.0, 1.0, 10, 10));
    spec.damping = Damping { structural: 0.0, shear: 0.0, bend: 0.0 };
    spec.mass = MassSpec::Total(0.2);
    spec.stiffness = StiffnessSet {
        structural: Stiffness::Modulus(200.0),
        shear: Stiffness::Modulus(100.0),
        bend: Stiffness::Modulus(10.0),
    };
    spec.pins = vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0]))];
    let model = ModelBuilder::new()
        .forces(ForceParams { drag: 0.0, ..ForceParams::default() })
        .cloth(spec)
        .build()
        .unwrap();
    let mut s = State::new(&model);
    let e0 = s.total_energy(&model);
    let scale = 0.2 * 9.81 * 1.0; // m g L: the energy the swing trades
    let mut sol = solver(&model, Integrator::SYMPLECTIC_EULER);
    let dt = 5e-4f32;
    let mut worst = 0.0f64;
    let mut max_ke = 0.0f64;
    while s.time < 10.0 {
        sol.step(&model, &mut s, &Control::NONE, dt).unwrap();
        worst = worst.max((s.total_energy(&model) - e0).abs());
        max_ke = max_ke.max(s.kinetic_energy(&model));
    }
    assert!(max_ke > 0.2 * scale, "the cloth should swing (max KE {max_ke})");
    assert!(worst < 0.02 * scale, "energy error {worst} J exceeds 2 % of {scale} J");
}
