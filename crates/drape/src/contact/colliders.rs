//! How far each cloth triangle is from each collider, as a lower bound on
//! the true distance, and what that allows each vertex: a ball of
//! displacements (around the collider's own motion at the vertex) that
//! cannot carry any of its triangles into the solid over a round.
//!
//! Why it holds: if every corner of a triangle moves by at most δ relative
//! to the collider's motion at that corner, and the collider turns by θ, no
//! point of the triangle comes closer to the solid than d − δ − θ·(d + the
//! triangle's diameter) — the solid's points near the triangle are within
//! d + diameter of a corner, and a turn by θ moves them at most θ × that
//! relative to the corner's own motion.

use super::distance::{closest_on_triangle, closest_segment_triangle, closest_triangle_triangle, point_triangle, segment_triangle, triangle_triangle};
use super::pairs::corners;
use super::rounds::{GAMMA, room};
use crate::collide::{Collider, Pose, Response, Shape};
use crate::intersect::bvh::{Aabb, Bvh};
use crate::parallel;
use glam::{DVec3, Vec3};

/// Triangles per work item.
const CHUNK: usize = 2048;

/// Per-collider layouts derived once: a hierarchy over a mesh collider's
/// triangles in its own frame.
#[derive(Debug, Clone, Default)]
pub(crate) struct Trees {
    trees: Vec<Option<Bvh>>,
}

impl Trees {
    pub fn get(&mut self, index: usize, shape: &Shape) -> Option<&Bvh> {
        if self.trees.len() <= index {
            self.trees.resize(index + 1, None);
        }
        let Shape::Mesh(m) = shape else { return None };
        let p = m.positions();
        Some(self.trees[index].get_or_insert_with(|| Bvh::build(m.triangles().iter().map(|t| Aabb::of(&t.map(|v| p[v as usize]))).collect())))
    }
}

/// The cheap test of whether a triangle may come within some reach of a
/// collider: the collider's bounding ball, or a plane's half-space.
pub(crate) struct Near {
    ball: Option<(Vec3, f32)>,
    normal: Vec3,
    origin: Vec3,
}

impl Near {
    pub fn new(shape: &Shape, pose: &Pose) -> Near {
        Near { ball: shape.bounding_ball().map(|(centre, r)| (pose.transform_point(centre), r)), normal: pose.rotation * Vec3::Y, origin: pose.translation }
    }

    /// Whether the triangle `w` (world) may be within `reach` [m].
    pub fn within(&self, w: &[Vec3; 3], reach: f32) -> bool {
        match self.ball {
            Some((centre, r)) => {
                let b = Aabb::of(w);
                (centre.clamp(b.min, b.max) - centre).length() <= r + reach
            }
            None => w.iter().map(|&x| self.normal.dot(x - self.origin)).fold(f32::INFINITY, f32::min) <= reach,
        }
    }
}

/// One vertex's room with respect to one collider over a round. With a
/// direction `n`, its displacement Δ must keep n·(Δ − centre) ≥ −room (it
/// may approach the collider along n by at most `room` [m]); without one
/// (`n` zero) it must stay within `room` of `centre` (the collider's own
/// displacement at the vertex). A negative room cannot be met.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bound {
    pub vertex: u32,
    pub collider: u32,
    pub n: Vec3,
    pub centre: Vec3,
    pub room: f32,
}

impl Bound {
    #[inline]
    pub fn holds(&self, delta: Vec3) -> bool {
        let d = delta - self.centre;
        if self.n == Vec3::ZERO { d.length() <= self.room } else { self.n.dot(d) >= -self.room }
    }
}

/// A collider over one round: its index in the model, and where it is at
/// the round's start and end.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Posed<'m> {
    pub index: usize,
    pub collider: &'m Collider,
    pub from: Pose,
    pub to: Pose,
    pub response: Response,
}

