//! The physical part of guaranteed contact against colliders, for what the
//! easy model's vertex response cannot see: a triangle whose inside ends
//! the step closer than the thickness to a collider (a rod under a cell, a
//! box edge across a face) is pushed out to it along the direction that
//! separated them at the start, with the collider's friction on the
//! sliding of the contact point relative to the surface. A point mostly on
//! pinned or held corners is left to the fail-safe ([`movable`]).

use super::colliders::{Near, Posed, Trees, closest};
use super::distance::closest_on_triangle;
use super::pairs::corners;
use crate::collide::Response;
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
            let motion = (0..3).map(|i| a[i].distance(b[i])).fold(0.0f32, f32::max);
            let reach = thickness + motion;
            if !near.within(&a, reach) || !(a.iter().all(|p| p.is_finite()) && b.iter().all(|p| p.is_finite())) {
                continue;
            }
            let local = corners(start, tri).map(|p| c.from.inverse_transform_point(p.as_vec3()).as_dvec3());
            let Some((q, on_surface)) = closest(shape, tree, local, reach) else { continue };
            let d = q.distance(on_surface);
            if !(d > 0.0 && d < reach as f64) {
                continue;
            }
            let w = closest_on_triangle(q, local).1.map(|w| w as f32);
            if w.iter().any(|&x| x >= 0.999) {
                continue; // a corner: the vertex response has it
            }
            let n = c.to.rotation * ((q - on_surface) / d).as_vec3();
            let sl = on_surface.as_vec3();
            if !movable(&w, &tri, inv_mass) {
                continue;
            }
            let denom = (0..3).map(|k| w[k] * w[k] * inv_mass[tri[k] as usize]).sum();
            s.touches.push(Touch { tri, w, n, s0: c.from.transform_point(sl), s1: c.to.transform_point(sl), mu, denom, pushed: 0.0 });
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

/// Whether a contact point with corner weights `w` on `vertices` can be
/// pushed through its free vertices: it moves by at least half of what they
/// move (the weights of the free ones add up to at least ½). A point mostly
/// on pinned or held vertices would fling the others by many times its gap;
/// the fail-safe keeps it safe, or reports it.
pub(crate) fn movable(w: &[f32], vertices: &[u32], inv_mass: &[f32]) -> bool {
    w.iter().zip(vertices).filter(|(_, v)| inv_mass[**v as usize] != 0.0).map(|(w, _)| w.abs()).sum::<f32>() >= 0.5
}
