//! The notes' second demonstration, built in Rust: a flat square cloth held by
//! two vertices in its middle falls under gravity. With marbles (back-up
//! response) no two non-exempt marbles ever overlap after a step and the cloth
//! ends without self-intersections; without them it passes through itself.

use drape::intersect::count_self_intersections;
use drape::self_collision::spatial_hash::brute_force_pairs;
use drape::self_collision::{self as sc, MarbleSettings};
use drape::*;

const N: u32 = 24;
const DT: f32 = 1.0 / 2000.0;
const SECONDS: f32 = 3.0;

fn pinned_middle(marbles: Option<MarbleSettings>) -> Model {
    let pins = vec![PinSpec::fixed(PinSelector::GridCoords(vec![[N / 2 - N / 8, N / 2], [N / 2 + N / 8, N / 2]]))];
    let cloth = ClothSpec::grid(GridSpec::new(1.0, 1.0, N, N)).with_pins(pins);
    ModelBuilder::new().cloth(cloth).self_collision(marbles).build().unwrap()
}

/// Runs 3 s; calls `each_step` after every step.
fn run(model: &Model, mut each_step: impl FnMut(&State, &StepReport)) -> State {
    let mut state = State::new(model);
    let mut solver = Solver::new(model, SolverSettings::default());
    let steps = (SECONDS / DT).round() as u32;
    for _ in 0..steps {
        let report = solver.step(model, &mut state, &Control::NONE, DT).unwrap();
        each_step(&state, &report);
    }
    state
}

#[test]
fn marbles_keep_the_falling_cloth_from_passing_through_itself() {
    let with = pinned_middle(Some(MarbleSettings::default()));
    let settings = with.self_collision().cloned().unwrap();
    let d = 2.0 * settings.radius_m();
    let (mut ws, mut pairs) = (sc::Workspace::default(), Vec::new());
    let (mut step, mut contacts, mut moved, mut passes, mut reverted) = (0u32, 0u64, 0u64, 0u32, 0u64);
    let end = run(&with, |state, report| {
        sc::overlapping_pairs(&with, &settings, &state.positions, &mut ws, &mut pairs);
        assert!(pairs.is_empty(), "step {step}: {} overlapping marble pairs, first {:?}", pairs.len(), pairs[0]);
        assert_eq!(report.marbles.remaining_pairs, 0, "step {step}");
        // The hash is checked against brute force elsewhere; here an
        // independent O(n²) look now and then.
        if step % 500 == 0 {
            let brute = brute_force_pairs(&state.positions, d, |a, b| !sc::is_exempt(&with, &settings, a, b));
            assert!(brute.is_empty(), "step {step}: brute force finds {} overlaps", brute.len());
        }
        contacts += report.marbles.overlapping_pairs as u64;
        moved += report.marbles.moved as u64;
        passes = passes.max(report.marbles.passes);
        reverted += report.marbles.reverted as u64;
        step += 1;
    });
    let crossings_with = count_self_intersections(&end.positions, &with.triangles());

    let without = pinned_middle(None);
    let free = run(&without, |_, _| {});
    let crossings_without = count_self_intersections(&free.positions, &without.triangles());
    println!("pinned-middle {N}x{N}, {SECONDS} s: intersecting triangle pairs with marbles {crossings_with}, without {crossings_without}; contacts {contacts}, vertex moves {moved}, most passes in a step {passes}, vertices fully reverted {reverted}");
    // The marbles must actually have worked: the cloth touched itself.
    assert!(contacts > 0 && moved > 0, "no marble contact at all: the test would prove nothing");
    assert_eq!(crossings_with, 0);
    assert!(crossings_without > 0, "without marbles the cloth should pass through itself");
}

/// Centre of the sphere (radius 0.3 m) that [`drape_on_sphere`]'s cloth falls onto.
const BALL: Vec3 = Vec3::new(0.0, -0.35, 0.0);

/// A free n × n cloth above a sphere with Coulomb friction (μ = 0.5),
/// default marbles on. The friction keeps the cloth draped for the whole
/// run: on a frictionless sphere it slid off after 1.2–2.1 s, and the
/// tests then checked a cloth in free fall (see
/// `a_frictionless_drape_slid_off_the_sphere_and_the_test_checked_a_falling_cloth`).
fn drape_on_sphere(n: u32) -> Model {
    use drape::collide::{Collider, Pose, Response, Shape};
    let cloth = ClothSpec::grid(GridSpec::new(1.0, 1.0, n, n));
    let sphere = Collider::fixed("ball", Shape::Sphere { radius: 0.3 }, Pose::at(BALL), Response::Friction(0.5), "collider[0]").unwrap();
    ModelBuilder::new().cloth(cloth).collider(sphere).self_collision(Some(MarbleSettings::default())).build().unwrap()
}

