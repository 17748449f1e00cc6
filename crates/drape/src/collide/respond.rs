//! The cloth–object response of one step, as the notes' easy model: only
//! vertices, only their end-of-step positions; a vertex inside a collider
//! (grown by its thickness) is moved out by the collider's [`Response`], and
//! its velocity made to agree.

use super::collider::Collider;
use super::frame::Frame;
use super::response::Response;
use super::shape::Projection;
use super::ContactStats;
use crate::model::Model;
use crate::state::State;
use glam::Vec3;

/// Colliders whose per-step frames live on the stack; more than this take one
/// small heap allocation per step.
const STACK_FRAMES: usize = 16;

/// See [`super::respond`].
pub fn respond(model: &Model, start: &[Vec3], state: &mut State, t0: f64, t1: f64, passes: u32) -> ContactStats {
    let colliders = &model.colliders;
    let mut stats = ContactStats::default();
    if colliders.is_empty() {
        return stats;
    }
    let mut stack = [Frame::default(); STACK_FRAMES];
    let heap: Vec<Frame>;
    let frames: &[Frame] = if colliders.len() <= STACK_FRAMES {
        for (f, c) in stack.iter_mut().zip(colliders) {
            *f = Frame::new(c, t0, t1);
        }
        &stack[..colliders.len()]
    } else {
        heap = colliders.iter().map(|c| Frame::new(c, t0, t1)).collect();
        &heap
    };
    let passes = passes.max(1);
    // Vertices are independent: chunks in parallel, their statistics combined
    // in chunk order (sums and maxima, so the totals do not depend on threads).
    let n = state.positions.len();
    let mut parts = [ContactStats::default(); MAX_CHUNKS];
    let chunk = n.div_ceil(MAX_CHUNKS).max(MIN_CHUNK);
    let chunks = n.div_ceil(chunk);
    crate::parallel::for_each_chunk2_with(&mut state.positions, &mut state.velocities, chunk, &mut parts[..chunks], |k, xs, vs, part| {
        let first = k * chunk;
        let vertices = xs.iter_mut().zip(vs.iter_mut()).zip(&start[first..]).zip(&model.inv_mass[first..]);
        for (((x, v), &s), &w) in vertices {
            if w != 0.0 {
                resolve_vertex(colliders, frames, passes, s, x, v, part);
            }
        }
    });
    for p in &parts[..chunks] {
        stats.contacts += p.contacts;
        stats.max_penetration = stats.max_penetration.max(p.max_penetration);
        stats.still_inside += p.still_inside;
    }
    stats
}

/// Work items of the parallel sweep: at most this many...
const MAX_CHUNKS: usize = 64;
/// ...of at least this many vertices.
const MIN_CHUNK: usize = 1024;

/// Up to `passes` sweeps over the colliders for one free vertex.
#[inline]
fn resolve_vertex(cs: &[Collider], frames: &[Frame], passes: u32, s: Vec3, x: &mut Vec3, v: &mut Vec3, stats: &mut ContactStats) {
    let mut touched = false;
    for pass in 0..passes {
        let mut hit = false;
        for (c, f) in cs.iter().zip(frames) {
            // Once moved, rounding-level depths are not contacts any more.
            let threshold = if pass == 0 { 0.0 } else { rounding(*x) };
            let Some((proj, depth)) = contact(c, f, *x, threshold) else { continue };
            hit = true;
            if pass == 0 {
                touched = true;
                stats.max_penetration = stats.max_penetration.max(depth);
            }
            apply(c, f, &proj, depth, s, x, v);
        }
        if !hit {
            stats.contacts += touched as u32;
            return;
        }
    }
    stats.contacts += touched as u32;
    let tolerance = rounding(*x);
    if cs.iter().zip(frames).any(|(c, f)| contact(c, f, *x, tolerance).is_some()) {
        stats.still_inside += 1;
    }
}

/// The collider-frame projection and penetration depth [m] of a world point
/// deeper than `threshold` [m] inside the collider grown by its thickness at
/// the end of the step.
#[inline]
fn contact(c: &Collider, f: &Frame, x: Vec3, threshold: f32) -> Option<(Projection, f32)> {
    let th = c.thickness();
    let proj = c.shape().contact_local(f.local(x), th - threshold)?;
    let depth = th - proj.distance;
    (depth > threshold).then_some((proj, depth))
}

/// The depth [m] that rounding can leave after a vertex was put on a surface:
/// a few units in the last place of its coordinates. A vertex no deeper than
/// this is not in contact again in a later pass, nor "still inside".
#[inline]
fn rounding(x: Vec3) -> f32 {
    2.0 * f32::EPSILON * (1.0 + x.abs().max_element())
}

/// Moves one vertex out of one collider and sets its velocity.
fn apply(c: &Collider, f: &Frame, proj: &Projection, depth: f32, s: Vec3, x: &mut Vec3, v: &mut Vec3) {
    let n = f.rotate(proj.normal);
    let surface = f.world(proj.point) + n * c.thickness();
    match c.response() {
        Response::Stick => {
            let carried = f.carry(s);
            let target = if contact(c, f, carried, rounding(carried)).is_some() { surface } else { carried };
            *x = target;
            *v = f.surface_velocity(target);
        }
        Response::Slide => {
            *x = surface;
            *v = contact_velocity(*v, f.surface_velocity(surface), n, 1.0);
        }
        Response::Friction(mu) => {
            // Tangential displacement over the step relative to the surface.
            let d = surface - f.carry(s);
            let tangential = d - n * n.dot(d);
            let len = tangential.length();
            let reduce = mu * depth;
            let (target, keep) = if len <= reduce {
                (surface - tangential, 0.0)
            } else {
                (surface - tangential * (reduce / len), 1.0 - reduce / len)
            };
            *x = target;
            *v = contact_velocity(*v, f.surface_velocity(target), n, keep);
        }
    }
}

/// Velocity after contact, relative to the surface velocity `vs`: the inward
/// normal part removed, the tangential part scaled by `keep` (the same factor
/// the tangential displacement was scaled by, so the two agree).
#[inline]
fn contact_velocity(v: Vec3, vs: Vec3, n: Vec3, keep: f32) -> Vec3 {
    let vr = v - vs;
    let vn = n.dot(vr);
    let tangential = vr - n * vn;
    vs + n * vn.max(0.0) + tangential * keep
}
