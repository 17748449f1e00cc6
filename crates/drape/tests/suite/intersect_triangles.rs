//! The self-intersection check: hand-made triangle pairs, and the BVH count
//! against an all-pairs count.

use drape::Vec3;
use drape::intersect::{count_self_intersections, segment_intersects_triangle, self_intersecting_pairs, skipped_triangles, triangles_intersect};

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

/// A horizontal triangle at height 0.
fn floor() -> [Vec3; 3] {
    [v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0)]
}

fn both_ways(a: [Vec3; 3], b: [Vec3; 3]) -> bool {
    let r = triangles_intersect(&a, &b);
    assert_eq!(r, triangles_intersect(&b, &a), "the test must be symmetric");
    // Reordering the corners changes nothing.
    assert_eq!(r, triangles_intersect(&[a[1], a[2], a[0]], &[b[2], b[1], b[0]]));
    r
}

#[test]
fn crossing_triangles_intersect() {
    // A vertical triangle piercing the floor triangle's interior.
    assert!(both_ways(floor(), [v(0.2, -0.5, 0.2), v(0.3, 0.5, 0.2), v(0.25, 0.5, 0.3)]));
    // The floor's edge passes through a vertical triangle, none of whose edges crosses the floor.
    assert!(both_ways(floor(), [v(0.5, -1.0, -1.0), v(0.5, 1.0, -1.0), v(0.5, 0.0, 2.0)]));
}

#[test]
fn touching_at_a_point_or_an_edge_counts() {
    // A vertex resting on the interior of the other.
    assert!(both_ways(floor(), [v(0.25, 0.0, 0.25), v(0.3, 1.0, 0.2), v(0.2, 1.0, 0.4)]));
    // A vertex touching the other's edge, and corner to corner.
    assert!(both_ways(floor(), [v(0.5, 0.0, 0.0), v(0.5, 1.0, -0.1), v(0.6, 1.0, 0.0)]));
    assert!(both_ways(floor(), [v(1.0, 0.0, 0.0), v(2.0, 1.0, 0.0), v(2.0, -1.0, 0.0)]));
    // The same vertex a hair above the face: apart.
    let above = f32::from_bits(0.0f32.to_bits() + 1);
    assert!(!both_ways(floor(), [v(0.25, above, 0.25), v(0.3, 1.0, 0.2), v(0.2, 1.0, 0.4)]));
}

#[test]
fn coplanar_triangles_intersect_only_when_they_overlap() {
    // Overlapping in the plane y = 0.
    assert!(both_ways(floor(), [v(0.2, 0.0, 0.2), v(1.2, 0.0, 0.2), v(0.2, 0.0, 1.2)]));
    // One inside the other, no edges crossing.
    assert!(both_ways(floor(), [v(0.1, 0.0, 0.1), v(0.3, 0.0, 0.1), v(0.1, 0.0, 0.3)]));
    // Same plane, apart.
    assert!(!both_ways(floor(), [v(0.6, 0.0, 0.6), v(1.6, 0.0, 0.6), v(0.6, 0.0, 1.6)]));
    // Sharing only part of an edge, in a tilted plane.
    let t = |p: Vec3| v(p.x, p.x + 2.0 * p.z, p.z);
    assert!(both_ways(floor().map(t), [v(0.5, 0.0, 0.0), v(1.5, 0.0, 0.0), v(1.0, 0.0, -1.0)].map(t)));
}

#[test]
fn far_apart_and_parallel_triangles_do_not() {
    assert!(!both_ways(floor(), floor().map(|p| p + v(10.0, 0.0, 0.0))));
    assert!(!both_ways(floor(), floor().map(|p| p + v(0.0, 0.01, 0.0))));
    // Planes cross, but outside the triangles.
    assert!(!both_ways(floor(), [v(2.0, -1.0, 0.0), v(2.0, 1.0, 0.0), v(2.0, 0.0, 1.0)]));
}

#[test]
fn degenerate_triangles_are_tested_as_segments() {
    let needle = [v(0.2, -1.0, 0.2), v(0.2, 0.0, 0.2), v(0.2, 1.0, 0.2)];
    assert!(both_ways(floor(), needle));
    assert!(!both_ways(floor(), needle.map(|p| p + v(2.0, 0.0, 0.0))));
}

