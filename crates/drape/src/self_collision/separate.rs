//! The `separate` response: each overlapping pair is pushed apart along the
//! line between its vertices to exactly 2r, the two moves in proportion to
//! inverse mass (a pinned vertex does not move), pairs in sorted order, each
//! seeing the moves of the pairs before it. A sweep can push a vertex into a
//! third marble, so each further sweep searches again around the vertices
//! just moved. It does not look at the path: a marble that went through
//! another within the step is pushed out on the far side.

use super::backup::mark_moved;
use super::exemption::Exempt;
use super::{MARGIN, Workspace};
use glam::Vec3;

/// Projects every pair of `ws.pairs` in order; the vertices it moves go to
/// `ws.active` (once each), the pairs to `ws.contacts`.
pub(crate) fn sweep(inv_mass: &[f32], start: &[Vec3], positions: &mut [Vec3], d: f32, ws: &mut Workspace) {
    let target = d * (1.0 + MARGIN);
    ws.active.clear();
    for k in 0..ws.pairs.len() {
        let (i, j) = (ws.pairs[k].0 as usize, ws.pairs[k].1 as usize);
        let (wi, wj) = (inv_mass[i], inv_mass[j]);
        let delta = positions[j] - positions[i];
        // The same test as the searches' (squared), so a pair they report is never skipped.
        if wi + wj == 0.0 || delta.length_squared() >= d * d {
            continue;
        }
        let dist = delta.length();
        // Coincident vertices: part them along their start-of-step offset, or +Y.
        let n = delta.try_normalize().or_else(|| (start[j] - start[i]).try_normalize()).unwrap_or(Vec3::Y);
        let push = n * ((target - dist) / (wi + wj));
        for (v, w) in [(i, wi), (j, wj)] {
            if w > 0.0 && !ws.flag[v] {
                ws.flag[v] = true;
                ws.active.push(v as u32);
                mark_moved(ws, v, positions[v]);
            }
        }
        positions[i] -= push * wi;
        positions[j] += push * wj;
    }
    for &v in &ws.active {
        ws.flag[v as usize] = false;
    }
    ws.contacts.extend_from_slice(&ws.pairs);
}

/// Resolves `ws.pairs` (the overlapping pairs at `positions`) with up to
/// `iterations` sweeps. Returns the number of overlapping pairs left.
pub(crate) fn resolve(exempt: &Exempt, inv_mass: &[f32], start: &[Vec3], positions: &mut [Vec3], iterations: u32, d: f32, ws: &mut Workspace) -> u32 {
    // Pairs of two pinned vertices cannot be moved; they stay counted.
    let fixed = ws.pairs.iter().filter(|&&(i, j)| inv_mass[i as usize] + inv_mass[j as usize] == 0.0).count() as u32;
    for _ in 0..iterations {
        if ws.pairs.iter().all(|&(i, j)| inv_mass[i as usize] + inv_mass[j as usize] == 0.0) {
            break;
        }
        ws.passes += 1;
        sweep(inv_mass, start, positions, d, ws);
        ws.find_touching(positions, d, exempt);
    }
    let movable = ws.pairs.iter().filter(|&&(i, j)| inv_mass[i as usize] + inv_mass[j as usize] > 0.0).count() as u32;
    movable + fixed
}
