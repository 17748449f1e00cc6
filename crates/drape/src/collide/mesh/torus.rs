//! A closed torus mesh about the Y axis, wound counter-clockwise seen from
//! outside: a ready-made mesh collider (the `mesh-drape` scene uses it).

use super::super::invalid;
use crate::error::ModelError;
use glam::Vec3;

/// Positions and triangles of a torus centred on the origin, symmetric about
/// the Y axis: tube centre circle of radius `major` [m] in the XZ plane, tube
/// radius `minor` [m] (0 < minor < major), `nu` ≥ 3 segments around the Y
/// axis and `nv` ≥ 3 around the tube. Vertex (i, j) has index `i·nv + j`.
/// `field` names the parameters in errors (e.g. `collider[0].torus`).
pub fn torus(major: f32, minor: f32, nu: u32, nv: u32, field: &str) -> Result<(Vec<Vec3>, Vec<[u32; 3]>), ModelError> {
    if !(minor.is_finite() && minor > 0.0) {
        return Err(invalid(format!("{field}.minor_radius"), format!("expected a positive tube radius in metres, got {minor}")));
    }
    if !(major.is_finite() && major > minor) {
        return Err(invalid(format!("{field}.major_radius"), format!("expected a radius in metres larger than the tube radius {minor}, got {major}")));
    }
    for (name, k) in [("segments_around", nu), ("segments_tube", nv)] {
        if k < 3 {
            return Err(invalid(format!("{field}.{name}"), format!("expected at least 3 segments, got {k}")));
        }
    }
    if nu as u64 * nv as u64 > 10_000_000 {
        return Err(invalid(field.to_string(), format!("expected at most 10 million vertices, got {} x {}", nu, nv)));
    }
    let mut positions = Vec::with_capacity((nu * nv) as usize);
    for i in 0..nu {
        let u = std::f64::consts::TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let v = std::f64::consts::TAU * j as f64 / nv as f64;
            let ring = major as f64 + minor as f64 * v.cos();
            positions.push(Vec3::new((ring * u.cos()) as f32, (minor as f64 * v.sin()) as f32, (ring * u.sin()) as f32));
        }
    }
    let id = |i: u32, j: u32| (i % nu) * nv + (j % nv);
    let mut triangles = Vec::with_capacity(2 * (nu * nv) as usize);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            // (∂p/∂v) × (∂p/∂u) points out of the tube.
            triangles.push([a, d, c]);
            triangles.push([a, c, b]);
        }
    }
    Ok((positions, triangles))
}
