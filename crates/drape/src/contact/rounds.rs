//! The fail-safe of guaranteed contact: moves every vertex from its
//! start-of-step position toward its end position in rounds, each of which
//! is proved free of contact before it is taken.
//!
//! A round wants to move vertex v by `want[v]` along a straight line. Each
//! vertex gets a box holding every displacement the round may give it (its
//! start, its wanted end, the cloth's mean displacement, the colliders' own
//! motion at it), and only features whose boxes overlap, and that are no
//! farther apart than their vertices can move within them, can meet
//! ([`super::pairs`]). For a listed pair, the gap g along an axis n that
//! separates it at the round's start falls along straight-line motion by at
//! most the largest approach along n of a vertex of one feature toward a
//! vertex of the other, so each such vertex pair may close by γ·g (never
//! below a quarter of the thickness). Against a collider, each corner of a
//! triangle must keep to its [`Bound`] ([`super::colliders`]). Vertices in a
//! broken condition first lose only the forbidden approach ([`project`]),
//! then have their displacement halved toward an anchor (the cloth's mean
//! displacement, or the collider's own motion where a collider is near),
//! until every condition holds; at the anchors they all hold, except where a
//! pinned or held vertex, or a moving collider, drives into the cloth, which
//! is reported. Vertices cut short try again in the next round from where
//! they got to; after the last round they stay there, with a velocity that
//! agrees with the move.

use super::Unsaved;
use super::colliders::{self, Bound, Posed, Trees};
use super::distance::{closest_between_segments, closest_on_triangle};
use super::pairs::{self, Pairs};
use crate::intersect::bvh::Aabb;
use crate::topology::Edges;
use glam::Vec3;

/// Fraction of a pair's distance that a round may close (dimensionless).
/// Below 1 so a pair never closes completely; 0.8 leaves a fifth.
pub(crate) const GAMMA: f64 = 0.8;

/// The gap, as a fraction of the thickness, below which a round closes no
/// pair further (dimensionless): rounds that each close a fraction of a gap
/// would otherwise squeeze it toward zero, where rounding rules. A quarter
/// of the thickness is well clear of rounding and leaves the proximity
/// response most of the thickness to restore.
pub(crate) const FLOOR: f64 = 0.25;

/// How far a pair `gap` [m] apart may close in a round, never below the
/// `floor` [m] (`eps` [m] of rounding taken off); negative when it cannot.
pub(crate) fn room(gap: f64, floor: f64, eps: f64) -> f64 {
    let g = gap - eps;
    if g <= 0.0 { -1.0 } else { (GAMMA * g).min(g - floor).max(0.0) }
}

/// Passes of a round's settling. A broken condition's vertices are halved
/// toward their anchors for the first half (2⁻³² of a displacement is below
/// f32 rounding) and put on them for the rest, while anchors spread from the
/// colliders one vertex pair per pass.
const PASSES: u32 = 64;

/// What one step's rounds did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Outcome {
    pub rounds: u32,
    /// Vertices left short of their end position after the last round.
    pub limited: u32,
    /// Conditions that could not be met (a kinematic vertex or a moving
    /// collider driving into the cloth), and the first of them.
    pub unsaved: u32,
    pub first_unsaved: Option<Unsaved>,
}

/// Two vertices of a listed pair, `i` on one feature and `j` on the other,
/// and how far they may approach each other along `n` (the direction from
/// the second feature to the first at the round's start) [m]. A zero `n`
/// (features touching): they may not move relative to each other at all.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Link {
    i: u32,
    j: u32,
    n: Vec3,
    room: f32,
}

impl Link {
    #[inline]
    fn holds(&self, di: Vec3, dj: Vec3) -> bool {
        if self.n == Vec3::ZERO { di == dj } else { self.n.dot(di - dj) >= -self.room }
    }
}

/// Scratch of the rounds, reused from step to step.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    y: Vec<Vec3>,
    want: Vec<Vec3>,
    delta: Vec<Vec3>,
    anchor: Vec<Vec3>,
    near_collider: Vec<bool>,
    broken: Vec<bool>,
    boxes: Vec<Aabb>,
    pairs: Pairs,
    /// The boxes `pairs` were found with in this step (empty: none yet).
    found_boxes: Vec<Aabb>,
    links: Vec<Link>,
    bounds: Vec<Bound>,
    /// Per vertex: its collider bounds, `bounds[bound_start[v]..bound_start[v + 1]]`.
    bound_start: Vec<u32>,
    /// Conditions that could not be met.
    unsaved: Vec<Unsaved>,
}

