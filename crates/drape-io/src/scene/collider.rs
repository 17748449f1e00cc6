//! `[[collider]]` sections to the core's [`Collider`]s.

use super::SceneFiles;
use super::convert::{Failure, field, rotation_degrees, v3};
use super::schema::{ColliderSection, PoseSection, ResponseName, ShapeName};
use crate::mesh::cloth_mesh;
use drape::collide::{Collider, ColliderMotion, MeshShape, Pose, PoseKeyframe, Response, Shape};
use glam::Vec3;
use std::sync::Arc;

/// The collider of section `c` (the i-th); what the repair of its mesh
/// changed goes to `warnings`, one line each.
pub fn collider(c: &ColliderSection, i: usize, files: &dyn SceneFiles, warnings: &mut Vec<String>) -> Result<Collider, Failure> {
    let p = format!("collider[{i}]");
    let lengths: [(&str, Vec<f32>); 5] = [
        ("radius", c.radius.into_iter().collect()),
        ("half_height", c.half_height.into_iter().collect()),
        ("half_extents", c.half_extents.map(Vec::from).unwrap_or_default()),
        ("thickness", c.thickness.into_iter().collect()),
        ("pose.translation", c.pose.as_ref().and_then(|s| s.translation).map(Vec::from).unwrap_or_default()),
    ];
    for (key, values) in &lengths {
        super::cloth::within_range(format!("{p}.{key}"), values)?;
    }
    let shape = shape(c, &p, files, warnings)?;
    let motion = motion(c, &p)?;
    let response = match (c.response.unwrap_or_default(), c.mu) {
        (ResponseName::Friction, None) => return Err(field(&p, "`response = \"friction\"` needs the friction coefficient `mu`")),
        // The core checks μ (and names `collider[i].mu`).
        (ResponseName::Friction, Some(mu)) => Response::Friction(mu),
        (ResponseName::Stick, None) => Response::Stick,
        (ResponseName::Slide, None) => Response::Slide,
        (r, Some(_)) => {
            let name = if r == ResponseName::Stick { Response::Stick } else { Response::Slide }.name();
            return Err(field(format!("{p}.mu"), format!("`mu` only applies to `response = \"friction\"`, not `{name}`")));
        }
    };
    let name = c.name.clone().unwrap_or_else(|| format!("{}{i}", shape.kind_name()));
    // Range errors of the core name `collider[i].radius` and the like: the keys of this section.
    Collider::new(name, shape, motion, response, c.thickness.unwrap_or(0.0), &p).map_err(|e| field(e.field(), super::model_error_message(&e)))
}

fn shape(c: &ColliderSection, p: &str, files: &dyn SceneFiles, warnings: &mut Vec<String>) -> Result<Shape, Failure> {
    let kind = c.shape;
    let given = [("radius", c.radius.is_some()), ("half_height", c.half_height.is_some()), ("half_extents", c.half_extents.is_some()), ("mesh", c.mesh.is_some())];
    let needs: &[&str] = match kind {
        ShapeName::Sphere => &["radius"],
        ShapeName::Plane => &[],
        ShapeName::Box => &["half_extents"],
        ShapeName::Cylinder | ShapeName::Capsule => &["radius", "half_height"],
        ShapeName::Mesh => &["mesh"],
    };
    for (key, present) in given {
        if present && !needs.contains(&key) {
            return Err(field(format!("{p}.{key}"), format!("`{key}` does not apply to a {}", kind.name())));
        }
        if !present && needs.contains(&key) {
            return Err(field(p, format!("a {} collider needs `{key}` ({})", kind.name(), needs.join(", "))));
        }
    }
    let (r, h) = (c.radius.unwrap_or(0.0), c.half_height.unwrap_or(0.0));
    Ok(match kind {
        ShapeName::Sphere => Shape::Sphere { radius: r },
        ShapeName::Plane => Shape::Plane,
        ShapeName::Box => Shape::Box { half_extents: v3(c.half_extents, Vec3::ZERO) },
        ShapeName::Cylinder => Shape::Cylinder { radius: r, half_height: h },
        ShapeName::Capsule => Shape::Capsule { radius: r, half_height: h },
        ShapeName::Mesh => {
            let path = c.mesh.as_deref().unwrap_or_default();
            let key = format!("{p}.mesh");
            let (label, text) = files.read(path).map_err(|e| field(&key, format!("cannot read the mesh file `{path}`: {e}")))?;
            // The cloth meshes' repair: exact duplicates (split at UV seams or
            // hard edges, which would leave the surface open) merged,
            // zero-area and repeated triangles dropped, stray vertices too.
            let repaired = cloth_mesh(&label, &text).map_err(|error| Failure::Mesh { path: key.clone(), error })?;
            warnings.extend(repaired.warnings.iter().map(|w| format!("{w} (the mesh of {key})")));
            let mesh = repaired.mesh;
            let shape = MeshShape::new(mesh.positions, mesh.triangles, &key)
                .map_err(|e| field(&key, format!("{label}: {}", super::model_error_message(&e))))?;
            Shape::Mesh(Arc::new(shape))
        }
    })
}

fn pose(s: Option<&PoseSection>) -> Pose {
    let s = s.map_or((None, None), |s| (s.translation, s.rotation));
    Pose::new(v3(s.0, Vec3::ZERO), rotation_degrees(s.1))
}

fn motion(c: &ColliderSection, p: &str) -> Result<ColliderMotion, Failure> {
    let start = pose(c.pose.as_ref());
    let Some(keys) = &c.keyframes else {
        return Ok(if c.velocity.is_some() || c.angular_velocity.is_some() {
            let degrees = v3(c.angular_velocity, Vec3::ZERO);
            ColliderMotion::Velocity { start, linear: v3(c.velocity, Vec3::ZERO), angular: degrees * super::convert::DEGREE }
        } else {
            ColliderMotion::Static(start)
        });
    };
    for key in ["pose", "velocity", "angular_velocity"] {
        let given = match key {
            "pose" => c.pose.is_some(),
            "velocity" => c.velocity.is_some(),
            _ => c.angular_velocity.is_some(),
        };
        if given {
            return Err(field(format!("{p}.{key}"), format!("`{key}` cannot be combined with `keyframes`, which give the pose at every time")));
        }
    }
    Ok(ColliderMotion::Keyframes(
        keys.iter()
            .map(|k| PoseKeyframe { time: k.time, pose: Pose::new(v3(k.translation, Vec3::ZERO), rotation_degrees(k.rotation)) })
            .collect(),
    ))
}
