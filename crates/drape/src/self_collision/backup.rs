//! The back-up response: vertices whose marbles overlap go back along their
//! straight start → end path, seen in the frame that moves with the colliding
//! vertices, until no two marbles overlap.
//!
//! Each pass takes every overlapping pair and finds the largest fraction β of
//! the two paths (from the back-up target toward the current position) at
//! which the pair is still 2r apart — the first root of a quadratic — and
//! scales each vertex's displacement by the smallest β of its pairs. Scaling
//! one vertex can make it overlap a third, so the pass repeats on the pairs
//! touching the vertices just moved (the others cannot have changed). After
//! `max_iterations` passes, both vertices of every pair still overlapping go
//! all the way back to their targets, again and again until none is left:
//! a pair with both ends at their targets does not overlap (the start had no
//! overlap), so every round sends at least one more vertex back and it ends.
//!
//! A pinned vertex cannot move back: its target is its end position, which
//! does not move with the frame. Pairs that overlap already between their
//! targets ("stuck": the start had an overlap, a keyframed pin moved into a
//! marble or a free target moved into a pinned one, the cloth–object
//! response pushed two vertices together, or the frame's shift rounded a
//! pair that rested at exactly 2r to just below it) cannot be resolved by
//! backing up; up to [`STUCK_SWEEPS`] separation sweeps push them apart
//! instead, and any that remain are counted.

use super::exemption::Exempt;
use super::separate;
use super::{MARGIN, Workspace};
use glam::Vec3;

/// Separation sweeps for the pairs that backing up cannot resolve; each
/// searches again around the vertices it moved.
const STUCK_SWEEPS: u32 = 4;

/// Largest β ∈ [0, 1] with |d0 + β·(d1 − d0)| ≥ `target` on all of [0, β],
/// where d0 is the pair's separation at the targets (|d0| ≥ target expected)
/// and d1 the current one.
pub(crate) fn first_contact(d0: Vec3, d1: Vec3, target: f32) -> f32 {
    let (d0, d1) = (d0.as_dvec3(), d1.as_dvec3());
    let delta = d1 - d0;
    let a = delta.length_squared();
    let b = d0.dot(delta);
    let c = d0.length_squared() - (target as f64) * (target as f64);
    if c <= 0.0 {
        return 0.0;
    }
    if a + 2.0 * b + c >= 0.0 {
        return 1.0; // still apart at β = 1
    }
    // A root in (0, 1) exists and b < 0; this form avoids cancellation.
    let disc = (b * b - a * c).max(0.0);
    let beta = c / (-b + disc.sqrt());
    if beta.is_finite() { beta.clamp(0.0, 1.0) as f32 } else { 0.0 }
}

/// Sets each vertex's back-up target: its start moved by `shift`, or its end
/// if pinned. Backing up in the frame that moves with the colliding vertices
/// ([`common_displacement`]) keeps their common motion (a folded cloth in
/// free fall keeps falling), and one translation for all free vertices keeps
/// the distances between their starts, so those targets overlap no more than
/// the start did (up to rounding; a free target inside the marble of a
/// pinned vertex that moved otherwise than the frame makes a stuck pair).
pub(crate) fn set_targets(inv_mass: &[f32], start: &[Vec3], positions: &[Vec3], shift: Vec3, ws: &mut Workspace) {
    ws.base.clear();
    ws.base.extend(start.iter().zip(positions).zip(inv_mass).map(|((&s, &p), &w)| if w == 0.0 { p } else { s + shift }));
}

/// The displacement of the frame the back-up works in: the mass-weighted
/// mean displacement of the vertices of `ws.pairs` (each once, summed in
/// f64 in pair order), a pinned one counting as infinitely heavy, so that
/// where pinned vertices collide the frame moves with them (it stands still
/// with fixed pins); zero when no vertex is there.
pub(crate) fn common_displacement(inv_mass: &[f32], start: &[Vec3], positions: &[Vec3], ws: &mut Workspace) -> Vec3 {
    let (mut free, mut mass, mut pinned, mut pins) = (glam::DVec3::ZERO, 0.0f64, glam::DVec3::ZERO, 0u32);
    for &(i, j) in &ws.pairs {
        for v in [i as usize, j as usize] {
            if ws.flag[v] {
                continue;
            }
            ws.flag[v] = true;
            let d = (positions[v] - start[v]).as_dvec3();
            if inv_mass[v] > 0.0 {
                let m = 1.0 / inv_mass[v] as f64;
                free += d * m;
                mass += m;
            } else {
                pinned += d;
                pins += 1;
            }
        }
    }
    for &(i, j) in &ws.pairs {
        ws.flag[i as usize] = false;
        ws.flag[j as usize] = false;
    }
    let shift = if pins > 0 {
        (pinned / pins as f64).as_vec3()
    } else if mass > 0.0 {
        (free / mass).as_vec3()
    } else {
        Vec3::ZERO
    };
    if shift.is_finite() { shift } else { Vec3::ZERO }
}

