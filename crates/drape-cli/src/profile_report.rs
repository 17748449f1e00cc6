//! `drape run --profile`: where the time of the run went, phase by phase.

use drape::{Parts, Profile};
use std::time::Duration;

/// Evaluations of each part timed apart, of which the median is printed.
pub const PARTS_REPS: usize = 50;

/// The phase times of a run, gathered by the session.
#[derive(Debug, Clone, Default)]
pub struct RunProfile {
    pub steps: Profile,
    /// Writing the frames (the exporter).
    pub output: Duration,
    /// The `--render` film and the per-frame statistics.
    pub other: Duration,
    /// The parts of a step measured apart on the final state.
    pub parts: Parts,
    pub vertices: usize,
    /// Worker threads the solver ran on.
    pub threads: usize,
}

/// Prints the profile as a table on standard output.
pub fn print(p: &RunProfile) {
    let s = &p.steps;
    let steps = s.steps.max(1) as f64;
    let total = (s.total() + p.output + p.other).as_secs_f64().max(1e-12);
    let fused = if s.fused_contacts { "forces + integration + object response (fused)" } else { "forces + integration" };
    println!("profile of {} steps of {} vertices on {} thread(s):", s.steps, p.vertices, p.threads);
    println!("  {:<48} {:>9} {:>7} {:>11}", "phase", "total s", "share", "µs/step");
    let rows = [
        ("setup (pin targets, collider poses)", s.setup),
        (fused, s.forces_and_integration),
        ("object collisions (separate pass)", s.object_collisions),
        ("marbles (neighbour search + response)", s.marbles),
        ("guaranteed contact (proximity + fail-safe)", s.guaranteed_contact),
        ("blow-up guard", s.guard),
        ("output (writing frames)", p.output),
        ("statistics and film", p.other),
    ];
    for (name, d) in rows {
        let t = d.as_secs_f64();
        println!("  {:<48} {:>9.3} {:>6.1}% {:>11.2}", name, t, 100.0 * t / total, t * 1e6 / steps);
        if name == fused && s.linear_solve > Duration::ZERO {
            let t = s.linear_solve.as_secs_f64();
            println!("  {:<48} {:>9.3} {:>6.1}% {:>11.2}", "  of which the implicit step (forces, assembly, CG)", t, 100.0 * t / total, t * 1e6 / steps);
        }
    }
    let per_step = (s.total().as_secs_f64() / steps).max(1e-12);
    println!("  {:<48} {:>9.3e}", "vertex-steps per second (stepping only)", p.vertices as f64 / per_step);
    let q = &p.parts;
    println!(
        "  parts run apart on the final state (median of {PARTS_REPS}): forces {:.1} µs, integration {:.1} µs, object response {:.1} µs",
        q.forces.as_secs_f64() * 1e6,
        q.integration.as_secs_f64() * 1e6,
        q.object_collisions.as_secs_f64() * 1e6
    );
}