/// Inputs of [`run`] that stay the same over a step.
pub(crate) struct Step<'a> {
    pub triangles: &'a [[u32; 3]],
    pub edges: &'a Edges,
    pub mass: &'a [f32],
    /// 0 for kinematic vertices (pinned or held), which move as told.
    pub inv_mass: &'a [f32],
    /// The contact thickness [m]: boxes grow by half of it (pairs closer
    /// than it are listed), and no round closes a gap below a quarter of it.
    pub thickness: f32,
    pub max_rounds: u32,
}

/// Moves `positions` (end positions on entry) to where the rounds got them
/// from `start`; vertices left short get the velocity of their move over `dt`.
/// `colliders` are posed at the step's start and end.
/// `found` are pairs already found at `start` with their boxes: a round
/// takes them, or the last ones it found itself, when its own boxes fit
/// inside (every position it may reach is then where they were looked for).
#[allow(clippy::too_many_arguments)]
pub(crate) fn run(step: &Step, colliders: &[Posed], trees: &mut Trees, found: (&[Aabb], &Pairs), start: &[Vec3], dt: f32, positions: &mut [Vec3], velocities: &mut [Vec3], s: &mut Scratch) -> Outcome {
    let n = start.len();
    s.y.clear();
    s.y.extend_from_slice(start);
    s.delta.resize(n, Vec3::ZERO);
    s.anchor.resize(n, Vec3::ZERO);
    s.near_collider.resize(n, false);
    s.broken.resize(n, false);
    s.want.resize(n, Vec3::ZERO);
    let mut out = Outcome::default();
    s.found_boxes.clear();
    let at_end: Vec<Posed> = colliders.iter().map(|c| Posed { from: c.to, ..*c }).collect();
    for round in 0..step.max_rounds.max(1) {
        for v in 0..n {
            s.want[v] = positions[v] - s.y[v];
        }
        if round > 0 && s.want.iter().all(|w| *w == Vec3::ZERO) {
            break;
        }
        out.rounds = round + 1;
        let limited = one_round(step, if round == 0 { colliders } else { &at_end }, trees, found, positions, s, &mut out);
        if limited == 0 {
            break;
        }
    }
    let inv_dt = 1.0 / dt;
    out.limited = 0;
    for v in 0..n {
        if s.y[v] != positions[v] {
            out.limited += 1;
            positions[v] = s.y[v];
            velocities[v] = (s.y[v] - start[v]) * inv_dt;
        }
    }
    out
}

/// The mass-weighted mean displacement from `a` to `b` of the free vertices.
pub(crate) fn mean_displacement(mass: &[f32], inv_mass: &[f32], a: &[Vec3], b: &[Vec3]) -> Vec3 {
    let (mut sum, mut total) = (glam::DVec3::ZERO, 0.0f64);
    for v in (0..a.len()).filter(|&v| inv_mass[v] != 0.0) {
        sum += (b[v] - a[v]).as_dvec3() * mass[v] as f64;
        total += mass[v] as f64;
    }
    if total > 0.0 { (sum / total).as_vec3() } else { Vec3::ZERO }
}