/// The bounds of every corner of a triangle within reach of a collider,
/// sorted by vertex, into `out`. A collider that stays put over the round
/// gives each corner a direction: the one from the closest point of the
/// solid (of each nearby triangle, for a mesh) to the triangle's, with the
/// gap along it (a separating axis: the gap along it falls by at most
/// the corners' approach along it). A moving one gives balls around its own
/// motion, from a lower bound on the distance. A round may close a gap as
/// [`room`] allows, never below `floor` [m]; `free_motion` [m] is the most
/// any vertex wants to move in the round (triangles farther than it allows
/// are skipped).
pub(crate) fn bounds(colliders: &[Posed], trees: &mut Trees, positions: &[Vec3], triangles: &[[u32; 3]], floor: f64, free_motion: f32, out: &mut Vec<Bound>) {
    out.clear();
    for c in colliders {
        let turn = (c.to.rotation * c.from.rotation.inverse()).as_dquat();
        // In f64 from the quaternion's parts: glam's f32 angle rounds small turns to 0.
        let theta = 2.0 * turn.xyz().length().atan2(turn.w.abs());
        let shift = c.to.transform_point(c.from.inverse_transform_point(Vec3::ZERO));
        let own = |x: Vec3| c.to.transform_point(c.from.inverse_transform_point(x)) - x;
        // Beyond this distance the collider cannot bind: its ball's radius exceeds any wanted motion.
        let reach = if theta == 0.0 { ((free_motion + shift.length()) as f64 / GAMMA) as f32 * 1.01 + 1e-6 } else { f32::INFINITY };
        let tree = trees.get(c.index, c.collider.shape());
        let shape = c.collider.shape();
        let near = Near::new(shape, &c.from);
        let still = c.from == c.to;
        let mut chunks: Vec<Vec<Bound>> = vec![Vec::new(); triangles.len().div_ceil(CHUNK)];
        parallel::for_each_item(&mut chunks, |k, out| {
            for t in k * CHUNK..((k + 1) * CHUNK).min(triangles.len()) {
                let tri = triangles[t];
                let w = tri.map(|v| positions[v as usize]);
                if !w.iter().all(|x| x.is_finite()) {
                    continue;
                }
                if !near.within(&w, reach) {
                    continue;
                }
                let local = corners(positions, tri).map(|x| c.from.inverse_transform_point(x.as_vec3()).as_dvec3());
                // The collider-frame corners are rounded at the collider's position too.
                let eps = rounding(&[w[0], w[1], w[2], c.from.translation]);
                if still {
                    for (n, gap) in separations(shape, tree, local, reach) {
                        let room = room(gap, floor, eps) as f32;
                        let n = c.from.rotation * n.as_vec3();
                        if room < 0.0 || n == Vec3::ZERO {
                            out.extend(tri.map(|v| Bound { vertex: v, collider: c.index as u32, n: Vec3::ZERO, centre: Vec3::ZERO, room: -1.0 }));
                        } else if gap < reach as f64 {
                            out.extend(tri.map(|v| Bound { vertex: v, collider: c.index as u32, n, centre: Vec3::ZERO, room }));
                        }
                    }
                    continue;
                }
                let d = lower_bound(shape, tree, local, reach);
                let diameter = (0..3).map(|i| w[i].distance(w[(i + 1) % 3])).fold(0.0f32, f32::max) as f64;
                let r = room(d, floor, eps);
                let room = if r >= 0.0 { (r - theta * (d + diameter)) as f32 } else { -1.0 };
                for (i, &v) in tri.iter().enumerate() {
                    out.push(Bound { vertex: v, collider: c.index as u32, n: Vec3::ZERO, centre: own(w[i]), room });
                }
            }
        });
        out.extend(chunks.into_iter().flatten());
    }
    // Stable: the order within a vertex is the order found, whatever the threads.
    out.sort_by_key(|b| b.vertex);
}

