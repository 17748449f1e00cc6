//! The conjugate gradients' preconditioner: one V-cycle of an aggregation
//! multigrid (Notay's pairwise aggregation, unsmoothed), whose coarse
//! levels make the stiff cloth's smooth error, which block Jacobi leaves to
//! hundreds of iterations, a few iterations' work.
//!
//! Aggregates are made once per model: each level pairs each vertex with
//! its most strongly coupled unpaired neighbour (if it has one) (by the springs' stiffness
//! on the finest level, the sums of those couplings above), twice, so a
//! coarse vertex stands for about four finer ones. Each step the coarse
//! matrices are the Galerkin products Pᵀ·A'·P of the filtered system A'
//! (P the piecewise-constant prolongation), summed in a fixed order; the
//! coarsest is factored densely. The cycle smooths with damped block Jacobi,
//! before and after the coarse correction, so it is symmetric and positive
//! definite, as conjugate gradients need.

use super::system::{CHUNK, Rows};
use crate::model::Model;
use crate::parallel;
use glam::{Mat3, Vec3};

/// The hierarchy coarsens until a level has at most this many vertices (or
/// stops shrinking); its last level is solved directly.
pub(super) const COARSEST: usize = 48;

/// A coarsest level larger than this (a mesh that stopped pairing up early)
/// is not factored: block Jacobi alone preconditions.
const MAX_DENSE: usize = 256;

/// A level that does not shrink below this fraction of the one above ends
/// the hierarchy (a mesh whose vertices no longer pair up).
const SHRINK: f32 = 0.75;

/// Damping of the block Jacobi smoother: below 2/λ_max(D⁻¹A), which is at
/// most 2 for the springs' graph Laplacians.
const OMEGA: f32 = 0.6;

/// No entry: an entry of the finer level that adds to its aggregate's diagonal.
const DIAGONAL: u32 = u32::MAX;

/// One coarse level: its matrix (symmetric block rows) and its vectors.
#[derive(Debug, Clone, Default)]
pub(super) struct Level {
    /// The aggregate of each vertex of the level above.
    parent: Vec<u32>,
    offsets: Vec<u32>,
    cols: Vec<u32>,
    off: Vec<Mat3>,
    diag: Vec<Mat3>,
    inv: Vec<Mat3>,
    /// For each entry of the level above (in its global order), the entry of
    /// this level it adds to, or [`DIAGONAL`].
    slot: Vec<u32>,
    r: Vec<Vec3>,
    z: Vec<Vec3>,
    t: Vec<Vec3>,
}

impl Level {
    pub(super) fn len(&self) -> usize {
        self.diag.len()
    }

    /// t = A·z.
    fn product(&mut self) {
        let (z, t) = (&self.z, &mut self.t);
        for (i, t) in t.iter_mut().enumerate() {
            let mut s = self.diag[i] * z[i];
            for e in self.offsets[i] as usize..self.offsets[i + 1] as usize {
                s += self.off[e] * z[self.cols[e] as usize];
            }
            *t = s;
        }
    }
}

/// The aggregation hierarchy and its scratch.
#[derive(Debug, Clone, Default)]
pub(super) struct Multigrid {
    pub(super) levels: Vec<Level>,
    /// The coarsest level's matrix, factored (Cholesky, f64, row-major),
    /// and the dense solve's vector.
    dense: Vec<f64>,
    dense_y: Vec<f64>,
    /// The filter of each fine vertex, this step.
    projectors: Vec<Mat3>,
    /// Fine vectors: residual, correction, A·z, and a residual of the correction.
    r: Vec<Vec3>,
    z: Vec<Vec3>,
    q: Vec<Vec3>,
    t: Vec<Vec3>,
}

/// A weighted graph as rows of (neighbour, weight), neighbours sorted.
type Graph = Vec<Vec<(u32, f32)>>;

