//! `drape check FILE.obj`: vertices, triangles, non-finite values and
//! self-intersecting triangle pairs of a mesh.

use crate::Failure;
use anyhow::anyhow;
use drape::intersect::{count_self_intersections, skipped_triangles};
use drape_io::mesh::parse_obj_for_check;
use std::path::Path;

/// Prints the report; a mesh with non-finite values or intersecting
/// triangles fails the check (exit code 1).
pub fn check(path: &Path) -> Result<(), Failure> {
    let label = path.display().to_string();
    let text = drape_io::text::read_text(path).map_err(|e| Failure::Input(anyhow!("{label}: cannot read the mesh file: {e}")))?;
    let (mesh, found) = parse_obj_for_check(&label, &text).map_err(Failure::input)?;
    let pairs = count_self_intersections(&mesh.positions, &mesh.triangles);
    let skipped = skipped_triangles(&mesh.positions, &mesh.triangles);
    println!("{label}: {} vertices, {} triangles", mesh.positions.len(), mesh.triangles.len());
    println!("non-finite values: {} vertices with a NaN or infinite coordinate", found.non_finite_vertices);
    println!("faces that use a vertex twice: {}", found.repeated_vertex_faces);
    println!("triangles skipped by the intersection test (degenerate or not finite): {skipped}");
    println!("intersecting triangle pairs (sharing no vertex): {pairs}");
    if found.non_finite_vertices > 0 || pairs > 0 {
        return Err(Failure::Run(anyhow!(
            "{label}: check failed: {} non-finite vertices, {pairs} intersecting triangle pairs",
            found.non_finite_vertices
        )));
    }
    Ok(())
}