/// One round from `s.y` toward `target`; returns how many free vertices it cut short.
#[allow(clippy::too_many_arguments)]
fn one_round(step: &Step, colliders: &[Posed], trees: &mut Trees, found: (&[Aabb], &Pairs), target: &[Vec3], s: &mut Scratch, out: &mut Outcome) -> u32 {
    let n = s.y.len();
    let free = |v: usize| step.inv_mass[v] != 0.0;
    // The cloth's mean displacement: vertices moving with it move with each other.
    let mean = mean_displacement(step.mass, step.inv_mass, &s.y, target);
    // The farthest any vertex may go in the round: its wish or the mean, and
    // its box's growth (a pinned vertex's wish counts too).
    let farthest = (0..n).map(|v| s.want[v].length()).fold(mean.length(), f32::max) + step.thickness;
    let floor = FLOOR * step.thickness as f64;
    colliders::bounds(colliders, trees, &s.y, step.triangles, floor, farthest, &mut s.bounds);
    s.bound_start.clear();
    s.bound_start.resize(n + 1, 0);
    for b in &s.bounds {
        s.bound_start[b.vertex as usize + 1] += 1;
    }
    for v in 0..n {
        s.bound_start[v + 1] += s.bound_start[v];
    }
    let grow = Vec3::splat(0.5 * step.thickness);
    s.boxes.clear();
    for v in 0..n {
        let y = s.y[v];
        let mut b = Aabb::of(&[y, y + s.want[v]]);
        if free(v) {
            b = b.union(Aabb::of(&[y + mean]));
            for bound in &s.bounds[s.bound_start[v] as usize..s.bound_start[v + 1] as usize] {
                b = b.union(Aabb::of(&[y + bound.centre]));
            }
        }
        s.boxes.push(Aabb { min: b.min - grow, max: b.max + grow });
    }
    // Boxes inside those some pairs were found with: every pair that may meet is there.
    let inside = |boxes: &[Aabb]| boxes.len() == n && s.boxes.iter().zip(boxes).all(|(a, b)| a.min.cmpge(b.min).all() && a.max.cmple(b.max).all());
    let pairs = if inside(found.0) {
        found.1
    } else {
        if !inside(&s.found_boxes) {
            pairs::find(&s.y, &s.boxes, step.triangles, step.edges, &mut s.pairs);
            s.found_boxes.clone_from(&s.boxes);
        }
        &s.pairs
    };
    let eps = colliders::rounding(&s.y);
    let y = &s.y;
    let x = |v: u32| y[v as usize].as_dvec3();
    s.links.clear();
    for p in &pairs.point_triangle {
        let tri = step.triangles[p.t as usize];
        let q = closest_on_triangle(x(p.p), tri.map(x)).0;
        let n = (x(p.p) - q).normalize_or_zero();
        let gap = n.dot(x(p.p)) - tri.iter().map(|&c| n.dot(x(c))).fold(f64::NEG_INFINITY, f64::max);
        link(&mut s.links, &[p.p], &tri, n, room(gap, floor, eps));
    }
    for p in &pairs.edge_edge {
        let ([a, b], [c, d]) = (step.edges.ends[p.e as usize], step.edges.ends[p.f as usize]);
        let (u, w) = closest_between_segments(x(a), x(b), x(c), x(d));
        let n = ((x(a) + (x(b) - x(a)) * u) - (x(c) + (x(d) - x(c)) * w)).normalize_or_zero();
        let gap = n.dot(x(a)).min(n.dot(x(b))) - n.dot(x(c)).max(n.dot(x(d)));
        link(&mut s.links, &[a, b], &[c, d], n, room(gap, floor, eps));
    }

    for v in 0..n {
        s.delta[v] = s.want[v];
        s.anchor[v] = mean;
        s.near_collider[v] = false;
    }
    project(step, s);
    if !settle(step, s, false) {
        // Not settled: the round stands still (no free vertex moves), which
        // breaks nothing unless something kinematic moves into the cloth.
        s.delta.iter_mut().enumerate().filter(|(v, _)| step.inv_mass[*v] != 0.0).for_each(|(_, d)| *d = Vec3::ZERO);
    }
    s.unsaved.clear();
    settle(step, s, true);
    out.unsaved += s.unsaved.len() as u32;
    if let Some(&pair) = s.unsaved.first() {
        out.first_unsaved.get_or_insert(pair);
    }
    let mut limited = 0;
    for v in 0..n {
        if !free(v) || s.delta[v] == s.want[v] {
            s.y[v] = target[v];
        } else {
            limited += 1;
            s.y[v] += s.delta[v];
        }
    }
    limited
}

/// The links of a pair: every vertex of feature `a` with every vertex of
/// feature `b`, which lies behind it along `n` (the gap along a fixed axis
/// between the features' hulls falls by at most the approach of a vertex
/// pair along it, so each may close by the pair's `room` [m]). No room or no
/// direction: the pair may not move relative to each other.
fn link(links: &mut Vec<Link>, a: &[u32], b: &[u32], n: glam::DVec3, room: f64) {
    let (n, room) = if room >= 0.0 && n != glam::DVec3::ZERO { (n.as_vec3(), room as f32) } else { (Vec3::ZERO, 0.0) };
    for &i in a {
        for &j in b {
            links.push(Link { i, j, n, room });
        }
    }
}

/// Sweeps of [`project`].
const PROJECTIONS: u32 = 4;

