//! The spatial hash returns exactly the pairs the O(n²) search returns.

use drape::Vec3;
use drape::self_collision::spatial_hash::{SpatialHash, brute_force_pairs};

/// A small deterministic generator (PCG-style LCG), so the tests need no crate.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    fn point(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next()) * (hi - lo) + Vec3::splat(lo)
    }
}

fn hashed_pairs(points: &[Vec3], d: f32, keep: impl Fn(u32, u32) -> bool + Sync) -> Vec<(u32, u32)> {
    let mut hash = SpatialHash::default();
    hash.build(points, d);
    let mut out = Vec::new();
    hash.pairs(points, d, keep, &mut out);
    out
}

fn assert_same(points: &[Vec3], d: f32, what: &str) {
    let brute = brute_force_pairs(points, d, |_, _| true);
    let hashed = hashed_pairs(points, d, |_, _| true);
    assert_eq!(hashed, brute, "{what}: d = {d}, {} points", points.len());
}

#[test]
fn random_points_at_several_radii() {
    let mut rng = Rng(7);
    let points: Vec<Vec3> = (0..1500).map(|_| rng.point(-1.0, 1.0)).collect();
    for d in [0.01, 0.05, 0.13, 0.4, 3.0] {
        assert_same(&points, d, "uniform cube");
    }
    // Far from the origin, where cell coordinates are large.
    let far: Vec<Vec3> = points.iter().map(|p| *p * 0.1 + Vec3::new(1.0e4, -2.5e3, 7.0e2)).collect();
    for d in [0.004, 0.02] {
        assert_same(&far, d, "far from the origin");
    }
}

#[test]
fn points_on_cell_boundaries_and_exactly_the_distance_apart() {
    // A lattice of spacing exactly d: neighbours at exactly d are not pairs
    // (strictly closer is required); the same lattice nudged by one ulp
    // toward its neighbours, and the cell side itself, all agree too.
    for d in [0.25f32, 0.1, 1.0 / 3.0] {
        let mut points = Vec::new();
        for i in -3..=3 {
            for j in -3..=3 {
                for k in -2..=2 {
                    points.push(Vec3::new(i as f32, j as f32, k as f32) * d);
                }
            }
        }
        let lattice = points.len();
        if d == 0.25 {
            // Binary-exact spacing: every neighbour is exactly d away, so none is a pair.
            assert!(brute_force_pairs(&points, d, |_, _| true).is_empty());
        }
        assert_same(&points, d, "lattice");
        for k in 0..lattice {
            let p = points[k];
            points.push(Vec3::new(f32::from_bits(p.x.to_bits() + 1), p.y, p.z));
            let cell = d * (1.0 + 1.0 / 1024.0);
            points.push(p / d * cell);
        }
        assert_same(&points, d, "lattice with nudged copies and cell-side lattice");
    }
}

#[test]
fn integer_lattice_has_pairs_exactly_at_the_boundary_of_the_search() {
    // Distance exactly 1 between neighbours: with d = 1 no pair, with the next
    // float above 1 every neighbour pair.
    let points: Vec<Vec3> = (0..5).flat_map(|i| (0..5).map(move |j| Vec3::new(i as f32, j as f32, 0.0))).collect();
    assert!(hashed_pairs(&points, 1.0, |_, _| true).is_empty());
    let above = f32::from_bits(1.0f32.to_bits() + 1);
    let pairs = hashed_pairs(&points, above, |_, _| true);
    assert_eq!(pairs.len(), 2 * 5 * 4, "horizontal and vertical neighbours");
    assert_same(&points, above, "integer lattice");
}

#[test]
fn clusters_duplicates_and_the_filter() {
    let mut rng = Rng(99);
    let mut points: Vec<Vec3> = (0..400).map(|_| rng.point(0.0, 0.05)).collect();
    points.extend_from_within(..50); // exact duplicates
    points.push(Vec3::NAN); // never a pair
    let d = 0.01;
    assert_same(&points, d, "clusters");
    let keep = |a: u32, b: u32| !(a + b).is_multiple_of(3);
    assert_eq!(hashed_pairs(&points, d, keep), brute_force_pairs(&points, d, keep));
}

