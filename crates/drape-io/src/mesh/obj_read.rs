//! A small Wavefront OBJ reader: `v` and `f` statements, everything else
//! (texture coordinates, normals, groups, materials) is skipped. Polygons are
//! fan-triangulated; negative (relative) indices are supported.

use super::TriangleMesh;
use crate::error::{Location, MeshError};
use glam::Vec3;
use std::path::Path;

/// Reads an OBJ file. Errors name the file and line.
pub fn read_obj(path: &Path) -> Result<TriangleMesh, MeshError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| MeshError::Read { file: file.clone(), source })?;
    parse_obj(&file, &text)
}

/// Parses OBJ text; `file` is used in error messages only.
pub fn parse_obj(file: &str, text: &str) -> Result<TriangleMesh, MeshError> {
    parse(file, text, false).map(|(mesh, _)| mesh)
}

/// What [`parse_obj_for_check`] found besides the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ObjFindings {
    /// Vertices with a NaN or infinite coordinate (kept as they are).
    pub non_finite_vertices: usize,
    /// Faces that use a vertex twice (kept; their triangles are degenerate).
    pub repeated_vertex_faces: usize,
}

/// Parses OBJ text for inspection: non-finite coordinates and faces that
/// repeat a vertex are kept and counted instead of refused. Everything else
/// (syntax, index range, no faces) is an error as in [`parse_obj`].
pub fn parse_obj_for_check(file: &str, text: &str) -> Result<(TriangleMesh, ObjFindings), MeshError> {
    parse(file, text, true)
}

fn parse(file: &str, text: &str, lenient: bool) -> Result<(TriangleMesh, ObjFindings), MeshError> {
    let mut found = ObjFindings::default();
    let err = |line: usize, message: String| MeshError::Invalid {
        location: Location { file: file.to_string(), line, column: None },
        message,
    };
    let mut mesh = TriangleMesh::default();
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
                let coords: Vec<&str> = tokens.take(3).collect();
                if coords.len() < 3 {
                    return Err(err(line, format!("a vertex needs 3 coordinates, got {}", coords.len())));
                }
                let mut p = [0.0f32; 3];
                for (k, tok) in coords.iter().enumerate() {
                    let x: f32 = tok.parse().map_err(|_| err(line, format!("expected a number for vertex coordinate {}, got `{tok}`", k + 1)))?;
                    if !x.is_finite() && !lenient {
                        return Err(err(line, format!("vertex coordinate {} is not a finite number: `{tok}`", k + 1)));
                    }
                    p[k] = x;
                }
                if !Vec3::from(p).is_finite() {
                    found.non_finite_vertices += 1;
                }
                mesh.positions.push(Vec3::from(p));
            }
            Some("f") => {
                let count = mesh.positions.len() as i64;
                let mut refs = Vec::new();
                for tok in tokens {
                    let index_text = tok.split('/').next().unwrap_or("");
                    let i: i64 = index_text.parse().map_err(|_| err(line, format!("expected a vertex index, got `{tok}`")))?;
                    let resolved = match i {
                        0 => return Err(err(line, "vertex index 0 is not valid: OBJ indices start at 1 (or count back from -1)".into())),
                        i if i > 0 => i - 1,
                        i => {
                            if -i > count {
                                return Err(err(line, format!("relative vertex index {i} is out of range: only {count} vertices are defined before this line")));
                            }
                            count + i
                        }
                    };
                    refs.push(resolved);
                }
                if refs.len() < 3 {
                    return Err(err(line, format!("a face needs at least 3 vertices, got {}", refs.len())));
                }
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
    let count = mesh.positions.len() as i64;
    let mut last_face_line = 0;
    for (tri, line) in faces {
        for &i in &tri {
            if i >= count {
                return Err(err(line, format!("vertex index {} is out of range: the file has {count} vertices", i + 1)));
            }
        }
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) && !lenient {
            return Err(err(line, format!("the face uses vertex {} twice", if tri[0] == tri[1] || tri[0] == tri[2] { tri[0] + 1 } else { tri[1] + 1 })));
        }
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) && line != last_face_line {
            found.repeated_vertex_faces += 1;
            last_face_line = line;
        }
        mesh.triangles.push(tri.map(|i| i as u32));
    }
    Ok((mesh, found))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(text: &str) -> String {
        parse_obj("m.obj", text).unwrap_err().to_string()
    }

    #[test]
    fn polygons_are_fan_triangulated_and_extras_skipped() {
        let text = "# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\ng side\nf 1/1/1 2/1/1 3//1 4\n";
        let m = parse_obj("m.obj", text).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn negative_indices_count_back_from_the_last_vertex() {
        let m = parse_obj("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -4 -3 -1\n").unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 1, 3]]);
    }

    #[test]
    fn the_check_parse_keeps_and_counts_what_the_strict_one_refuses() {
        let text = "v 0 0 0\nv 1 nan 0\nv 0 1 0\nv 0 0 inf\nf 1 2 3\nf 1 1 3 4\n";
        let (m, found) = parse_obj_for_check("m.obj", text).unwrap();
        assert_eq!(found, ObjFindings { non_finite_vertices: 2, repeated_vertex_faces: 1 });
        assert_eq!(m.triangles.len(), 3);
        assert!(m.positions[1].y.is_nan());
        assert!(parse_obj_for_check("m.obj", "v 0 0 0\nf 1 2 3\n").is_err(), "out of range is still an error");
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(message("v 0 0 0\nv 1 0 0\n"), "m.obj:2: the file has no faces (`f` lines): a mesh needs at least one triangle");
        assert_eq!(message("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), "m.obj:4: vertex index 9 is out of range: the file has 3 vertices");
        assert!(message("v 0 0 0\nv 1 nan 0\n").starts_with("m.obj:2: vertex coordinate 2 is not a finite number"));
        assert!(message("v 0 0 inf\n").starts_with("m.obj:1: vertex coordinate 3 is not a finite number"));
        assert!(message("v 0 0 1e39\n").starts_with("m.obj:1: vertex coordinate 3 is not a finite number"));
        assert!(message("v 0 0 0\nf 0 1 1\n").starts_with("m.obj:2: vertex index 0 is not valid"));
        assert!(message("v 0 0 0\nf -2 1 1\n").starts_with("m.obj:2: relative vertex index -2 is out of range"));
        assert!(message("v 0 0 0\nv 1 0 0\nf 1 2\n").starts_with("m.obj:3: a face needs at least 3 vertices"));
        assert!(message("v 0 0\n").starts_with("m.obj:1: a vertex needs 3 coordinates"));
        assert!(message("v 0 0 x\n").starts_with("m.obj:1: expected a number"));
        assert!(message("v 0 0 0\nv 1 0 0\nf 1 2 2\n").starts_with("m.obj:3: the face uses vertex 2 twice"));
    }
}