/// Takes out of each displacement only the approach a broken directional
/// condition forbids (a vertex sliding on a collider keeps its sliding),
/// kept within the vertex's box so no unlisted pair can meet. A few
/// sweeps; whatever is still broken is left to [`settle`], which checks
/// everything.
fn project(step: &Step, s: &mut Scratch) {
    let free = |v: usize| step.inv_mass[v] != 0.0;
    let clamp = |d: Vec3, y: Vec3, b: &Aabb| (y + d).clamp(b.min, b.max) - y;
    for _ in 0..PROJECTIONS {
        for b in &s.bounds {
            let v = b.vertex as usize;
            if !free(v) || b.n == Vec3::ZERO || b.room < 0.0 || b.holds(s.delta[v]) {
                continue;
            }
            let excess = -0.999 * b.room - b.n.dot(s.delta[v] - b.centre);
            s.delta[v] = clamp(s.delta[v] + b.n * excess, s.y[v], &s.boxes[v]);
        }
        for l in &s.links {
            let (i, j) = (l.i as usize, l.j as usize);
            if l.n == Vec3::ZERO || l.holds(s.delta[i], s.delta[j]) || !(free(i) || free(j)) {
                continue;
            }
            let excess = -0.999 * l.room - l.n.dot(s.delta[i] - s.delta[j]);
            let (si, sj) = match (free(i), free(j)) {
                (true, true) => (0.5, 0.5),
                (true, false) => (1.0, 0.0),
                _ => (0.0, 1.0),
            };
            s.delta[i] = clamp(s.delta[i] + l.n * (si * excess), s.y[i], &s.boxes[i]);
            s.delta[j] = clamp(s.delta[j] - l.n * (sj * excess), s.y[j], &s.boxes[j]);
        }
    }
}

