//! The cloth–object response of one step, as the notes' easy model: only
//! vertices, only their end-of-step positions; a vertex inside a collider
//! (grown by its thickness) is moved out by the collider's [`Response`], and
//! its velocity made to agree.

use super::collider::Collider;
use super::frame::Frame;
use super::response::Response;
use super::shape::{Projection, Shape};
use super::sphere_block::SphereBlock;
use super::ContactStats;
use crate::model::Model;
use crate::state::State;
use glam::Vec3;

/// Colliders whose per-step frames live on the stack; more than this take one
/// small heap allocation per step.
const STACK_FRAMES: usize = 16;

/// The colliders of one step, posed at its two ends: what the response of
/// any vertex needs. Built once per step, shared by all threads.
pub(crate) struct StepContacts<'m> {
    colliders: &'m [Collider],
    stack: [Frame; STACK_FRAMES],
    heap: Vec<Frame>,
    /// World-space bounding ball (centre, (radius + thickness)²) of each
    /// collider at t1; `None` for unbounded ones (planes). Only the first
    /// STACK_FRAMES colliders are pre-tested; with more, every lane is a candidate.
    bounds: [Option<(Vec3, f32)>; STACK_FRAMES],
    passes: u32,
    /// The only collider, when it is a sphere that neither moves nor turns:
    /// blocks of vertices are then resolved all at once.
    sphere: Option<SphereBlock>,
}

impl<'m> StepContacts<'m> {
    /// `None` when the model has no colliders.
    pub fn new(model: &'m Model, t0: f64, t1: f64, passes: u32) -> Option<StepContacts<'m>> {
        let colliders = &model.colliders[..];
        if colliders.is_empty() {
            return None;
        }
        let mut sc = StepContacts { colliders, stack: [Frame::default(); STACK_FRAMES], heap: Vec::new(), bounds: [None; STACK_FRAMES], passes: passes.max(1), sphere: None };
        if colliders.len() <= STACK_FRAMES {
            for (f, c) in sc.stack.iter_mut().zip(colliders) {
                *f = Frame::new(c, t0, t1);
            }
        } else {
            sc.heap = colliders.iter().map(|c| Frame::new(c, t0, t1)).collect();
        }
        for (k, (c, f)) in colliders.iter().zip(sc.stack).enumerate().take(STACK_FRAMES) {
            sc.bounds[k] = c.shape().bounding_ball().map(|(centre, r)| (f.world(centre), (r + c.thickness()).powi(2)));
        }
        if let [c] = colliders
            && let Shape::Sphere { radius } = c.shape()
            && let Some(centre) = sc.stack[0].fixed_translation()
        {
            sc.sphere = Some(SphereBlock { centre: centre.to_array(), radius: *radius, thickness: c.thickness(), response: c.response() });
        }
        Some(sc)
    }

    fn frames(&self) -> &[Frame] {
        if self.colliders.len() <= STACK_FRAMES { &self.stack[..self.colliders.len()] } else { &self.heap }
    }

    /// Bit l set when lane l of the block of end-of-step positions `x` may be
    /// in contact with some collider (inside its bounding ball).
    #[inline(always)]
    pub(crate) fn candidates(&self, isa: impl crate::simd::Isa, x: [&[f32; LANES]; 3]) -> u32 {
        if self.colliders.len() > STACK_FRAMES {
            return u32::MAX;
        }
        let mut mask = 0u32;
        for b in &self.bounds[..self.colliders.len()] {
            let Some((c, reach2)) = *b else { return u32::MAX };
            mask |= isa.mask_within(x[0], x[1], x[2], c.to_array(), reach2);
        }
        mask
    }

    /// Resolves the lanes `todo` of a block of end-of-step positions and
    /// velocities `x`, `v` (start-of-step `s`) all at once where the scene
    /// allows it (a lone unmoving sphere); returns the lanes left for
    /// [`Self::resolve`], one by one: all of `todo` otherwise.
    #[inline(always)]
    pub fn resolve_block(&self, todo: u32, s: [&[f32; LANES]; 3], x: &mut [[f32; LANES]; 3], v: &mut [[f32; LANES]; 3], stats: &mut ContactStats) -> u32 {
        match &self.sphere {
            Some(sphere) if todo != 0 => sphere.resolve(todo, self.passes, s, x, v, stats),
            _ => todo,
        }
    }

    /// The block path's sphere, if the scene has one.
    #[cfg(test)]
    pub(super) fn sphere_block(&self) -> Option<&SphereBlock> {
        self.sphere.as_ref()
    }

    /// Resolves one free vertex: start-of-step position `s`, end-of-step `x`, `v`.
    #[inline]
    pub fn resolve(&self, s: Vec3, x: &mut Vec3, v: &mut Vec3, stats: &mut ContactStats) {
        resolve_vertex(self.colliders, self.frames(), self.passes, s, x, v, stats);
    }
}

/// Lanes of the blocks [`StepContacts::candidates`] tests.
pub(crate) const LANES: usize = crate::forces::stencil::LANES;

/// See [`super::respond`].
pub fn respond(model: &Model, start: &[Vec3], state: &mut State, t0: f64, t1: f64, passes: u32) -> ContactStats {
    let mut stats = ContactStats::default();
    let Some(contacts) = StepContacts::new(model, t0, t1, passes) else { return stats };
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
                contacts.resolve(s, x, v, part);
            }
        }
    });
    for p in &parts[..chunks] {
        stats.add(p);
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
    vs + n * outward(vn) + tangential * keep
}

/// The outward part of a normal speed: `vn` if positive, else +0 (a select,
/// not `max`, so −0 and NaN come out the same in every lane of every path).
#[inline(always)]
pub(super) fn outward(vn: f32) -> f32 {
    if vn > 0.0 { vn } else { 0.0 }
}
