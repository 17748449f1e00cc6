//! Forces on every vertex: gravity, air drag and wind, springs with dashpots,
//! and the optional per-triangle aerodynamic force.
//!
//! Spring forces are gathered per vertex in a fixed order. Grid cloths go
//! through the vectorised, banded [`stencil`], other meshes through the
//! general [`gather`], 16 vertices at a time ([`gather_blocks`]); all give
//! the same bits. The layouts are derived from the model by
//! [`ForceLayout`]; each integrator owns a [`Forces`] (the
//! layout and the evaluation's scratch). What becomes of a vertex's total
//! force is up to a [`Sink`]: write it out ([`ForceSink`]), or advance the
//! vertex right away (the fused symplectic Euler step brings its own).

mod aero;
mod banding;
mod gather;
mod gather_blocks;
mod grid_stencil;
mod layout;
mod sink;
mod stencil;

use crate::collide::ContactStats;
use crate::model::Model;
use crate::parallel;
use banding::Banding;
use glam::Vec3;
use grid_stencil::GridStencil;
pub(crate) use layout::ForceLayout;
pub(crate) use sink::{ForceSink, Sink};
use std::ops::Range;
use stencil::BandScratch;
pub(crate) use stencil::{LANES, Lane};

/// A force evaluator: the model's springs in the kernels' layouts, and the
/// evaluation's scratch. Each integrator owns one.
#[derive(Debug, Clone)]
pub(crate) struct Forces {
    layout: ForceLayout,
    scratch: ForceScratch,
}

/// Scratch buffers of the force evaluation.
#[derive(Debug, Clone, Default)]
struct ForceScratch {
    triangle_force: Vec<Vec3>,
    /// Per grid cloth: its cut into bands and one buffer set per band.
    grids: Vec<GridScratch>,
}

/// The bands of one grid cloth.
#[derive(Debug, Clone, Default)]
struct GridScratch {
    banding: Banding,
    bands: Vec<BandScratch>,
}

/// Vertices per parallel work item of the general gather.
const CHUNK: usize = 2048;

impl Forces {
    pub fn new(model: &Model) -> Forces {
        Forces::with_layout(ForceLayout::new(model))
    }

    pub fn with_layout(layout: ForceLayout) -> Forces {
        Forces { layout, scratch: ForceScratch::default() }
    }

    pub fn layout(&self) -> &ForceLayout {
        &self.layout
    }

    /// Writes the total force [N] on each vertex at `at` into `out`.
    pub fn compute(&mut self, model: &Model, at: Inputs, out: &mut [Vec3]) {
        // `()` is zero-sized: this vector allocates nothing.
        let mut none = vec![(); out.len()];
        self.run(model, at, &ForceSink, out, &mut none);
    }

    /// Hands each vertex's total force at `at` to `sink`, which writes the
    /// outputs `a` and `b` (one entry per vertex).
    pub fn run<S: Sink>(&mut self, model: &Model, at: Inputs, sink: &S, a: &mut [S::A], b: &mut [S::B]) -> Tally {
        run(model, at, &self.layout, &mut self.scratch, sink, a, b)
    }
}

#[cfg(test)]
impl Forces {
    /// Cuts the (only) grid cloth of `ny` rows into bands starting at `starts`
    /// (ending with `ny`) for the next evaluation.
    pub fn cut_bands(&mut self, ny: usize, starts: &[usize]) {
        self.scratch.grids.resize_with(1, Default::default);
        let b = &mut self.scratch.grids[0].banding;
        b.fit(ny, starts.len() - 1);
        b.set(starts.to_vec());
    }
}

/// What a force evaluation reads besides the model.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inputs<'a> {
    /// Positions [m].
    pub x: &'a [Vec3],
    /// Velocities [m/s].
    pub v: &'a [Vec3],
    /// Inverse masses [1/kg] handed to the sink: the model's, 0 for the
    /// vertices a [`crate::Control`] holds.
    pub inv_mass: &'a [f32],
    /// (Stretch limit)², when the springs of `x` are to be checked on the
    /// way: a spring with l² > this · l₀² is reported as overstretched.
    pub stretch2: Option<f32>,
}

