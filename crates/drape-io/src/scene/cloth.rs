//! `[[cloth]]` sections to the core's [`ClothSpec`]s: grid placement, mesh
//! files (read and repaired, see [`crate::mesh::repair`]), masses,
//! stiffness, damping and pins.

use super::SceneFiles;
use super::convert::{Failure, SceneSize, field, rotation_degrees, v3};
use super::schema::*;
use crate::mesh::{MAX_COORDINATE, cloth_mesh};
use drape::{ClothSpec, Corner, Damping, GridSpec, Keyframe, MassSpec, Material, PinMotion, PinSelector, PinSpec, Stiffness, StiffnessSet};
use glam::Vec3;

/// A converted cloth, its size, and the warnings of its mesh repair.
pub struct ConvertedCloth {
    pub spec: ClothSpec,
    pub size: SceneSize,
    pub warnings: Vec<String>,
}

/// Refuses a length or coordinate beyond [`MAX_COORDINATE`].
pub(super) fn within_range(path: impl Into<String>, values: &[f32]) -> Result<(), Failure> {
    match values.iter().find(|x| x.abs() > MAX_COORDINATE) {
        Some(x) => Err(field(path, format!("expected at most {MAX_COORDINATE:e} m in magnitude (drape works in metres), got {x:e}"))),
        None => Ok(()),
    }
}

fn grid(g: &GridSection, p: &str) -> Result<GridSpec, Failure> {
    within_range(format!("{p}.grid.width"), &[g.width])?;
    within_range(format!("{p}.grid.height"), &[g.height])?;
    if let Some(o) = g.origin {
        within_range(format!("{p}.grid.origin"), &o)?;
    }
    let d = GridSpec::new(g.width, g.height, g.nx, g.ny);
    let (u, v) = (v3(g.u, d.u), v3(g.v, d.v));
    // Default placement: centred on the world origin, as the core's axes make it.
    let origin = match (u.try_normalize(), (v - u.normalize_or_zero() * u.normalize_or_zero().dot(v)).try_normalize()) {
        (Some(un), Some(vn)) => -0.5 * g.width * un - 0.5 * g.height * vn,
        _ => Vec3::ZERO,
    };
    Ok(GridSpec { origin: v3(g.origin, origin), u, v, ..d })
}

/// Vertices, triangles and springs of an nx × ny grid (the closed formulas
/// of the topology; saturating, for absurd sizes that are refused later).
fn grid_size(nx: u64, ny: u64) -> SceneSize {
    let m = |a: u64, b: u64| a.saturating_mul(b);
    let structural = m(nx - 1, ny).saturating_add(m(nx, ny - 1));
    let shear = m(2, m(nx - 1, ny - 1));
    let bend = m(nx - 2, ny).saturating_add(m(nx, ny - 2));
    SceneSize { vertices: m(nx, ny), triangles: shear, springs: structural.saturating_add(shear).saturating_add(bend), cloths: 1 }
}

