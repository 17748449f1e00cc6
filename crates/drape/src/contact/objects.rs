//! The physical part of guaranteed contact against colliders, for what the
//! easy model's vertex response cannot see: a triangle whose inside ends
//! the step closer than the thickness to a collider (a rod under a cell, a
//! box edge across a face) is pushed out to it along the direction that
//! separated them at the start, with the collider's friction on the
//! sliding of the contact point relative to the surface.

use super::colliders::{Posed, Trees, closest};
use super::distance::closest_on_triangle;
use super::pairs::corners;
use crate::collide::Response;
use crate::intersect::bvh::Aabb;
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
        let bound = shape.bounding_ball().map(|(centre, r)| (c.from.transform_point(centre), r));
        let (normal, origin) = (c.from.rotation * Vec3::Y, c.from.translation);
        let mu = match c.response {
            Response::Slide => 0.0,
            Response::Friction(mu) => mu,
            Response::Stick => f32::INFINITY,
        };
        for &tri in triangles {
            let (a, b) = (tri.map(|v| start[v as usize]), tri.map(|v| x[v as usize]));
            let motion = (0..3).map(|i| a[i].distance(b[i])).fold(0.0f32, f32::max);
            let reach = thickness + motion;
            let near = match bound {
                Some((centre, r)) => {
                    let h = Aabb::of(&a);
                    (centre.clamp(h.min, h.max) - centre).length() <= r + reach
                }
                None => a.iter().map(|&p| normal.dot(p - origin)).fold(f32::INFINITY, f32::min) <= reach,
            };
            if !near || !(a.iter().all(|p| p.is_finite()) && b.iter().all(|p| p.is_finite())) {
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
            s.touches.push(Touch { tri, w, n, s0: c.from.transform_point(sl), s1: c.to.transform_point(sl), mu });
        }
    }
    let im = |v: u32| inv_mass[v as usize];
    let mut pushed = vec![0.0f32; s.touches.len()];
    let mut count = 0;
    for _ in 0..iterations {
        for (t, p) in s.touches.iter().zip(&mut pushed) {
            let point: Vec3 = (0..3).map(|k| x[t.tri[k] as usize] * t.w[k]).sum();
            let gap = t.n.dot(point - t.s1);
            let denom: f32 = (0..3).map(|k| t.w[k] * t.w[k] * im(t.tri[k])).sum();
            if gap >= thickness || !(denom > 0.0) {
                continue;
            }
            let lambda = (thickness - gap) / denom;
            for k in 0..3 {
                x[t.tri[k] as usize] += t.n * (t.w[k] * im(t.tri[k]) * lambda);
                moved[t.tri[k] as usize] |= im(t.tri[k]) != 0.0;
            }
            count += (*p == 0.0) as u32;
            *p += thickness - gap;
        }
    }
    for (t, &p) in s.touches.iter().zip(&pushed) {
        let denom: f32 = (0..3).map(|k| t.w[k] * t.w[k] * im(t.tri[k])).sum();
        if p == 0.0 || !(denom > 0.0) {
            continue;
        }
        let slide: Vec3 = (0..3).map(|k| (x[t.tri[k] as usize] - start[t.tri[k] as usize]) * t.w[k]).sum::<Vec3>() - (t.s1 - t.s0);
        let tangent = slide - t.n * t.n.dot(slide);
        let len = tangent.length();
        if !(len > 0.0) {
            continue;
        }
        let keep = if t.mu.is_finite() { (t.mu * p / len).min(1.0) } else { 1.0 };
        for k in 0..3 {
            x[t.tri[k] as usize] -= tangent * (keep * t.w[k] * im(t.tri[k]) / denom);
        }
    }
    count
}