#[test]
fn pairs_touching_a_subset_are_the_brute_force_pairs_with_an_end_in_it() {
    let mut rng = Rng(3);
    let points: Vec<Vec3> = (0..800).map(|_| rng.point(-0.5, 0.5)).collect();
    let subset: Vec<u32> = (0..800).filter(|i| i % 7 == 2).collect();
    let d = 0.09;
    let mut hash = SpatialHash::default();
    hash.build(&points, d);
    let mut out = Vec::new();
    hash.pairs_touching(&points, &subset, d, |_, _| true, &mut out);
    let expect: Vec<_> = brute_force_pairs(&points, d, |a, b| subset.contains(&a) || subset.contains(&b));
    assert_eq!(out, expect);
    assert!(!out.is_empty());
}

#[test]
fn rebuilding_is_deterministic_and_reuses_the_hash() {
    let mut rng = Rng(11);
    let a: Vec<Vec3> = (0..900).map(|_| rng.point(-1.0, 1.0)).collect();
    let b: Vec<Vec3> = (0..300).map(|_| rng.point(-1.0, 1.0)).collect();
    let mut hash = SpatialHash::default();
    let (mut first, mut second, mut small) = (Vec::new(), Vec::new(), Vec::new());
    hash.build(&a, 0.1);
    hash.pairs(&a, 0.1, |_, _| true, &mut first);
    hash.build(&b, 0.2);
    hash.pairs(&b, 0.2, |_, _| true, &mut small);
    hash.build(&a, 0.1);
    hash.pairs(&a, 0.1, |_, _| true, &mut second);
    assert_eq!(first, second);
    assert_eq!(small, brute_force_pairs(&b, 0.2, |_, _| true));
}

#[test]
fn pairs_just_under_the_distance_apart_are_found_wherever_they_sit() {
    // Pairs a hair closer than d along an axis or a diagonal, their first point
    // sweeping across several cells: a cell smaller than d, or a rounding slip
    // at a cell boundary, would lose some of them.
    for d in [0.1f32, 0.37, 2.0] {
        let mut points = Vec::new();
        let dirs = [Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(1.0, 1.0, 0.0).normalize(), Vec3::ONE.normalize()];
        for s in 0..400 {
            let base = Vec3::new(s as f32 * d * 0.01237, -(s as f32) * d * 0.0173, 0.5 * d) + Vec3::splat(-3.0 * d);
            let dir = dirs[s % dirs.len()];
            let apart = Vec3::new((s / 20) as f32, 0.0, (s % 20) as f32) * (4.0 * d);
            points.push(base + apart);
            points.push(base + apart + dir * (d * 0.9995));
        }
        let brute = brute_force_pairs(&points, d, |_, _| true);
        assert_eq!(brute.len(), 400, "{} pairs", brute.len());
        assert_eq!(hashed_pairs(&points, d, |_, _| true), brute, "d = {d}");
    }
}

#[test]
fn a_hash_with_spare_reach_serves_points_that_moved_a_little() {
    // Hashed at `old`, queried at `new`, each point at most (reach − d)/2
    // away: the pairs are those of the new points (how the back-up reuses
    // one hash for all its passes).
    let mut rng = Rng(21);
    let old: Vec<Vec3> = (0..3000).map(|_| rng.point(-1.0, 1.0)).collect();
    let (d, slack) = (0.08f32, 0.01f32);
    let new: Vec<Vec3> = old.iter().map(|p| *p + (rng.point(-1.0, 1.0).normalize_or_zero() * slack * rng.next())).collect();
    let mut hash = SpatialHash::default();
    hash.build(&old, d + 2.0 * slack);
    let all: Vec<u32> = (0..3000).collect();
    let mut out = Vec::new();
    hash.pairs_touching(&new, &all, d, |_, _| true, &mut out);
    assert_eq!(out, brute_force_pairs(&new, d, |_, _| true));
    // And at the full reach, the all-pairs search over the hashed points.
    hash.pairs(&old, d + 2.0 * slack, |_, _| true, &mut out);
    assert_eq!(out, brute_force_pairs(&old, d + 2.0 * slack, |_, _| true));
    // Large sets run in several parallel chunks; the result is the same.
    let many: Vec<Vec3> = (0..20000).map(|_| rng.point(-1.0, 1.0)).collect();
    assert_eq!(hashed_pairs(&many, 0.02, |_, _| true), brute_force_pairs(&many, 0.02, |_, _| true));
}