pub fn cloth(c: &ClothSection, i: usize, files: &dyn SceneFiles) -> Result<ConvertedCloth, Failure> {
    let p = format!("cloth[{i}]");
    let mut warnings = Vec::new();
    // For a mesh: each file vertex's vertex in the repaired mesh.
    let mut vertex_map: Option<Vec<Option<u32>>> = None;
    let (mut spec, size) = match (&c.grid, &c.mesh) {
        (Some(g), None) => {
            (ClothSpec::grid(grid(g, &p)?), grid_size(g.nx.max(2) as u64, g.ny.max(2) as u64))
        }
        (None, Some(m)) => {
            let (label, text) = files.read(m).map_err(|e| field(format!("{p}.mesh"), format!("cannot read the mesh file `{m}`: {e}")))?;
            let repaired = cloth_mesh(&label, &text).map_err(|error| Failure::Mesh { path: format!("{p}.mesh"), error })?;
            warnings.extend(repaired.warnings.iter().map(|w| format!("{w} (the mesh of {p}.mesh)")));
            let mesh = repaired.mesh;
            // Edges and bend springs: about 1.5 of each per triangle.
            let size = SceneSize { vertices: mesh.positions.len() as u64, triangles: mesh.triangles.len() as u64, springs: 3 * mesh.triangles.len() as u64, cloths: 1 };
            vertex_map = Some(repaired.vertex_map);
            (ClothSpec::mesh(mesh.positions, mesh.triangles), size)
        }
        (Some(_), Some(_)) => return Err(field(format!("{p}.mesh"), "expected either `grid` or `mesh`, not both")),
        (None, None) => return Err(field(p, "expected a `grid = {...}` or a `mesh = \"file.obj\"` for the cloth's rest shape")),
    };
    spec.name = c.name.clone().unwrap_or_else(|| if i == 0 { "cloth".into() } else { format!("cloth{i}") });
    if let Some(name) = &c.material {
        let m = Material::parse(name).ok_or_else(|| field(format!("{p}.material"), format!("expected one of {}, got `{name}`", Material::names())))?;
        spec = spec.with_material(m);
    }
    spec.mass = match (c.mass, c.density) {
        (Some(_), Some(_)) => return Err(field(format!("{p}.density"), "expected either `mass` (kg) or `density` (kg/m²), not both")),
        (Some(kg), None) => MassSpec::Total(kg),
        (None, Some(d)) => MassSpec::AreaDensity(d),
        (None, None) => spec.mass,
    };
    if let Some(s) = &c.stiffness {
        if c.material.is_some() && s.model == StiffnessModel::PerSpring {
            return Err(field(
                format!("{p}.stiffness.model"),
                "a material's stiffness is a set of moduli: with `material`, give the values to override as `model = \"modulus\"`",
            ));
        }
        let d = spec.stiffness;
        let value = |x: Option<f32>, default: Stiffness| {
            let default = match default {
                Stiffness::Modulus(k) | Stiffness::PerSpring(k) => k,
            };
            let k = x.unwrap_or(default);
            match s.model {
                StiffnessModel::Modulus => Stiffness::Modulus(k),
                StiffnessModel::PerSpring => Stiffness::PerSpring(k),
            }
        };
        spec.stiffness = StiffnessSet { structural: value(s.structural, d.structural), shear: value(s.shear, d.shear), bend: value(s.bend, d.bend) };
    }
    if let Some(s) = &c.damping {
        let d = spec.damping;
        spec.damping = Damping { structural: s.structural.unwrap_or(d.structural), shear: s.shear.unwrap_or(d.shear), bend: s.bend.unwrap_or(d.bend) };
    }
    spec.initial_velocity = v3(c.velocity, Vec3::ZERO);
    spec.pins = c.pin.iter().enumerate().map(|(k, pin)| pin_spec(pin, &format!("{p}.pin[{k}]"), vertex_map.as_deref())).collect::<Result<_, _>>()?;
    Ok(ConvertedCloth { spec, size, warnings })
}

/// Vertex indices as written (those of the mesh file, from 0) to the
/// repaired mesh's.
fn map_vertices(list: &[u32], map: &[Option<u32>], p: &str) -> Result<Vec<u32>, Failure> {
    let n = map.len();
    list.iter()
        .map(|&i| match map.get(i as usize) {
            None => Err(field(format!("{p}.vertices"), format!("vertex index {i} is out of range: the mesh file has {n} vertices (0..{})", n.saturating_sub(1)))),
            Some(None) => Err(field(
                format!("{p}.vertices"),
                format!("vertex {i} was dropped by the mesh repair (no triangle with an area uses it); pin another vertex"),
            )),
            Some(Some(v)) => Ok(*v),
        })
        .collect()
}

fn pin_spec(pin: &PinSection, p: &str, vertex_map: Option<&[Option<u32>]>) -> Result<PinSpec, Failure> {
    let given = [pin.vertices.is_some(), pin.grid.is_some(), pin.corners.is_some(), pin.box_.is_some()];
    if given.iter().filter(|&&g| g).count() != 1 {
        return Err(field(p, "expected exactly one of `vertices`, `grid`, `corners` or `box` to select the pinned vertices"));
    }
    let selector = if let Some(v) = &pin.vertices {
        PinSelector::Vertices(match vertex_map {
            Some(map) => map_vertices(v, map, p)?,
            None => v.clone(),
        })
    } else if let Some(g) = &pin.grid {
        PinSelector::GridCoords(g.clone())
    } else if let Some(names) = &pin.corners {
        let corners = names
            .iter()
            .enumerate()
            .map(|(k, n)| Corner::parse(n).ok_or_else(|| field(format!("{p}.corners[{k}]"), format!("expected one of {}, got `{n}`", Corner::NAMES))))
            .collect::<Result<_, _>>()?;
        PinSelector::Corners(corners)
    } else {
        let b = pin.box_.as_ref().expect("exactly one selector is given");
        PinSelector::Box { min: Vec3::from(b.min), max: Vec3::from(b.max) }
    };
    let motion = match &pin.keyframes {
        None => {
            if pin.pivot.is_some() {
                return Err(field(format!("{p}.pivot"), "a pivot only applies to a pin with `keyframes`; add keyframes or remove it"));
            }
            PinMotion::Fixed
        }
        Some(keys) => PinMotion::Keyframes {
            keyframes: keys
                .iter()
                .map(|k| Keyframe { time: k.time, translation: v3(k.translation, Vec3::ZERO), rotation: rotation_degrees(k.rotation) })
                .collect(),
            pivot: pin.pivot.map(Vec3::from),
        },
    };
    Ok(PinSpec { selector, motion })
}