impl Multigrid {
    /// The hierarchy of `model`'s rows; empty (no coarse level) for a model
    /// too small to need one.
    pub fn new(model: &Model, rows: &[Rows]) -> Multigrid {
        let n = model.vertex_count();
        let s = model.springs();
        let mut graph: Graph = vec![Vec::new(); n];
        // The finer level's entries as (row, column), in their global order.
        let mut entries: Vec<(u32, u32)> = Vec::new();
        for r in rows {
            for (i, j, k) in r.links() {
                graph[i].push((j as u32, s.stiffness[k]));
                entries.push((i as u32, j as u32));
            }
        }
        let mut levels = Vec::new();
        let mut size = n;
        while size > COARSEST {
            let (first, count) = pair(&graph);
            let (parent, coarse) = if count > COARSEST {
                let g1 = coarsen(&graph, &first, count);
                let (second, count2) = pair(&g1);
                (first.iter().map(|&a| second[a as usize]).collect::<Vec<u32>>(), count2)
            } else {
                (first, count)
            };
            if coarse as f32 > SHRINK * size as f32 {
                break;
            }
            let g = coarsen(&graph, &parent, coarse);
            let offsets: Vec<u32> = std::iter::once(0)
                .chain(g.iter().scan(0u32, |acc, row| {
                    *acc += row.len() as u32;
                    Some(*acc)
                }))
                .collect();
            let cols: Vec<u32> = g.iter().flat_map(|row| row.iter().map(|&(j, _)| j)).collect();
            let slot = entries
                .iter()
                .map(|&(i, j)| {
                    let (a, b) = (parent[i as usize], parent[j as usize]);
                    if a == b {
                        return DIAGONAL;
                    }
                    let row = &cols[offsets[a as usize] as usize..offsets[a as usize + 1] as usize];
                    offsets[a as usize] + row.binary_search(&b).expect("a coarse entry for every fine one") as u32
                })
                .collect();
            entries = (0..coarse).flat_map(|a| cols[offsets[a] as usize..offsets[a + 1] as usize].iter().map(move |&b| (a as u32, b))).collect();
            let e = cols.len();
            levels.push(Level {
                parent,
                offsets,
                cols,
                off: vec![Mat3::ZERO; e],
                diag: vec![Mat3::ZERO; coarse],
                inv: vec![Mat3::ZERO; coarse],
                slot,
                r: vec![Vec3::ZERO; coarse],
                z: vec![Vec3::ZERO; coarse],
                t: vec![Vec3::ZERO; coarse],
            });
            graph = g;
            size = coarse;
        }
        if levels.last().is_some_and(|l: &Level| l.len() > MAX_DENSE) {
            levels.clear();
        }
        Multigrid { levels, dense: Vec::new(), dense_y: Vec::new(), projectors: vec![Mat3::ZERO; n], r: vec![Vec3::ZERO; n], z: vec![Vec3::ZERO; n], q: vec![Vec3::ZERO; n], t: vec![Vec3::ZERO; n] }
    }

    /// True when there is a coarse level: else block Jacobi alone preconditions.
    pub fn active(&self) -> bool {
        !self.levels.is_empty()
    }

    /// The coarse matrices of this step's assembled `rows`.
    pub fn load(&mut self, model: &Model, rows: &[Rows]) {
        let projectors = &mut self.projectors;
        parallel::for_each_chunk(projectors, CHUNK, |first, s| rows[first / CHUNK].projectors(s));
        let (first, rest) = self.levels.split_first_mut().expect("an active hierarchy");
        first.diag.fill(Mat3::ZERO);
        first.off.fill(Mat3::ZERO);
        for r in rows {
            r.filtered_blocks(model, &self.projectors, |i, entry, block| {
                let a = first.parent[i] as usize;
                match entry.map(|e| first.slot[e]) {
                    None | Some(DIAGONAL) => first.diag[a] += block,
                    Some(e) => first.off[e as usize] += block,
                }
            });
        }
        let mut above = first;
        for level in rest {
            level.diag.fill(Mat3::ZERO);
            level.off.fill(Mat3::ZERO);
            for i in 0..above.len() {
                let a = level.parent[i] as usize;
                level.diag[a] += above.diag[i];
                for e in above.offsets[i] as usize..above.offsets[i + 1] as usize {
                    match level.slot[e] {
                        DIAGONAL => level.diag[a] += above.off[e],
                        s => level.off[s as usize] += above.off[e],
                    }
                }
            }
            above = level;
        }
        // The coarsest level is factored densely below; its smoother is never used.
        let (_, smoothed) = self.levels.split_last_mut().expect("an active hierarchy");
        for level in smoothed {
            for (inv, d) in level.inv.iter_mut().zip(&level.diag) {
                *inv = d.inverse();
            }
        }
        let last = self.levels.last().expect("an active hierarchy");
        factor(last, &mut self.dense);
    }

