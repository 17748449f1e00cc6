//! What `drape run` tells about each frame and the whole run: strain and
//! energy, and where the scene has them, contacts with colliders, marble
//! overlaps and self-intersections.

use drape::{Model, State, StepReport};
use drape_io::checkpoint::RunTotals;
use drape_io::{Format, OutputDir, Scene};

/// Per-frame facts gathered over a run.
#[derive(Default)]
pub struct RunStats {
    /// Phase times (`--profile`).
    pub profile: Option<crate::profile_report::RunProfile>,
    colliders: bool,
    marbles: bool,
    guaranteed: bool,
    intersections: bool,
    pub steps: u64,
    /// The maxima and sums over frames, as a checkpoint keeps them.
    pub totals: RunTotals,
    /// Overlapping pairs left after the last step.
    last_remaining_pairs: u32,
    /// Self-intersecting triangle pairs and cloth edges inside a collider
    /// at the last frame (with `--check-intersections`).
    last_intersections: usize,
    last_crossings: usize,
    /// Total and kinetic energy at the end [J].
    pub energy: f64,
    pub kinetic: f64,
}

impl RunStats {
    pub fn new(model: &Model, state: &State, check_intersections: bool) -> RunStats {
        let mut s = RunStats {
            profile: None,
            colliders: !model.colliders().is_empty(),
            marbles: model.self_collision().is_some(),
            guaranteed: model.contact().is_some(),
            intersections: check_intersections,
            totals: RunTotals::new(model, state),
            ..RunStats::default()
        };
        if check_intersections {
            s.last_intersections = drape::intersect::count_self_intersections(&state.positions, &model.triangles());
            s.totals.max_intersections = s.last_intersections as u64;
            if s.colliders {
                s.last_crossings = drape::intersect::count_collider_crossings(model, &state.positions, state.time);
                s.totals.max_crossings = s.last_crossings as u64;
            }
        }
        s
    }

    /// Takes the totals of the frames before a checkpoint at frame `at`
    /// into account (`None`: the checkpoint had none, so they count from `at`).
    pub fn continue_from(&mut self, at: u32, before: Option<&RunTotals>) {
        // `new` counted the state it was given, which is frame `at`; so do the totals.
        let now = self.totals;
        self.totals = match before {
            None => RunTotals { maxima_from: at, counted_from: at, max_intersections_frame: at as u64, max_crossings_frame: at as u64, ..now },
            Some(t) if t.counted_from == at => RunTotals { max_strain: t.max_strain.max(now.max_strain), max_crossings: now.max_crossings, max_crossings_frame: at as u64, ..*t },
            Some(t) => RunTotals { max_strain: t.max_strain.max(now.max_strain), ..*t },
        };
    }

    /// Records a frame; returns its one-line facts for the progress output
    /// (empty when the scene has nothing beyond the basics).
    pub fn frame(&mut self, frame: u64, model: &Model, state: &State, r: &StepReport) -> String {
        self.steps = state.step;
        self.totals.record(model, state, r);
        let mut parts = Vec::new();
        if r.solve.steps > 0 {
            parts.push(format!("solve {:.1} iterations/step  residual {:.1e}", r.solve.mean_iterations(), r.solve.max_residual));
        }
        if self.colliders {
            let c = &r.contacts;
            parts.push(format!("contacts {}  max penetration {:.3} mm  still inside {}", c.contacts, c.max_penetration * 1e3, c.still_inside));
        }
        if self.marbles {
            let m = &r.marbles;
            self.last_remaining_pairs = m.remaining_pairs;
            parts.push(format!("marble overlaps {} (moved {}, left {})", m.overlapping_pairs, m.moved, m.remaining_pairs));
        }
        if self.guaranteed {
            let g = &r.guaranteed;
            parts.push(format!("pushed: layer pairs {} triangles {}  rounds {}  cut short {}  unsaved {}", g.pushed_pairs, g.pushed_triangles, g.rounds, g.limited, g.unsaved));
        }
        if self.intersections {
            let n = drape::intersect::count_self_intersections(&state.positions, &model.triangles());
            self.last_intersections = n;
            if n as u64 > self.totals.max_intersections {
                (self.totals.max_intersections, self.totals.max_intersections_frame) = (n as u64, frame);
            }
            parts.push(format!("self-intersections {n}"));
            if self.colliders {
                let n = drape::intersect::count_collider_crossings(model, &state.positions, state.time);
                self.last_crossings = n;
                if n as u64 > self.totals.max_crossings {
                    (self.totals.max_crossings, self.totals.max_crossings_frame) = (n as u64, frame);
                }
                parts.push(format!("edges inside colliders {n}"));
            }
        }
        parts.join("  ")
    }

