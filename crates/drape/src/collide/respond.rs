//! The cloth–object response of one step, as the notes' easy model: only
//! vertices, only their end-of-step positions; a vertex inside a collider
//! (grown by its thickness) is moved out by the collider's [`Response`], and
//! its velocity made to agree.

use super::ContactStats;
use super::block_response::{BlockCollider, BlockShape};
use super::collider::Collider;
use super::frame::Frame;
use super::pose::Pose;
use super::response::Response;
use super::shape::{Projection, Shape};
use crate::control::Control;
use crate::model::Model;
use crate::state::State;
use glam::Vec3;

/// Colliders whose per-step frames live on the stack; more than this take one
/// small heap allocation per step.
const STACK_FRAMES: usize = 16;

/// One collider in force for a step: the description, its poses at the two
/// ends of the step, and the response it answers with.
#[derive(Debug, Clone, Copy)]
struct Active<'m> {
    collider: &'m Collider,
    /// Its index in the model's colliders.
    index: usize,
    frame: Frame,
    response: Response,
    /// The collider's thickness, or the guaranteed contact's if larger [m].
    thickness: f32,
}

/// The cloth–object collisions of one step, as the integrators see them: the
/// colliders in force, posed at the step's two ends. Three queries —
/// [`Self::candidates`] for a block of end positions, [`Self::resolve_block`]
/// and [`Self::resolve`] — are all an integrator needs to resolve contacts as
/// it goes. Built once per step, shared by all threads.
pub(crate) struct ContactQuery<'m> {
    stack: [Option<Active<'m>>; STACK_FRAMES],
    heap: Vec<Active<'m>>,
    len: usize,
    /// Where each collider, grown by its thickness, can be at t1. Only the
    /// first STACK_FRAMES colliders are pre-tested; with more, every lane is
    /// a candidate.
    bounds: [Bound; STACK_FRAMES],
    passes: u32,
    /// Per collider in `bounds`: the block path's form of it, when it is a
    /// sphere or a floor that neither moves nor turns. The lanes of a block
    /// of vertices near one of these and no other collider are resolved all
    /// at once.
    blocks: [Option<BlockCollider>; STACK_FRAMES],
}

/// Which lanes of a block of end-of-step positions may touch which collider
/// (see [`ContactQuery::candidates`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Near {
    /// Bit l set when lane l may be in contact with some collider.
    pub any: u32,
    /// The same per collider, for the first STACK_FRAMES.
    each: [u32; STACK_FRAMES],
}

impl Near {
    /// The lanes near some collider other than collider `k`.
    #[inline(always)]
    fn others_than(&self, k: usize) -> u32 {
        self.each.iter().enumerate().fold(0, |m, (j, &e)| if j == k { m } else { m | e })
    }
}

/// A world-space region at t1 that holds every end-of-step position a
/// collider can be in contact with.
#[derive(Debug, Clone, Copy)]
enum Bound {
    /// A ball: centre, (radius + thickness)².
    Ball(Vec3, f32),
    /// A half-space n·x ≤ offset (a plane grown by its thickness, with a
    /// margin for the rounding of the collider-frame test).
    Below(Vec3, f32),
}

/// How far above a plane's grown surface a vertex still counts as a
/// candidate [m]: far more than the rounding of the collider-frame test of
/// coordinates within kilometres of the origin, and too thin to cost anything.
const PLANE_MARGIN: f32 = 1e-3;

