//! Checks that a triangle mesh bounds a solid: finite coordinates, indices
//! in range, no degenerate triangle, every edge shared by exactly two
//! triangles that run it in opposite directions (closed and consistently
//! wound), and a non-zero enclosed volume.

use super::super::invalid;
use crate::error::ModelError;
use glam::Vec3;

/// Validates the mesh and returns its signed volume [m³] (negative when the
/// triangles are wound clockwise seen from outside).
pub fn check(positions: &[Vec3], triangles: &[[u32; 3]], field: &str) -> Result<f64, ModelError> {
    let err = |message: String| Err(invalid(field.to_string(), message));
    if triangles.len() < 4 {
        return err(format!("a collider mesh needs at least 4 triangles to enclose a volume, got {}", triangles.len()));
    }
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return err(format!("vertex {i} has a non-finite coordinate {}", positions[i]));
    }
    let n = positions.len();
    for (t, tri) in triangles.iter().enumerate() {
        if let Some(&i) = tri.iter().find(|&&i| i as usize >= n) {
            return err(format!("triangle {t} uses vertex index {i}, out of range: the mesh has {n} vertices"));
        }
        let [a, b, c] = *tri;
        if a == b || b == c || a == c {
            return err(format!("triangle {t} uses vertex {} twice ({a}, {b}, {c})", if a == b || a == c { a } else { b }));
        }
        let [pa, pb, pc] = tri.map(|i| positions[i as usize]);
        if (pb - pa).cross(pc - pa).length_squared() <= 0.0 {
            return err(format!("triangle {t} ({a}, {b}, {c}) has zero area (its corners are collinear)"));
        }
    }
    check_edges(triangles, field)?;
    let volume: f64 = triangles
        .iter()
        .map(|tri| {
            let [a, b, c] = tri.map(|i| positions[i as usize].as_dvec3());
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    let (lo, hi) = positions.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let extent = (hi - lo).as_dvec3();
    if volume.abs() <= 1e-9 * extent.x * extent.y * extent.z {
        return err(format!("the mesh encloses no volume (signed volume {volume:e} m³): it has no interior"));
    }
    Ok(volume)
}

/// Every directed edge once, and its reverse once.
fn check_edges(triangles: &[[u32; 3]], field: &str) -> Result<(), ModelError> {
    let mut edges: Vec<(u32, u32, u32)> = Vec::with_capacity(3 * triangles.len());
    for (t, &[a, b, c]) in triangles.iter().enumerate() {
        edges.extend([(a, b, t as u32), (b, c, t as u32), (c, a, t as u32)]);
    }
    edges.sort_unstable();
    let find = |a: u32, b: u32| edges.partition_point(|e| (e.0, e.1) < (a, b));
    let count = |a: u32, b: u32| {
        let i = find(a, b);
        edges[i..].iter().take_while(|e| (e.0, e.1) == (a, b)).count()
    };
    for w in edges.windows(2) {
        let ((a, b, t1), (a2, b2, t2)) = (w[0], w[1]);
        if (a, b) == (a2, b2) {
            let message = if count(a, b) + count(b, a) > 2 {
                format!("edge {a}-{b} is shared by more than two triangles (non-manifold), among them triangles {t1} and {t2}; a collider mesh must be a closed surface")
            } else {
                format!("the mesh is inconsistently wound: triangles {t1} and {t2} both run edge {a}->{b} in the same direction; orient all triangles the same way (counter-clockwise seen from outside)")
            };
            return Err(invalid(field.to_string(), message));
        }
    }
    for &(a, b, t) in &edges {
        let i = find(b, a);
        if !(i < edges.len() && (edges[i].0, edges[i].1) == (b, a)) {
            return Err(invalid(
                field.to_string(),
                format!("the mesh is open: edge {a}-{b} of triangle {t} belongs to no other triangle, so the mesh has no interior; a collider mesh must be closed"),
            ));
        }
    }
    Ok(())
}
