//! Runs a scene of the peer benchmarks and prints one JSON line in the
//! peers' format (see `shared/peers/`), so `bench/peers.sh` can put drape in
//! the same table. Example:
//! `cargo run --release -p drape --example peer_scene -- --scene 1 --n 128 --threads 2 --substeps 2000`
//! Options: --scene 1|2|3|4, --n N, --threads T, --substeps S, --sim-time T [s]
//! (overrides --substeps), --warmup W, --marbles off|back-up|separate
//! (scene 2, default back-up), --obj FILE (final mesh), --json FILE (append).
//! Scene 3 is the stiff drape (scene 1's cloth at --membrane, --shear and
//! --bend moduli [N/m]); any scene takes --integrator NAME, --dt DT [s], and
//! for an implicit integrator --tolerance and --max-iterations. Scene 1
//! takes --colliders LIST (sphere, moving-sphere, box, plane; default the
//! lone sphere) for the speed of the general collider paths, or --mesh
//! (its cloth as a mesh of the same vertices: the mesh cloths' path).
//! Scene 4 is a garment: a 29k-vertex skirt on a mesh body above a floor.
//! To time two builds against each other, alternate their binaries
//! (`bench/ab.sh`).

#[path = "../benches/common/peer_scenes.rs"]
mod peer_scenes;