#[test]
fn pairs_sharing_a_vertex_are_skipped() {
    // Two triangles crossing each other through shared vertex 0: geometrically
    // they intersect, but they are neighbours in the mesh.
    let positions = vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(0.5, -1.0, 0.5), v(0.5, 1.0, 0.5)];
    let tris = [[0, 1, 2], [0, 3, 4]];
    assert!(triangles_intersect(&tris[0].map(|i| positions[i as usize]), &tris[1].map(|i| positions[i as usize])));
    assert_eq!(count_self_intersections(&positions, &tris), 0);
    // The same crossing with its own copy of vertex 0 is counted.
    let mut p2 = positions.clone();
    p2.push(positions[0]);
    assert_eq!(count_self_intersections(&p2, &[[0, 1, 2], [5, 3, 4]]), 1);
}

#[test]
fn bad_triangles_are_skipped_and_reported() {
    let positions = vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0), v(f32::NAN, 0.0, 0.0)];
    let tris = [[0, 1, 2], [0, 1, 3], [0, 0, 2], [0, 1, 9]];
    assert_eq!(skipped_triangles(&positions, &tris), 3);
    assert_eq!(count_self_intersections(&positions, &tris), 0);
}

/// A flat n x n grid (XZ plane) followed by a second one tilted by `angle`
/// about the X axis through its centre, as one triangle list.
fn two_grids(n: u32, lift: f32, angle: f32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut p = Vec::new();
    let mut t = Vec::new();
    for g in 0..2 {
        let base = p.len() as u32;
        for j in 0..n {
            for i in 0..n {
                let (x, z) = (i as f32 / (n - 1) as f32 - 0.5, j as f32 / (n - 1) as f32 - 0.5);
                p.push(if g == 0 { v(x, 0.0, z) } else { v(x + 0.013, lift + z * angle.sin(), z * angle.cos() + 0.007) });
            }
        }
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let a = base + j * n + i;
                t.push([a, a + 1, a + n + 1]);
                t.push([a, a + n + 1, a + n]);
            }
        }
    }
    (p, t)
}

fn all_pairs_count(p: &[Vec3], t: &[[u32; 3]]) -> usize {
    let mut c = 0;
    for i in 0..t.len() {
        for j in i + 1..t.len() {
            if t[i].iter().any(|x| t[j].contains(x)) {
                continue;
            }
            c += triangles_intersect(&t[i].map(|k| p[k as usize]), &t[j].map(|k| p[k as usize])) as usize;
        }
    }
    c
}

#[test]
fn the_bvh_count_equals_the_all_pairs_count() {
    for (lift, angle, crossing) in [(0.0, 0.6, true), (0.001, 1.2, true), (0.2, 0.1, false), (0.0, 0.0, true)] {
        let (p, t) = two_grids(12, lift, angle);
        let count = count_self_intersections(&p, &t);
        assert_eq!(count, all_pairs_count(&p, &t), "lift {lift}, angle {angle}");
        assert_eq!(count > 0, crossing, "lift {lift}, angle {angle}: {count}");
        let pairs = self_intersecting_pairs(&p, &t);
        assert_eq!(pairs.len(), count);
        assert!(pairs.windows(2).all(|w| w[0] < w[1]) && pairs.iter().all(|&(a, b)| a < b));
    }
    // One flat grid alone never intersects itself.
    let (p, t) = two_grids(12, 0.0, 0.0);
    assert_eq!(count_self_intersections(&p[..144], &t[..t.len() / 2]), 0);
}

#[test]
fn segments_against_a_triangle() {
    let t = floor();
    assert!(segment_intersects_triangle(v(0.2, -1.0, 0.2), v(0.2, 1.0, 0.2), &t), "through the interior");
    assert!(segment_intersects_triangle(v(0.5, -1.0, 0.0), v(0.5, 1.0, 0.0), &t), "through an edge");
    assert!(segment_intersects_triangle(v(0.2, 0.0, 0.2), v(0.2, 1.0, 0.2), &t), "ending on the face");
    assert!(!segment_intersects_triangle(v(0.2, 0.001, 0.2), v(0.2, 1.0, 0.2), &t), "ending just above");
    assert!(!segment_intersects_triangle(v(0.8, -1.0, 0.8), v(0.8, 1.0, 0.8), &t), "beside it");
    assert!(segment_intersects_triangle(v(-1.0, 0.0, 0.5), v(2.0, 0.0, 0.5), &t), "in its plane, across it");
    assert!(!segment_intersects_triangle(v(-1.0, 0.0, 2.0), v(2.0, 0.0, 2.0), &t), "in its plane, beside it");
    assert!(!segment_intersects_triangle(v(0.2, -1.0, 0.2), v(0.2, 1.0, 0.2), &[v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(2.0, 0.0, 0.0)]));
}
