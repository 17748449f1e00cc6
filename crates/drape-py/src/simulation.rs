//! `drape.Simulation`: a scene's model, its solver and its state, stepped
//! from Python with the GIL released.

use crate::arrays;
use crate::control::Control;
use crate::errors::{SimulationError, export_error, step_error, value_error};
use crate::recording::Recording;
use drape::collide::Pose;
use drape::self_collision::MarbleSettings;
use drape::{ColliderControl, MarbleControl, Solver, State, StepError, StepReport, Vec3};
use drape_io::Scene;
use drape_io::checkpoint::RunTotals;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A running simulation of one scene (from drape.load_scene,
/// drape.SceneBuilder.build or drape.resume).
///
/// Units are SI: metres, seconds, kilograms. `positions` and `velocities`
/// are read-only (N, 3) float32 numpy views of the state after the last
/// call, without copying; they stay valid (they keep the simulation alive)
/// and show each new state in place. Assigning an array copies it in.
#[pyclass(module = "drape._drape", weakref)]
pub struct Simulation {
    pub(crate) scene: Scene,
    pub(crate) solver: Solver,
    pub(crate) state: State,
    control: Py<Control>,
    /// What Python's views show: a copy of the state after each call, in
    /// buffers that never move (the solver swaps its own).
    positions: Box<[Vec3]>,
    velocities: Box<[Vec3]>,
    /// Frames advanced by `frame()` (a resumed run starts at its checkpoint's).
    pub(crate) frame: u32,
    /// The report of the last call.
    last: StepReport,
    pub(crate) totals: RunTotals,
    pub(crate) recording: Option<Recording>,
    /// Each collider's pose where a Control put it last (None: its motion's).
    placed: Vec<Option<Pose>>,
    /// The marble settings `Control.marbles = True` switches on, or why there are none.
    marbles: Result<MarbleSettings, String>,
    /// The run's last frame: the scene's, or record()'s / resume()'s.
    pub(crate) run_frames: u32,
    /// Why the simulation cannot go on (it blew up).
    failed: Option<String>,
}

impl Simulation {
    /// A simulation at time 0; what loading repaired goes to Python's warnings.
    pub fn new(py: Python<'_>, scene: Scene, threads: Option<usize>) -> PyResult<Simulation> {
        for w in &scene.warnings {
            PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyUserWarning>(), &std::ffi::CString::new(w.as_str()).unwrap_or_default(), 1)?;
        }
        let mut solver = Solver::new(&scene.model, scene.solver);
        if let Some(n) = threads {
            if n == 0 {
                return Err(value_error("threads: expected a positive number"));
            }
            solver = solver.with_threads(n).map_err(|e| value_error(e.to_string()))?;
        }
        let state = State::new(&scene.model);
        let marbles = match scene.model.self_collision() {
            Some(s) => Ok(s.clone()),
            None => MarbleSettings::default().validated(&scene.model).map_err(|e| e.to_string()),
        };
        let control = Py::new(py, Control::for_model(&scene.model))?;
        let totals = RunTotals::new(&scene.model, &state);
        let scene_frames = scene.timing.frames;
        Ok(Simulation {
            positions: state.positions.clone().into_boxed_slice(),
            velocities: state.velocities.clone().into_boxed_slice(),
            placed: vec![None; scene.model.colliders().len()],
            scene,
            solver,
            state,
            control,
            frame: 0,
            last: StepReport::default(),
            totals,
            recording: None,
            marbles,
            run_frames: scene_frames,
            failed: None,
        })
    }

    /// Puts `state` in (a resumed run's), with the frame it is at.
    pub(crate) fn restore(&mut self, state: State, frame: u32) {
        self.state = state;
        self.frame = frame;
        self.publish();
    }

    fn publish(&mut self) {
        self.positions.copy_from_slice(&self.state.positions);
        self.velocities.copy_from_slice(&self.state.velocities);
    }

    /// `n` steps of the scene's step length under `control`: held vertices
    /// and moved colliders go in a straight line to their targets over the
    /// `n` steps.
    fn advance(&mut self, control: &Control, n: u32) -> Result<StepReport, StepError> {
        let model = &self.scene.model;
        let dt = self.scene.timing.clock().step_dt();
        for &i in &control.released {
            self.placed[i] = None;
        }
        let idle = control.held.is_empty() && control.poses.is_empty() && control.disabled.is_empty() && control.marbles.is_none() && self.placed.iter().all(Option::is_none);
        if idle {
            return self.solver.steps(model, &mut self.state, &drape::Control::NONE, dt, n);
        }
        let held: Vec<(u32, Vec3, Vec3)> = control.held.iter().map(|(&v, &target)| (v, self.state.positions.get(v as usize).copied().unwrap_or(target), target)).collect();
        let moves: Vec<(usize, Pose, Pose)> = control.poses.iter().map(|(&i, &to)| (i, self.placed[i].unwrap_or_else(|| model.colliders()[i].pose_at(self.state.time)), to)).collect();
        let mut c = drape::Control {
            marbles: match control.marbles {
                None => MarbleControl::AsModel,
                Some(false) => MarbleControl::Off,
                Some(true) => MarbleControl::On(self.marbles.clone().map_err(|why| StepError::InvalidControl(format!("marbles: {why}")))?),
            },
            ..drape::Control::default()
        };
        let mut total = StepReport::default();
        for k in 0..n {
            let (f0, f1) = (k as f32 / n as f32, (k + 1) as f32 / n as f32);
            c.held.clear();
            c.held.extend(held.iter().map(|&(v, a, b)| (v, a.lerp(b, f1))));
            c.colliders.clear();
            c.colliders.extend((0..model.colliders().len()).map(|i| ColliderControl {
                enabled: !control.disabled.contains(&i),
                poses: match moves.iter().find(|m| m.0 == i) {
                    Some(&(_, a, b)) => Some((lerp(a, b, f0), lerp(a, b, f1))),
                    None => self.placed[i].map(|p| (p, p)),
                },
            }));
            let r = self.solver.steps(model, &mut self.state, &c, dt, 1)?;
            total.merge(&r);
        }
        for (i, _, to) in moves {
            self.placed[i] = Some(to);
        }
        Ok(total)
    }

    /// Steps with the GIL released; a blow-up keeps the last good state in
    /// the views and stops the simulation.
    fn run_steps(slf: &Bound<'_, Self>, n: Option<u32>) -> PyResult<Py<PyDict>> {
        let py = slf.py();
        let mut guard = slf.try_borrow_mut().map_err(|_| busy())?;
        let this = &mut *guard;
        if let Some(why) = &this.failed {
            return Err(SimulationError::new_err(format!("{why}; this simulation cannot go on: load the scene again")));
        }
        let is_frame = n.is_none();
        if !is_frame && this.recording.is_some() {
            return Err(value_error("step(): a recorded run advances by frame(), so that its frames and checkpoints fall on frame times"));
        }
        let n = n.unwrap_or(this.scene.timing.substeps);
        if n == 0 {
            return this.stats_dict(py);
        }
        let control = this.control.borrow(py).clone();
        let result = py.detach(|| this.advance(&control, n));
        match result {
            Ok(report) => {
                this.last = report;
                this.publish();
                if is_frame {
                    this.frame += 1;
                    this.run_frames = this.run_frames.max(this.frame);
                    this.count_frame();
                    let frame = this.frame;
                    if let Some(rec) = &mut this.recording {
                        let written = py.detach(|| rec.frame(&this.scene, &this.state, frame, &this.totals));
                        if let Err(e) = written {
                            rec.abort();
                            this.recording = None;
                            return Err(export_error(e));
                        }
                    }
                }
                this.stats_dict(py)
            }
            Err(e) => {
                if matches!(e, StepError::BlowUp { .. }) {
                    this.failed = Some(e.to_string());
                    // As the CLI: a failed run leaves no files behind.
                    if let Some(mut rec) = this.recording.take() {
                        rec.abort();
                    }
                }
                Err(step_error(py, e))
            }
        }
    }

    fn count_frame(&mut self) {
        self.totals.record(&self.scene.model, &self.state, &self.last);
    }

    fn stats_dict(&self, py: Python<'_>) -> PyResult<Py<PyDict>> {
        let (r, d) = (&self.last, PyDict::new(py));
        d.set_item("frame", self.frame)?;
        d.set_item("time", self.state.time)?;
        d.set_item("step", self.state.step)?;
        d.set_item("contacts", r.contacts.contacts)?;
        d.set_item("max_penetration", r.contacts.max_penetration)?;
        d.set_item("still_inside", r.contacts.still_inside)?;
        d.set_item("marble_pairs", r.marbles.overlapping_pairs)?;
        d.set_item("marble_pairs_left", r.marbles.most_remaining_pairs)?;
        d.set_item("contact_pairs_pushed", r.guaranteed.pushed_pairs)?;
        d.set_item("contact_triangles_pushed", r.guaranteed.pushed_triangles)?;
        d.set_item("contact_rounds", r.guaranteed.rounds)?;
        d.set_item("contact_cut_short", r.guaranteed.limited)?;
        d.set_item("contact_unsaved", r.guaranteed.unsaved)?;
        d.set_item("contact_first_unsaved", r.guaranteed.first_unsaved.map(|u| u.describe(&self.scene.model)))?;
        d.set_item("solve_steps", r.solve.steps)?;
        d.set_item("solve_iterations", r.solve.iterations)?;
        d.set_item("solve_max_residual", r.solve.max_residual)?;
        d.set_item("solve_unconverged", r.solve.unconverged)?;
        d.set_item("max_strain", self.state.max_strain(&self.scene.model))?;
        d.set_item("kinetic_energy", self.state.kinetic_energy(&self.scene.model))?;
        Ok(d.unbind())
    }
}

