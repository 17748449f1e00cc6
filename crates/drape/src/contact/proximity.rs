//! The physical part of guaranteed contact between cloth layers: features
//! that end a step closer than the thickness are pushed apart to it along
//! the direction that separated them at the start of the step, with
//! Coulomb friction on their relative sliding (a pair that is mostly pinned
//! or held is left to the fail-safe). Positions are corrected
//! (Gauss–Seidel over the pairs in their listed order, so the result does
//! not depend on the thread count) and the velocities made to agree.

use super::distance::{closest_between_segments, closest_on_triangle};
use super::pairs::{Pairs, corners};
use crate::topology::Edges;
use glam::{DVec3, Vec3};

/// One pair as four weighted vertices: the gap is n · Σ wᵢ xᵢ (positive
/// weights on one feature, negative on the other).
#[derive(Debug, Clone, Copy)]
struct Gap {
    v: [u32; 4],
    w: [f32; 4],
    n: Vec3,
    /// Σ wₖ² / mₖ: how the push is shared (0: kinematic on both sides).
    denom: f32,
    /// The normal push it has given this step [m].
    pushed: f32,
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Scratch {
    gaps: Vec<Gap>,
}

/// Inputs of [`resolve`].
pub(crate) struct Layers<'a> {
    pub triangles: &'a [[u32; 3]],
    pub edges: &'a Edges,
    pub inv_mass: &'a [f32],
    /// [m]
    pub thickness: f32,
    /// Coulomb coefficient between layers (dimensionless).
    pub friction: f32,
    pub iterations: u32,
}

/// Pushes apart the pairs (found at `start`) that end closer than the
/// thickness at `x`; returns how many it pushed, and sets `moved[v]` for the
/// vertices it moved (their velocity is for the caller to set).
pub(crate) fn resolve(l: &Layers, pairs: &Pairs, start: &[Vec3], x: &mut [Vec3], moved: &mut [bool], s: &mut Scratch) -> u32 {
    s.gaps.clear();
    for p in &pairs.point_triangle {
        let tri = l.triangles[p.t as usize];
        let a = start[p.p as usize].as_dvec3();
        let (q, w) = closest_on_triangle(a, corners(start, tri));
        push_gap(&mut s.gaps, l.inv_mass, a - q, [p.p, tri[0], tri[1], tri[2]], [1.0, -w[0], -w[1], -w[2]]);
    }
    for p in &pairs.edge_edge {
        let ([a, b], [c, d]) = (l.edges.ends[p.e as usize], l.edges.ends[p.f as usize]);
        let (xa, xb, xc, xd) = (start[a as usize].as_dvec3(), start[b as usize].as_dvec3(), start[c as usize].as_dvec3(), start[d as usize].as_dvec3());
        let (u, v) = closest_between_segments(xa, xb, xc, xd);
        push_gap(&mut s.gaps, l.inv_mass, (xa + (xb - xa) * u) - (xc + (xd - xc) * v), [a, b, c, d], [1.0 - u, u, -(1.0 - v), -v]);
    }
    let im = |v: u32| l.inv_mass[v as usize];
    let mut pushed = 0;
    for _ in 0..l.iterations {
        for g in &mut s.gaps {
            let gap: f32 = (0..4).map(|k| g.w[k] * g.n.dot(x[g.v[k] as usize])).sum();
            // Kinematic on both sides (no denominator): the fail-safe reports it.
            if gap >= l.thickness || !(g.denom > 0.0) {
                continue;
            }
            let lambda = (l.thickness - gap) / g.denom;
            for k in 0..4 {
                x[g.v[k] as usize] += g.n * (g.w[k] * im(g.v[k]) * lambda);
                moved[g.v[k] as usize] |= im(g.v[k]) != 0.0;
            }
            pushed += (g.pushed == 0.0) as u32;
            g.pushed += l.thickness - gap;
        }
    }
    // Coulomb: the relative sliding over the step shrinks by at most μ × the normal push.
    for g in s.gaps.iter().filter(|g| g.pushed > 0.0) {
        let slide: Vec3 = (0..4).map(|k| (x[g.v[k] as usize] - start[g.v[k] as usize]) * g.w[k]).sum();
        let tangent = slide - g.n * g.n.dot(slide);
        let len = tangent.length();
        if !(len > 0.0 && g.denom > 0.0) {
            continue;
        }
        let keep = (l.friction * g.pushed / len).min(1.0);
        for k in 0..4 {
            x[g.v[k] as usize] -= tangent * (keep * g.w[k] * im(g.v[k]) / g.denom);
        }
    }
    pushed
}

/// A pair whose features were apart at the start: its direction then is its
/// normal. Left to the fail-safe if it cannot be pushed ([`super::objects::movable`]).
fn push_gap(gaps: &mut Vec<Gap>, inv_mass: &[f32], between: DVec3, v: [u32; 4], w: [f64; 4]) {
    let d = between.length();
    let w = w.map(|x| x as f32);
    if d > 0.0 && d.is_finite() && super::objects::movable(&w, &v, inv_mass) {
        let denom = (0..4).map(|k| w[k] * w[k] * inv_mass[v[k] as usize]).sum();
        gaps.push(Gap { v, w, n: (between / d).as_vec3(), denom, pushed: 0.0 });
    }
}