/// What a force evaluation found besides the forces, gathered over its work items.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Tally {
    /// Cloth–object contacts of a fused step.
    pub contacts: ContactStats,
    /// Some new position or velocity of a fused step is NaN or infinite.
    pub non_finite: bool,
    /// Some spring of the *input* positions is longer than the stretch limit
    /// (or its length is not finite).
    pub overstretched: bool,
}

impl Tally {
    pub fn add(&mut self, o: &Tally) {
        self.contacts.add(&o.contacts);
        self.non_finite |= o.non_finite;
        self.overstretched |= o.overstretched;
    }
}

/// What every work item reads.
pub(crate) struct Context<'a> {
    pub model: &'a Model,
    pub x: &'a [Vec3],
    pub v: &'a [Vec3],
    pub inv_mass: &'a [f32],
    gather: &'a gather::SpringGather,
    triangle_force: Option<&'a [Vec3]>,
    pub stretch2: Option<f32>,
}

impl Context<'_> {
    /// Total force on vertex i given its spring force: gravity, drag relative
    /// to the wind, springs, aerodynamics [N].
    #[inline(always)]
    fn total(&self, i: usize, spring: Vec3) -> Vec3 {
        let fp = &self.model.forces;
        let m = self.model.mass[i];
        let mut f = m * fp.gravity - (m * fp.drag) * (self.v[i] - fp.wind);
        f += spring;
        self.add_aero(i, &mut f);
        f
    }

    /// [`Self::total`] for a block of lanes starting at vertex `g0` with masses `m`, in the same order.
    #[inline(always)]
    fn total_lanes(&self, g0: usize, lanes: Range<usize>, spring: &[Lane; 3], v: [&Lane; 3], m: &Lane) -> [Lane; 3] {
        let fp = &self.model.forces;
        let (g, w, drag) = (fp.gravity.to_array(), fp.wind.to_array(), fp.drag);
        let mut f = [[0.0f32; LANES]; 3];
        // Lanes outermost, so the compiler vectorises across them.
        for l in 0..LANES {
            for c in 0..3 {
                let t = m[l] * g[c] - (m[l] * drag) * (v[c][l] - w[c]);
                f[c][l] = t + spring[c][l];
            }
        }
        if self.triangle_force.is_some() {
            for l in lanes {
                let mut fl = Vec3::new(f[0][l], f[1][l], f[2][l]);
                self.add_aero(g0 + l, &mut fl);
                (f[0][l], f[1][l], f[2][l]) = (fl.x, fl.y, fl.z);
            }
        }
        f
    }

    #[inline(always)]
    fn add_aero(&self, i: usize, f: &mut Vec3) {
        if let Some(tf) = self.triangle_force {
            for &t in self.model.vertex_triangles.row(i) {
                *f += tf[t as usize];
            }
        }
    }
}

fn run<S: Sink>(model: &Model, at: Inputs, layout: &ForceLayout, scratch: &mut ForceScratch, sink: &S, a: &mut [S::A], b: &mut [S::B]) -> Tally {
    let Inputs { x, v, inv_mass, stretch2 } = at;
    let fp = &model.forces;
    let aero = fp.aero_coefficient > 0.0 && fp.air_density > 0.0;
    if aero {
        scratch.triangle_force.resize(model.triangles.len(), Vec3::ZERO);
        aero::triangle_forces(model, x, v, &mut scratch.triangle_force);
    }
    let stencils = layout.stencils();
    scratch.grids.resize_with(stencils.len(), GridScratch::default);
    let ctx = Context { model, x, v, inv_mass, gather: layout.gather(), triangle_force: if aero { Some(&scratch.triangle_force) } else { None }, stretch2 };
    let gathered = |a: &mut [S::A], b: &mut [S::B], first: usize| match layout.blocks_at(first, a.len()) {
        Some(blocks) => blocks_range(&ctx, blocks, sink, a, b),
        None => gather_range(&ctx, sink, a, b, first),
    };
    // Vertices in order: each grid cloth banded, everything between gathered.
    let (mut a, mut b) = (a, b);
    let mut next = 0usize;
    let mut stats = Tally::default();
    for (st, grid) in stencils.iter().zip(scratch.grids.iter_mut()) {
        let (base, n) = (st.base as usize, (st.nx * st.ny) as usize);
        let (ga, ra) = std::mem::take(&mut a).split_at_mut(base - next);
        let (gb, rb) = std::mem::take(&mut b).split_at_mut(base - next);
        stats.add(&gathered(ga, gb, next));
        let (ca, ra) = ra.split_at_mut(n);
        let (cb, rb) = rb.split_at_mut(n);
        stats.add(&banded(&ctx, st, grid, sink, ca, cb));
        (a, b, next) = (ra, rb, base + n);
    }
    stats.add(&gathered(a, b, next));
    stats
}

