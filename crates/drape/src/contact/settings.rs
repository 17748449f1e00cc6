//! The user-facing parameters of guaranteed contact, their defaults, and
//! their validation against a built [`Model`] (which also refuses a start
//! that already intersects).

use super::colliders::{self, Posed, Trees};
use super::pairs::{self, Pairs};
use crate::error::ModelError;
use crate::intersect::bvh::Aabb;
use crate::model::Model;
use crate::topology::Edges;
use glam::Vec3;

/// Most rounds and proximity sweeps a scene may ask for.
pub const MAX_PASSES: u32 = 64;

/// Guaranteed contact (`[contact] mode = "guaranteed"` in a scene): cloth
/// layers and cloth and objects are kept a `thickness` apart by a proximity
/// response, and a fail-safe proves every step free of crossings before it
/// is taken (see [`crate::contact`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSettings {
    /// The gap kept between cloth layers, and the least gap kept outside
    /// every collider (a collider's own thickness counts if larger) [m].
    /// Default 1 mm: about the thickness of woven cotton, and far above the
    /// rounding of f32 positions within kilometres of the origin.
    pub thickness: f32,
    /// Coulomb friction coefficient between cloth layers (dimensionless).
    /// Default 0.3, between silk on silk (about 0.2) and cotton on cotton
    /// (about 0.5); colliders keep their own response.
    pub friction: f32,
    /// Most rounds of the fail-safe per step (count, 1 to 64). Default 8: a
    /// vertex cut short by a close pair gets up to that many tries to finish
    /// its step; most steps need one.
    pub max_rounds: u32,
    /// Gauss–Seidel sweeps of the proximity response per step (count, 1 to
    /// 64). Default 4: a stack of a few layers pushed apart.
    pub iterations: u32,
}

impl Default for ContactSettings {
    fn default() -> Self {
        ContactSettings { thickness: 1e-3, friction: 0.3, max_rounds: 8, iterations: 4 }
    }
}

impl ContactSettings {
    /// Checks the ranges, that the thickness fits the cloth (at most half
    /// the closest rest distance between two of its features that share no
    /// vertex, so the rest shape is not pushed apart), and that nothing
    /// touches or crosses at the start.
    pub(crate) fn validated(self, model: &Model) -> Result<Self, ModelError> {
        let p = |field: &str, expected: &str, got: &dyn std::fmt::Display| ModelError::param(format!("contact.{field}"), expected, got);
        if !(self.thickness.is_finite() && self.thickness > 0.0) {
            return Err(p("thickness", "a positive thickness in metres", &self.thickness));
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(p("friction", "a non-negative friction coefficient", &self.friction));
        }
        for (field, n) in [("max_rounds", self.max_rounds), ("iterations", self.iterations)] {
            if !(1..=MAX_PASSES).contains(&n) {
                return Err(p(field, &format!("a count from 1 to {MAX_PASSES}"), &n));
            }
        }
        let mut x = model.rest_positions.clone();
        model.place_pins(0.0, &mut x);
        if let Some((t, u)) = crate::intersect::self_intersecting_pairs(&x, &model.triangles).first() {
            let (ct, cu) = (cloth_of(model, *t), cloth_of(model, *u));
            let local = |c: usize, t: u32| t - model.cloths[c].triangles.start;
            return Err(ModelError::contact(format!(
                "the cloths intersect at the start: triangle {} of cloth[{ct}] and triangle {} of cloth[{cu}]; guaranteed contact needs a start without crossings",
                local(ct, *t),
                local(cu, *u)
            )));
        }
        let (reach, closest) = rest_clearance(model, &x, model.edges());
        if self.thickness > 0.5 * closest && closest < reach {
            return Err(p(
                "thickness",
                &format!("at most {:.3e} m, half the closest rest distance ({closest:.3e} m) between two features of one cloth that share no vertex", 0.5 * closest),
                &self.thickness,
            ));
        }
        let posed: Vec<Posed> = model.colliders.iter().enumerate().map(|(index, c)| Posed { index, collider: c, from: c.pose_at(0.0), to: c.pose_at(0.0), response: c.response() }).collect();
        let mut bounds = Vec::new();
        colliders::bounds(&posed, &mut Trees::default(), &x, &model.triangles, 0.0, 0.0, &mut bounds);
        // A vertex inside a collider, however far from its surface (a cloth inside a mesh), is refused too.
        let inside = (0..x.len() as u32).find_map(|v| model.colliders.iter().position(|c| c.project(x[v as usize], 0.0).inside).map(|c| (v, c as u32)));
        let first = bounds.iter().find(|b| b.room < 0.0).map(|b| (b.vertex, b.collider)).or(inside);
        if let Some((vertex, collider)) = first {
            let name = model.colliders[collider as usize].name();
            let (c, v) = model.cloth_of_vertex(vertex).unwrap_or((0, vertex));
            return Err(ModelError::contact(format!("vertex {v} of cloth[{c}] touches or is inside collider \"{name}\" at the start; guaranteed contact needs the cloth clear of every collider")));
        }
        Ok(self)
    }
}

/// The closest rest distance between two features of one cloth that share no
/// vertex, looked for within `reach` (the mean edge length) [m]; `reach` if none is closer.
fn rest_clearance(model: &Model, x: &[Vec3], edges: &Edges) -> (f32, f32) {
    let reach = model.mean_edge_length().max(f32::MIN_POSITIVE);
    let grow = Vec3::splat(0.5 * reach);
    let boxes: Vec<Aabb> = x.iter().map(|&p| Aabb { min: p - grow, max: p + grow }).collect();
    let mut found = Pairs::default();
    pairs::find(x, &boxes, &model.triangles, edges, &mut found);
    let same = |a: u32, b: u32| model.cloth_of_vertex(a).map(|c| c.0) == model.cloth_of_vertex(b).map(|c| c.0);
    let vt = found.point_triangle.iter().filter(|p| same(p.p, model.triangles[p.t as usize][0])).map(|p| p.d);
    let ee = found.edge_edge.iter().filter(|p| same(edges.ends[p.e as usize][0], edges.ends[p.f as usize][0])).map(|p| p.d);
    (reach, vt.chain(ee).fold(reach as f64, f64::min) as f32)
}

fn cloth_of(model: &Model, triangle: u32) -> usize {
    model.cloths.iter().position(|c| c.triangles.contains(&triangle)).unwrap_or(0)
}