use drape::*;
use peer_scenes::Marbles;
use std::io::Write;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let opt = |name: &str| args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).cloned();
    let num = |name: &str, default: f64| opt(name).map(|s| s.parse::<f64>().unwrap_or_else(|_| panic!("{name}: expected a number, got {s}"))).unwrap_or(default);
    let scene = num("--scene", 1.0) as u32;
    let n = num("--n", 64.0) as u32;
    let threads = num("--threads", 2.0) as usize;
    let warmup = num("--warmup", 20.0) as u64;
    let marbles = if scene == 2 { Marbles::parse(&opt("--marbles").unwrap_or("back-up".into())).expect("--marbles: off, back-up or separate") } else { Marbles::Off };
    rayon::ThreadPoolBuilder::new().num_threads(threads).build_global().expect("one global thread pool");
    let model = match scene {
        4 => peer_scenes::garment(),
        3 => peer_scenes::stiff_drape(n, num("--membrane", 2e4) as f32, num("--shear", 2e3) as f32, num("--bend", 20.0) as f32),
        1 if args.iter().any(|a| a == "--mesh") => peer_scenes::scene1_mesh(n),
        1 if opt("--colliders").is_some() => peer_scenes::scene1_with(n, &opt("--colliders").unwrap_or_default()).unwrap_or_else(|e| panic!("{e}")),
        _ => peer_scenes::model(scene, n, marbles),
    };
    let dt = num("--dt", if scene == 4 { 1.0 / 12000.0 } else { peer_scenes::dt(n) as f64 }) as f32;
    let vertices = model.vertex_count() as f64;
    let integrator = opt("--integrator").map(|s| Integrator::parse(&s).unwrap_or_else(|| panic!("--integrator: one of {}", Integrator::names()))).unwrap_or_default();
    let sim_time = num("--sim-time", 0.0);
    let total = if sim_time > 0.0 { (sim_time / dt as f64).round() as u64 - warmup } else { num("--substeps", 1000.0) as u64 };
    let mut state = State::new(&model);
    let d = ImplicitSettings::default();
    let implicit = ImplicitSettings { tolerance: num("--tolerance", d.tolerance as f64) as f32, max_iterations: num("--max-iterations", d.max_iterations as f64) as u32 };
    let mut solver = Solver::new(&model, SolverSettings { integrator, implicit, ..SolverSettings::default() });
    let mut solve = SolveStats::default();
    for _ in 0..warmup {
        solver.step(&model, &mut state, &Control::NONE, dt).expect("the benchmark is stable");
    }
    let t0 = Instant::now();
    let (mut max_overlaps, mut most_contacts, mut still_inside) = (0, 0, 0);
    // In batches of 100 steps, as `drape run` steps a frame: one hand-off to the worker threads per batch.
    let mut left = total;
    // Each full batch's rate too: on a shared host the fastest batch shows the code's own speed.
    let mut batch_rates = Vec::new();
    while left > 0 {
        let count = left.min(100);
        let tb = Instant::now();
        let r = solver.steps(&model, &mut state, &Control::NONE, dt, count as u32).expect("the benchmark is stable");
        if count == 100 {
            batch_rates.push(count as f64 * vertices / tb.elapsed().as_secs_f64());
        }
        max_overlaps = max_overlaps.max(r.marbles.most_remaining_pairs);
        (most_contacts, still_inside) = (most_contacts.max(r.contacts.contacts), still_inside.max(r.contacts.still_inside));
        solve.merge(&r.solve);
        left -= count;
    }
    let wall = t0.elapsed().as_secs_f64();
    if std::env::var_os("PEER_SCENE_BATCHES").is_some() {
        eprintln!("batch rates: {:?}", batch_rates.iter().map(|r| format!("{r:.2e}")).collect::<Vec<_>>());
    }
    batch_rates.sort_by(f64::total_cmp);
    let fastest = batch_rates.last().copied().unwrap_or(f64::NAN);
    let median = batch_rates.get(batch_rates.len() / 2).copied().unwrap_or(f64::NAN);
    let p = &state.positions;
    let h = 1.0 / (n - 1) as f32;
    let (mut smax, mut ssum, mut smin, mut count) = (0.0f32, 0.0f64, f32::MAX, 0usize);
    for (s, kind) in model.springs().kind.iter().enumerate() {
        if *kind == drape::SpringKind::Structural {
            // The grids' spacing (what the peers measure against), or a mesh's own rest lengths.
            let rest = if scene == 4 { model.springs().rest[s] } else { h };
            let l = (p[model.springs().a[s] as usize] - p[model.springs().b[s] as usize]).length() / rest;
            (smax, smin, ssum, count) = (smax.max(l), smin.min(l), ssum + l as f64, count + 1);
        }
    }
    let mut json = format!(
        "{{\"peer\": \"drape\", \"version\": \"{}\", \"solver\": \"mass-spring, {integrator:?}\", \"cg_iterations_mean\": {:.2}, \"cg_iterations_max\": {}, \"cg_residual_max\": {:.3e}, \"cg_unconverged\": {}, \"scene\": {scene}, \"n\": {n}, \"threads\": {threads}, \"dt\": {dt}, \"timed_substeps\": {total}, \"timed_wall_s\": {wall:.6}, \"substeps_per_s\": {:.3}, \"vertex_substeps_per_s\": {:.6e}, \"realtime_factor\": {:.5}, \"batch_rate_median\": {median:.6e}, \"batch_rate_fastest\": {fastest:.6e}, \"self_collision\": \"{marbles:?}\", \"finite\": {}, \"struct_stretch_max\": {smax:.6}, \"struct_stretch_mean\": {:.6}, \"struct_compress_min\": {smin:.6}",
        env!("CARGO_PKG_VERSION"),
        solve.mean_iterations(),
        solve.max_iterations,
        solve.max_residual,
        solve.unconverged,
        total as f64 / wall,
        total as f64 * vertices / wall,
        total as f64 * dt as f64 / wall,
        p.iter().all(|x| x.is_finite()),
        ssum / count as f64,
    );
    if scene == 1 || scene == 3 {
        let d: Vec<f32> = p.iter().map(|x| (*x - peer_scenes::SPHERE_CENTRE).length()).collect();
        let min = d.iter().copied().fold(f32::MAX, f32::min);
        let inside = d.iter().filter(|&&x| x < peer_scenes::SPHERE_RADIUS - 1e-6).count();
        json += &format!(", \"min_dist_minus_radius\": {:.6e}, \"n_inside\": {inside}", min - peer_scenes::SPHERE_RADIUS);
    } else if scene == 2 {
        let crossings = drape::intersect::count_self_intersections(p, &model.triangles());
        json += &format!(", \"self_intersections\": {crossings}, \"overlapping_marble_pairs_max\": {max_overlaps}");
    } else {
        json += &format!(", \"vertices\": {vertices}, \"contacts_max\": {most_contacts}, \"still_inside_max\": {still_inside}");
    }
    json += "}";
    println!("{json}");
    if let Some(path) = opt("--json") {
        let mut f = std::fs::OpenOptions::new().create(true).append(true).open(&path).expect("--json: file can be opened");
        writeln!(f, "{json}").expect("--json: file can be written");
    }
    if let Some(path) = opt("--obj") {
        let mut s = String::new();
        for x in p {
            s += &format!("v {} {} {}\n", x.x, x.y, x.z);
        }
        for t in model.triangles() {
            s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        std::fs::write(&path, s).expect("--obj: file can be written");
    }
}
