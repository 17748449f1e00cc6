//! Validates cloth descriptions and assembles the [`Model`].

use super::mass::{lumped_areas, triangle_areas};
use super::pins::PinGroup;
use super::spec::*;
use super::springs::Springs;
use super::{ClothInfo, Model};
use crate::collide::Collider;
use crate::error::ModelError;
use crate::contact::ContactSettings;
use crate::self_collision::MarbleSettings;
use crate::topology::{self, Csr, SpringKind};
use glam::Vec3;

/// Collects cloths, forces, colliders and self-collision settings, then
/// checks them all and builds the [`Model`].
#[derive(Debug, Clone, Default)]
pub struct ModelBuilder {
    cloths: Vec<ClothSpec>,
    forces: ForceParams,
    colliders: Vec<Collider>,
    self_collision: Option<MarbleSettings>,
    contact: Option<ContactSettings>,
}

impl ModelBuilder {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn cloth(mut self, cloth: ClothSpec) -> Self {
        self.cloths.push(cloth);
        self
    }
    pub fn forces(mut self, forces: ForceParams) -> Self {
        self.forces = forces;
        self
    }
    pub fn collider(mut self, collider: Collider) -> Self {
        self.colliders.push(collider);
        self
    }
    pub fn self_collision(mut self, settings: Option<MarbleSettings>) -> Self {
        self.self_collision = settings;
        self
    }

    /// Guaranteed contact instead of the easy model (`None`, the default).
    pub fn contact(mut self, settings: Option<ContactSettings>) -> Self {
        self.contact = settings;
        self
    }

    pub fn build(self) -> Result<Model, ModelError> {
        check_forces(&self.forces)?;
        if self.cloths.is_empty() {
            return Err(ModelError::param("cloth", "at least one cloth", "none"));
        }
        let mut m = Model {
            rest_positions: Vec::new(),
            initial_velocities: Vec::new(),
            triangles: Vec::new(),
            mass: Vec::new(),
            inv_mass: Vec::new(),
            springs: Springs::default(),
            neighbours: Csr::default(),
            vertex_triangles: Csr::default(),
            edges: Default::default(),
            pins: Vec::new(),
            forces: self.forces,
            cloths: Vec::new(),
            colliders: self.colliders,
            self_collision: None,
            contact: None,
        };
        // The scene path of each pin group, for error messages.
        let mut pin_fields = Vec::new();
        for (ci, spec) in self.cloths.iter().enumerate() {
            add_cloth(&mut m, spec, &format!("cloth[{ci}]"))?;
            pin_fields.extend((0..spec.pins.len()).map(|pi| format!("cloth[{ci}].pin[{pi}]")));
        }
        let n = m.rest_positions.len();
        let sp = &m.springs;
        m.neighbours = Csr::from_pairs(n, sp.a.iter().zip(&sp.b).flat_map(|(&a, &b)| [(a, b), (b, a)]));
        m.neighbours.sort_rows();
        m.vertex_triangles = Csr::from_pairs(
            n,
            m.triangles.iter().enumerate().flat_map(|(t, tri)| tri.iter().map(move |&v| (v, t as u32))),
        );
        m.inv_mass = m.mass.iter().map(|&w| 1.0 / w).collect();
        let mut owner = vec![u32::MAX; n];
        for (gi, g) in m.pins.iter().enumerate() {
            for &v in &g.vertices {
                if owner[v as usize] != u32::MAX {
                    let first = &pin_fields[owner[v as usize] as usize];
                    return Err(ModelError::pin(
                        pin_fields[gi].clone(),
                        format!("vertex {v} is already held by {first}; a vertex can belong to one pin group only"),
                    ));
                }
                owner[v as usize] = gi as u32;
                m.inv_mass[v as usize] = 0.0;
            }
        }
        if let Some(s) = self.self_collision {
            m.self_collision = Some(s.validated(&m)?);
        }
        if let Some(c) = self.contact {
            m.contact = Some(c.validated(&m)?);
        }
        Ok(m)
    }
}

fn finite3(v: Vec3) -> bool {
    v.is_finite()
}

