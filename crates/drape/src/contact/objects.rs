//! The physical part of guaranteed contact against colliders, for what the
//! easy model's vertex response cannot see: a triangle whose inside ends
//! the step closer than the thickness to a collider (a rod under a cell, a
//! box edge across a face) is pushed out to it along the direction that
//! separated them at the start, with the collider's friction on the
//! sliding of the contact point relative to the surface. A point mostly on
//! pinned or held corners is left to the fail-safe ([`movable`]). An
//! implicit step learns beforehand which triangles rest on a collider
//! ([`resting`]), so that its solve holds them there.

use super::colliders::{Near, Posed, Trees, closest};
use super::distance::closest_on_triangle;
use super::pairs::corners;
use crate::collide::{self, Response};
use crate::intersect::bvh::Bvh;
use glam::Vec3;

/// One triangle near one collider: the corners' weights of the contact
/// point, the world normal at the end of the step, and the surface point at
/// the start and the end of the step.
#[derive(Debug, Clone, Copy)]
struct Touch {
    tri: [u32; 3],
    w: [f32; 3],
    n: Vec3,
    s0: Vec3,
    s1: Vec3,
    mu: f32,
    /// Σ wₖ² / mₖ: how the push is shared (0: every corner kinematic).
    denom: f32,
    /// The normal push it has given this step [m].
    pushed: f32,
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    touches: Vec<Touch>,
    /// Per vertex: the weight of its contact in [`resting`].
    weight: Vec<f32>,
}

/// Pushes out the triangles that end closer than `thickness` [m] to a
/// collider (found at `start`); returns how many, and sets `moved[v]` for
/// the vertices it moved. `iterations` Gauss–Seidel sweeps, in triangle order.
#[allow(clippy::too_many_arguments)]
pub(crate) fn resolve(
    colliders: &[Posed],
    trees: &mut Trees,
    triangles: &[[u32; 3]],
    inv_mass: &[f32],
    start: &[Vec3],
    x: &mut [Vec3],
    thickness: f32,
    iterations: u32,
    moved: &mut [bool],
    s: &mut Scratch,
) -> u32 {
    s.touches.clear();
    for c in colliders {
        let shape = c.collider.shape();
        let tree = trees.get(c.index, shape);
        let near = Near::new(shape, &c.from);
        let mu = match c.response {
            Response::Slide => 0.0,
            Response::Friction(mu) => mu,
            Response::Stick => f32::INFINITY,
        };
        for &tri in triangles {
            let (a, b) = (tri.map(|v| start[v as usize]), tri.map(|v| x[v as usize]));
            if !b.iter().all(|p| p.is_finite()) {
                continue;
            }
            let motion = (0..3).map(|i| a[i].distance(b[i])).fold(0.0f32, f32::max);
            let Some(t) = touch(c, tree, &near, start, tri, thickness + motion, inv_mass) else { continue };
            let denom = (0..3).map(|k| t.w[k] * t.w[k] * inv_mass[tri[k] as usize]).sum();
            let (s0, s1) = t.surface_in_world(c);
            s.touches.push(Touch { tri, w: t.w, n: c.to.rotation * t.normal, s0, s1, mu, denom, pushed: 0.0 });
        }
    }
    let im = |v: u32| inv_mass[v as usize];
    let mut count = 0;
    for _ in 0..iterations {
        for t in &mut s.touches {
            let point: Vec3 = (0..3).map(|k| x[t.tri[k] as usize] * t.w[k]).sum();
            let gap = t.n.dot(point - t.s1);
            if gap >= thickness || !(t.denom > 0.0) {
                continue;
            }
            let lambda = (thickness - gap) / t.denom;
            for k in 0..3 {
                x[t.tri[k] as usize] += t.n * (t.w[k] * im(t.tri[k]) * lambda);
                moved[t.tri[k] as usize] |= im(t.tri[k]) != 0.0;
            }
            count += (t.pushed == 0.0) as u32;
            t.pushed += thickness - gap;
        }
    }
    for t in s.touches.iter().filter(|t| t.pushed > 0.0) {
        let slide: Vec3 = (0..3).map(|k| (x[t.tri[k] as usize] - start[t.tri[k] as usize]) * t.w[k]).sum::<Vec3>() - (t.s1 - t.s0);
        let tangent = slide - t.n * t.n.dot(slide);
        let len = tangent.length();
        if !(len > 0.0) {
            continue;
        }
        let keep = if t.mu.is_finite() { (t.mu * t.pushed / len).min(1.0) } else { 1.0 };
        for k in 0..3 {
            x[t.tri[k] as usize] -= tangent * (keep * t.w[k] * im(t.tri[k]) / t.denom);
        }
    }
    count
}

