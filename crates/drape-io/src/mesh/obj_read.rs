//! A small Wavefront OBJ reader: `v` and `f` statements, everything else
//! (texture coordinates, normals, groups, materials) is skipped. Polygons are
//! fan-triangulated; negative (relative) indices are supported.

use super::TriangleMesh;
use crate::error::{Location, MeshError};
use glam::Vec3;
use std::path::Path;

/// The largest coordinate magnitude accepted in a mesh [m]: 100 km. drape
/// works in metres with `f32` positions; 1e5 m from the origin neighbouring
/// `f32` values are already 8 mm apart, too coarse for cloth, and squared
/// lengths of larger meshes approach `f32` overflow. A mesh modelled in other
/// units must be scaled to metres first.
pub const MAX_COORDINATE: f32 = 1.0e5;

/// Reads an OBJ file. Errors name the file and line.
pub fn read_obj(path: &Path) -> Result<TriangleMesh, MeshError> {
    let file = path.display().to_string();
    let text = crate::text::read_text(path).map_err(|error| MeshError::Read { file: file.clone(), error })?;
    parse_obj(&file, &text)
}

/// Parses OBJ text; `file` is used in error messages only. Refuses non-finite
/// or huge coordinates and faces that use a vertex twice.
pub fn parse_obj(file: &str, text: &str) -> Result<TriangleMesh, MeshError> {
    parse_lines(file, text, Mode::Strict).map(|o| o.mesh)
}

/// What [`parse_obj_for_check`] found besides the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ObjFindings {
    /// Vertices with a NaN or infinite coordinate (kept as they are).
    pub non_finite_vertices: usize,
    /// Faces that use a vertex twice (kept; their triangles are degenerate).
    pub repeated_vertex_faces: usize,
}

/// Parses OBJ text for inspection: non-finite or huge coordinates and faces
/// that repeat a vertex are kept and counted instead of refused. Everything
/// else (syntax, index range, no faces) is an error as in [`parse_obj`].
pub fn parse_obj_for_check(file: &str, text: &str) -> Result<(TriangleMesh, ObjFindings), MeshError> {
    parse_lines(file, text, Mode::Check).map(|o| (o.mesh, o.found))
}

/// An OBJ file as read, with the line of every vertex and triangle.
#[derive(Debug, Clone, Default)]
pub struct ObjLines {
    pub mesh: TriangleMesh,
    /// 1-based line of each vertex's `v` statement.
    pub vertex_lines: Vec<usize>,
    /// 1-based line of the `f` statement each triangle comes from.
    pub triangle_lines: Vec<usize>,
    pub found: ObjFindings,
}

/// How forgiving [`parse_lines`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Everything a simulation cannot use is an error.
    Strict,
    /// Keeps non-finite and huge coordinates and repeated-vertex faces, counted.
    Check,
    /// As strict, but keeps faces that repeat a vertex (the cloth repair drops them).
    Cloth,
}

/// Parses OBJ text, keeping the source line of every vertex and triangle.
pub fn parse_lines(file: &str, text: &str, mode: Mode) -> Result<ObjLines, MeshError> {
    let err = |line: usize, message: String| MeshError::Invalid { location: Location { file: file.to_string(), line, column: None }, message };
    let mut out = ObjLines::default();
    // Face indices as written, resolved to 0-based (may still be out of range),
    // with the line of their face, checked once every vertex is known.
    let mut faces: Vec<([i64; 3], usize)> = Vec::new();
    let mut last_line = 1;
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        last_line = line;
        let content = raw.split('#').next().unwrap_or("");
        let mut tokens = content.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let p = vertex(tokens, mode).map_err(|m| err(line, m))?;
                if !p.is_finite() {
                    out.found.non_finite_vertices += 1;
                }
                out.mesh.positions.push(p);
                out.vertex_lines.push(line);
            }
            Some("f") => {
                let refs = face(tokens, out.mesh.positions.len() as i64).map_err(|m| err(line, m))?;
                for k in 1..refs.len() - 1 {
                    faces.push(([refs[0], refs[k], refs[k + 1]], line));
                }
            }
            _ => {}
        }
    }
    if faces.is_empty() {
        return Err(err(last_line, "the file has no faces (`f` lines): a mesh needs at least one triangle".into()));
    }
    let count = out.mesh.positions.len() as i64;
    let mut last_face_line = 0;
    for (tri, line) in faces {
        if let Some(&i) = tri.iter().find(|&&i| i >= count) {
            return Err(err(line, format!("vertex index {} is out of range: the file has {count} vertices", i + 1)));
        }
        let repeated = tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
        if repeated && mode == Mode::Strict {
            return Err(err(line, format!("the face uses vertex {} twice", if tri[0] == tri[1] || tri[0] == tri[2] { tri[0] + 1 } else { tri[1] + 1 })));
        }
        if repeated && line != last_face_line {
            out.found.repeated_vertex_faces += 1;
            last_face_line = line;
        }
        out.mesh.triangles.push(tri.map(|i| i as u32));
        out.triangle_lines.push(line);
    }
    Ok(out)
}

/// The position of a `v` statement (its tokens after `v`).
fn vertex<'a>(tokens: impl Iterator<Item = &'a str>, mode: Mode) -> Result<Vec3, String> {
    let coords: Vec<&str> = tokens.take(3).collect();
    if coords.len() < 3 {
        return Err(format!("a vertex needs 3 coordinates, got {}", coords.len()));
    }
    let mut p = [0.0f32; 3];
    for (k, tok) in coords.iter().enumerate() {
        let x: f32 = tok.parse().map_err(|_| format!("expected a number for vertex coordinate {}, got `{tok}`", k + 1))?;
        if mode != Mode::Check {
            if !x.is_finite() {
                return Err(format!("vertex coordinate {} is not a finite number: `{tok}`", k + 1));
            }
            if x.abs() > MAX_COORDINATE {
                return Err(format!(
                    "vertex coordinate {} is {tok}: expected at most {MAX_COORDINATE:e} m in magnitude (drape works in metres; scale the mesh)",
                    k + 1
                ));
            }
        }
        p[k] = x;
    }
    Ok(Vec3::from(p))
}

/// The 0-based vertex indices of an `f` statement (its tokens after `f`);
/// `count` vertices are defined before it.
fn face<'a>(tokens: impl Iterator<Item = &'a str>, count: i64) -> Result<Vec<i64>, String> {
    let mut refs = Vec::new();
    for tok in tokens {
        let index_text = tok.split('/').next().unwrap_or("");
        let i: i64 = index_text.parse().map_err(|_| format!("expected a vertex index, got `{tok}`"))?;
        let resolved = match i {
            0 => return Err("vertex index 0 is not valid: OBJ indices start at 1 (or count back from -1)".into()),
            i if i > 0 => i - 1,
            i => {
                if i.checked_neg().is_none_or(|n| n > count) {
                    return Err(format!("relative vertex index {i} is out of range: only {count} vertices are defined before this line"));
                }
                count + i
            }
        };
        refs.push(resolved);
    }
    if refs.len() < 3 {
        return Err(format!("a face needs at least 3 vertices, got {}", refs.len()));
    }
    Ok(refs)
}

#[cfg(test)]
mod tests;
