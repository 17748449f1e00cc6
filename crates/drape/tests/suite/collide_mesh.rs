//! The mesh collider against brute force: the closest point over all
//! triangles, and the generalised winding number for inside. Also the
//! torus generator, and what happens to a mesh wound the other way.

use crate::collide_support;

use collide_support::*;
use drape::Vec3;
use drape::collide::mesh::torus;
use drape::collide::{MeshShape, Shape};
use std::sync::Arc;

/// Random points around the mesh's bounds, and points near its vertices
/// (within `near` of the surface) where edge and vertex features decide.
fn sample(rng: &mut Rng, positions: &[Vec3], far: usize, near: usize, spread: f32) -> Vec<Vec3> {
    let (lo, hi) = positions.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(a, b), p| (a.min(*p), b.max(*p)));
    let (c, h) = ((lo + hi) * 0.5, (hi - lo) * 0.6);
    let mut pts: Vec<Vec3> = (0..far).map(|_| c + rng.in_box(h)).collect();
    pts.extend((0..near).map(|_| {
        let v = positions[(rng.next_u64() % positions.len() as u64) as usize];
        v + rng.dir() * rng.range(0.0, spread)
    }));
    pts
}

fn check_against_brute_force(mesh: &MeshShape, pts: &[Vec3]) {
    let (pos, tri) = (mesh.positions(), mesh.triangles());
    let (mut inside, mut near_edges) = (0, 0);
    for &p in pts {
        let q = mesh.project(p);
        let brute = brute_distance(pos, tri, p) as f32;
        let ctx = format!("{p}: {q:?}, brute-force distance {brute}");
        assert!((q.distance.abs() - brute).abs() <= 1e-5, "distance: {ctx}");
        assert!(((q.point - p).length() - brute).abs() <= 1e-5, "closest point: {ctx}");
        assert!(brute_distance(pos, tri, q.point) <= 1e-5, "point not on the mesh: {ctx}");
        assert!((q.normal.length() - 1.0).abs() < 1e-4, "normal: {ctx}");
        if brute > 1e-4 {
            let w = winding_number(pos, tri, p);
            assert!((w - 1.0).abs() < 1e-3 || w.abs() < 1e-3, "winding number {w} at {p}: the mesh is not closed");
            assert_eq!(q.inside, w > 0.5, "inside (winding number {w}): {ctx}");
            let away = (p - q.point).normalize() * if q.inside { -1.0 } else { 1.0 };
            assert!((q.normal - away).length() < 1e-3, "normal direction: {ctx}");
        }
        inside += q.inside as u32;
        near_edges += (brute < 0.02) as u32;
    }
    assert!(inside > 0 && inside < pts.len() as u32, "{inside} of {} inside", pts.len());
    assert!(near_edges > 50, "only {near_edges} samples near the surface");
}

#[test]
fn torus_mesh_matches_brute_force_and_winding_number() {
    let (p, t) = torus(0.5, 0.2, 24, 12, "torus").unwrap();
    let mesh = MeshShape::new(p, t, "mesh").unwrap();
    assert!(!mesh.reversed(), "the generator winds counter-clockwise seen from outside");
    let mut rng = Rng::new(11);
    let pts = sample(&mut rng, mesh.positions(), 1500, 1500, 0.03);
    check_against_brute_force(&mesh, &pts);
}

#[test]
fn contact_query_agrees_with_the_full_query_near_and_far() {
    // Points far from the surface take the ray test: one that called a deep
    // point outside would answer None where the full query says inside.
    let (p, t) = torus(0.5, 0.2, 16, 8, "torus").unwrap();
    let mesh = Arc::new(MeshShape::new(p, t, "mesh").unwrap());
    let shape = Shape::Mesh(mesh.clone());
    let mut rng = Rng::new(12);
    let (mut none, mut deep) = (0, 0);
    for _ in 0..3000 {
        let x = rng.vec(-0.8, 0.8);
        let full = mesh.project(x);
        assert_eq!(shape.project_local(x), full);
        match shape.contact_local(x, 0.01) {
            // Near the surface the grid finds the closest point: the same up to rounding.
            Some(q) => {
                assert_eq!(q.inside, full.inside, "{x}: {q:?} vs {full:?}");
                assert!((q.distance - full.distance).abs() <= 1e-6 && (q.point - full.point).length() <= 1e-6, "{x}: {q:?} vs {full:?}");
                assert!((q.normal - full.normal).length() <= 1e-4, "{x}: {q:?} vs {full:?}");
            }
            None => assert!(full.distance > 0.01, "no contact answer for a point within the margin: {x} {full:?}"),
        }
        none += shape.contact_local(x, 0.01).is_none() as u32;
        deep += (full.distance < -0.05) as u32;
    }
    assert!(none > 500 && deep > 100, "{none} far, {deep} deep");
}