    /// z = M⁻¹·r for the rows' residuals (one V-cycle), into the rows' `z`;
    /// each chunk sums its r·z.
    pub fn precondition(&mut self, rows: &mut [Rows]) {
        {
            let rows: &[Rows] = rows;
            parallel::for_each_chunk(&mut self.r, CHUNK, |first, r| rows[first / CHUNK].copy_residual(r));
            let r = &self.r;
            // Pre-smoothing from z = 0, then the coarse correction of what is left.
            self.z.fill(Vec3::ZERO);
            parallel::for_each_chunk(&mut self.z, CHUNK, |first, z| rows[first / CHUNK].smooth(OMEGA, r, None, z));
            self.fine_product(rows);
            let (q, r) = (&self.q, &self.r);
            parallel::for_each_chunk(&mut self.t, CHUNK, |first, t| rows[first / CHUNK].residual(r, q, t));
            let first = &mut self.levels[0];
            first.r.fill(Vec3::ZERO);
            for (i, t) in self.t.iter().enumerate() {
                first.r[first.parent[i] as usize] += *t;
            }
            cycle(&mut self.levels, &self.dense, &mut self.dense_y);
            let (first, s) = (&self.levels[0], &self.projectors);
            for (i, z) in self.z.iter_mut().enumerate() {
                *z += s[i] * first.z[first.parent[i] as usize];
            }
            // Post-smoothing.
            self.fine_product(rows);
            let (q, r) = (&self.q, &self.r);
            parallel::for_each_chunk(&mut self.z, CHUNK, |first, z| rows[first / CHUNK].smooth(OMEGA, r, Some(q), z));
        }
        let z = &self.z;
        parallel::for_each_item(rows, |_, r| r.take_z(z));
    }

    /// q = A·z on the fine level.
    fn fine_product(&mut self, rows: &[Rows]) {
        let z = &self.z;
        parallel::for_each_chunk(&mut self.q, CHUNK, |first, q| {
            rows[first / CHUNK].times(z, q);
        });
    }
}

/// The V-cycle below the fine level: `levels[0].r` in, `levels[0].z` out.
fn cycle(levels: &mut [Level], dense: &[f64], y: &mut Vec<f64>) {
    let (level, below) = levels.split_first_mut().expect("a level");
    if below.is_empty() {
        solve(dense, &level.r, &mut level.z, y);
        return;
    }
    for (z, (inv, r)) in level.z.iter_mut().zip(level.inv.iter().zip(&level.r)) {
        *z = OMEGA * (*inv * *r);
    }
    level.product();
    let next = &mut below[0];
    next.r.fill(Vec3::ZERO);
    for i in 0..level.len() {
        next.r[next.parent[i] as usize] += level.r[i] - level.t[i];
    }
    cycle(below, dense, y);
    let next = &below[0];
    for (i, z) in level.z.iter_mut().enumerate() {
        *z += next.z[next.parent[i] as usize];
    }
    level.product();
    for (z, (inv, (r, t))) in level.z.iter_mut().zip(level.inv.iter().zip(level.r.iter().zip(&level.t))) {
        *z += OMEGA * (*inv * (*r - *t));
    }
}