/// Separating directions (collider frame) between the triangle `t` and the
/// solid, each with the gap along it [m] (from the support of the solid along
/// it to the triangle's lowest corner on it): one for a convex shape, one per
/// triangle within `reach` for a mesh. A zero direction: they meet.
fn separations(shape: &Shape, tree: Option<&Bvh>, t: [DVec3; 3], reach: f32) -> Vec<(DVec3, f64)> {
    let along = |n: DVec3, support: f64| (n, t.iter().map(|p| p.dot(n)).fold(f64::INFINITY, f64::min) - support);
    let dir = |(q, s): (DVec3, DVec3)| (q - s).normalize_or_zero();
    if let Shape::Mesh(m) = shape {
        let b = Aabb::of(&t.map(|p| p.as_vec3()));
        let query = Aabb { min: b.min - Vec3::splat(reach), max: b.max + Vec3::splat(reach) };
        let (p, tris) = (m.positions(), m.triangles());
        let mut out = Vec::new();
        if let Some(tree) = tree {
            tree.query(&query, |u| {
                let u = tris[u as usize].map(|v| p[v as usize].as_dvec3());
                match closest_triangle_triangle(t, u) {
                    None => out.push((DVec3::ZERO, 0.0)),
                    Some(pair) => {
                        let n = dir(pair);
                        out.push(along(n, u.iter().map(|x| x.dot(n)).fold(f64::NEG_INFINITY, f64::max)));
                    }
                }
            });
        }
        return out;
    }
    let Some(pair) = closest(shape, None, t, reach) else { return Vec::new() };
    let n = dir(pair);
    if n == DVec3::ZERO {
        return vec![(n, 0.0)];
    }
    vec![best_axis(shape, t, n)]
}

/// The support of a convex shape (collider frame) along `n`: the largest
/// n·x over its points. Infinite where unbounded.
fn support(shape: &Shape, n: DVec3) -> f64 {
    match shape {
        Shape::Sphere { radius } => *radius as f64,
        Shape::Plane => {
            if n.y > 0.0 && n.x == 0.0 && n.z == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        }
        Shape::Box { half_extents: h } => h.x as f64 * n.x.abs() + h.y as f64 * n.y.abs() + h.z as f64 * n.z.abs(),
        Shape::Capsule { radius, half_height } => *radius as f64 + *half_height as f64 * n.y.abs(),
        Shape::Cylinder { radius, half_height } => *radius as f64 * (n.x * n.x + n.z * n.z).sqrt() + *half_height as f64 * n.y.abs(),
        Shape::Mesh(_) => f64::INFINITY,
    }
}

/// Sides of the prism around a cylinder whose separating axes are tried
/// (each face normal with both signs): the prism holds the cylinder and lies
/// within 0.12 % of its radius of it (1/cos(π/64) − 1), so an axis among them
/// separates whenever the two are farther apart.
const PRISM_SIDES: usize = 64;

/// The unit direction, among `n` and the separating-axis candidates, along
/// which the triangle `t` lies farthest beyond the convex shape, and that
/// gap [m] (a lower bound on their distance, whatever the direction).
fn best_axis(shape: &Shape, t: [DVec3; 3], n: DVec3) -> (DVec3, f64) {
    let along = |n: DVec3| (n, t.iter().map(|p| p.dot(n)).fold(f64::INFINITY, f64::min) - support(shape, n));
    let mut best = along(n);
    if !matches!(shape, Shape::Box { .. } | Shape::Cylinder { .. }) {
        return best;
    }
    // For a box the candidates are complete: one separates whenever the two
    // are apart. For a cylinder, those of a prism around it.
    let edges = [t[1] - t[0], t[2] - t[1], t[0] - t[2]];
    let mut axes = vec![edges[0].cross(edges[1])];
    let mut directions = vec![DVec3::X, DVec3::Y, DVec3::Z];
    if matches!(shape, Shape::Cylinder { .. }) {
        directions = vec![DVec3::Y];
        for k in 0..PRISM_SIDES / 2 {
            let a = 2.0 * std::f64::consts::PI * k as f64 / PRISM_SIDES as f64;
            let (sin, cos) = a.sin_cos();
            axes.push(DVec3::new(cos, 0.0, sin));
            directions.push(DVec3::new(-sin, 0.0, cos));
        }
    }
    for d in &directions {
        axes.push(*d);
        axes.extend(edges.iter().map(|e| e.cross(*d)));
    }
    for l in axes {
        let l = l.normalize_or_zero();
        if l == DVec3::ZERO {
            continue;
        }
        for l in [l, -l] {
            let g = along(l);
            if g.1 > best.1 {
                best = g;
            }
        }
    }
    best
}

