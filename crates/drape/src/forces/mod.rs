//! Forces on every vertex: gravity, air drag and wind, springs with dashpots,
//! and the optional per-triangle aerodynamic force.
//!
//! Spring forces are gathered per vertex in a fixed order. Grid cloths go
//! through the vectorised, banded [`stencil`], other meshes through the
//! general [`springs::gather`]; both give the same bits. What becomes of a
//! vertex's total force is up to a [`Store`]: write it out, or advance the
//! vertex right away (the fused symplectic Euler step).

mod aero;
mod banding;
pub mod spring_law;
pub mod springs;
pub mod stencil;
mod store;

use crate::collide::{ContactStats, StepContacts};

use crate::model::{GridStencil, Model};
use crate::parallel;
use glam::Vec3;
use std::ops::Range;
use banding::Banding;
use stencil::{BandScratch, LANES, Lane};
pub(crate) use store::{ForceStore, Store, SymplecticStore};

/// Scratch buffers of the force evaluation.
#[derive(Debug, Clone, Default)]
pub struct ForceScratch {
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

/// How the spring forces are evaluated; `Auto` uses the stencil where it applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpringPath {
    #[default]
    Auto,
    /// The general gather for every vertex (the stencil's oracle).
    GatherOnly,
}

/// Writes the total force [N] on each vertex into `out`.
pub fn compute(model: &Model, x: &[Vec3], v: &[Vec3], scratch: &mut ForceScratch, out: &mut [Vec3]) {
    compute_with(model, x, v, scratch, out, SpringPath::Auto)
}

/// [`compute`] with a choice of spring path.
pub fn compute_with(model: &Model, x: &[Vec3], v: &[Vec3], scratch: &mut ForceScratch, out: &mut [Vec3], path: SpringPath) {
    // `()` is zero-sized: this vector allocates nothing.
    let mut none = vec![(); out.len()];
    run(model, x, v, None, scratch, path, &ForceStore, out, &mut none);
}

/// One fused symplectic Euler step: each vertex's new position and velocity
/// [m, m/s] go to `x_out`, `v_out` as soon as its force is known, after the
/// cloth–object response of `contacts` (the colliders posed for this step).
/// Also checks the new values are finite and, given `max_stretch`, that no
/// spring of `x` is longer than that many times its rest length.
#[allow(clippy::too_many_arguments)]
pub(crate) fn symplectic_step(
    model: &Model,
    x: &[Vec3],
    v: &[Vec3],
    dt: f32,
    max_stretch: Option<f32>,
    contacts: Option<&StepContacts>,
    scratch: &mut ForceScratch,
    x_out: &mut [Vec3],
    v_out: &mut [Vec3],
) -> Tally {
    let store = SymplecticStore { dt, inv_mass: &model.inv_mass, contacts };
    run(model, x, v, max_stretch.map(|m| m * m), scratch, SpringPath::Auto, &store, x_out, v_out)
}

/// What a force evaluation found besides the forces, gathered over its work items.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Tally {
    /// Cloth–object contacts of the fused step.
    pub contacts: ContactStats,
    /// Some new position or velocity of the fused step is NaN or infinite.
    pub non_finite: bool,
    /// Some spring of the *input* positions is longer than the stretch limit
    /// (or its length is not finite).
    pub overstretched: bool,
}