impl<'m> ContactQuery<'m> {
    /// The model's colliders between `t0` and `t1` [s] as `control` leaves
    /// them, with `passes` response sweeps per vertex; `None` when none is in force.
    pub fn new(model: &'m Model, control: &Control, t0: f64, t1: f64, passes: u32) -> Option<ContactQuery<'m>> {
        // Guaranteed contact keeps the cloth at least its thickness outside every collider.
        let floor = model.contact().map_or(0.0, |g| g.thickness);
        let active = model.colliders.iter().enumerate().filter_map(|(i, c)| {
            let ctl = control.collider(i);
            let frame = match ctl.poses {
                Some((a, b)) => Frame::from_poses(a, b, t0, t1),
                None => Frame::new(c, t0, t1),
            };
            let response = control.response.and_then(|r| r.validated("response").ok()).unwrap_or(c.response());
            ctl.enabled.then_some(Active { collider: c, index: i, frame, response, thickness: c.thickness().max(floor) })
        });
        let mut q = ContactQuery { stack: [None; STACK_FRAMES], heap: Vec::new(), len: 0, bounds: [Bound::Ball(Vec3::ZERO, 0.0); STACK_FRAMES], passes: passes.max(1), blocks: [None; STACK_FRAMES] };
        for a in active {
            if q.len < STACK_FRAMES {
                q.stack[q.len] = Some(a);
            } else {
                if q.heap.is_empty() {
                    q.heap = q.stack.iter().flatten().copied().collect();
                }
                q.heap.push(a);
            }
            q.len += 1;
        }
        if q.len == 0 {
            return None;
        }
        for (k, a) in q.stack.iter().flatten().enumerate() {
            let (c, f) = (a.collider, &a.frame);
            q.bounds[k] = match c.shape().bounding_ball() {
                Some((centre, r)) => Bound::Ball(f.world(centre), (r + a.thickness).powi(2)),
                None => {
                    let n = f.rotate(Vec3::Y);
                    Bound::Below(n, n.dot(f.world(Vec3::ZERO)) + a.thickness + PLANE_MARGIN)
                }
            };
            let shape = match c.shape() {
                Shape::Sphere { radius } => Some(BlockShape::Sphere(*radius)),
                Shape::Plane => Some(BlockShape::Floor),
                _ => None,
            };
            if let (Some(shape), Some(origin)) = (shape, f.fixed_translation()) {
                q.blocks[k] = Some(BlockCollider { origin: origin.to_array(), shape, thickness: a.thickness, response: a.response });
            }
        }
        Some(q)
    }

    /// Each collider in force: its index in the model, its poses at the
    /// start and the end of the step, and its response.
    pub fn posed(&self) -> impl Iterator<Item = (usize, &'m Collider, Pose, Pose, Response)> + '_ {
        let on_stack = if self.heap.is_empty() { self.len } else { 0 };
        self.heap.iter().chain(self.stack.iter().flatten().take(on_stack)).map(|a| {
            let (from, to) = a.frame.poses();
            (a.index, a.collider, from, to, a.response)
        })
    }

    fn active(&self) -> &[Option<Active<'m>>] {
        &self.stack[..self.len.min(STACK_FRAMES)]
    }

    /// Which lanes of the block of end-of-step positions `x` may be in
    /// contact with which collider (inside its bound).
    #[inline(always)]
    pub fn candidates(&self, isa: impl crate::simd::Isa, x: [&[f32; LANES]; 3]) -> Near {
        if self.len > STACK_FRAMES {
            return Near { any: u32::MAX, each: [u32::MAX; STACK_FRAMES] };
        }
        let mut near = Near { any: 0, each: [0; STACK_FRAMES] };
        for (k, b) in self.bounds[..self.len].iter().enumerate() {
            let mask = match *b {
                Bound::Ball(c, reach2) => isa.mask_within(x[0], x[1], x[2], c.to_array(), reach2),
                Bound::Below(n, offset) => isa.mask_below(x[0], x[1], x[2], n.to_array(), offset),
            };
            near.any |= mask;
            near.each[k] = mask;
        }
        near
    }

    /// Resolves the lanes `todo` of a block of end-of-step positions and
    /// velocities `x`, `v` (start-of-step `s`) all at once where the scene
    /// allows it: the lanes near one of the block path's colliders and no
    /// other (`near`, from [`Self::candidates`]). Returns the lanes left for
    /// [`Self::resolve`], one by one. Should a collider move a lane near
    /// another (into a crease between the two), that collider's lanes are
    /// put back and left to the per-vertex path, which tests every collider
    /// again after each move.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn resolve_block(&self, isa: impl crate::simd::Isa, todo: u32, near: &Near, s: [&[f32; LANES]; 3], x: &mut [[f32; LANES]; 3], v: &mut [[f32; LANES]; 3], stats: &mut ContactStats) -> u32 {
        if self.len > STACK_FRAMES {
            return todo;
        }
        let mut left = todo;
        for (k, block) in self.blocks[..self.len].iter().enumerate() {
            let Some(block) = block else { continue };
            let lanes = left & near.each[k] & !near.others_than(k);
            if lanes == 0 {
                continue;
            }
            if self.len == 1 {
                return (left & !lanes) | block.resolve(lanes, self.passes, s, x, v, stats);
            }
            let (x0, v0) = (*x, *v);
            let mut part = ContactStats::default();
            let back = block.resolve(lanes, self.passes, s, x, v, &mut part);
            if self.candidates(isa, [&x[0], &x[1], &x[2]]).others_than(k) & lanes & !back != 0 {
                (*x, *v) = (x0, v0);
                continue;
            }
            stats.add(&part);
            left = (left & !lanes) | back;
        }
        left
    }

    /// The block path's form of collider `k`, if it has one.
    #[cfg(test)]
    pub(super) fn block(&self, k: usize) -> Option<&BlockCollider> {
        self.blocks.get(k).and_then(|b| b.as_ref())
    }

    /// Resolves one free vertex: start-of-step position `s`, end-of-step `x`, `v`.
    #[inline]
    pub fn resolve(&self, s: Vec3, x: &mut Vec3, v: &mut Vec3, stats: &mut ContactStats) {
        if self.len > STACK_FRAMES {
            resolve_vertex(&self.heap, self.passes, s, x, v, stats);
        } else {
            resolve_vertex_opt(self.active(), self.passes, s, x, v, stats);
        }
    }
}

/// A surface a vertex rests on at the start of a step (see [`ContactQuery::touching`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Touch {
    /// Unit outward normal (world) [-].
    pub normal: Vec3,
    /// The surface's velocity at the contact [m/s].
    pub velocity: Vec3,
    pub response: Response,
}