/// The closest point of a triangle to a collider, in the collider's frame
/// at the start of the step.
struct Closest {
    /// The corners' weights of the triangle's point.
    w: [f32; 3],
    /// The unit direction from the surface to the triangle.
    normal: Vec3,
    /// The closest point of the collider's surface.
    surface: Vec3,
}

impl Closest {
    /// The surface point in the world at the start and at the end of the step.
    fn surface_in_world(&self, c: &Posed) -> (Vec3, Vec3) {
        (c.from.transform_point(self.surface), c.to.transform_point(self.surface))
    }
}

/// Where the triangle `tri` at `x` comes within `reach` [m] of the collider
/// `c` (posed at the step's start) with a point that is not a corner (the
/// vertex response has those) and can be moved ([`movable`]).
fn touch(c: &Posed, tree: Option<&Bvh>, near: &Near, x: &[Vec3], tri: [u32; 3], reach: f32, inv_mass: &[f32]) -> Option<Closest> {
    let a = tri.map(|v| x[v as usize]);
    if !near.within(&a, reach) || !a.iter().all(|p| p.is_finite()) {
        return None;
    }
    let local = corners(x, tri).map(|p| c.from.inverse_transform_point(p.as_vec3()).as_dvec3());
    let (q, on_surface) = closest(c.collider.shape(), tree, local, reach)?;
    let d = q.distance(on_surface);
    if !(d > 0.0 && d < reach as f64) {
        return None;
    }
    let w = closest_on_triangle(q, local).1.map(|w| w as f32);
    if w.iter().any(|&x| x >= 0.999) || !movable(&w, &tri, inv_mass) {
        return None;
    }
    Some(Closest { w, normal: ((q - on_surface) / d).as_vec3(), surface: on_surface.as_vec3() })
}

/// How much farther than the thickness a triangle may be from a collider at
/// the start of a step and still rest on it, as a fraction of the
/// thickness. The push leaves a triangle at the thickness along the normal
/// it had, a little farther in distance where it turns about an edge; a
/// held cloth may stay up to this much more than the thickness off the surface.
const RESTING_MARGIN: f32 = 0.25;

/// The least weight of a corner in a resting contact point for that corner
/// to be held by it: a corner that carries less moves the point little, and
/// holding it would only stiffen the cloth around the contact.
const RESTING_WEIGHT: f32 = 0.25;

/// The colliders that cloth triangles rest on at the start of a step (`x`),
/// with the inside of a triangle (over an edge or a corner, on a rod or a
/// curved surface: a corner of a triangle is a vertex contact): for each free
/// vertex carrying at least [`RESTING_WEIGHT`] of such a contact point, the
/// surface at that point carried over the step of `dt` seconds (the
/// heaviest such contact when there are several). An implicit integrator
/// holds these along their normals when they press in, as it holds the
/// vertices resting on a surface, but without friction; without this, each step's solve pulls a
/// cloth lying over an edge into the collider and the push throws it back
/// out, stretching the cloth a little more every step. The hold is stronger
/// than the contact (each such vertex keeps its normal velocity, where only
/// their weighted sum must), so a triangle turns about an edge over steps,
/// not within one.
#[allow(clippy::too_many_arguments)]
pub(crate) fn resting(colliders: &[Posed], trees: &mut Trees, triangles: &[[u32; 3]], inv_mass: &[f32], x: &[Vec3], thickness: f32, dt: f32, s: &mut Scratch, out: &mut Vec<Option<collide::Touch>>) {
    out.clear();
    out.resize(x.len(), None);
    s.weight.clear();
    s.weight.resize(x.len(), 0.0);
    let reach = thickness * (1.0 + RESTING_MARGIN);
    for c in colliders {
        let tree = trees.get(c.index, c.collider.shape());
        let near = Near::new(c.collider.shape(), &c.from);
        for &tri in triangles {
            let Some(t) = touch(c, tree, &near, x, tri, reach, inv_mass) else { continue };
            let (s0, s1) = t.surface_in_world(c);
            // Without friction of its own: the hold's impulse at a vertex is not the contact's, and
            // friction bounded by it held a cloth on a box corner that slides off it. The push's applies.
            let surface = collide::Touch { normal: c.to.rotation * t.normal, velocity: (s1 - s0) / dt, response: Response::Slide };
            for k in 0..3 {
                let v = tri[k] as usize;
                if t.w[k] >= RESTING_WEIGHT && t.w[k] > s.weight[v] && inv_mass[v] != 0.0 {
                    s.weight[v] = t.w[k];
                    out[v] = Some(surface);
                }
            }
        }
    }
}

