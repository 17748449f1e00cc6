//! Which features of the cloth may meet in a round: every point–triangle and
//! edge–edge pair that shares no vertex and whose boxes overlap, with its
//! distance. Each vertex has a box that holds every place the round may put
//! it (the caller's); a triangle's or an edge's box is the union of its
//! corners'. Pairs whose boxes are apart cannot touch in the round, so only
//! the listed ones need checking. Broad phase: a [`Bvh`] over the
//! triangles' boxes, queried by each vertex and each edge. Work is cut into
//! fixed chunks whose results are concatenated in order, so the pairs and
//! their order do not depend on the thread count.

use super::distance::{point_triangle, segment_segment};
use super::layout::Edges;
use crate::intersect::bvh::{Aabb, Bvh};
use crate::parallel;
use glam::{DVec3, Vec3};

/// Vertices or edges per work item.
const CHUNK: usize = 1024;

/// A vertex and a triangle it is not a corner of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PointTriangle {
    pub p: u32,
    pub t: u32,
    /// Distance [m] at the positions searched.
    pub d: f64,
}

/// Two edges (indices into [`Edges`]) that share no vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EdgeEdge {
    pub e: u32,
    pub f: u32,
    /// Distance [m] at the positions searched.
    pub d: f64,
}

/// The pairs found by [`find`].
#[derive(Debug, Clone, Default)]
pub(crate) struct Pairs {
    pub point_triangle: Vec<PointTriangle>,
    pub edge_edge: Vec<EdgeEdge>,
}

#[derive(Default)]
struct Job {
    edges: bool,
    first: usize,
    vt: Vec<PointTriangle>,
    ee: Vec<EdgeEdge>,
}

pub(crate) fn corners(positions: &[Vec3], t: [u32; 3]) -> [DVec3; 3] {
    t.map(|v| positions[v as usize].as_dvec3())
}

/// Every pair whose boxes overlap (vertex `v` may be anywhere in
/// `boxes[v]`), with its distance at `positions`, into `out`. Vertices with
/// a non-finite position or box are left out (the guard stops such a state).
pub(crate) fn find(positions: &[Vec3], boxes: &[Aabb], triangles: &[[u32; 3]], edges: &Edges, out: &mut Pairs) {
    out.point_triangle.clear();
    out.edge_edge.clear();
    let ok = |v: u32| positions[v as usize].is_finite() && boxes[v as usize].min.is_finite() && boxes[v as usize].max.is_finite();
    let union = |vs: &[u32]| if vs.iter().all(|&v| ok(v)) { vs.iter().fold(Aabb::EMPTY, |b, &v| b.union(boxes[v as usize])) } else { Aabb::EMPTY };
    let edge_boxes: Vec<Aabb> = edges.ends.iter().map(|e| union(e)).collect();
    let bvh = Bvh::build(triangles.iter().map(|t| union(t)).collect());
    let mut jobs: Vec<Job> = (0..positions.len().div_ceil(CHUNK))
        .map(|k| Job { first: k * CHUNK, ..Job::default() })
        .chain((0..edges.ends.len().div_ceil(CHUNK)).map(|k| Job { edges: true, first: k * CHUNK, ..Job::default() }))
        .collect();
    parallel::for_each_item(&mut jobs, |_, job| {
        if !job.edges {
            for p in job.first..(job.first + CHUNK).min(positions.len()) {
                if !ok(p as u32) {
                    continue;
                }
                let x = positions[p].as_dvec3();
                bvh.query(&boxes[p], |t| {
                    let tri = triangles[t as usize];
                    if !tri.contains(&(p as u32)) {
                        job.vt.push(PointTriangle { p: p as u32, t, d: point_triangle(x, corners(positions, tri)) });
                    }
                });
            }
        } else {
            for e in job.first..(job.first + CHUNK).min(edges.ends.len()) {
                let [a, b] = edges.ends[e];
                let own = edge_boxes[e];
                if own == Aabb::EMPTY {
                    continue;
                }
                let (xa, xb) = (positions[a as usize].as_dvec3(), positions[b as usize].as_dvec3());
                bvh.query(&own, |t| {
                    for &f in &edges.of_triangle[t as usize] {
                        let [c, d] = edges.ends[f as usize];
                        if f as usize <= e || edges.first_triangle[f as usize] != t || c == a || c == b || d == a || d == b || !own.overlaps(&edge_boxes[f as usize]) {
                            continue;
                        }
                        let dist = segment_segment(xa, xb, positions[c as usize].as_dvec3(), positions[d as usize].as_dvec3());
                        job.ee.push(EdgeEdge { e: e as u32, f, d: dist });
                    }
                });
            }
        }
    });
    for job in &jobs {
        out.point_triangle.extend_from_slice(&job.vt);
        out.edge_edge.extend_from_slice(&job.ee);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hierarchy finds exactly the pairs a search of all pairs finds.
    #[test]
    fn matches_brute_force_on_a_crumpled_sheet() {
        let (nx, ny) = (9u32, 7u32);
        let triangles = crate::model::grid_triangles(nx, ny);
        let mut seed = 12345u32;
        let mut rnd = || {
            seed = seed.wrapping_mul(1664525).wrapping_add(1013904223);
            (seed >> 8) as f32 / (1 << 24) as f32 - 0.5
        };
        let positions: Vec<Vec3> = (0..nx * ny).map(|i| Vec3::new((i % nx) as f32 * 0.1, 0.3 * rnd(), (i / nx) as f32 * 0.1) + 0.03 * Vec3::new(rnd(), rnd(), rnd())).collect();
        let boxes: Vec<Aabb> = positions.iter().map(|&x| Aabb::of(&[x, x + 0.3 * Vec3::new(rnd(), rnd(), rnd())])).collect();
        let edges = Edges::new(&triangles);
        let mut pairs = Pairs::default();
        find(&positions, &boxes, &triangles, &edges, &mut pairs);
        let hull = |vs: &[u32]| vs.iter().fold(Aabb::EMPTY, |b, &v| b.union(boxes[v as usize]));
        let (mut vt, mut ee) = (Vec::new(), Vec::new());
        for p in 0..positions.len() as u32 {
            for (t, tri) in triangles.iter().enumerate() {
                if !tri.contains(&p) && boxes[p as usize].overlaps(&hull(tri)) {
                    vt.push((p, t as u32));
                }
            }
        }
        for (e, &[a, b]) in edges.ends.iter().enumerate() {
            for (f, &[c, d]) in edges.ends.iter().enumerate().skip(e + 1) {
                if ![c, d].contains(&a) && ![c, d].contains(&b) && hull(&[a, b]).overlaps(&hull(&[c, d])) {
                    ee.push((e as u32, f as u32));
                }
            }
        }
        for p in &pairs.point_triangle {
            assert_eq!(p.d, point_triangle(positions[p.p as usize].as_dvec3(), corners(&positions, triangles[p.t as usize])));
        }
        let mut found_vt: Vec<_> = pairs.point_triangle.iter().map(|p| (p.p, p.t)).collect();
        let mut found_ee: Vec<_> = pairs.edge_edge.iter().map(|p| (p.e, p.f)).collect();
        found_vt.sort_unstable();
        found_ee.sort_unstable();
        assert!(vt.len() > 100 && ee.len() > 100);
        assert_eq!((found_vt, found_ee), (vt, ee));
    }
}
