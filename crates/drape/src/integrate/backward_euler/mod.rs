//! Backward (implicit) Euler, linearised once per step (Baraff & Witkin
//! 1998): (M − h·∂f/∂v − h²·∂f/∂x)·Δv = h·(f₀ + h·∂f/∂x·v₀), then
//! v' = v + Δv, x' = x + h·v'. The springs' Jacobians, their transverse
//! part clamped ([`system`]), and the drag's make the matrix symmetric
//! positive definite: no spring stiffness or step length makes the linear
//! step grow. What long steps cost is numerical damping, and artefacts where
//! the cloth turns far within a step (one linearisation pulls each spring
//! along its start-of-step direction: keep g·h² well under the edge length
//! near pins). The aerodynamic force is explicit and bounds the step of a
//! light cloth in strong wind.
//!
//! The system is solved by conjugate gradients preconditioned by an
//! aggregation multigrid V-cycle ([`multigrid`]; block Jacobi for a model
//! too small for one). Kinematic vertices (pins, held) are filtered out with
//! Δv = 0, their velocity over the step being set by the solver beforehand.
//! A free vertex resting on a collider at the start of the step and pressed
//! into it is a filtered constraint too (Baraff & Witkin's §5): its normal
//! velocity is the surface's, so the springs around it see it held up (with
//! guaranteed contact, so is a vertex whose triangle rests on a collider with
//! its inside, over an edge or on a rod, along that contact's normal and
//! without friction, which the contact push applies);
//! after the solve its tangential velocity is slowed by its collider's
//! response, Coulomb friction bounded by the normal impulse the constraint
//! applied, and where that holds it, the step is solved again with it held
//! in every direction, so its neighbours know it stays. Other contacts are
//! resolved afterwards by the solver, on the end-of-step positions, as for
//! the other integrators.

mod multigrid;
mod system;

use super::{Advanced, Registration, SolveStats, Step, TimeStepper};
use crate::forces::{ForceLayout, Forces, Inputs};
use crate::model::Model;
use crate::parallel;
use crate::solver::SolverSettings;
use crate::state::State;
use glam::Vec3;
use multigrid::Multigrid;
use system::{CHUNK, Rows};

pub(super) const REGISTRATION: Registration = Registration { name: "backward-euler", aliases: &["implicit-euler", "implicit"], implicit: true, build: |m, s| Box::new(BackwardEuler::new(m, s)) };

#[derive(Debug, Clone)]
struct BackwardEuler {
    forces: Forces,
    tolerance: f32,
    max_iterations: u32,
    /// Forces at the start of the step [N].
    f0: Vec<Vec3>,
    rows: Vec<Rows>,
    multigrid: Multigrid,
    /// Search direction and A times it.
    p: Vec<Vec3>,
    q: Vec<Vec3>,
    /// Per chunk: its part of p·q.
    pq: Vec<f64>,
}

impl BackwardEuler {
    fn new(model: &Model, settings: &SolverSettings) -> Self {
        let n = model.vertex_count();
        let rows = Rows::for_model(model);
        BackwardEuler {
            forces: Forces::new(model),
            tolerance: settings.implicit.tolerance,
            max_iterations: settings.implicit.max_iterations,
            f0: vec![Vec3::ZERO; n],
            pq: vec![0.0; rows.len()],
            multigrid: Multigrid::new(model, &rows),
            rows,
            p: vec![Vec3::ZERO; n],
            q: vec![Vec3::ZERO; n],
        }
    }

    /// The rows' two sums, added in chunk order.
    fn sums(&self) -> [f64; 2] {
        self.rows.iter().fold([0.0; 2], |a, r| [a[0] + r.sums[0], a[1] + r.sums[1]])
    }

    /// z = M⁻¹·r in the rows (a multigrid V-cycle, or block Jacobi for a
    /// model too small for one); returns r·z.
    fn precondition(&mut self) -> f64 {
        if self.multigrid.active() {
            self.multigrid.precondition(&mut self.rows);
        } else {
            parallel::for_each_item(&mut self.rows, |_, r| r.jacobi());
        }
        self.sums()[0]
    }

    /// Sets p = z + β·p (β = 0: p = z).
    fn next_direction(&mut self, beta: f32) {
        let rows = &self.rows;
        parallel::for_each_chunk(&mut self.p, CHUNK, |first, ps| {
            let z = &rows[first / CHUNK].z;
            if beta == 0.0 {
                ps.copy_from_slice(z);
            } else {
                for (p, z) in ps.iter_mut().zip(z) {
                    *p = *z + beta * *p;
                }
            }
        });
    }