impl ContactQuery<'_> {
    /// The nearest surface (of a collider grown by its thickness) within
    /// `margin` [m] of the start-of-step position `s`, carried with its
    /// collider to the end of the step; `None` when there is none.
    pub fn touching(&self, s: Vec3, margin: f32) -> Option<Touch> {
        let mut best: Option<(f32, Touch)> = None;
        // With more colliders than the stack holds, the heap holds them all.
        let on_stack = if self.heap.is_empty() { self.len } else { 0 };
        for a in self.heap.iter().chain(self.stack.iter().flatten().take(on_stack)) {
            let (c, f) = (a.collider, &a.frame);
            let carried = f.carry(s);
            let Some(proj) = c.shape().contact_local(f.local(carried), a.thickness + margin) else { continue };
            let gap = proj.distance - a.thickness;
            if gap > margin || best.is_some_and(|(g, _)| g <= gap) {
                continue;
            }
            let (normal, surface) = surface(a, &proj);
            best = Some((gap, Touch { normal, velocity: f.surface_velocity(surface), response: a.response }));
        }
        best.map(|(_, t)| t)
    }
}

/// Lanes of the blocks [`ContactQuery::candidates`] tests.
pub(crate) const LANES: usize = crate::forces::LANES;

/// See [`super::respond_with`].
pub fn respond(query: &ContactQuery, inv_mass: &[f32], start: &[Vec3], state: &mut State) -> ContactStats {
    let mut stats = ContactStats::default();
    // Vertices are independent: chunks in parallel, their statistics combined
    // in chunk order (sums and maxima, so the totals do not depend on threads).
    let n = state.positions.len();
    let mut parts = [ContactStats::default(); MAX_CHUNKS];
    let chunk = n.div_ceil(MAX_CHUNKS).max(MIN_CHUNK);
    let chunks = n.div_ceil(chunk);
    crate::parallel::for_each_chunk2_with(&mut state.positions, &mut state.velocities, chunk, &mut parts[..chunks], |k, xs, vs, part| {
        let first = k * chunk;
        let vertices = xs.iter_mut().zip(vs.iter_mut()).zip(&start[first..]).zip(&inv_mass[first..]);
        for (((x, v), &s), &w) in vertices {
            if w != 0.0 {
                query.resolve(s, x, v, part);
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

/// [`resolve_vertex`] over the stack's entries, all `Some`.
#[inline]
fn resolve_vertex_opt(active: &[Option<Active>], passes: u32, s: Vec3, x: &mut Vec3, v: &mut Vec3, stats: &mut ContactStats) {
    resolve_in(active.iter().flatten(), passes, s, x, v, stats)
}

#[inline]
fn resolve_vertex(active: &[Active], passes: u32, s: Vec3, x: &mut Vec3, v: &mut Vec3, stats: &mut ContactStats) {
    resolve_in(active.iter(), passes, s, x, v, stats)
}

/// Up to `passes` sweeps over the colliders in force for one free vertex.
#[inline]
fn resolve_in<'a, 'm: 'a>(active: impl Iterator<Item = &'a Active<'m>> + Clone, passes: u32, s: Vec3, x: &mut Vec3, v: &mut Vec3, stats: &mut ContactStats) {
    let mut touched = false;
    for pass in 0..passes {
        let mut hit = false;
        for a in active.clone() {
            // Once moved, rounding-level depths are not contacts any more.
            let threshold = if pass == 0 { 0.0 } else { rounding(*x) };
            let Some((proj, depth)) = contact(a, *x, threshold) else { continue };
            hit = true;
            if pass == 0 {
                touched = true;
                stats.max_penetration = stats.max_penetration.max(depth);
            }
            apply(a, &proj, s, x, v);
        }
        if !hit {
            stats.contacts += touched as u32;
            return;
        }
    }
    stats.contacts += touched as u32;
    let tolerance = rounding(*x);
    if active.clone().any(|a| contact(a, *x, tolerance).is_some()) {
        stats.still_inside += 1;
    }
}

/// The collider-frame projection and penetration depth [m] of a world point
/// deeper than `threshold` [m] inside the collider grown by its thickness at
/// the end of the step.
#[inline]
fn contact(a: &Active, x: Vec3, threshold: f32) -> Option<(Projection, f32)> {
    let th = a.thickness;
    let proj = a.collider.shape().contact_local(a.frame.local(x), th - threshold)?;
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

/// The world normal at a projection and the point of the grown surface
/// there, a thickness out along it.
#[inline]
fn surface(a: &Active, proj: &Projection) -> (Vec3, Vec3) {
    let n = a.frame.rotate(proj.normal);
    (n, a.frame.world(proj.point) + n * a.thickness)
}

/// Moves one vertex out of one collider with its response and sets its velocity.
fn apply(a: &Active, proj: &Projection, s: Vec3, x: &mut Vec3, v: &mut Vec3) {
    let (f, response) = (&a.frame, a.response);
    let (n, surface) = surface(a, proj);
    match response {
        Response::Stick => {
            let carried = f.carry(s);
            let target = if contact(a, carried, rounding(carried)).is_some() { surface } else { carried };
            *x = target;
            *v = f.surface_velocity(target);
        }
        Response::Slide => {
            *x = surface;
            *v = contact_velocity(*v, f.surface_velocity(surface), n, 1.0);
        }
        Response::Friction(mu) => {
            // Coulomb's law on velocities relative to the surface: the
            // tangential speed drops by at most μ × the normal speed the
            // contact removes (sticking if that is at least all of it), at
            // any step size; the step's tangential displacement relative
            // to the surface is scaled alike.
            let vr = *v - f.surface_velocity(surface);
            let vn = n.dot(vr);
            let speed = (vr - n * vn).length();
            let reduce = mu * outward(-vn);
            let d = surface - f.carry(s);
            let tangential = d - n * n.dot(d);
            // No normal speed removed, no friction (and no 0/0 at rest).
            let ratio = if speed > 0.0 { reduce / speed } else { 0.0 };
            let (target, keep) = if speed <= reduce && reduce > 0.0 { (surface - tangential, 0.0) } else { (surface - tangential * ratio, 1.0 - ratio) };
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