/// Another thread holds the simulation (it is stepping there).
fn busy() -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err("the simulation is stepping in another thread; wait for that call to return")
}

/// The pose a fraction `f` of the way from `a` to `b`.
fn lerp(a: Pose, b: Pose, f: f32) -> Pose {
    Pose::new(a.translation.lerp(b.translation, f), a.rotation.slerp(b.rotation, f))
}

#[pymethods]
impl Simulation {
    /// Takes `n` steps of the scene's step length (1 / (fps × substeps) s)
    /// with the GIL released, and returns their statistics (see `stats`).
    /// Raises drape.SimulationError if the blow-up guard stops a step.
    #[pyo3(signature = (n = 1))]
    fn step(slf: &Bound<'_, Self>, n: u32) -> PyResult<Py<PyDict>> {
        Simulation::run_steps(slf, Some(n))
    }

    /// Advances one output frame (the scene's substeps), writes it to the
    /// run folder when recording, and returns the frame's statistics.
    fn frame(slf: &Bound<'_, Self>) -> PyResult<Py<PyDict>> {
        Simulation::run_steps(slf, None)
    }

    /// The statistics of the last step() or frame() call: contacts (vertices
    /// in contact at the last step), max_penetration [m], still_inside,
    /// marble_pairs, marble_pairs_left, guaranteed contact's pairs and
    /// triangles pushed, rounds, vertices cut short, unsaved conditions and
    /// the first of them in words (None when there was none), the implicit
    /// solve's steps, iterations, max relative residual and unconverged
    /// steps, max_strain, kinetic_energy [J], frame, time [s], step.
    #[getter]
    fn stats(&self, py: Python<'_>) -> PyResult<Py<PyDict>> {
        self.stats_dict(py)
    }

