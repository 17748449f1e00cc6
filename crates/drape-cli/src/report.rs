//! What `drape run` tells about each frame and the whole run: strain and
//! energy, and where the scene has them, contacts with colliders, marble
//! overlaps and self-intersections.

use drape::{Model, SolveStats, State, StepReport};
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
    /// Largest structural strain of any frame (dimensionless).
    pub max_strain: f32,
    /// Most vertices in contact in a frame (at its last step).
    max_contacts: u32,
    /// Deepest penetration found before the response [m].
    max_penetration: f32,
    /// Most vertices left inside a collider after the response.
    max_still_inside: u32,
    /// Most overlapping marble pairs found in a step.
    max_marble_pairs: u32,
    /// Overlapping pairs left after the last step.
    last_remaining_pairs: u32,
    /// Guaranteed contact over the frames this run simulated (a checkpoint
    /// does not keep them): the most of each per step, and every condition
    /// it could not meet.
    guaranteed_stats: drape::contact::GuaranteeStats,
    /// The first condition it could not meet, in words.
    first_unsaved: Option<String>,
    /// Self-intersecting triangle pairs: at the last frame, the most and where.
    last_intersections: usize,
    max_intersections: (usize, u64),
    /// Cloth edges inside a collider (with `--check-intersections` and
    /// colliders): at the last frame, and the most and where, over the
    /// frames this run simulated (a checkpoint does not keep them).
    last_crossings: usize,
    max_crossings: (usize, u64),
    /// The implicit integrator's linear solves over the run (steps 0 when explicit).
    pub solve: SolveStats,
    /// Total and kinetic energy at the end [J].
    pub energy: f64,
    pub kinetic: f64,
    /// The first frame the maxima cover: 0, unless the run was resumed from
    /// a checkpoint that did not carry the totals before it (version 1).
    pub covered_from: u32,
}

impl RunStats {
    pub fn new(model: &Model, state: &State, check_intersections: bool) -> RunStats {
        let mut s = RunStats {
            profile: None,
            colliders: !model.colliders().is_empty(),
            marbles: model.self_collision().is_some(),
            guaranteed: model.contact().is_some(),
            intersections: check_intersections,
            max_strain: state.max_strain(model),
            ..RunStats::default()
        };
        if check_intersections {
            s.last_intersections = drape::intersect::count_self_intersections(&state.positions, &model.triangles());
            s.max_intersections = (s.last_intersections, 0);
            if s.colliders {
                s.last_crossings = drape::intersect::count_collider_crossings(model, &state.positions, state.time);
                s.max_crossings = (s.last_crossings, 0);
            }
        }
        s
    }

    /// Takes the maxima of the frames before a checkpoint at frame `at`
    /// into account (`None`: the checkpoint had none, so they cover `at` on).
    pub fn continue_from(&mut self, at: u32, before: Option<&RunTotals>) {
        let Some(t) = before else {
            self.covered_from = at;
            // `new` counted the state it was given, which is frame `at`.
            self.max_intersections.1 = at as u64;
            return;
        };
        self.max_strain = self.max_strain.max(t.max_strain);
        self.max_contacts = self.max_contacts.max(t.max_contacts);
        self.max_penetration = self.max_penetration.max(t.max_penetration);
        self.max_still_inside = self.max_still_inside.max(t.max_still_inside);
        self.max_marble_pairs = self.max_marble_pairs.max(t.max_marble_pairs);
        // The totals already count frame `at`, the state `new` was given.
        self.max_intersections = (t.max_intersections as usize, t.max_intersections_frame);
    }

    /// The maxima so far, for a checkpoint.
    pub fn totals(&self) -> RunTotals {
        RunTotals {
            max_strain: self.max_strain,
            max_contacts: self.max_contacts,
            max_penetration: self.max_penetration,
            max_still_inside: self.max_still_inside,
            max_marble_pairs: self.max_marble_pairs,
            max_intersections: self.max_intersections.0 as u64,
            max_intersections_frame: self.max_intersections.1,
        }
    }