/// Pairs each vertex, in order, with its most strongly coupled unpaired
/// neighbour (the first of equals); returns each vertex's pair and the count.
fn pair(graph: &Graph) -> (Vec<u32>, usize) {
    let mut parent = vec![u32::MAX; graph.len()];
    let mut count = 0u32;
    for i in 0..graph.len() {
        if parent[i] != u32::MAX {
            continue;
        }
        let mut best: Option<(u32, f32)> = None;
        for &(j, w) in &graph[i] {
            if j as usize != i && parent[j as usize] == u32::MAX && best.is_none_or(|(_, b)| w > b) {
                best = Some((j, w));
            }
        }
        parent[i] = count;
        if let Some((j, _)) = best {
            parent[j as usize] = count;
        }
        count += 1;
    }
    (parent, count as usize)
}

/// The graph of the aggregates: coupling weights summed, self-loops dropped.
fn coarsen(graph: &Graph, parent: &[u32], count: usize) -> Graph {
    let mut out: Graph = vec![Vec::new(); count];
    for (i, row) in graph.iter().enumerate() {
        let a = parent[i];
        for &(j, w) in row {
            let b = parent[j as usize];
            if a != b {
                out[a as usize].push((b, w));
            }
        }
    }
    for row in &mut out {
        row.sort_by_key(|&(j, _)| j);
        let mut merged: Vec<(u32, f32)> = Vec::with_capacity(row.len());
        for &(j, w) in row.iter() {
            match merged.last_mut() {
                Some((k, v)) if *k == j => *v += w,
                _ => merged.push((j, w)),
            }
        }
        *row = merged;
    }
    out
}

/// The Cholesky factor (lower, row-major, f64) of a level's matrix, into `a`. A pivot
/// that is not positive (rounding on a near-singular level) is replaced by a
/// tiny positive one, which keeps the factor, and so the preconditioner,
/// positive definite (conjugate gradients correct what it gets wrong).
fn factor(level: &Level, a: &mut Vec<f64>) {
    let n = 3 * level.len();
    a.clear();
    a.resize(n * n, 0.0);
    for i in 0..level.len() {
        let mut put = |j: usize, m: &Mat3| {
            for c in 0..3 {
                for r in 0..3 {
                    a[(3 * i + r) * n + 3 * j + c] = m.col(c)[r] as f64;
                }
            }
        };
        put(i, &level.diag[i]);
        for e in level.offsets[i] as usize..level.offsets[i + 1] as usize {
            put(level.cols[e] as usize, &level.off[e]);
        }
    }
    let scale = (0..n).map(|i| a[i * n + i].abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    for j in 0..n {
        let mut d = a[j * n + j] - (0..j).map(|k| a[j * n + k] * a[j * n + k]).sum::<f64>();
        if !(d > 1e-12 * scale) {
            d = 1e-12 * scale;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let s = a[i * n + j] - (0..j).map(|k| a[i * n + k] * a[j * n + k]).sum::<f64>();
            a[i * n + j] = s / d;
        }
    }
}

/// z = L⁻ᵀ·L⁻¹·r with the factor of [`factor`]; `y` is scratch.
fn solve(l: &[f64], r: &[Vec3], z: &mut [Vec3], y: &mut Vec<f64>) {
    let n = 3 * r.len();
    y.clear();
    y.extend(r.iter().flat_map(|v| v.to_array().map(f64::from)));
    for i in 0..n {
        let s = y[i] - (0..i).map(|k| l[i * n + k] * y[k]).sum::<f64>();
        y[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let s = y[i] - (i + 1..n).map(|k| l[k * n + i] * y[k]).sum::<f64>();
        y[i] = s / l[i * n + i];
    }
    for (k, z) in z.iter_mut().enumerate() {
        *z = Vec3::new(y[3 * k] as f32, y[3 * k + 1] as f32, y[3 * k + 2] as f32);
    }
}