    pub fn finish(&mut self, model: &Model, state: &State) {
        self.energy = state.total_energy(model);
        self.kinetic = state.kinetic_energy(model);
    }

    /// Summary lines beyond the basics.
    pub fn extra_lines(&self, model: &Model) -> Vec<String> {
        let mut out = Vec::new();
        let s = &self.totals.solve;
        if s.steps > 0 {
            out.push(format!(
                "linear solve: {:.1} conjugate gradient iterations per step (at most {}), largest final residual {:.2e}, {} of {} steps stopped at the iteration cap; at most {} vertices held on colliders by the solve",
                s.mean_iterations(),
                s.max_iterations,
                s.max_residual,
                s.unconverged,
                s.steps,
                s.contacts
            ));
        }
        if self.colliders {
            out.push(format!(
                "contacts: at most {} vertices in a frame, deepest penetration before the response {:.3} mm, at most {} vertices still inside after it",
                self.totals.max_contacts,
                self.totals.max_penetration * 1e3,
                self.totals.max_still_inside
            ));
        }
        if self.marbles {
            out.push(format!(
                "marbles: at most {} overlapping pairs found in a step, {} left after the last step",
                self.totals.max_marble_pairs, self.last_remaining_pairs
            ));
        }
        if self.guaranteed {
            let g = &self.totals.guaranteed;
            let first = self.totals.first_unsaved(model).map_or(String::new(), |(what, t)| format!(" (the first: {what} by t = {t:.4} s)"));
            out.push(format!(
                "guaranteed contact: at most {} layer pairs and {} triangles off colliders pushed apart in a step, at most {} rounds, at most {} vertices cut short; {} conditions a pinned or held vertex or a moving collider broke{first}",
                g.pushed_pairs, g.pushed_triangles, g.rounds, g.limited, g.unsaved
            ));
        }
        if self.intersections {
            out.push(format!(
                "self-intersecting triangle pairs: {} at the end, at most {} (frame {})",
                self.last_intersections, self.totals.max_intersections, self.totals.max_intersections_frame
            ));
            if self.colliders {
                out.push(format!(
                    "cloth edges inside colliders (deeper than 1 % of their length): {} at the end, at most {} (frame {})",
                    self.last_crossings, self.totals.max_crossings, self.totals.max_crossings_frame
                ));
            }
        }
        out
    }
}

/// The summary on stdout at the end of a run (or of its resumed part, from
/// frame `first`).
pub fn summary(scene: &Scene, format: Format, out: &OutputDir, t: &RunStats, wall: f64, first: u32) {
    let timing = scene.timing;
    let frames = timing.frames - first;
    let steps = frames as u64 * timing.substeps as u64;
    let resumed = if first > 0 { format!(", resumed at frame {first}") } else { String::new() };
    println!(
        "{}: {} frames{resumed}, {:.3} s simulated in {} steps of {:.4} ms ({})",
        scene.name,
        frames,
        frames as f64 / timing.fps as f64,
        steps,
        timing.clock().step_dt() as f64 * 1e3,
        scene.solver.integrator.name()
    );
    println!("wall time {:.2} s, {:.0} steps/s", wall, steps as f64 / wall.max(1e-9));
    if first > 0 {
        let (maxima, counted, last) = (t.totals.maxima_from, t.totals.counted_from, timing.frames);
        let older = "the run was resumed from a checkpoint of a drape that did not keep them";
        println!("{}", match (maxima, counted) {
            (0, 0) => format!("maxima below over all frames 0..={last}"),
            (0, from) => format!("maxima below over all frames 0..={last}, the solve, guaranteed-contact and collider-crossing figures over frames {from}..={last} only: {older}"),
            (from, _) => format!("maxima below over frames {from}..={last} only: {older}"),
        });
    }
    println!("max strain {:.2} %, energy at the end {:.6} J (kinetic {:.6} J)", t.totals.max_strain * 100.0, t.energy, t.kinetic);
    for line in t.extra_lines(&scene.model) {
        println!("{line}");
    }
    if t.totals.solve.unconverged > 0 {
        let i = scene.solver.implicit;
        eprintln!(
            "warning: the implicit solve stopped above its tolerance {:e} in {} of {} steps (largest residual {:.2e}): raise simulation.max_iterations (now {}) or take more substeps",
            i.tolerance, t.totals.solve.unconverged, t.totals.solve.steps, t.totals.solve.max_residual, i.max_iterations
        );
    }
    println!("wrote {} {} file(s) to {}", out.written().len(), format.name().to_uppercase(), out.path().display());
}