    /// Totals over the frames so far (as the CLI's summary, and kept by a
    /// checkpoint): max_strain, max_contacts, max_penetration [m],
    /// max_still_inside, max_marble_pairs; the implicit solve's steps,
    /// iterations, most iterations of a step, largest residual and
    /// unconverged steps; guaranteed contact's most pairs and triangles
    /// pushed, rounds and vertices cut short in a step, its unsaved
    /// conditions, the first of them in words and the time [s] of the frame
    /// that reported it (None when there was none); maxima_from and
    /// counted_from, the first frames the maxima and the solve and
    /// guaranteed-contact figures cover (0 unless resumed from a checkpoint
    /// of an older drape).
    #[getter]
    fn totals(&self, py: Python<'_>) -> PyResult<Py<PyDict>> {
        let (t, d) = (&self.totals, PyDict::new(py));
        d.set_item("max_strain", t.max_strain)?;
        d.set_item("max_contacts", t.max_contacts)?;
        d.set_item("max_penetration", t.max_penetration)?;
        d.set_item("max_still_inside", t.max_still_inside)?;
        d.set_item("max_marble_pairs", t.max_marble_pairs)?;
        d.set_item("solve_steps", t.solve.steps)?;
        d.set_item("solve_iterations", t.solve.iterations)?;
        d.set_item("solve_max_iterations", t.solve.max_iterations)?;
        d.set_item("solve_max_residual", t.solve.max_residual)?;
        d.set_item("solve_unconverged", t.solve.unconverged)?;
        let g = &t.guaranteed;
        d.set_item("contact_pairs_pushed", g.pushed_pairs)?;
        d.set_item("contact_triangles_pushed", g.pushed_triangles)?;
        d.set_item("contact_rounds", g.rounds)?;
        d.set_item("contact_cut_short", g.limited)?;
        d.set_item("contact_unsaved", g.unsaved)?;
        let first = t.first_unsaved(&self.scene.model);
        d.set_item("contact_first_unsaved", first.as_ref().map(|f| f.0.clone()))?;
        d.set_item("contact_first_unsaved_time", first.map(|f| f.1))?;
        d.set_item("maxima_from", t.maxima_from)?;
        d.set_item("counted_from", t.counted_from)?;
        Ok(d.unbind())
    }