/// Resolves `ws.pairs` (the overlapping pairs at `positions`) by backing up;
/// [`set_targets`] has set the targets. Returns the number of overlapping
/// pairs left (0 unless pairs were stuck).
pub(crate) fn resolve(exempt: &Exempt, inv_mass: &[f32], start: &[Vec3], positions: &mut [Vec3], max_iterations: u32, d: f32, ws: &mut Workspace) -> u32 {
    let d2 = d * d;
    let target = d * (1.0 + MARGIN);
    let keep = |a: u32, b: u32| exempt.collides(a, b);
    for _ in 0..max_iterations {
        split_stuck(ws, d2);
        if ws.pairs.is_empty() {
            break;
        }
        ws.passes += 1;
        ws.active.clear();
        for k in 0..ws.pairs.len() {
            let (i, j) = (ws.pairs[k].0 as usize, ws.pairs[k].1 as usize);
            let beta = first_contact(ws.base[j] - ws.base[i], positions[j] - positions[i], target);
            for v in [i, j] {
                if beta < ws.scale[v] && inv_mass[v] > 0.0 {
                    if ws.scale[v] == 1.0 {
                        ws.active.push(v as u32);
                    }
                    ws.scale[v] = beta;
                }
            }
        }
        ws.contacts.extend_from_slice(&ws.pairs);
        for k in 0..ws.active.len() {
            let v = ws.active[k] as usize;
            mark_moved(ws, v, positions[v]);
            positions[v] = ws.base[v] + ws.scale[v] * (positions[v] - ws.base[v]);
            ws.scale[v] = 1.0;
        }
        ws.find_touching(positions, d, exempt);
    }
    // Cap reached (or 0 passes asked): send still-involved vertices home.
    loop {
        split_stuck(ws, d2);
        if ws.pairs.is_empty() {
            break;
        }
        ws.active.clear();
        for k in 0..ws.pairs.len() {
            let (i, j) = ws.pairs[k];
            for v in [i as usize, j as usize] {
                if positions[v] != ws.base[v] {
                    mark_moved(ws, v, positions[v]);
                    positions[v] = ws.base[v];
                    ws.reverted += 1;
                    ws.active.push(v as u32);
                }
            }
        }
        ws.contacts.extend_from_slice(&ws.pairs);
        ws.find_touching(positions, d, exempt);
    }
    if ws.stuck.is_empty() {
        return 0;
    }
    ws.stuck.sort_unstable();
    ws.stuck.dedup();
    std::mem::swap(&mut ws.pairs, &mut ws.stuck);
    for _ in 0..STUCK_SWEEPS {
        if ws.pairs.is_empty() {
            break;
        }
        separate::sweep(inv_mass, start, positions, d, ws);
        ws.find_touching(positions, d, exempt);
    }
    // Count what is left over all pairs: from the list while it covers the
    // positions, else from a fresh hash.
    if ws.list.covers(positions, d) {
        ws.list.overlapping(positions, &mut ws.pairs);
    } else {
        ws.hash.build(positions, d);
        ws.hash.pairs(positions, d, keep, &mut ws.pairs);
    }
    ws.pairs.len() as u32
}

/// Moves the pairs of `ws.pairs` that overlap between their back-up targets to `ws.stuck`.
fn split_stuck(ws: &mut Workspace, d2: f32) {
    let base = &ws.base;
    let stuck = &mut ws.stuck;
    ws.pairs.retain(|&(i, j)| {
        let is_stuck = (base[j as usize] - base[i as usize]).length_squared() < d2;
        if is_stuck {
            stuck.push((i, j));
        }
        !is_stuck
    });
}

/// Records that vertex `v`, now at `end`, is about to be moved, if it has
/// not been in this step: the velocity response needs where it was.
#[inline]
pub(crate) fn mark_moved(ws: &mut Workspace, v: usize, end: Vec3) {
    if !ws.moved[v] {
        ws.moved[v] = true;
        ws.moved_list.push(v as u32);
        ws.ends.push(end);
    }
}