    /// Conjugate gradients from the prescribed velocity changes (contacts
    /// moving with their surfaces, 0 elsewhere; `v0` the start-of-step
    /// velocities) until |r| ≤ tolerance·`scale` [N·s]; Δv ends in the rows' `x`.
    fn solve(&mut self, scale: f64, v0: &[Vec3], contacts: bool) -> SolveStats {
        parallel::for_each_item(&mut self.rows, |_, r| r.prescribe(v0));
        // Without contacts the prescribed Δv is 0, and so is A·Δv.
        if contacts {
            product_of_solution(&self.rows, &mut self.p, &mut self.q, &mut self.pq);
        }
        let q = contacts.then_some(&self.q[..]);
        parallel::for_each_item(&mut self.rows, |_, r| r.start(q));
        let mut rr = self.sums()[1];
        let mut rz = self.precondition();
        self.next_direction(0.0);
        let goal = self.tolerance as f64 * scale;
        let mut iterations = 0;
        while rr.sqrt() > goal && iterations < self.max_iterations {
            let (rows, p) = (&self.rows, &self.p);
            parallel::for_each_chunk_with(&mut self.q, CHUNK, &mut self.pq, |k, q, pq| *pq = rows[k].times(p, q));
            let pq: f64 = self.pq.iter().sum();
            // A is positive definite; anything else is a breakdown (non-finite input).
            if !(pq > 0.0) {
                break;
            }
            let alpha = (rz / pq) as f32;
            let (p, q) = (&self.p, &self.q);
            parallel::for_each_item(&mut self.rows, |_, r| r.update(alpha, p, q));
            rr = self.sums()[1];
            iterations += 1;
            let rz_next = self.precondition();
            self.next_direction((rz_next / rz) as f32);
            rz = rz_next;
        }
        let residual = if scale > 0.0 { (rr.sqrt() / scale) as f32 } else { 0.0 };
        let converged = rr.sqrt() <= goal;
        SolveStats { steps: 1, iterations: iterations as u64, max_iterations: iterations, max_residual: residual, unconverged: !converged as u32, contacts: 0 }
    }
}

/// q = A·Δv, Δv being the rows' `x` (copied into `p`).
fn product_of_solution(rows: &[Rows], p: &mut [Vec3], q: &mut [Vec3], pq: &mut [f64]) {
    parallel::for_each_chunk(p, CHUNK, |first, p| rows[first / CHUNK].copy_solution(p));
    let p: &[Vec3] = p;
    parallel::for_each_chunk_with(q, CHUNK, pq, |k, q, pq| *pq = rows[k].times(p, q));
}

impl TimeStepper for BackwardEuler {
    fn advance(&mut self, step: &Step, state: &mut State, start: &mut Vec<Vec3>) -> Advanced {
        let clock = std::time::Instant::now();
        let (model, h) = (step.model, step.dt);
        start.copy_from_slice(&state.positions);
        let (x, v) = (&state.positions, &state.velocities);
        self.forces.compute(model, Inputs { x, v, inv_mass: step.inv_mass, stretch2: None }, &mut self.f0);
        let f0 = &self.f0;
        parallel::for_each_item(&mut self.rows, |_, r| r.assemble(model, step.inv_mass, h, x, v, f0));
        let [bb, mm] = self.sums();
        let mut held = 0;
        if let Some(query) = step.contacts {
            parallel::for_each_item(&mut self.rows, |_, r| r.find_contacts(model, query, step.resting, h, x, v, f0));
            held = self.rows.iter().map(|r| r.contacts).sum();
        }
        if self.multigrid.active() {
            self.multigrid.load(model, &self.rows);
        }
        // The weight's impulse over the step: the scale of a cloth at rest, whose b is near 0.
        let weight = h as f64 * model.forces().gravity.length() as f64 * mm.sqrt();
        let scale = bb.sqrt().max(weight);
        let mut solve = self.solve(scale, v, held > 0);
        solve.contacts = held;
        // The constraint impulses of the contacts, for their friction.
        if held > 0 {
            product_of_solution(&self.rows, &mut self.p, &mut self.q, &mut self.pq);
            // Where friction holds a contact, solve again with it held: its
            // neighbours then move knowing it stays (friction applied after
            // the solve alone would let them pull away from it, step after step).
            let q = &self.q;
            parallel::for_each_item(&mut self.rows, |_, r| r.stick(model, v, q));
            if self.rows.iter().any(|r| r.newly_held > 0) {
                if self.multigrid.active() {
                    self.multigrid.load(model, &self.rows);
                }
                let again = self.solve(scale, v, true);
                solve.iterations += again.iterations;
                solve.max_iterations = solve.iterations as u32;
                solve.max_residual = again.max_residual;
                solve.unconverged = solve.unconverged.max(again.unconverged);
                product_of_solution(&self.rows, &mut self.p, &mut self.q, &mut self.pq);
            }
        }
        let q = (held > 0).then_some(&self.q[..]);
        parallel::for_each_chunk2_with(&mut state.positions, &mut state.velocities, CHUNK, &mut self.rows, |_, xs, vs, r| {
            r.velocities(model, q, vs);
            for (x, v) in xs.iter_mut().zip(vs.iter()) {
                *x += h * *v;
            }
        });
        Advanced { solve: Some(solve), solve_time: clock.elapsed(), ..Advanced::default() }
    }
    fn layout(&self) -> &ForceLayout {
        self.forces.layout()
    }
}