fn check_forces(f: &ForceParams) -> Result<(), ModelError> {
    if !finite3(f.gravity) {
        return Err(ModelError::param("forces.gravity", "a finite vector in m/s²", f.gravity));
    }
    if !(f.drag.is_finite() && f.drag >= 0.0) {
        return Err(ModelError::param("forces.drag", "a non-negative rate in 1/s", f.drag));
    }
    if !finite3(f.wind) {
        return Err(ModelError::param("forces.wind", "a finite velocity in m/s", f.wind));
    }
    if !(f.aero_coefficient.is_finite() && f.aero_coefficient >= 0.0) {
        return Err(ModelError::param("forces.aero", "a non-negative coefficient", f.aero_coefficient));
    }
    if !(f.air_density.is_finite() && f.air_density >= 0.0) {
        return Err(ModelError::param("forces.air_density", "a non-negative density in kg/m³", f.air_density));
    }
    Ok(())
}

fn positive(field: String, what: &str, x: f32) -> Result<f32, ModelError> {
    if x.is_finite() && x > 0.0 { Ok(x) } else { Err(ModelError::param(field, format!("a positive number of {what}"), x)) }
}

fn non_negative(field: String, what: &str, x: f32) -> Result<f32, ModelError> {
    if x.is_finite() && x >= 0.0 { Ok(x) } else { Err(ModelError::param(field, format!("a non-negative {what}"), x)) }
}

/// Positions and triangles of a grid, after checking its parameters.
fn grid_mesh(g: &GridSpec, f: &str) -> Result<(Vec<Vec3>, Vec<[u32; 3]>), ModelError> {
    positive(format!("{f}.grid.width"), "metres", g.width)?;
    positive(format!("{f}.grid.height"), "metres", g.height)?;
    for (name, n) in [("nx", g.nx), ("ny", g.ny)] {
        if n < 2 {
            return Err(ModelError::param(format!("{f}.grid.{name}"), "at least 2 vertices", n));
        }
    }
    if (g.nx as u64) * (g.ny as u64) > 50_000_000 {
        return Err(ModelError::param(format!("{f}.grid"), "at most 50 million vertices", g.nx as u64 * g.ny as u64));
    }
    if !finite3(g.origin) {
        return Err(ModelError::param(format!("{f}.grid.origin"), "a finite position in metres", g.origin));
    }
    let u = g.u.try_normalize().filter(|u| u.is_finite());
    let v = g.v.try_normalize().filter(|v| v.is_finite());
    let (Some(u), Some(v)) = (u, v) else {
        return Err(ModelError::param(format!("{f}.grid.u"), "two non-zero finite axis vectors u and v", format!("{} and {}", g.u, g.v)));
    };
    if u.cross(v).length() < 0.5 {
        return Err(ModelError::param(format!("{f}.grid.v"), "an axis at least 30° away from u", v));
    }
    // Make v exactly perpendicular to u, keeping the plane.
    let v = (v - u * u.dot(v)).normalize();
    let (hx, hy) = (g.width / (g.nx - 1) as f32, g.height / (g.ny - 1) as f32);
    let mut p = Vec::with_capacity((g.nx * g.ny) as usize);
    for j in 0..g.ny {
        for i in 0..g.nx {
            p.push(g.origin + u * (i as f32 * hx) + v * (j as f32 * hy));
        }
    }
    Ok((p, topology::grid_triangles(g.nx, g.ny)))
}

