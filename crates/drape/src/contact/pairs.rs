//! Which features of the cloth may meet in a round: every point–triangle and
//! edge–edge pair that shares no vertex, whose boxes overlap, and whose
//! distance is within the reach of its vertices, with that distance. Each
//! vertex has a box that holds every place the round may put it (the
//! caller's); a triangle's or an edge's box is the union of its corners'.
//! Pairs whose boxes are apart cannot touch in the round; nor can pairs
//! farther apart than the largest move of a vertex of one feature plus that
//! of the other (a point of a feature moves by a weighted mean of its
//! corners' moves), which leaves out the in-plane neighbours of a cloth at
//! rest. So only the listed ones need checking. Broad phase: a [`Bvh`] over the
//! triangles' boxes, queried by each vertex and each edge. Work is cut into
//! fixed chunks whose results are concatenated in order, so the pairs and
//! their order do not depend on the thread count.

use super::distance::{point_triangle, segment_segment};
use crate::intersect::bvh::{Aabb, Bvh};
use crate::parallel;
use crate::topology::Edges;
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
/// `boxes[v]`) and whose distance at `positions` is within [`reach`] of its
/// vertices, with that distance, into `out`. Vertices with a non-finite
/// position or box are left out (the guard stops such a state).
pub(crate) fn find(positions: &[Vec3], boxes: &[Aabb], triangles: &[[u32; 3]], edges: &Edges, out: &mut Pairs) {
    out.point_triangle.clear();
    out.edge_edge.clear();
    let ok = |v: u32| positions[v as usize].is_finite() && boxes[v as usize].min.is_finite() && boxes[v as usize].max.is_finite();
    let union = |vs: &[u32]| if vs.iter().all(|&v| ok(v)) { vs.iter().fold(Aabb::EMPTY, |b, &v| b.union(boxes[v as usize])) } else { Aabb::EMPTY };
    let edge_boxes: Vec<Aabb> = edges.ends.iter().map(|e| union(e)).collect();
    let reaches: Vec<f64> = positions.iter().zip(boxes).map(|(&x, b)| reach(x, b)).collect();
    let far = |vs: &[u32]| vs.iter().map(|&v| reaches[v as usize]).fold(0.0, f64::max);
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
                        let (corners, limit) = (corners(positions, tri), far(&[p as u32]) + far(&tri));
                        if beyond(&[x], &corners, limit) {
                            return;
                        }
                        let d = point_triangle(x, corners);
                        if d <= limit {
                            job.vt.push(PointTriangle { p: p as u32, t, d });
                        }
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
                let own_reach = far(&[a, b]);
                bvh.query(&own, |t| {
                    for &f in &edges.of_triangle[t as usize] {
                        let [c, d] = edges.ends[f as usize];
                        if f as usize <= e || edges.first_triangle[f as usize] != t || c == a || c == b || d == a || d == b || !own.overlaps(&edge_boxes[f as usize]) {
                            continue;
                        }
                        let (xc, xd, limit) = (positions[c as usize].as_dvec3(), positions[d as usize].as_dvec3(), own_reach + far(&[c, d]));
                        if beyond(&[xa, xb], &[xc, xd], limit) {
                            continue;
                        }
                        let dist = segment_segment(xa, xb, xc, xd);
                        if dist <= limit {
                            job.ee.push(EdgeEdge { e: e as u32, f, d: dist });
                        }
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

/// Whether the hulls of the points `a` and `b` are surely farther apart
/// than `limit` [m]: the gap between their bounding boxes is a lower bound
/// on it, taken with a margin far above its rounding.
#[inline]
fn beyond(a: &[DVec3], b: &[DVec3], limit: f64) -> bool {
    let bounds = |p: &[DVec3]| p.iter().fold((p[0], p[0]), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    let ((alo, ahi), (blo, bhi)) = (bounds(a), bounds(b));
    let gap = (alo - bhi).max(blo - ahi).max(DVec3::ZERO);
    gap.length_squared() > (limit * (1.0 + 1e-9) + 1e-12).powi(2)
}

/// The farthest a vertex at `x` may move within its `b`ox [m]: the distance
/// to the box's farthest corner, plus eight units in the last place of the
/// largest coordinate (a position clamped to the box may round just past it).
fn reach(x: Vec3, b: &Aabb) -> f64 {
    let (x, lo, hi) = (x.as_dvec3(), b.min.as_dvec3(), b.max.as_dvec3());
    let size = x.abs().max(lo.abs()).max(hi.abs()).max_element();
    (hi - x).abs().max((lo - x).abs()).length() + 8.0 * f32::EPSILON as f64 * size
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hierarchy finds exactly the pairs a search of all pairs finds, and
    /// the reach leaves some overlapping pairs out.
    #[test]
    fn matches_brute_force_on_a_crumpled_sheet() {
        let (nx, ny) = (18u32, 14u32);
        let triangles = crate::model::grid_triangles(nx, ny);
        let mut seed = crate::testing::Xorshift32::new(12345);
        let mut rnd = || seed.centred();
        let positions: Vec<Vec3> = (0..nx * ny).map(|i| Vec3::new((i % nx) as f32 * 0.1, 0.3 * rnd(), (i / nx) as f32 * 0.1) + 0.03 * Vec3::new(rnd(), rnd(), rnd())).collect();
        let boxes: Vec<Aabb> = positions.iter().map(|&x| Aabb::of(&[x, x + 0.12 * Vec3::new(rnd(), rnd(), rnd())])).collect();
        let edges = Edges::new(&triangles);
        let mut pairs = Pairs::default();
        find(&positions, &boxes, &triangles, &edges, &mut pairs);
        let hull = |vs: &[u32]| vs.iter().fold(Aabb::EMPTY, |b, &v| b.union(boxes[v as usize]));
        let x = |v: u32| positions[v as usize].as_dvec3();
        // The farthest any point of the box is from the vertex, sampled at its corners.
        let moves = |vs: &[u32]| -> f64 {
            let corner = |v: u32, k: u32| {
                let b = &boxes[v as usize];
                DVec3::new(if k & 1 == 0 { b.min.x } else { b.max.x } as f64, if k & 2 == 0 { b.min.y } else { b.max.y } as f64, if k & 4 == 0 { b.min.z } else { b.max.z } as f64)
            };
            vs.iter().flat_map(|&v| (0..8).map(move |k| (corner(v, k) - x(v)).length())).fold(0.0, f64::max)
        };
        // A vertex anywhere in its box, for pairs left out: they stay apart wherever their vertices go.
        let mut anywhere = |v: u32| {
            let b = boxes[v as usize];
            let t = DVec3::new(rnd() as f64 + 0.5, rnd() as f64 + 0.5, rnd() as f64 + 0.5);
            b.min.as_dvec3() + (b.max - b.min).as_dvec3() * t
        };
        let (mut vt, mut ee, mut apart) = (Vec::new(), Vec::new(), 0);
        for p in 0..positions.len() as u32 {
            for (t, tri) in triangles.iter().enumerate() {
                if !tri.contains(&p) && boxes[p as usize].overlaps(&hull(tri)) {
                    if point_triangle(x(p), corners(&positions, *tri)) <= moves(&[p]) + moves(tri) {
                        vt.push((p, t as u32));
                    } else {
                        apart += 1;
                        // What leaving it out rests on: the distance falls by at most each
                        // feature's largest corner move.
                        let d0 = point_triangle(x(p), corners(&positions, *tri));
                        for _ in 0..4 {
                            let (q, u) = (anywhere(p), tri.map(&mut anywhere));
                            let moved = (0..3).map(|k| u[k].distance(x(tri[k]))).fold(0.0, f64::max);
                            let d = point_triangle(q, u);
                            assert!(d > 0.0 && d >= d0 - q.distance(x(p)) - moved - 1e-9, "vertex {p}, triangle {t}: {d} from {d0}");
                        }
                    }
                }
            }
        }
        for (e, &[a, b]) in edges.ends.iter().enumerate() {
            for (f, &[c, d]) in edges.ends.iter().enumerate().skip(e + 1) {
                if ![c, d].contains(&a) && ![c, d].contains(&b) && hull(&[a, b]).overlaps(&hull(&[c, d])) {
                    if segment_segment(x(a), x(b), x(c), x(d)) <= moves(&[a, b]) + moves(&[c, d]) {
                        ee.push((e as u32, f as u32));
                    } else {
                        apart += 1;
                        let d0 = segment_segment(x(a), x(b), x(c), x(d));
                        for _ in 0..4 {
                            let (pa, pb, pc, pd) = (anywhere(a), anywhere(b), anywhere(c), anywhere(d));
                            let (m1, m2) = (pa.distance(x(a)).max(pb.distance(x(b))), pc.distance(x(c)).max(pd.distance(x(d))));
                            let dist = segment_segment(pa, pb, pc, pd);
                            assert!(dist > 0.0 && dist >= d0 - m1 - m2 - 1e-9, "edges {e} and {f}: {dist} from {d0}");
                        }
                    }
                }
            }
        }
        assert!(apart > 100, "the reach leaves pairs out: {apart} (listed: {} and {})", vt.len(), ee.len());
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