/// What f32 positions near these points may be off by [m]: a few units in
/// the last place of their largest coordinate.
pub(crate) fn rounding(points: &[Vec3]) -> f64 {
    let m = points.iter().fold(1.0f32, |m, x| m.max(x.abs().max_element()));
    8.0 * f32::EPSILON as f64 * m as f64
}

/// A lower bound on the distance [m] between the triangle `t` (collider
/// frame) and the solid; 0 when they may meet. Meshes look `reach` [m] around
/// the triangle (none of their triangles within it: the bound is `reach`).
fn lower_bound(shape: &Shape, tree: Option<&Bvh>, t: [DVec3; 3], reach: f32) -> f64 {
    match shape {
        Shape::Sphere { radius } => point_triangle(DVec3::ZERO, t) - *radius as f64,
        Shape::Plane => t.iter().map(|p| p.y).fold(f64::INFINITY, f64::min),
        Shape::Box { .. } => best_axis(shape, t, DVec3::Y).1.max(0.0),
        Shape::Capsule { radius, half_height } => {
            let h = *half_height as f64;
            segment_triangle(DVec3::new(0.0, -h, 0.0), DVec3::new(0.0, h, 0.0), t) - *radius as f64
        }
        Shape::Cylinder { .. } => {
            let (q, on_surface) = alternating(shape, t);
            if q == on_surface { 0.0 } else { best_axis(shape, t, (q - on_surface).normalize_or_zero()).1.max(0.0) }
        }
        Shape::Mesh(m) => {
            let reach = if reach.is_finite() { reach } else { (m.bounds().1 - m.bounds().0).length() };
            let b = Aabb::of(&t.map(|p| p.as_vec3()));
            let query = Aabb { min: b.min - Vec3::splat(reach), max: b.max + Vec3::splat(reach) };
            let (p, tris) = (m.positions(), m.triangles());
            let mut d = reach as f64;
            if let Some(tree) = tree {
                tree.query(&query, |u| d = d.min(triangle_triangle(t, tris[u as usize].map(|v| p[v as usize].as_dvec3()))));
            }
            d
        }
    }
}

/// The closest points of the triangle `t` (collider frame) and the solid's
/// surface (on the triangle, on the surface); two equal points when they
/// meet; `None` when nothing of the solid is within `reach` [m] (meshes and
/// the GJK shapes look no farther; the others always answer).
pub(crate) fn closest(shape: &Shape, tree: Option<&Bvh>, t: [DVec3; 3], reach: f32) -> Option<(DVec3, DVec3)> {
    let out_by = |q: DVec3, axis: DVec3, r: f64| {
        let d = q - axis;
        let len = d.length();
        if len > r { (q, axis + d * (r / len)) } else { (q, q) }
    };
    let reach = if reach.is_finite() { reach } else { 1e6 };
    match shape {
        Shape::Sphere { radius } => Some(out_by(closest_on_triangle(DVec3::ZERO, t).0, DVec3::ZERO, *radius as f64)),
        Shape::Plane => {
            let low = t.iter().copied().min_by(|a, b| a.y.total_cmp(&b.y))?;
            Some(if low.y > 0.0 { (low, DVec3::new(low.x, 0.0, low.z)) } else { (low, low) })
        }
        Shape::Capsule { radius, half_height } => {
            let h = *half_height as f64;
            Some(match closest_segment_triangle(DVec3::new(0.0, -h, 0.0), DVec3::new(0.0, h, 0.0), t) {
                Some((on_axis, q)) => out_by(q, on_axis, *radius as f64),
                None => (t[0], t[0]),
            })
        }
        Shape::Box { .. } | Shape::Cylinder { .. } => Some(alternating(shape, t)),
        Shape::Mesh(m) => {
            let b = Aabb::of(&t.map(|p| p.as_vec3()));
            let query = Aabb { min: b.min - Vec3::splat(reach), max: b.max + Vec3::splat(reach) };
            let (p, tris) = (m.positions(), m.triangles());
            let mut best: Option<(DVec3, DVec3)> = None;
            let mut meets = false;
            tree?.query(&query, |u| match closest_triangle_triangle(t, tris[u as usize].map(|v| p[v as usize].as_dvec3())) {
                None => meets = true,
                Some((a, b)) => {
                    if best.is_none_or(|(c, d)| a.distance_squared(b) < c.distance_squared(d)) {
                        best = Some((a, b));
                    }
                }
            });
            if meets { Some((t[0], t[0])) } else { best }
        }
    }
}

