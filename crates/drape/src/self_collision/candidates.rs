//! A Verlet list: the non-exempt pairs closer than d + s (the skin s = d/2)
//! at some reference positions, kept over many steps.
//!
//! While every vertex stays within s/2 of its reference position, any pair
//! closer than d is on the list (its reference distance is below
//! d + s/2 + s/2), so filtering the list by distance gives exactly the pairs
//! the spatial hash — and the brute-force search — would give, at a fraction
//! of the cost: on a cloth the list is short (no pair that no spring joins is
//! within 1.5·d of another in a flat region, the nearest being a knight's move
//! 2.24·h = 1.9·d apart at the default radius), and the hash is rebuilt only
//! when some vertex has moved s/2 = d/4, every few tens of steps.
//!
//! Only relative motion matters: the displacements are measured against
//! their mean (the drift, computed from the end-of-step positions), so a
//! cloth falling as a whole keeps its list: if every displacement is within
//! s/2 of the same drift, two vertices have come at most s closer.

use super::spatial_hash::SpatialHash;
use glam::Vec3;

/// The skin, as a fraction of d.
const SKIN: f32 = 0.5;

/// The candidate pairs and the positions they were found at.
#[derive(Debug, Clone, Default)]
pub(crate) struct Candidates {
    reference: Vec<Vec3>,
    /// Sorted pairs (i < j), non-exempt, closer than d + s at `reference`.
    pairs: Vec<(u32, u32)>,
    /// The d the list was built for [m] (0: never built).
    d: f32,
    /// The common displacement the deviations of this step are taken from [m].
    drift: Vec3,
}

impl Candidates {
    /// How far a vertex may be from its reference position for the list to
    /// hold, with a margin for rounding [m].
    #[inline]
    fn limit(&self) -> f32 {
        0.5 * SKIN * self.d * (1.0 - 1e-3)
    }

    /// Takes the drift of this step from `points` (the end positions): the
    /// mean displacement from the reference, summed in f64 in vertex order.
    pub fn set_drift(&mut self, points: &[Vec3]) {
        self.drift = Vec3::ZERO;
        if self.reference.len() == points.len() && !points.is_empty() {
            let sum = points.iter().zip(&self.reference).fold(glam::DVec3::ZERO, |acc, (p, r)| acc + (*p - *r).as_dvec3());
            let mean = (sum / points.len() as f64).as_vec3();
            if mean.is_finite() {
                self.drift = mean;
            }
        }
    }

    /// True when the list was built for `d` over as many vertices and every
    /// point of `points` is within the limit of its reference position moved
    /// by the drift.
    pub fn covers(&self, points: &[Vec3], d: f32) -> bool {
        let limit2 = self.limit() * self.limit();
        self.d == d
            && self.reference.len() == points.len()
            && points.iter().zip(&self.reference).all(|(p, r)| (*p - *r - self.drift).length_squared() <= limit2)
    }

    /// True when the listed vertices are all within the limit (same drift).
    pub fn covers_vertices(&self, points: &[Vec3], vertices: &[u32]) -> bool {
        let limit2 = self.limit() * self.limit();
        vertices.iter().all(|&v| (points[v as usize] - self.reference[v as usize] - self.drift).length_squared() <= limit2)
    }

    /// Finds the candidates anew around `points`.
    pub fn rebuild(&mut self, hash: &mut SpatialHash, points: &[Vec3], d: f32, keep: impl Fn(u32, u32) -> bool + Sync) {
        let reach = d * (1.0 + SKIN);
        hash.build(points, reach);
        hash.pairs(points, reach, keep, &mut self.pairs);
        self.reference.clear();
        self.reference.extend_from_slice(points);
        self.d = d;
        self.drift = Vec3::ZERO;
    }

    /// The listed pairs closer than d at `points`, sorted, into `out`.
    pub fn overlapping(&self, points: &[Vec3], out: &mut Vec<(u32, u32)>) {
        let d2 = self.d * self.d;
        out.clear();
        out.extend(self.pairs.iter().copied().filter(|&(i, j)| (points[j as usize] - points[i as usize]).length_squared() < d2));
    }

    /// The listed pairs closer than d at `points` with an end in `subset`
    /// (distinct indices), sorted, into `out`; `mark` is all false and is
    /// left so.
    pub fn touching(&self, points: &[Vec3], subset: &[u32], mark: &mut [bool], out: &mut Vec<(u32, u32)>) {
        let d2 = self.d * self.d;
        for &v in subset {
            mark[v as usize] = true;
        }
        out.clear();
        out.extend(self.pairs.iter().copied().filter(|&(i, j)| {
            (mark[i as usize] || mark[j as usize]) && (points[j as usize] - points[i as usize]).length_squared() < d2
        }));
        for &v in subset {
            mark[v as usize] = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::self_collision::spatial_hash::brute_force_pairs;

    #[test]
    fn while_it_covers_the_points_the_list_gives_the_brute_force_pairs() {
        let mut seed = 5u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 40) as f32 / (1u64 << 24) as f32 - 0.5
        };
        let start: Vec<Vec3> = (0..2000).map(|_| Vec3::new(rnd(), rnd(), rnd())).collect();
        let (d, keep) = (0.06f32, |a: u32, b: u32| !(a ^ b).is_multiple_of(5));
        let mut list = Candidates::default();
        list.rebuild(&mut SpatialHash::default(), &start, d, keep);
        let mut out = Vec::new();
        for step in 1..=8 {
            // Every point drifts by up to step/8 of the limit.
            let moved: Vec<Vec3> = start.iter().map(|p| *p + Vec3::new(rnd(), rnd(), rnd()).normalize_or_zero() * (list.limit() * 0.999 * step as f32 / 8.0)).collect();
            assert!(list.covers(&moved, d));
            list.overlapping(&moved, &mut out);
            assert_eq!(out, brute_force_pairs(&moved, d, keep), "step {step}");
            let subset: Vec<u32> = (0..2000).filter(|v| v % 3 == 0).collect();
            let mut mark = vec![false; 2000];
            list.touching(&moved, &subset, &mut mark, &mut out);
            assert_eq!(out, brute_force_pairs(&moved, d, |a, b| keep(a, b) && (a % 3 == 0 || b % 3 == 0)));
            assert!(mark.iter().all(|m| !m));
        }
        // A common translation far beyond the limit keeps the list valid.
        let shifted: Vec<Vec3> = start.iter().map(|p| *p + Vec3::new(3.0, -2.0, 0.5) * d).collect();
        list.set_drift(&shifted);
        assert!(list.covers(&shifted, d));
        list.overlapping(&shifted, &mut out);
        assert_eq!(out, brute_force_pairs(&shifted, d, keep));
        list.set_drift(&start);
        let mut far = start.clone();
        far[7].x += list.limit() * 1.01;
        assert!(!list.covers(&far, d) && !list.covers_vertices(&far, &[7]) && list.covers_vertices(&far, &[8]));
        assert!(!list.covers(&start, 2.0 * d), "built for another distance");
    }
}