#[cfg(test)]
mod tests {
    use super::multigrid::COARSEST;
    use super::*;
    use crate::collide::{Collider, ContactQuery, Pose, Response, Shape};
    use crate::{ClothSpec, Control, Corner, GridSpec, ImplicitSettings, ModelBuilder, PinSelector, PinSpec};

    /// The multigrid-preconditioned solve (the oracle: block Jacobi alone)
    /// ends in the same state to the solve's tolerance, on a cloth with
    /// pinned, free and constrained (resting on a plane) vertices; and its
    /// hierarchy shrinks to a level small enough to factor.
    #[test]
    fn the_multigrid_solve_matches_block_jacobi() {
        let grid = GridSpec { origin: Vec3::new(-0.5, 0.0, 0.5), ..GridSpec::new(1.0, 1.0, 40, 40) };
        let cloth = ClothSpec::grid(grid).with_material(crate::Material::DENIM).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::INJ0]))]);
        let ground = Collider::fixed("ground", Shape::Plane, Pose::IDENTITY, Response::Friction(0.3), "collider[0]").unwrap();
        let model = ModelBuilder::new().cloth(cloth).collider(ground).build().unwrap();
        let mut state = State::new(&model);
        // Half the cloth lifted off the ground and crumpled, half resting on it.
        for (k, x) in state.positions.iter_mut().enumerate() {
            if x.x > 0.0 {
                x.y = 0.02 + 0.01 * ((k * 7919) % 13) as f32 / 13.0;
            }
        }
        let settings = SolverSettings { implicit: ImplicitSettings { tolerance: 1e-6, max_iterations: 5000 }, ..SolverSettings::default() };
        let dt = 1.0 / 30.0;
        let contacts = ContactQuery::new(&model, &Control::NONE, 0.0, dt as f64, 4);
        let step = Step { model: &model, inv_mass: model.inv_mass(), t0: 0.0, dt, contacts: contacts.as_ref(), resting: None, max_stretch: None };
        let run = |jacobi: bool| {
            let mut be = BackwardEuler::new(&model, &settings);
            if jacobi {
                be.multigrid = Multigrid::default();
            }
            let (mut s, mut start) = (state.clone(), vec![Vec3::ZERO; model.vertex_count()]);
            let advanced = be.advance(&step, &mut s, &mut start);
            (s, advanced.solve.unwrap(), be.multigrid)
        };
        let (with, stats, hierarchy) = run(false);
        let (without, oracle, _) = run(true);
        assert!(hierarchy.levels.len() >= 2, "{} levels", hierarchy.levels.len());
        assert!(hierarchy.levels.last().unwrap().len() <= COARSEST);
        assert!(stats.contacts > 500 && stats.contacts == oracle.contacts, "{stats:?} {oracle:?}");
        assert!(stats.unconverged == 0 && oracle.unconverged == 0, "{stats:?} {oracle:?}");
        assert!(stats.iterations * 4 < oracle.iterations, "multigrid {} iterations against block Jacobi's {}", stats.iterations, oracle.iterations);
        let dv = with.velocities.iter().zip(&without.velocities).map(|(a, b)| (*a - *b).length()).fold(0.0f32, f32::max);
        let fall = 9.81 * dt;
        assert!(dv < 1e-3 * fall, "velocities differ by {dv} m/s");
    }
}