/// Halves the displacements of the vertices in broken conditions toward
/// their anchors until none is broken; false if that takes too long. With
/// `report`, only lists the broken conditions in `s.unsaved`.
fn settle(step: &Step, s: &mut Scratch, report: bool) -> bool {
    let n = s.y.len();
    let free = |v: usize| step.inv_mass[v] != 0.0;
    for pass in 0..PASSES {
        s.broken.iter_mut().for_each(|b| *b = false);
        let mut any = false;
        for l in &s.links {
            let (i, j) = (l.i as usize, l.j as usize);
            if l.holds(s.delta[i], s.delta[j]) {
                continue;
            }
            if report {
                s.unsaved.push(Unsaved::Vertices(l.i, l.j));
                continue;
            }
            if !(free(i) || free(j)) {
                continue; // two kinematic vertices: nothing to move
            }
            // A kinematic vertex driving into the cloth may be beyond saving:
            // after half the passes it is left to the report.
            any |= (free(i) && free(j)) || pass < PASSES / 2;
            if free(i) && free(j) && pass >= 4 && s.anchor[i] != s.anchor[j] {
                // Anchored apart (one follows a collider): both follow the
                // collider, if that stays inside the other's box.
                let (from, to) = if s.near_collider[i] { (i, j) } else { (j, i) };
                let (b, p) = (&s.boxes[to], s.y[to] + s.anchor[from]);
                if p.cmpge(b.min).all() && p.cmple(b.max).all() {
                    s.anchor[to] = s.anchor[from];
                    s.near_collider[to] = s.near_collider[from];
                }
            }
            s.broken[i] |= free(i);
            s.broken[j] |= free(j);
        }
        for v in 0..n {
            for bound in &s.bounds[s.bound_start[v] as usize..s.bound_start[v + 1] as usize] {
                if bound.holds(s.delta[v]) {
                    continue;
                }
                if report {
                    s.unsaved.push(Unsaved::Collider { vertex: v as u32, collider: bound.collider });
                    continue;
                }
                if !free(v) {
                    continue; // a kinematic vertex in a collider's way
                }
                // No room at all (touching): follow the collider, which is the best there is.
                any |= bound.room >= 0.0;
                s.anchor[v] = bound.centre;
                s.near_collider[v] = true;
                s.broken[v] = true;
            }
        }
        if report {
            return s.unsaved.is_empty();
        }
        if !any {
            return true;
        }
        let to_anchor = pass >= PASSES / 2;
        for v in 0..n {
            if s.broken[v] {
                s.delta[v] = if to_anchor { s.anchor[v] } else { s.anchor[v] + 0.5 * (s.delta[v] - s.anchor[v]) };
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{Collider, Pose, Response, Shape};

    fn rng(seed: &mut crate::testing::Xorshift32) -> f32 {
        seed.centred()
    }

    /// Random wishes, however large, never carry the sheet through itself or
    /// through a thin collider: the rounds' end state has no crossing that
    /// the start did not have, by the exact triangle test and by sampling
    /// the collider.
    #[test]
    fn random_wishes_never_cross_the_sheet_or_a_collider() {
        let shapes = [
            (Shape::Box { half_extents: Vec3::new(0.3, 0.001, 0.3) }, Pose::IDENTITY),
            (Shape::Capsule { radius: 0.004, half_height: 1.0 }, Pose::new(Vec3::ZERO, glam::Quat::from_rotation_z(std::f32::consts::FRAC_PI_2))),
            (Shape::Sphere { radius: 0.1 }, Pose::IDENTITY),
            (Shape::Cylinder { radius: 0.05, half_height: 0.2 }, Pose::IDENTITY),
            (Shape::Plane, Pose::at(Vec3::new(0.0, -0.02, 0.0))),
        ];
        let (nx, ny) = (12u32, 12u32);
        let triangles = crate::model::grid_triangles(nx, ny);
        let edges = Edges::new(&triangles);
        let mut seed = crate::testing::Xorshift32::new(0x1234_5678);
        for (k, (shape, pose)) in shapes.iter().enumerate() {
            let collider = Collider::fixed("c", shape.clone(), *pose, Response::Slide, "collider[0]").unwrap();
            for trial in 0..6 {
                // A sheet 2 cm above the collider's top, gently crumpled.
                let start: Vec<Vec3> = (0..nx * ny).map(|i| Vec3::new((i % nx) as f32 * 0.05 - 0.275, 0.02 + 0.004 * rng(&mut seed).abs(), (i / nx) as f32 * 0.05 - 0.275)).collect();
                let start: Vec<Vec3> = start
                    .iter()
                    .map(|p| *p + Vec3::new(0.0, if matches!(shape, Shape::Sphere { .. }) { 0.1 } else { 0.0 } + if matches!(shape, Shape::Cylinder { .. }) { 0.2 } else { 0.0 }, 0.0))
                    .collect();
                assert_eq!(crate::intersect::count_self_intersections(&start, &triangles), 0);
                // Wishes: fall through the collider by up to 10 cm, jumble by up to 5 cm.
                let mut end: Vec<Vec3> = start.iter().map(|p| *p + Vec3::new(0.05 * rng(&mut seed), -0.1 * (0.5 + rng(&mut seed)), 0.05 * rng(&mut seed))).collect();
                let mut velocities = vec![Vec3::ZERO; end.len()];
                let mass = vec![1.0; end.len()];
                let mut inv_mass = vec![1.0; end.len()];
                inv_mass[0] = 0.0; // one pinned corner that stays put
                end[0] = start[0];
                let step = Step { triangles: &triangles, edges: &edges, mass: &mass, inv_mass: &inv_mass, thickness: 1e-3, max_rounds: 8 };
                let posed = [Posed { index: 0, collider: &collider, from: *pose, to: *pose, response: Response::Slide }];
                let mut s = Scratch::default();
                let out = run(&step, &posed, &mut Trees::default(), (&[], &Pairs::default()), &start, 0.01, &mut end, &mut velocities, &mut s);
                assert_eq!(out.unsaved, 0, "shape {k}, trial {trial}: {out:?}");
                assert_eq!(crate::intersect::count_self_intersections(&end, &triangles), 0, "shape {k}, trial {trial}: the sheet crossed itself");
                if k == 0 {
                    // Nothing passed through the board: whatever is over it is still above it.
                    let under = end.iter().filter(|p| p.x.abs() < 0.29 && p.z.abs() < 0.29 && p.y < 0.0).count();
                    assert_eq!(under, 0, "trial {trial}: {under} vertices went through the board ({out:?})");
                }
                for t in &triangles {
                    for i in 0..=8 {
                        for j in 0..=8 - i {
                            let (a, b) = (i as f32 / 8.0, j as f32 / 8.0);
                            let p = end[t[0] as usize] * (1.0 - a - b) + end[t[1] as usize] * a + end[t[2] as usize] * b;
                            assert!(!shape.project_local(pose.inverse_transform_point(p)).inside, "shape {k}, trial {trial}: triangle {t:?} inside ({out:?})");
                        }
                    }
                }
            }
        }
    }
}