#[test]
fn a_cube_mesh_agrees_with_the_box_primitive() {
    // 8 corners, 12 triangles, counter-clockwise seen from outside.
    let h = Vec3::new(0.5, 0.3, 0.8);
    let p: Vec<Vec3> = (0..8).map(|i| h * Vec3::new([-1.0, 1.0][i & 1], [-1.0, 1.0][(i >> 1) & 1], [-1.0, 1.0][i >> 2])).collect();
    let t = vec![
        [0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], // -z, +z
        [0, 1, 5], [0, 5, 4], [2, 6, 7], [2, 7, 3], // -y, +y
        [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5], // -x, +x
    ];
    let mesh = MeshShape::new(p, t, "cube").unwrap();
    assert!((mesh.volume() - 8.0 * (h.x * h.y * h.z) as f64).abs() < 1e-6);
    let mut rng = Rng::new(13);
    for _ in 0..3000 {
        let x = rng.in_box(h * 1.4);
        let (m, b) = (mesh.project(x), Shape::Box { half_extents: h }.project_local(x));
        assert!((m.distance - b.distance).abs() < 1e-5, "{x}: mesh {m:?} box {b:?}");
        if b.distance.abs() > 1e-5 {
            assert_eq!(m.inside, b.inside, "{x}");
        }
    }
    // The contact grid at sharp edges and corners, where the feature's
    // pseudo-normal alone decides the side: points hugging the surface,
    // within its reach, against the box primitive.
    let reach = 0.02 * (2.0 * h).length();
    let mut near = 0;
    for _ in 0..20000 {
        let x = rng.in_box(h + Vec3::splat(reach));
        let b = Shape::Box { half_extents: h }.project_local(x);
        let Some(m) = mesh.contact(x, reach) else {
            assert!(b.distance > reach - 1e-5, "{x}: culled at {}", b.distance);
            continue;
        };
        assert!((m.distance - b.distance).abs() < 1e-5, "{x}: grid {m:?} box {b:?}");
        if b.distance.abs() > 1e-5 {
            assert_eq!(m.inside, b.inside, "{x}: grid {m:?} box {b:?}");
        }
        // (Closer in, the offset's direction is rounding-level noise.)
        if b.distance.abs() > 1e-3 {
            assert!((m.normal - b.normal).length() < 1e-3, "{x}: grid {m:?} box {b:?}");
        }
        near += (b.distance.abs() < reach) as u32;
    }
    assert!(near > 1000, "{near} points near the surface");
}

#[test]
fn a_mesh_wound_inside_out_is_reversed_and_has_the_same_interior() {
    let (p, t) = torus(0.5, 0.2, 20, 10, "torus").unwrap();
    let flipped: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
    let (good, bad) = (MeshShape::new(p.clone(), t, "m").unwrap(), MeshShape::new(p, flipped, "m").unwrap());
    assert!(bad.reversed() && !good.reversed());
    let mut rng = Rng::new(14);
    for _ in 0..1000 {
        let x = rng.vec(-0.8, 0.8);
        let (a, b) = (good.project(x), bad.project(x));
        assert_eq!(a.inside, b.inside, "{x}");
        assert!((a.distance - b.distance).abs() < 1e-6, "{x}");
    }
}