fn add_cloth(m: &mut Model, spec: &ClothSpec, f: &str) -> Result<(), ModelError> {
    let (positions, triangles, grid) = match &spec.source {
        ClothSource::Grid(g) => {
            let (p, t) = grid_mesh(g, f)?;
            (p, t, Some((g.nx, g.ny)))
        }
        ClothSource::Mesh { positions, triangles } => {
            if triangles.is_empty() {
                return Err(ModelError::mesh(format!("{f}.mesh"), "the mesh has no triangles"));
            }
            if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
                return Err(ModelError::mesh(format!("{f}.mesh"), format!("vertex {i} has a non-finite coordinate")));
            }
            (positions.clone(), triangles.clone(), None)
        }
    };
    let nv = positions.len() as u32;
    let pairs = match grid {
        Some((nx, ny)) => topology::grid_springs(nx, ny),
        None => topology::mesh_springs(&triangles, nv, &format!("{f}.mesh"))?,
    };
    let tri_areas = triangle_areas(&positions, &triangles);
    let vert_areas = lumped_areas(positions.len(), &triangles, &tri_areas);
    if let Some(v) = vert_areas.iter().position(|&a| !(a > 0.0)) {
        return Err(ModelError::mesh(
            format!("{f}.mesh"),
            format!("vertex {v} belongs to no triangle of non-zero area (unused vertex or degenerate triangles)"),
        ));
    }
    let area: f32 = tri_areas.iter().map(|&a| a as f64).sum::<f64>() as f32;
    let density = match spec.mass {
        MassSpec::Total(kg) => positive(format!("{f}.mass"), "kilograms", kg)? / area,
        MassSpec::AreaDensity(d) => positive(format!("{f}.density"), "kilograms per square metre", d)?,
    };
    let mass: Vec<f32> = vert_areas.iter().map(|&a| a * density).collect();

    let stiff = |k: SpringKind| match k {
        SpringKind::Structural => (spec.stiffness.structural, spec.damping.structural),
        SpringKind::Shear => (spec.stiffness.shear, spec.damping.shear),
        SpringKind::Bend => (spec.stiffness.bend, spec.damping.bend),
    };
    for kind in SpringKind::ALL {
        let (s, d) = stiff(kind);
        let value = match s {
            Stiffness::PerSpring(k) | Stiffness::Modulus(k) => k,
        };
        non_negative(format!("{f}.stiffness.{}", kind.name()), "stiffness in N/m", value)?;
        non_negative(format!("{f}.damping.{}", kind.name()), "damping ratio", d)?;
    }
    // Spring area shares for the modulus rule, per kind.
    let weight = |a: u32, b: u32| 0.5 * (vert_areas[a as usize] + vert_areas[b as usize]);
    let mut weight_sum = [0.0f64; 3];
    for &(a, b, k) in &pairs {
        weight_sum[k as usize] += weight(a, b) as f64;
    }
    let base = m.rest_positions.len() as u32;
    let first_spring = m.springs.len();
    for &(a, b, kind) in &pairs {
        // Measured as the force law measures lengths, so the rest shape is exactly at rest.
        let rest = crate::spring_law::length((positions[b as usize] - positions[a as usize]).to_array());
        if !(rest > 1e-9) {
            return Err(ModelError::mesh(
                format!("{f}.mesh"),
                format!("vertices {a} and {b} are joined by a spring but lie at the same place (duplicate vertices)"),
            ));
        }
        let (s, zeta) = stiff(kind);
        let k = match s {
            Stiffness::PerSpring(k) => k,
            Stiffness::Modulus(y) => {
                let share = area as f64 * weight(a, b) as f64 / weight_sum[kind as usize];
                (y as f64 * share / (rest as f64 * rest as f64)) as f32
            }
        };
        let (ma, mb) = (mass[a as usize], mass[b as usize]);
        let mu = ma * mb / (ma + mb);
        let c = 2.0 * zeta * (k * mu).sqrt();
        m.springs.push(base + a, base + b, rest, k, c, kind);
    }
    if !finite3(spec.initial_velocity) {
        return Err(ModelError::param(format!("{f}.velocity"), "a finite velocity in m/s", spec.initial_velocity));
    }
    for (pi, pin) in spec.pins.iter().enumerate() {
        let fp = format!("{f}.pin[{pi}]");
        let local = resolve_pin(&pin.selector, &positions, grid, &fp)?;
        let vertices: Vec<u32> = local.iter().map(|&v| v + base).collect();
        let motion = check_motion(&pin.motion, &fp)?;
        let centroid = local.iter().map(|&v| positions[v as usize]).sum::<Vec3>() / local.len() as f32;
        let pivot = match &motion {
            PinMotion::Keyframes { pivot: Some(p), .. } => *p,
            _ => centroid,
        };
        m.pins.push(PinGroup { vertices, pivot, motion });
    }
    let tri_base = m.triangles.len() as u32;
    m.cloths.push(ClothInfo {
        name: spec.name.clone(),
        vertices: base..base + nv,
        triangles: tri_base..tri_base + triangles.len() as u32,
        springs: first_spring as u32..m.springs.len() as u32,
        grid,
        area,
        mass: mass.iter().sum(),
    });
    m.triangles.extend(triangles.iter().map(|t| t.map(|v| v + base)));
    m.initial_velocities.extend(std::iter::repeat_n(spec.initial_velocity, positions.len()));
    m.rest_positions.extend(positions);
    m.mass.extend(mass);
    Ok(())
}

