//! The repair of a cloth mesh read from OBJ. Meshes from modelling tools
//! often carry exact duplicate vertices (split at UV seams: the cloth would
//! tear along them), zero-area triangles, faces listed twice and stray
//! vertices, none of which a mass–spring cloth can use. They are repaired,
//! each kind reported in one warning line with the place of its first case:
//!
//! 1. vertices at exactly the same position are merged into the first of them;
//! 2. triangles that then use a vertex twice, have zero area, or repeat the
//!    three vertices of an earlier triangle are dropped;
//! 3. vertices that no remaining triangle uses are dropped.
//!
//! What cannot be repaired without guessing is refused with the line of the
//! face: nothing left after the repair, an edge of more than two triangles
//! (not a surface), or two distinct vertices of a face closer than 1e-9 m.

use super::TriangleMesh;
use super::obj_read::{Mode, ObjLines, parse_lines};
use crate::error::{Location, MeshError};
use glam::Vec3;

/// Two vertices of an edge closer than this are the same place [m]; the
/// core refuses springs shorter than this.
pub const MIN_EDGE_LENGTH: f32 = 1e-9;

/// A repaired cloth mesh and what the repair did.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothMesh {
    pub mesh: TriangleMesh,
    /// For each vertex of the file (0-based, file order), its vertex in
    /// `mesh`, or `None` when the repair dropped it.
    pub vertex_map: Vec<Option<u32>>,
    pub repairs: Repairs,
    /// One line per kind of repair made, each starting with `file:line:`.
    pub warnings: Vec<String>,
}

/// Counts of what the repair changed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Repairs {
    pub merged_vertices: usize,
    pub degenerate_triangles: usize,
    pub duplicate_triangles: usize,
    pub unused_vertices: usize,
}

/// Reads OBJ text as a cloth mesh and repairs it.
pub fn cloth_mesh(file: &str, text: &str) -> Result<ClothMesh, MeshError> {
    repair(file, parse_lines(file, text, Mode::Cloth)?)
}

/// Repairs a parsed OBJ for use as a cloth (see the module documentation).
pub fn repair(file: &str, obj: ObjLines) -> Result<ClothMesh, MeshError> {
    let err = |line: usize, message: String| MeshError::Invalid { location: Location { file: file.to_string(), line, column: None }, message };
    let p = &obj.mesh.positions;
    let rep = merge_exact_duplicates(p);
    let mut r = Repairs::default();
    let mut warnings = Vec::new();
    if let Some(first) = (0..p.len()).find(|&i| rep[i] as usize != i) {
        r.merged_vertices = (0..p.len()).filter(|&i| rep[i] as usize != i).count();
        let line = obj.vertex_lines[first];
        warnings.push(format!("{file}:{line}: merged {} vertices into an earlier vertex at exactly the same place (first: vertex {} = vertex {})", r.merged_vertices, first + 1, rep[first] + 1));
    }
    // Triangles in representatives; the kept ones with their lines.
    let mut kept: Vec<([u32; 3], usize)> = Vec::with_capacity(obj.mesh.triangles.len());
    let mut seen: Vec<([u32; 3], usize)> = Vec::with_capacity(obj.mesh.triangles.len());
    let (mut first_degenerate, mut first_duplicate) = (None, None);
    for (t, &line) in obj.mesh.triangles.iter().zip(&obj.triangle_lines) {
        let tri = t.map(|v| rep[v as usize]);
        let [a, b, c] = tri.map(|v| p[v as usize]);
        let area = 0.5 * (b - a).cross(c - a).length();
        // As the core lumps it: a third of the area must stay positive.
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] || !(area / 3.0 > 0.0) {
            r.degenerate_triangles += 1;
            first_degenerate.get_or_insert(line);
            continue;
        }
        let mut sorted = tri;
        sorted.sort_unstable();
        seen.push((sorted, kept.len()));
        kept.push((tri, line));
    }
    // Faces repeating an earlier face's vertices (in any order) are dropped.
    seen.sort_unstable();
    let mut drop = vec![false; kept.len()];
    for w in seen.windows(2) {
        if w[0].0 == w[1].0 {
            drop[w[1].1] = true;
        }
    }
    if let Some(k) = drop.iter().position(|&d| d) {
        r.duplicate_triangles = drop.iter().filter(|&&d| d).count();
        first_duplicate = Some(kept[k].1);
    }
    let kept: Vec<([u32; 3], usize)> = kept.into_iter().zip(drop).filter(|(_, d)| !d).map(|(k, _)| k).collect();
    if let Some(line) = first_degenerate {
        warnings.push(format!("{file}:{line}: dropped {} triangles of zero area or with a repeated vertex (the first from this face)", r.degenerate_triangles));
    }
    if let Some(line) = first_duplicate {
        warnings.push(format!("{file}:{line}: dropped {} triangles that repeat the vertices of an earlier triangle (the first from this face)", r.duplicate_triangles));
    }
    if kept.is_empty() {
        let line = obj.triangle_lines.first().copied().unwrap_or(1);
        return Err(err(line, format!("none of the {} triangles has an area: the mesh has no surface to simulate", obj.mesh.triangles.len())));
    }
    // Compact the used representatives, in file order.
    let mut new_index = vec![u32::MAX; p.len()];
    for (tri, _) in &kept {
        for &v in tri {
            new_index[v as usize] = 0;
        }
    }
    let (mut positions, mut file_vertex) = (Vec::new(), Vec::new());
    for (i, slot) in new_index.iter_mut().enumerate() {
        if *slot == 0 {
            *slot = positions.len() as u32;
            positions.push(p[i]);
            file_vertex.push(i);
        }
    }
    let unused: Vec<usize> = (0..p.len()).filter(|&i| rep[i] as usize == i && new_index[i] == u32::MAX).collect();
    if let Some(&first) = unused.first() {
        r.unused_vertices = unused.len();
        let line = obj.vertex_lines[first];
        warnings.push(format!("{file}:{line}: dropped {} vertices that no triangle with an area uses (the first: vertex {})", unused.len(), first + 1));
    }
    let vertex_map = rep.iter().map(|&v| Some(new_index[v as usize]).filter(|&n| n != u32::MAX)).collect();
    let triangles: Vec<[u32; 3]> = kept.iter().map(|(t, _)| t.map(|v| new_index[v as usize])).collect();
    let lines: Vec<usize> = kept.iter().map(|k| k.1).collect();
    check_surface(&positions, &triangles, &lines, &file_vertex).map_err(|(line, m)| err(line, m))?;
    Ok(ClothMesh { mesh: TriangleMesh { positions, triangles }, vertex_map, repairs: r, warnings })
}