    /// Vertex positions [m]: a read-only (N, 3) float32 view, no copy.
    #[getter]
    fn get_positions<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let data: *const [Vec3] = &*slf.try_borrow().map_err(|_| busy())?.positions;
        // SAFETY: `slf` owns the boxed buffer, which never moves.
        Ok(unsafe { arrays::view(&*data, slf.clone().into_any()) })
    }
    #[setter]
    fn set_positions(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = arrays::points(value, "positions", Some(self.state.positions.len()))?;
        self.state.positions.copy_from_slice(&p);
        self.publish();
        Ok(())
    }

    /// Vertex velocities [m/s]: a read-only (N, 3) float32 view, no copy.
    #[getter]
    fn get_velocities<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let data: *const [Vec3] = &*slf.try_borrow().map_err(|_| busy())?.velocities;
        // SAFETY: as for positions.
        Ok(unsafe { arrays::view(&*data, slf.clone().into_any()) })
    }
    #[setter]
    fn set_velocities(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = arrays::points(value, "velocities", Some(self.state.velocities.len()))?;
        self.state.velocities.copy_from_slice(&v);
        self.publish();
        Ok(())
    }

    /// The run-time inputs (drape.Control): held vertices, moved colliders.
    #[getter]
    fn control(&self, py: Python<'_>) -> Py<Control> {
        self.control.clone_ref(py)
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self) -> f64 {
        self.state.time
    }
    /// Steps taken since time 0.
    #[getter]
    fn steps(&self) -> u64 {
        self.state.step
    }
    /// Frames advanced by frame() (for a resumed run, counted from time 0).
    #[getter]
    fn frame_index(&self) -> u32 {
        self.frame
    }
    /// The scene's last frame ([simulation] frames, or record()'s / resume()'s `frames`).
    #[getter]
    fn frames(&self) -> u32 {
        self.run_frames
    }
    /// The fingerprint of the model, solver settings and step that a
    /// checkpoint records: equal for simulations that step alike.
    #[getter]
    fn model_fingerprint(&self) -> u64 {
        drape_io::checkpoint::fingerprint(&self.scene)
    }
    /// Output frames per second [1/s].
    #[getter]
    fn fps(&self) -> f32 {
        self.scene.timing.fps
    }
    /// Steps per frame.
    #[getter]
    fn substeps(&self) -> u32 {
        self.scene.timing.substeps
    }
    /// The step length [s].
    #[getter]
    fn dt(&self) -> f32 {
        self.scene.timing.clock().step_dt()
    }
    #[getter]
    fn vertex_count(&self) -> usize {
        self.state.positions.len()
    }
    /// The scene's name (file stem or built-in name).
    #[getter]
    fn name(&self) -> &str {
        &self.scene.name
    }
    /// The scene file text this simulation was built from (with overrides
    /// applied, or written by the builder).
    #[getter]
    fn scene_text(&self) -> &str {
        &self.scene.source.text
    }
    /// Worker threads of this simulation's solver.
    #[getter]
    fn threads(&self) -> usize {
        self.solver.threads()
    }
    /// The cloths' triangles, (F, 3) int32 (a copy).
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        let rows: Vec<Vec<i32>> = self.scene.model.triangles().iter().map(|t| t.iter().map(|&i| i as i32).collect()).collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| value_error(e.to_string()))
    }
    /// Rest positions [m], (N, 3) float32 (a copy).
    #[getter]
    fn rest_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let p = self.scene.model.rest_positions();
        PyArray1::from_iter(py, p.iter().flat_map(|v| v.to_array())).reshape([p.len(), 3])
    }
    /// Vertex masses [kg], (N,) float32 (a copy).
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, self.scene.model.mass())
    }
    /// Kinetic + gravitational + spring energy [J].
    fn energy(&self) -> f64 {
        self.state.total_energy(&self.scene.model)
    }

    /// Starts writing this simulation's frames into the folder `out` as the
    /// CLI's `drape run` does: frame 0 now, then one file per frame() (obj,
    /// ply) or one animation.glb at finish(); a checkpoint every
    /// `checkpoint_every` frames (0: none) and at the last, so that
    /// drape.resume(out) — or `drape resume out` — continues bit for bit.
    /// `frames`: the run's last frame (default the scene's). Refuses a
    /// folder holding another run's checkpoint unless `force`. While
    /// recording, step() is refused (frames fall on frame times); a
    /// checkpoint holds the scene and the state, not the Control.
    #[pyo3(signature = (out, format = None, frames = None, checkpoint_every = 0, force = false))]
    fn record(&mut self, py: Python<'_>, out: PathBuf, format: Option<String>, frames: Option<u32>, checkpoint_every: u32, force: bool) -> PyResult<()> {
        if self.frame != 0 || self.state.step != 0 {
            return Err(value_error("record(): a run folder starts at frame 0; call it before stepping (or continue a recorded run with drape.resume)"));
        }
        let (scene, state) = (&self.scene, &self.state);
        let frames = frames.unwrap_or(scene.timing.frames);
        self.recording = Some(py.detach(|| Recording::start(scene, state, &out, format.as_deref(), frames, checkpoint_every, force))?);
        self.run_frames = frames;
        Ok(())
    }

    /// Writes a checkpoint into the run folder now.
    fn checkpoint(&mut self, py: Python<'_>) -> PyResult<PathBuf> {
        let rec = self.recording.as_mut().ok_or_else(|| value_error("checkpoint(): not recording (call record(out) first)"))?;
        let (scene, state, frame, totals) = (&self.scene, &self.state, self.frame, &self.totals);
        py.detach(|| rec.checkpoint(scene, state, frame, totals)).map_err(export_error)
    }

    /// Ends the recording: writes what the format keeps for the end (the
    /// GLB file). Returns the run folder.
    fn finish(&mut self, py: Python<'_>) -> PyResult<PathBuf> {
        let mut rec = self.recording.take().ok_or_else(|| value_error("finish(): not recording (call record(out) first)"))?;
        py.detach(|| rec.finish()).map_err(export_error)?;
        Ok(rec.out.path().to_path_buf())
    }

    /// The run folder being written, if recording.
    #[getter]
    fn out(&self) -> Option<PathBuf> {
        self.recording.as_ref().map(|r| r.out.path().to_path_buf())
    }

    fn __repr__(&self) -> String {
        format!("Simulation({:?}, {} vertices, t = {:.6} s, frame {})", self.scene.name, self.state.positions.len(), self.state.time, self.frame)
    }
}