fn resolve_pin(sel: &PinSelector, positions: &[Vec3], grid: Option<(u32, u32)>, f: &str) -> Result<Vec<u32>, ModelError> {
    let n = positions.len() as u32;
    let need_grid = |what: &str| {
        grid.ok_or_else(|| ModelError::pin(format!("{f}.{what}"), "grid coordinates and corners need a grid cloth; use vertex indices or a box"))
    };
    let mut v: Vec<u32> = match sel {
        PinSelector::Vertices(list) => {
            for &i in list {
                if i >= n {
                    return Err(ModelError::pin(format!("{f}.vertices"), format!("vertex index {i} is out of range: the cloth has {n} vertices (0..{})", n - 1)));
                }
            }
            list.clone()
        }
        PinSelector::GridCoords(list) => {
            let (nx, ny) = need_grid("grid")?;
            let mut out = Vec::new();
            for &[i, j] in list {
                if i >= nx || j >= ny {
                    return Err(ModelError::pin(format!("{f}.grid"), format!("grid coordinate ({i}, {j}) is out of range: the grid is {nx} x {ny}")));
                }
                out.push(topology::grid_index(nx, i, j));
            }
            out
        }
        PinSelector::Corners(list) => {
            let (nx, ny) = need_grid("corners")?;
            list.iter()
                .map(|c| match c {
                    Corner::I0J0 => topology::grid_index(nx, 0, 0),
                    Corner::INJ0 => topology::grid_index(nx, nx - 1, 0),
                    Corner::I0JN => topology::grid_index(nx, 0, ny - 1),
                    Corner::INJN => topology::grid_index(nx, nx - 1, ny - 1),
                })
                .collect()
        }
        PinSelector::Box { min, max } => {
            if !(min.is_finite() && max.is_finite() && min.cmple(*max).all()) {
                return Err(ModelError::pin(format!("{f}.box"), format!("expected finite corners with min <= max, got min {min} max {max}")));
            }
            (0..n).filter(|&i| positions[i as usize].cmpge(*min).all() && positions[i as usize].cmple(*max).all()).collect()
        }
    };
    v.sort_unstable();
    v.dedup();
    if v.is_empty() {
        return Err(ModelError::pin(f.to_string(), "the pin selects no vertex"));
    }
    Ok(v)
}

fn check_motion(m: &PinMotion, f: &str) -> Result<PinMotion, ModelError> {
    let PinMotion::Keyframes { keyframes, pivot } = m else { return Ok(PinMotion::Fixed) };
    if keyframes.is_empty() {
        return Err(ModelError::pin(format!("{f}.keyframes"), "a keyframed pin needs at least one keyframe"));
    }
    let mut out = Vec::with_capacity(keyframes.len());
    for (k, key) in keyframes.iter().enumerate() {
        let fk = format!("{f}.keyframes[{k}]");
        if !key.time.is_finite() || key.time < 0.0 {
            return Err(ModelError::param(format!("{fk}.time"), "a non-negative time in seconds", key.time));
        }
        if let Some(prev) = out.last().map(|p: &Keyframe| p.time) {
            if key.time <= prev {
                return Err(ModelError::param(format!("{fk}.time"), format!("a time later than the previous keyframe's {prev} s"), key.time));
            }
        }
        if !key.translation.is_finite() {
            return Err(ModelError::param(format!("{fk}.translation"), "a finite displacement in metres", key.translation));
        }
        let q = key.rotation;
        if !q.is_finite() || q.length() < 1e-6 {
            return Err(ModelError::param(format!("{fk}.rotation"), "a finite non-zero rotation", q));
        }
        out.push(Keyframe { rotation: q.normalize(), ..*key });
    }
    if let Some(p) = pivot {
        if !p.is_finite() {
            return Err(ModelError::param(format!("{f}.pivot"), "a finite position in metres", p));
        }
    }
    Ok(PinMotion::Keyframes { keyframes: out, pivot: *pivot })
}