/// The stencil over the bands of grid `st`, one per thread, in parallel,
/// with outputs `ca`, `cb`; then the cut moves toward equal band times.
fn banded<S: Sink>(ctx: &Context, st: &GridStencil, grid: &mut GridScratch, sink: &S, ca: &mut [S::A], cb: &mut [S::B]) -> Tally {
    let (base, nx, ny) = (st.base as usize, st.nx as usize, st.ny as usize);
    grid.banding.fit(ny, parallel::threads());
    let banding = &grid.banding;
    grid.bands.resize_with(banding.len(), BandScratch::default);
    let timed = banding.len() > 1;
    // The bands' outputs, cut unevenly: one item per thread, listed anew at
    // every step (two small allocations).
    let mut items = Vec::with_capacity(banding.len());
    let (mut ra, mut rb) = (ca, cb);
    for (k, sc) in grid.bands.iter_mut().enumerate() {
        let rows = banding.band(k);
        let (oa, rest_a) = std::mem::take(&mut ra).split_at_mut(rows.len() * nx);
        let (ob, rest_b) = std::mem::take(&mut rb).split_at_mut(rows.len() * nx);
        (ra, rb) = (rest_a, rest_b);
        items.push((rows, oa, ob, sc));
    }
    parallel::for_each_item(&mut items, |_, (rows, oa, ob, sc)| {
        let clock = timed.then(std::time::Instant::now);
        let start = base + rows.start * nx;
        stencil::band(ctx, st, rows.clone(), sc, sink, (&mut **oa, &mut **ob, start));
        sc.nanos = clock.map_or(0.0, |c| c.elapsed().as_nanos() as f32);
    });
    let mut stats = Tally::default();
    let mut nanos = Vec::with_capacity(grid.bands.len());
    for band in &grid.bands {
        stats.add(&band.tally);
        nanos.push(band.nanos);
    }
    grid.banding.learn(&nanos);
    stats
}

crate::simd::multiversion! {
    /// The gather for the vertices from `first` whose outputs are `ca`, `cb`.
    fn gather_chunk<S: Sink>(ctx: &Context, sink: &S, first: usize, ca: &mut [S::A], cb: &mut [S::B], acc: &mut Tally) => gather_chunk_body
}

#[inline(always)]
fn gather_chunk_body<I: crate::simd::Isa, S: Sink>(_: I, ctx: &Context, sink: &S, first: usize, ca: &mut [S::A], cb: &mut [S::B], acc: &mut Tally) {
    for i in first..first + ca.len() {
        let (spring, longest2) = gather::gather(ctx.gather, ctx.x, ctx.v, i);
        acc.overstretched |= ctx.stretch2.is_some_and(|s2| longest2 > s2);
        let f = ctx.total(i, spring);
        sink.one(ca, cb, acc, first, i, f, ctx.x[i], ctx.v[i]);
    }
}

crate::simd::multiversion! {
    /// The blocks `blocks` of `gb`, whose outputs are `out` (two slices from global vertex `out.2`).
    fn blocks_chunk<S: Sink>(ctx: &Context, gb: &gather_blocks::GatherBlocks, blocks: Range<usize>, sink: &S, out: (&mut [S::A], &mut [S::B], usize), acc: &mut Tally) => blocks_chunk_body
}