impl Tally {
    fn add(&mut self, o: &Tally) {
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
    triangle_force: Option<&'a [Vec3]>,
    /// (Stretch limit)², when springs are to be checked: a spring with
    /// l² > this · l₀² is reported as overstretched.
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

#[allow(clippy::too_many_arguments)]
fn run<S: Store>(model: &Model, x: &[Vec3], v: &[Vec3], stretch2: Option<f32>, scratch: &mut ForceScratch, path: SpringPath, store: &S, a: &mut [S::A], b: &mut [S::B]) -> Tally {
    let fp = &model.forces;
    let aero = fp.aero_coefficient > 0.0 && fp.air_density > 0.0;
    if aero {
        scratch.triangle_force.resize(model.triangles.len(), Vec3::ZERO);
        aero::triangle_forces(model, x, v, &mut scratch.triangle_force);
    }
    let stencils: &[GridStencil] = if path == SpringPath::Auto { &model.grid_stencils } else { &[] };
    scratch.grids.resize_with(stencils.len(), GridScratch::default);
    let ctx = Context { model, x, v, triangle_force: if aero { Some(&scratch.triangle_force) } else { None }, stretch2 };
    // Vertices in order: each grid cloth banded, everything between gathered.
    let (mut a, mut b) = (a, b);
    let mut next = 0usize;
    let mut stats = Tally::default();
    for (st, grid) in stencils.iter().zip(scratch.grids.iter_mut()) {
        let (base, n) = (st.base as usize, (st.nx * st.ny) as usize);
        let (ga, ra) = std::mem::take(&mut a).split_at_mut(base - next);
        let (gb, rb) = std::mem::take(&mut b).split_at_mut(base - next);
        stats.add(&gather_range(&ctx, store, ga, gb, next));
        let (ca, ra) = ra.split_at_mut(n);
        let (cb, rb) = rb.split_at_mut(n);
        stats.add(&banded(&ctx, st, grid, store, ca, cb));
        (a, b, next) = (ra, rb, base + n);
    }
    stats.add(&gather_range(&ctx, store, a, b, next));
    stats
}

/// The stencil over the bands of grid `st`, one per thread, in parallel,
/// with outputs `ca`, `cb`; then the cut moves toward equal band times.
fn banded<S: Store>(ctx: &Context, st: &GridStencil, grid: &mut GridScratch, store: &S, ca: &mut [S::A], cb: &mut [S::B]) -> Tally {
    let (base, nx, ny) = (st.base as usize, st.nx as usize, st.ny as usize);
    grid.banding.fit(ny, parallel::threads());
    let banding = &grid.banding;
    grid.bands.resize_with(banding.len(), BandScratch::default);
    let timed = banding.len() > 1;
    // The bands' outputs, cut unevenly: one item per thread, listed anew at
    // every step (two small allocations). Splitting by recursive
    // `rayon::join` with no list, or reusing the times' buffer, once
    // measured 13–17 % slower on two threads with the same kernel code;
    // that was most likely the false sharing between neighbouring
    // `BandScratch`es found later (see its doc), which moves with the heap's
    // layout. The list is cheap, so it stays.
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
        stencil::band(ctx, st, rows.clone(), sc, store, (&mut **oa, &mut **ob, start));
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
    fn gather_chunk<S: Store>(ctx: &Context, store: &S, first: usize, ca: &mut [S::A], cb: &mut [S::B], acc: &mut Tally) => gather_chunk_body
}

#[inline(always)]
fn gather_chunk_body<I: crate::simd::Isa, S: Store>(_: I, ctx: &Context, store: &S, first: usize, ca: &mut [S::A], cb: &mut [S::B], acc: &mut Tally) {
    for i in first..first + ca.len() {
        let (spring, longest2) = springs::gather(&ctx.model.gather, ctx.x, ctx.v, i);
        acc.overstretched |= ctx.stretch2.is_some_and(|s2| longest2 > s2);
        let f = ctx.total(i, spring);
        store.one(ca, cb, acc, first, i, f, ctx.x[i], ctx.v[i]);
    }
}

/// The general gather for the vertices whose outputs are `a`, `b`, from global vertex `start`.
fn gather_range<S: Store>(ctx: &Context, store: &S, a: &mut [S::A], b: &mut [S::B], start: usize) -> Tally {
    // At most MAX_CHUNKS work items of at least CHUNK vertices, each with its statistics.
    const MAX_CHUNKS: usize = 64;
    let chunk = a.len().div_ceil(MAX_CHUNKS).max(CHUNK);
    let mut parts = [Tally::default(); MAX_CHUNKS];
    let chunks = a.len().div_ceil(chunk);
    parallel::for_each_chunk2_with(a, b, chunk, &mut parts[..chunks], |k, ca, cb, acc| gather_chunk(ctx, store, start + k * chunk, ca, cb, acc));
    let mut stats = Tally::default();
    for p in &parts[..chunks] {
        stats.add(p);
    }
    stats
}
