//! A closed triangle mesh collider. The closest triangle is found by a grid
//! for the contact queries of points near the surface (`surface_grid`, the
//! step's hot path), else by parry3d's `TriMesh` BVH; the angle-weighted
//! pseudo-normal of the closest feature (face, edge or vertex) says whether
//! the point is inside — exact for a closed, consistently wound mesh.

mod ray_inside;
mod surface_grid;
mod torus;
mod validate;

pub use torus::torus;

use super::Projection;
use crate::error::ModelError;
use glam::Vec3;
use parry3d::query::PointQueryWithLocation;
use parry3d::shape::{TriMesh, TriMeshFlags, TrianglePointLocation};
use surface_grid::{Near, SurfaceGrid};

/// A validated closed mesh with its acceleration structure. Build it once and
/// share it (`Arc`) between colliders.
#[derive(Clone)]
pub struct MeshShape {
    mesh: TriMesh,
    /// Axis-aligned bounds in the collider frame [m].
    min: Vec3,
    max: Vec3,
    volume: f64,
    reversed: bool,
    /// Distance [m] within which contact queries use the closest point
    /// directly; farther points are first tested with a ray (2 % of the
    /// bounding box's diagonal).
    reach: f32,
    /// Contact queries near the surface, for margins within its reach
    /// (`None` for a mesh too fine for one).
    grid: Option<SurfaceGrid>,
}

impl std::fmt::Debug for MeshShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeshShape")
            .field("vertices", &self.mesh.vertices().len())
            .field("triangles", &self.mesh.num_triangles())
            .field("min", &self.min)
            .field("max", &self.max)
            .field("volume", &self.volume)
            .finish()
    }
}

impl PartialEq for MeshShape {
    fn eq(&self, other: &Self) -> bool {
        self.mesh.vertices() == other.mesh.vertices() && self.mesh.indices() == other.mesh.indices()
    }
}

impl MeshShape {
    /// Checks the mesh (see the module docs of `validate`: closed, consistently
    /// wound, indices in range, finite, no zero-area triangle, non-zero volume)
    /// and builds its BVH. Positions are in the collider's frame [m]. A mesh
    /// wound clockwise seen from outside is accepted and its triangles reversed
    /// ([`MeshShape::reversed`]): a closed mesh has one interior either way.
    /// `field` names the mesh in errors (e.g. `collider[1].mesh`).
    pub fn new(positions: Vec<Vec3>, mut triangles: Vec<[u32; 3]>, field: &str) -> Result<MeshShape, ModelError> {
        let signed = validate::check(&positions, &triangles, field)?;
        let reversed = signed < 0.0;
        if reversed {
            for t in &mut triangles {
                t.swap(1, 2);
            }
        }
        let (min, max) = positions.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        let mesh = TriMesh::with_flags(positions, triangles, TriMeshFlags::ORIENTED)
            .map_err(|e| super::invalid(field.to_string(), format!("cannot build the mesh: {e}")))?;
        let reach = 0.02 * (max - min).length();
        // Two edges' reach keeps every cell's list of triangles short on fine meshes (about 20).
        let edges: f32 = mesh.indices().iter().map(|t| (mesh.vertices()[t[1] as usize] - mesh.vertices()[t[0] as usize]).length()).sum();
        let grid = SurfaceGrid::new(&mesh, reach.min(2.0 * edges / mesh.num_triangles() as f32));
        Ok(MeshShape { mesh, min, max, volume: signed.abs(), reversed, reach, grid })
    }