    /// Records a frame; returns its one-line facts for the progress output
    /// (empty when the scene has nothing beyond the basics).
    pub fn frame(&mut self, frame: u64, model: &Model, state: &State, r: &StepReport) -> String {
        self.steps = state.step;
        self.max_strain = self.max_strain.max(state.max_strain(model));
        let mut parts = Vec::new();
        if r.solve.steps > 0 {
            self.solve.merge(&r.solve);
            parts.push(format!("solve {:.1} iterations/step  residual {:.1e}", r.solve.mean_iterations(), r.solve.max_residual));
        }
        if self.colliders {
            let c = &r.contacts;
            self.max_contacts = self.max_contacts.max(c.contacts);
            self.max_penetration = self.max_penetration.max(c.max_penetration);
            self.max_still_inside = self.max_still_inside.max(c.still_inside);
            parts.push(format!("contacts {}  max penetration {:.3} mm  still inside {}", c.contacts, c.max_penetration * 1e3, c.still_inside));
        }
        if self.marbles {
            let m = &r.marbles;
            self.max_marble_pairs = self.max_marble_pairs.max(m.overlapping_pairs);
            self.last_remaining_pairs = m.remaining_pairs;
            parts.push(format!("marble overlaps {} (moved {}, left {})", m.overlapping_pairs, m.moved, m.remaining_pairs));
        }
        if self.guaranteed {
            let g = &r.guaranteed;
            self.guaranteed_stats.merge(g);
            if self.first_unsaved.is_none() {
                self.first_unsaved = g.first_unsaved.map(|u| format!("{} by t = {:.4} s", u.describe(model), state.time));
            }
            parts.push(format!("pushed: layer pairs {} triangles {}  rounds {}  cut short {}  unsaved {}", g.pushed_pairs, g.pushed_triangles, g.rounds, g.limited, g.unsaved));
        }
        if self.intersections {
            let n = drape::intersect::count_self_intersections(&state.positions, &model.triangles());
            self.last_intersections = n;
            if n > self.max_intersections.0 {
                self.max_intersections = (n, frame);
            }
            parts.push(format!("self-intersections {n}"));
            if self.colliders {
                let n = drape::intersect::count_collider_crossings(model, &state.positions, state.time);
                self.last_crossings = n;
                if n > self.max_crossings.0 {
                    self.max_crossings = (n, frame);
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
    pub fn extra_lines(&self) -> Vec<String> {
        let mut out = Vec::new();
        let s = &self.solve;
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
                self.max_contacts,
                self.max_penetration * 1e3,
                self.max_still_inside
            ));
        }
        if self.marbles {
            out.push(format!(
                "marbles: at most {} overlapping pairs found in a step, {} left after the last step",
                self.max_marble_pairs, self.last_remaining_pairs
            ));
        }
        if self.guaranteed {
            let g = &self.guaranteed_stats;
            let first = self.first_unsaved.as_ref().map_or(String::new(), |w| format!(" (the first: {w})"));
            out.push(format!(
                "guaranteed contact: at most {} layer pairs and {} triangles off colliders pushed apart in a step, at most {} rounds, at most {} vertices cut short; {} conditions a pinned or held vertex or a moving collider broke{first}",
                g.pushed_pairs, g.pushed_triangles, g.rounds, g.limited, g.unsaved
            ));
        }
        if self.intersections {
            out.push(format!(
                "self-intersecting triangle pairs: {} at the end, at most {} (frame {})",
                self.last_intersections, self.max_intersections.0, self.max_intersections.1
            ));
            if self.colliders {
                out.push(format!(
                    "cloth edges inside colliders (deeper than 1 % of their length): {} at the end, at most {} (frame {}) of the frames this run simulated",
                    self.last_crossings, self.max_crossings.0, self.max_crossings.1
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
        println!("{}", match t.covered_from {
            0 => format!("maxima below over all frames 0..={}", timing.frames),
            from => format!("maxima below over frames {from}..={} only: the checkpoint is from a drape that did not keep them", timing.frames),
        });
    }
    println!("max strain {:.2} %, energy at the end {:.6} J (kinetic {:.6} J)", t.max_strain * 100.0, t.energy, t.kinetic);
    for line in t.extra_lines() {
        println!("{line}");
    }
    if t.solve.unconverged > 0 {
        let i = scene.solver.implicit;
        eprintln!(
            "warning: the implicit solve stopped above its tolerance {:e} in {} of {} steps (largest residual {:.2e}): raise simulation.max_iterations (now {}) or take more substeps",
            i.tolerance, t.solve.unconverged, t.solve.steps, t.solve.max_residual, i.max_iterations
        );
    }
    println!("wrote {} {} file(s) to {}", out.written().len(), format.name().to_uppercase(), out.path().display());
}
