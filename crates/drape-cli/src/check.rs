//! `drape check FILE.obj`: vertices, triangles, non-finite values and
//! self-intersecting triangle pairs of a mesh. `drape check SCENE` (a scene
//! file or a built-in name): the same for the scene's cloth as it starts,
//! and its edges that pass into a collider and vertices inside one (inside
//! the solid, not within its thickness). A scene with guaranteed contact
//! whose start crosses is refused as it loads, as `drape run` refuses it,
//! with the first crossing named.

use crate::Failure;
use anyhow::anyhow;
use drape::intersect::{count_collider_crossings, count_self_intersections, skipped_triangles};
use drape::State;
use drape_io::mesh::parse_obj_for_check;
use std::path::Path;

/// Prints the report; non-finite values, intersecting triangles, or cloth
/// in a collider fail the check (exit code 1).
pub fn check(arg: &str) -> Result<(), Failure> {
    let is_mesh = Path::new(arg).extension().is_some_and(|e| e.eq_ignore_ascii_case("obj"));
    if is_mesh { check_mesh(Path::new(arg)) } else { check_scene(arg) }
}

fn check_mesh(path: &Path) -> Result<(), Failure> {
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

fn check_scene(arg: &str) -> Result<(), Failure> {
    let scene = drape_io::builtin::plan_scene_arg(arg).and_then(|p| p.build()).map_err(Failure::input)?;
    let model = &scene.model;
    let state = State::new(model);
    let x = &state.positions;
    let pairs = count_self_intersections(x, model.triangles());
    let skipped = skipped_triangles(x, model.triangles());
    let crossings = count_collider_crossings(model, x, state.time);
    let inside = x.iter().filter(|p| model.colliders().iter().any(|c| c.project(**p, state.time).inside)).count();
    println!(
        "{}: {} cloths, {} vertices, {} triangles, {} colliders",
        scene.name,
        model.cloths().len(),
        model.vertex_count(),
        model.triangles().len(),
        model.colliders().len()
    );
    println!("triangles skipped by the intersection test (degenerate or not finite): {skipped}");
    println!("intersecting triangle pairs (sharing no vertex): {pairs}");
    println!("cloth edges passing into a collider: {crossings}");
    println!("cloth vertices inside a collider: {inside}");
    if pairs > 0 || crossings > 0 || inside > 0 {
        return Err(Failure::Run(anyhow!(
            "{}: check failed at the start: {pairs} intersecting triangle pairs, {crossings} edges and {inside} vertices in a collider",
            scene.name
        )));
    }
    Ok(())
}