    pub fn positions(&self) -> &[Vec3] {
        self.mesh.vertices()
    }
    /// Triangles, counter-clockwise seen from outside.
    pub fn triangles(&self) -> &[[u32; 3]] {
        self.mesh.indices()
    }
    /// Lower and upper corner of the bounding box [m].
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.min, self.max)
    }
    /// Enclosed volume [m³].
    pub fn volume(&self) -> f64 {
        self.volume
    }
    /// True when the input was wound clockwise and was reversed.
    pub fn reversed(&self) -> bool {
        self.reversed
    }

    /// The projection of `p` unless `p` is certainly farther than `margin`
    /// [m] outside (then `None`); fast however far `p` is from the surface.
    pub fn contact(&self, p: Vec3, margin: f32) -> Option<Projection> {
        let m = Vec3::splat(margin);
        if p.cmplt(self.min - m).any() || p.cmpgt(self.max + m).any() {
            return None;
        }
        if let Some(grid) = self.grid.as_ref().filter(|g| margin <= g.reach) {
            return match grid.near(&self.mesh, p, margin) {
                Near::Closest { point, pseudo_normal } => Some(self.projection(p, point, (p - point).dot(pseudo_normal) < 0.0, || pseudo_normal)),
                Near::FarOutside => None,
                Near::FarInside => Some(self.project(p)),
                Near::Far => ray_inside::is_inside(&self.mesh, p).then(|| self.project(p)),
            };
        }
        let reach = margin.max(self.reach);
        match self.mesh.project_local_point_and_get_location_with_max_dist(p, false, reach) {
            Some((proj, (tri, location))) => Some(self.projection(p, proj.point, proj.is_inside, || self.pseudo_normal(tri, location))),
            // Farther than `reach` from the surface: outside, or deep inside.
            None => ray_inside::is_inside(&self.mesh, p).then(|| self.project(p)),
        }
    }

    /// Where the segment from a to b (collider frame) first meets the
    /// surface, as a fraction of the way from a; `None` if it does not.
    pub fn segment_hit(&self, a: Vec3, b: Vec3) -> Option<f32> {
        let d = b - a;
        let len = d.length();
        let hit = parry3d::query::RayCast::cast_local_ray(&self.mesh, &parry3d::query::Ray::new(a, d / len.max(f32::MIN_POSITIVE)), len, false)?;
        (len > 0.0).then_some(hit / len)
    }

    /// Closest surface point, outward normal and inside test (collider frame).
    pub fn project(&self, p: Vec3) -> Projection {
        let (proj, (tri, location)) = self.mesh.project_local_point_and_get_location(p, false);
        self.projection(p, proj.point, proj.is_inside, || self.pseudo_normal(tri, location))
    }

    /// `on_surface` gives the normal where the offset to `point` is too short to.
    fn projection(&self, p: Vec3, point: Vec3, is_inside: bool, on_surface: impl FnOnce() -> Vec3) -> Projection {
        let diff = p - point;
        let d = diff.length();
        let inside = is_inside && d > 0.0;
        // Far from the surface the offset gives the normal; on it (where the
        // offset's direction is noise) the feature's pseudo-normal does.
        let scale = 1.0 + p.abs().max_element();
        let normal = if d > 1e-6 * scale { if inside { -diff / d } else { diff / d } } else { on_surface() };
        Projection { point, normal, inside, distance: if inside { -d } else { d } }
    }

    /// Unit outward pseudo-normal of the feature a projection landed on.
    fn pseudo_normal(&self, tri: u32, location: TrianglePointLocation) -> Vec3 {
        let face = self.mesh.triangle(tri).normal().unwrap_or(Vec3::Y);
        let Some(pn) = self.mesh.pseudo_normals() else { return face };
        let n = match location {
            TrianglePointLocation::OnEdge(i, _) => pn.edges_pseudo_normal.get(tri as usize).map(|e| e[i as usize]),
            TrianglePointLocation::OnVertex(i) => {
                let v = self.mesh.indices()[tri as usize][i as usize];
                pn.vertices_pseudo_normal.get(v as usize).copied()
            }
            TrianglePointLocation::OnFace(..) | TrianglePointLocation::OnSolid => None,
        };
        n.and_then(|n| n.try_normalize()).unwrap_or(face)
    }
}
