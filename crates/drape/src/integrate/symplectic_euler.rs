use super::IntegratorScratch;
use crate::collide::StepContacts;
use crate::forces::{self, Tally};
use crate::model::Model;
use crate::state::State;
use glam::Vec3;

/// v' = v + a(x, v)·dt, x' = x + v'·dt, each vertex advanced as soon as its
/// force is known. The new state is written into `start` and the scratch
/// velocity buffer, then swapped in, so `start` ends up holding the
/// start-of-step positions without a copy. The cloth–object response of
/// `contacts` is applied to each free vertex as it is advanced. The tally
/// also says whether a new value is not finite, or (given `max_stretch`) a
/// spring of the old positions is longer than that many times its rest length.
#[allow(clippy::too_many_arguments)]
pub(crate) fn step(model: &Model, state: &mut State, dt: f32, max_stretch: Option<f32>, s: &mut IntegratorScratch, start: &mut Vec<Vec3>, contacts: Option<&StepContacts>) -> Tally {
    let n = state.positions.len();
    start.resize(n, Vec3::ZERO);
    s.v_next.resize(n, Vec3::ZERO);
    let stats = forces::symplectic_step(model, &state.positions, &state.velocities, dt, max_stretch, contacts, &mut s.forces, start, &mut s.v_next);
    std::mem::swap(&mut state.positions, start);
    std::mem::swap(&mut state.velocities, &mut s.v_next);
    stats
}