/// A free cloth falls onto a sphere and drapes around it, its hanging sides
/// folding against each other, marbles on.
#[test]
fn draping_over_a_sphere_still_works_with_marbles() {
    let model = drape_on_sphere(N);
    let settings = model.self_collision().cloned().unwrap();
    let (mut ws, mut pairs) = (sc::Workspace::default(), Vec::new());
    let (mut touching, mut marble_contacts, mut worst_overlap_pairs) = (0u64, 0u64, 0usize);
    let end = run(&model, |state, report| {
        assert_eq!(report.contacts.still_inside, 0);
        touching += report.contacts.contacts as u64;
        marble_contacts += report.marbles.overlapping_pairs as u64;
        sc::overlapping_pairs(&model, &settings, &state.positions, &mut ws, &mut pairs);
        worst_overlap_pairs = worst_overlap_pairs.max(pairs.len());
    });
    let inside = end.positions.iter().filter(|p| (**p - BALL).length() < 0.3 - 1e-4).count();
    let crossings = count_self_intersections(&end.positions, &model.triangles());
    println!("drape-on-sphere {N}x{N}: sphere contacts {touching}, marble contacts {marble_contacts}, most overlapping pairs after a step {worst_overlap_pairs}, intersections {crossings}");
    assert!(touching > 0, "the cloth never reached the sphere");
    assert!(marble_contacts > 0, "the draped sides never touched: marbles untested");
    // Not guaranteed in general (the sphere's response runs again after the
    // marbles and may push two vertices together), but it holds here.
    assert_eq!(worst_overlap_pairs, 0);
    assert_eq!(inside, 0);
    assert_eq!(crossings, 0);
}

/// Regression: the tests' cloth was meant to drape over the sphere, but the
/// sphere was frictionless, so the cloth slid off after 1.2–2.1 s and fell
/// for the rest of the 3 s. Falling, it touched itself; the default
/// velocity response then stopped the touching vertices in mid-air, the
/// rest of the cloth crashed into them at up to 12 m/s, and cells crumpled
/// to 1.7 edge lengths among vertex pairs that springs exempt from the
/// marbles: 1 to 7 crossing triangle pairs, at sizes that moved with every
/// change of rounding (21², 23², 25², 26², 27², 28² in turn). That was
/// first read as "0.6·h marbles are too thin for a stretched drape". The
/// cloth now stays on the sphere (friction), and while it drapes no size
/// crosses itself with the default marbles, checked every 100 steps; each
/// size's middle vertex is asserted to lie on the sphere at the end.
#[test]
fn a_frictionless_drape_slid_off_the_sphere_and_the_test_checked_a_falling_cloth() {
    for n in [21, 23, 25, 27, 28] {
        let model = drape_on_sphere(n);
        let mut step = 0u32;
        let end = run(&model, |state, _| {
            step += 1;
            if step % 100 == 0 {
                let crossings = count_self_intersections(&state.positions, &model.triangles());
                assert_eq!(crossings, 0, "{n} x {n}, step {step}: {crossings} crossing triangle pairs");
            }
        });
        // Still draped: the middle vertex lies on the ball (not hovering below it, as the falling cloths did).
        let middle = end.positions[(n / 2 * n + n / 2) as usize];
        let gap = (middle - BALL).length() - 0.3;
        assert!((-1e-5..0.01).contains(&gap), "{n} x {n}: the middle vertex is {gap} m from the sphere: the cloth left it");
    }
}

/// The marble response gives the same bits with one thread and two (48 x 48
/// vertices: the broad phase runs in more than one parallel chunk).
#[test]
fn marbles_give_identical_bits_with_one_and_two_threads() {
    use drape::self_collision::MarbleResponse;
    let run_with = |threads: usize, response: MarbleResponse| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let n = 48;
            let pins = vec![PinSpec::fixed(PinSelector::GridCoords(vec![[n / 2 - n / 8, n / 2], [n / 2 + n / 8, n / 2]]))];
            let cloth = ClothSpec::grid(GridSpec::new(1.0, 1.0, n, n)).with_pins(pins);
            let marbles = MarbleSettings::default().with_response(response);
            let model = ModelBuilder::new().cloth(cloth).self_collision(Some(marbles)).build().unwrap();
            let mut state = State::new(&model);
            let mut solver = Solver::new(&model, SolverSettings::default());
            let mut contacts = 0u64;
            for _ in 0..1000 {
                contacts += solver.step(&model, &mut state, &Control::NONE, 2.5e-4).unwrap().marbles.overlapping_pairs as u64;
            }
            (state, contacts)
        })
    };
    let bits = |s: &State| s.positions.iter().chain(&s.velocities).flat_map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>();
    for response in [MarbleResponse::default(), MarbleResponse::Separate { iterations: 4 }] {
        let (a, ca) = run_with(1, response);
        let (b, cb) = run_with(2, response);
        assert!(ca > 0, "{response:?}: no marble contact in the run");
        assert_eq!(ca, cb);
        assert_eq!(bits(&a), bits(&b), "{response:?}");
    }
}