/// Whether a contact point with corner weights `w` on `vertices` can be
/// pushed through its free vertices: it moves by at least half of what they
/// move (the weights of the free ones add up to at least ½). A point mostly
/// on pinned or held vertices would fling the others by many times its gap;
/// the fail-safe keeps it safe, or reports it.
pub(crate) fn movable(w: &[f32], vertices: &[u32], inv_mass: &[f32]) -> bool {
    w.iter().zip(vertices).filter(|(_, v)| inv_mass[**v as usize] != 0.0).map(|(w, _)| w.abs()).sum::<f32>() >= 0.5
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{Collider, Pose, Shape};

    const THICKNESS: f32 = 1e-3;

    /// A triangle facing (1, 1, 1) at `gap` [m] from the top corner (0.1, 0.1, 0.1)
    /// of a 0.2 m cube, that corner's foot at weights `w` of its corners.
    fn over_the_corner(gap: f32, w: [f32; 3]) -> Vec<Vec3> {
        let n = Vec3::ONE.normalize();
        let (u, v) = n.any_orthonormal_pair();
        let foot = Vec3::splat(0.1) + n * gap;
        let c = [u, -0.5 * u + 0.866 * v, -0.5 * u - 0.866 * v].map(|d| d * 0.03);
        let at_w: Vec3 = (0..3).map(|k| c[k] * w[k]).sum();
        c.iter().map(|&p| p - at_w + foot).collect()
    }

    fn resting_of(x: &[Vec3], inv_mass: &[f32], to: Pose, dt: f32) -> Vec<Option<collide::Touch>> {
        let cube = Collider::fixed("cube", Shape::Box { half_extents: Vec3::splat(0.1) }, Pose::IDENTITY, Response::Friction(0.5), "collider[0]").unwrap();
        let posed = [Posed { index: 0, collider: &cube, from: Pose::IDENTITY, to, response: cube.response() }];
        let mut out = Vec::new();
        resting(&posed, &mut Trees::default(), &[[0, 1, 2]], inv_mass, x, THICKNESS, dt, &mut Scratch::default(), &mut out);
        out
    }

    /// The corners of a triangle resting on a cube's corner that carry a
    /// quarter or more of the contact point and are free get the corner's
    /// surface, its normal along the contact, without friction; a triangle
    /// rests on it up to the margin, and not beyond.
    #[test]
    fn the_free_corners_carrying_a_resting_contact_point_get_its_surface() {
        let n = Vec3::ONE.normalize();
        let x = over_the_corner(1.1 * THICKNESS, [1.0 / 3.0; 3]);
        let all = resting_of(&x, &[1.0; 3], Pose::IDENTITY, 0.01);
        for t in &all {
            let t = t.expect("every corner carries a third");
            assert!(t.normal.dot(n) > 0.999 && t.velocity == Vec3::ZERO && t.response == Response::Slide, "{t:?}");
        }
        let pinned = resting_of(&x, &[1.0, 0.0, 1.0], Pose::IDENTITY, 0.01);
        assert!(pinned[0].is_some() && pinned[1].is_none() && pinned[2].is_some(), "{pinned:?}");
        let light = resting_of(&over_the_corner(1.1 * THICKNESS, [0.6, 0.3, 0.1]), &[1.0; 3], Pose::IDENTITY, 0.01);
        assert!(light[0].is_some() && light[1].is_some() && light[2].is_none(), "the corner carrying a tenth is not held: {light:?}");
        for (scale, rests) in [(0.95, true), (1.05, false)] {
            let at = resting_of(&over_the_corner((1.0 + RESTING_MARGIN) * THICKNESS * scale, [1.0 / 3.0; 3]), &[1.0; 3], Pose::IDENTITY, 0.01);
            assert!(at.iter().all(|t| t.is_some() == rests), "at {scale} of the margin: {at:?}");
        }
    }

    /// The surface of a moving collider moves with it over the step.
    #[test]
    fn a_moving_colliders_resting_surface_has_its_velocity() {
        let x = over_the_corner(1.1 * THICKNESS, [1.0 / 3.0; 3]);
        let moved = resting_of(&x, &[1.0; 3], Pose::at(Vec3::new(0.0, 0.01, 0.0)), 0.01);
        for t in moved {
            let t = t.unwrap();
            assert!((t.velocity - Vec3::Y).length() < 1e-4, "{t:?}");
        }
    }
}