#[test]
fn torus_generator_makes_the_analytic_volume() {
    let (r, a) = (0.5f64, 0.2f64);
    let (p, t) = torus(r as f32, a as f32, 96, 48, "torus").unwrap();
    assert_eq!(p.len(), 96 * 48);
    assert_eq!(t.len(), 2 * 96 * 48);
    let mesh = MeshShape::new(p, t, "m").unwrap();
    let exact = 2.0 * std::f64::consts::PI.powi(2) * r * a * a;
    // The inscribed polyhedron loses O(1/n²) of the volume.
    assert!((mesh.volume() - exact).abs() / exact < 5e-3, "{} vs {exact}", mesh.volume());
    // Points on the tube's centre circle are inside, the hole's centre is not.
    assert!(mesh.project(Vec3::new(0.5, 0.0, 0.0)).inside);
    assert!(mesh.project(Vec3::new(0.0, 0.0, -0.5)).inside);
    assert!(!mesh.project(Vec3::ZERO).inside);
}

#[test]
fn a_100k_triangle_mesh_builds_and_answers_like_brute_force() {
    let (p, t) = torus(0.5, 0.2, 250, 200, "torus").unwrap();
    assert_eq!(t.len(), 100_000);
    let mesh = MeshShape::new(p, t, "m").unwrap();
    let mut rng = Rng::new(15);
    let pts = sample(&mut rng, mesh.positions(), 15, 15, 0.01);
    let (pos, tri) = (mesh.positions(), mesh.triangles());
    for &x in &pts {
        let q = mesh.project(x);
        let brute = brute_distance(pos, tri, x) as f32;
        assert!((q.distance.abs() - brute).abs() <= 1e-5, "{x}: {q:?} vs {brute}");
        if brute > 1e-4 {
            assert_eq!(q.inside, winding_number(pos, tri, x) > 0.5, "{x}");
        }
    }
}

/// `contact` (the near-surface grid) against brute force: every point within
/// the margin outside, and every point inside, gets the true projection;
/// points farther out may be culled but are never answered wrongly.
fn check_contact_against_brute_force(mesh: &MeshShape, pts: &[Vec3], margin: f32) -> (u32, u32) {
    let (pos, tri) = (mesh.positions(), mesh.triangles());
    let (mut answered, mut culled) = (0, 0);
    for &p in pts {
        let brute = brute_distance(pos, tri, p) as f32;
        let inside = winding_number(pos, tri, p) > 0.5;
        match mesh.contact(p, margin) {
            None => {
                assert!(!inside && brute > margin - 1e-5, "{p}: culled, but at {brute} m, inside {inside}");
                culled += 1;
            }
            Some(q) => {
                let ctx = format!("{p}: {q:?}, brute-force distance {brute}, inside {inside}");
                assert!((q.distance.abs() - brute).abs() <= 1e-5, "distance: {ctx}");
                assert!(brute_distance(pos, tri, q.point) <= 1e-5, "point not on the mesh: {ctx}");
                if brute > 1e-4 {
                    assert_eq!(q.inside, inside, "inside: {ctx}");
                    let away = (p - q.point).normalize() * if q.inside { -1.0 } else { 1.0 };
                    assert!((q.normal - away).length() < 1e-3, "normal direction: {ctx}");
                }
                answered += 1;
            }
        }
    }
    (answered, culled)
}

#[test]
fn contact_queries_near_the_surface_match_brute_force() {
    let (p, t) = torus(0.5, 0.2, 24, 12, "torus").unwrap();
    let mesh = MeshShape::new(p, t, "mesh").unwrap();
    let mut rng = Rng::new(21);
    let pts = sample(&mut rng, mesh.positions(), 3000, 3000, 0.05);
    for margin in [0.0, 0.003, 0.02, 0.2] {
        // (0.2 m is beyond the grid's reach: the tree walk answers.)
        let (answered, culled) = check_contact_against_brute_force(&mesh, &pts, margin);
        assert!(answered > 1000 && culled > 300, "margin {margin}: {answered} answered, {culled} culled");
    }
}

#[test]
fn contact_queries_of_a_fine_mesh_match_brute_force() {
    let (p, t) = torus(0.5, 0.2, 250, 200, "torus").unwrap();
    let mesh = MeshShape::new(p, t, "m").unwrap();
    let mut rng = Rng::new(23);
    let pts = sample(&mut rng, mesh.positions(), 300, 300, 0.01);
    let (answered, culled) = check_contact_against_brute_force(&mesh, &pts, 0.002);
    assert!(answered > 50 && culled > 50, "{answered} answered, {culled} culled");
}