/// With a pass cap of 1 the back-up often ends by sending vertices all the
/// way back; it must still leave no overlap after any step.
#[test]
fn the_full_revert_after_the_pass_cap_leaves_no_overlap_in_a_folding_cloth() {
    use drape::self_collision::MarbleResponse;
    let model = pinned_middle(Some(MarbleSettings::default().with_response(MarbleResponse::BackUp { max_iterations: 1 })));
    let settings = model.self_collision().cloned().unwrap();
    let (mut ws, mut pairs) = (sc::Workspace::default(), Vec::new());
    let mut state = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings::default());
    let mut reverted = 0u64;
    for step in 0..(1.5 / DT) as u32 {
        let report = solver.step(&model, &mut state, &Control::NONE, DT).unwrap();
        reverted += report.marbles.reverted as u64;
        sc::overlapping_pairs(&model, &settings, &state.positions, &mut ws, &mut pairs);
        assert!(pairs.is_empty(), "step {step}: {} overlapping pairs", pairs.len());
    }
    assert!(reverted > 0, "the cap was never reached: the fallback went untested");
}

/// With the default `zero` response the built-in `pinned-middle` cloth (32²,
/// 1/2400 s) keeps settling after its first contact: it keeps changing shape
/// rather than freezing, its kinetic energy does not grow back (as it did
/// when a vertex held back step after step kept the speed it never used)
/// but decays, and it never crosses itself on the way.
#[test]
fn the_cloth_keeps_settling_after_it_first_touches_itself() {
    let (n, dt) = (32u32, 1.0f32 / 2400.0);
    let pins = vec![PinSpec::fixed(PinSelector::GridCoords(vec![[12, 16], [20, 16]]))];
    let cloth = ClothSpec::grid(GridSpec::new(1.0, 1.0, n, n)).with_pins(pins);
    let model = ModelBuilder::new().cloth(cloth).self_collision(Some(MarbleSettings::default())).build().unwrap();
    let kinetic = |s: &State| s.velocities.iter().zip(model.mass()).map(|(v, m)| 0.5 * m * v.length_squared()).sum::<f32>();
    let mut state = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings::default());
    let (mut first, mut samples, mut shapes) = (None, Vec::new(), Vec::new());
    for step in 1..=(SECONDS / dt).round() as u32 {
        let report = solver.step(&model, &mut state, &Control::NONE, dt).unwrap();
        if first.is_none() && report.marbles.overlapping_pairs > 0 {
            first = Some((step, kinetic(&state)));
        }
        if step % 120 == 0 {
            samples.push(kinetic(&state));
            let crossings = count_self_intersections(&state.positions, model.triangles());
            assert_eq!(crossings, 0, "step {step}: {crossings} crossing triangle pairs");
        }
        if step % 1200 == 0 {
            shapes.push(state.positions.clone());
        }
    }
    let (contact_step, at_contact) = first.expect("the cloth never touched itself");
    // Samples every 0.05 s; the second half second and the last second.
    let mean = |s: &[f32]| s.iter().sum::<f32>() / s.len() as f32;
    let (early, late) = (mean(&samples[10..20]), mean(&samples[40..]));
    let most = samples[10..].iter().fold(0.0f32, |a, &b| a.max(b));
    let rms = |a: &[Vec3], b: &[Vec3]| (a.iter().zip(b).map(|(p, q)| (*p - *q).length_squared()).sum::<f32>() / a.len() as f32).sqrt();
    let moved = rms(&shapes[0], &shapes[1]);
    println!(
        "first contact at {:.3} s with {at_contact:.3e} J; kinetic energy {early:.3e} J over 0.5-1 s, {late:.3e} J over 2-3 s, at most {most:.3e} J after 0.5 s; rms move from 0.5 s to 1 s {moved:.4} m",
        contact_step as f32 * dt
    );
    assert!(contact_step as f32 * dt < 0.3, "the first contact came late, at step {contact_step}: the windows below assume 0.25 s");
    assert!(moved > 0.02, "the shape froze after the first contact: vertices moved {moved} m (rms) from 0.5 s to 1 s");
    assert!(late < 0.2 * early && late > 0.0, "the cloth did not settle: {early} J, then {late} J");
    assert!(most < at_contact, "kinetic energy came back: {most} J after {at_contact} J at first contact");
}