#[inline(always)]
fn blocks_chunk_body<I: crate::simd::Isa, S: Sink>(isa: I, ctx: &Context, gb: &gather_blocks::GatherBlocks, blocks: Range<usize>, sink: &S, out: (&mut [S::A], &mut [S::B], usize), acc: &mut Tally) {
    let (ca, cb, start) = out;
    let model = ctx.model;
    for b in blocks {
        let (g0, valid) = gb.lanes(b);
        // The block's own state and masses as lanes; padding lanes stay zero (no force, no motion).
        let (mut xi, mut vi) = ([[0.0f32; LANES]; 3], [[0.0f32; LANES]; 3]);
        let (mut m, mut w) = ([0.0f32; LANES], [0.0f32; LANES]);
        let [x0, x1, x2] = &mut xi;
        isa.deinterleave3(bytemuck::cast_slice(&ctx.x[g0..g0 + valid]), &mut x0[..valid], &mut x1[..valid], &mut x2[..valid]);
        let [v0, v1, v2] = &mut vi;
        isa.deinterleave3(bytemuck::cast_slice(&ctx.v[g0..g0 + valid]), &mut v0[..valid], &mut v1[..valid], &mut v2[..valid]);
        m[..valid].copy_from_slice(&model.mass[g0..g0 + valid]);
        w[..valid].copy_from_slice(&ctx.inv_mass[g0..g0 + valid]);
        let (x, v) = ([&xi[0], &xi[1], &xi[2]], [&vi[0], &vi[1], &vi[2]]);
        let (spring, longest2) = gb.forces(isa, ctx.x, ctx.v, b, x, v);
        if let Some(s2) = ctx.stretch2 {
            acc.overstretched |= longest2[..valid].iter().any(|&r2| r2 > s2);
        }
        let f = ctx.total_lanes(g0, 0..valid, &spring, v, &m);
        sink.lanes(isa, ca, cb, acc, start, g0, 0..valid, &f, x, v, &w);
    }
}

/// The gather in blocks for the vertices of `gb`, whose outputs are `a`, `b`.
fn blocks_range<S: Sink>(ctx: &Context, gb: &gather_blocks::GatherBlocks, sink: &S, a: &mut [S::A], b: &mut [S::B]) -> Tally {
    let first = gb.first;
    in_chunks(a, b, LANES, |start, ca, cb, acc| {
        let blocks = start / LANES..(start + ca.len()).div_ceil(LANES);
        blocks_chunk(ctx, gb, blocks, sink, (ca, cb, first + start), acc)
    })
}

/// The general gather for the vertices whose outputs are `a`, `b`, from global vertex `start`.
fn gather_range<S: Sink>(ctx: &Context, sink: &S, a: &mut [S::A], b: &mut [S::B], start: usize) -> Tally {
    in_chunks(a, b, 1, |k, ca, cb, acc| gather_chunk(ctx, sink, start + k, ca, cb, acc))
}

/// Runs `work(offset, ca, cb, tally)` in parallel over at most 64 chunks of
/// `a`, `b` of at least CHUNK vertices, each a multiple of `align` long
/// (`offset`: the chunk's first index), and adds the chunks' tallies in order.
fn in_chunks<A: Send, B: Send>(a: &mut [A], b: &mut [B], align: usize, work: impl Fn(usize, &mut [A], &mut [B], &mut Tally) + Sync) -> Tally {
    const MAX_CHUNKS: usize = 64;
    let chunk = a.len().div_ceil(MAX_CHUNKS).max(CHUNK).next_multiple_of(align);
    let mut parts = [Tally::default(); MAX_CHUNKS];
    let chunks = a.len().div_ceil(chunk);
    parallel::for_each_chunk2_with(a, b, chunk, &mut parts[..chunks], |k, ca, cb, acc| work(k * chunk, ca, cb, acc));
    let mut stats = Tally::default();
    for p in &parts[..chunks] {
        stats.add(p);
    }
    stats
}