/// Most alternating projections: each takes a fixed fraction of the
/// remaining error, so this reaches f32 accuracy on all but grazing pairs.
const ALTERNATING: usize = 96;

/// The closest points of a triangle and a convex solid by alternating
/// projections (each onto the other set's closest point), which converge to
/// the closest pair of two disjoint convex sets; a triangle point inside the
/// solid: they meet. Only the direction is used, with the exact gap along
/// it, so its accuracy bounds how much room is given, never whether it is safe.
fn alternating(shape: &Shape, t: [DVec3; 3]) -> (DVec3, DVec3) {
    // From the corner nearest the surface: fewer steps along a flat approach.
    let mut q = t.iter().copied().min_by(|a, b| shape.project_local(a.as_vec3()).distance.total_cmp(&shape.project_local(b.as_vec3()).distance)).unwrap_or(t[0]);
    let mut on_surface = q;
    for _ in 0..ALTERNATING {
        let p = shape.project_local(q.as_vec3());
        if p.inside {
            return (q, q);
        }
        on_surface = p.point.as_dvec3();
        let next = closest_on_triangle(on_surface, t).0;
        let moved = next.distance_squared(q);
        q = next;
        if moved < 1e-24 {
            break;
        }
    }
    (q, on_surface)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::Shape;

    /// Every bound is at most the distance to sampled surface points, and
    /// positive for triangles well outside.
    #[test]
    fn bounds_are_below_the_distance_and_positive_outside() {
        let shapes =
            [Shape::Sphere { radius: 0.5 }, Shape::Box { half_extents: Vec3::new(0.5, 0.2, 0.3) }, Shape::Capsule { radius: 0.2, half_height: 0.4 }, Shape::Cylinder { radius: 0.3, half_height: 0.4 }];
        let mut seed = crate::testing::Xorshift32::new(7);
        let mut rnd = || 2.0 * seed.centred() as f64;
        for shape in &shapes {
            let mut positive = 0;
            for _ in 0..400 {
                let c = DVec3::new(rnd(), rnd(), rnd()) * 1.2;
                let t = [0, 1, 2].map(|_| c + DVec3::new(rnd(), rnd(), rnd()) * 0.3);
                let lb = lower_bound(shape, None, t, 1.0);
                // The true distance is at most that of any sampled triangle point to the surface.
                let mut true_d = f64::INFINITY;
                let mut inside = false;
                for i in 0..=10 {
                    for j in 0..=10 - i {
                        let (x, y) = (i as f64 / 10.0, j as f64 / 10.0);
                        let p = t[0] * (1.0 - x - y) + t[1] * x + t[2] * y;
                        let proj = shape.project_local(p.as_vec3());
                        inside |= proj.inside;
                        true_d = true_d.min(proj.distance as f64);
                    }
                }
                if inside {
                    assert!(lb <= 1e-6, "{shape:?}: {lb} for a triangle reaching inside");
                } else {
                    assert!(lb <= true_d + 1e-6, "{shape:?}: bound {lb} above the distance {true_d}");
                    positive += (lb > 0.0) as u32;
                    if true_d > 0.05 {
                        assert!(lb > 0.0, "{shape:?}: no room for a triangle {true_d} m away");
                    }
                }
            }
            assert!(positive > 50);
        }
    }
}