/// For each vertex, the first vertex (lowest index) at exactly its position;
/// 0.0 and -0.0 are the same place.
fn merge_exact_duplicates(p: &[Vec3]) -> Vec<u32> {
    let key = |v: Vec3| v.to_array().map(|x| if x == 0.0 { 0 } else { x.to_bits() });
    let mut order: Vec<u32> = (0..p.len() as u32).collect();
    order.sort_unstable_by_key(|&i| (key(p[i as usize]), i));
    let mut rep: Vec<u32> = (0..p.len() as u32).collect();
    for w in order.windows(2) {
        if key(p[w[0] as usize]) == key(p[w[1] as usize]) {
            rep[w[1] as usize] = rep[w[0] as usize];
        }
    }
    rep
}

/// Every edge in at most two triangles, and no edge shorter than
/// [`MIN_EDGE_LENGTH`]; otherwise the line of the offending face and why.
/// `file_vertex` is the 0-based file index of each vertex, for messages.
fn check_surface(p: &[Vec3], triangles: &[[u32; 3]], lines: &[usize], file_vertex: &[usize]) -> Result<(), (usize, String)> {
    let mut edges: Vec<(u32, u32, u32)> = Vec::with_capacity(triangles.len() * 3);
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let length = (p[a as usize] - p[b as usize]).length();
            if !(length > MIN_EDGE_LENGTH) {
                let [fa, fb] = [a, b].map(|v| file_vertex[v as usize] + 1);
                return Err((lines[t], format!("vertices {fa} and {fb} of this face are {length:e} m apart: at most {MIN_EDGE_LENGTH:e} m is the same place; merge them")));
            }
            edges.push((a.min(b), a.max(b), t as u32));
        }
    }
    let p_at = |v: u32| p[v as usize];
    edges.sort_unstable();
    for w in edges.windows(3) {
        if (w[0].0, w[0].1) == (w[2].0, w[2].1) {
            let [l0, l1, l2] = [w[0].2, w[1].2, w[2].2].map(|t| lines[t as usize]);
            let [fa, fb] = [w[0].0, w[0].1].map(|v| file_vertex[v as usize] + 1);
            return Err((
                l2,
                format!("the edge between vertices {fa} and {fb} is shared by 3 or more triangles (faces on lines {l0}, {l1}, {l2}): a cloth must be a surface, at most two triangles per edge"),
            ));
        }
    }
    // The far corners of two triangles on an edge carry a bend spring, which
    // needs a length too (found by fuzzing: a fold flat onto itself).
    for w in edges.windows(2) {
        if (w[0].0, w[0].1) != (w[1].0, w[1].1) {
            continue;
        }
        let far = |t: u32| triangles[t as usize].into_iter().find(|&v| v != w[0].0 && v != w[0].1).unwrap_or(w[0].0);
        let (p, q) = (far(w[0].2), far(w[1].2));
        let length = (p_at(p) - p_at(q)).length();
        if p != q && !(length > MIN_EDGE_LENGTH) {
            let [fp, fq] = [p, q].map(|v| file_vertex[v as usize] + 1);
            let [l0, l1] = [w[0].2, w[1].2].map(|t| lines[t as usize]);
            return Err((
                l1,
                format!("this face and the one on line {l0} fold flat onto each other: their far corners, vertices {fp} and {fq}, are {length:e} m apart (at most {MIN_EDGE_LENGTH:e} m is the same place)"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
#[path = "repair_tests.rs"]
mod tests;
