use super::*;

fn repaired(text: &str) -> ClothMesh {
    cloth_mesh("m.obj", text).unwrap_or_else(|e| panic!("{e}"))
}

fn refused(text: &str) -> String {
    cloth_mesh("m.obj", text).unwrap_err().to_string()
}

/// Two triangles of a unit square.
const SQUARE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";

#[test]
fn a_clean_mesh_is_unchanged() {
    let c = repaired(SQUARE);
    assert_eq!(c.mesh, crate::mesh::parse_obj("m.obj", SQUARE).unwrap());
    assert_eq!(c.vertex_map, vec![Some(0), Some(1), Some(2), Some(3)]);
    assert_eq!((c.repairs, c.warnings.len()), (Repairs::default(), 0));
}

#[test]
fn a_seam_of_exact_duplicates_is_stitched() {
    // The square split along its diagonal: vertices 5 and 6 repeat 1 and 3 (and -0 is 0).
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -0 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 4 5 6\n";
    let c = repaired(text);
    assert_eq!(c.mesh.positions.len(), 4);
    assert_eq!(c.mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(c.vertex_map, vec![Some(0), Some(1), Some(2), Some(0), Some(2), Some(3)]);
    assert_eq!(c.repairs.merged_vertices, 2);
    assert_eq!(c.warnings, vec!["m.obj:4: merged 2 vertices into an earlier vertex at exactly the same place (first: vertex 4 = vertex 1)"]);
}

#[test]
fn degenerate_and_repeated_triangles_and_stray_vertices_are_dropped() {
    // Line 7: collinear (zero area); line 8: a vertex twice; line 9: face 5 again, turned round; v 9 9 9 unused.
    let text = format!("{SQUARE}f 1 2 2\nv 2 0 0\nf 1 2 5\nf 3 1 2\nv 9 9 9\n");
    let c = repaired(&text);
    assert_eq!(c.mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert_eq!(c.mesh.positions.len(), 4);
    assert_eq!(c.vertex_map, vec![Some(0), Some(1), Some(2), Some(3), None, None]);
    assert_eq!(c.repairs, Repairs { merged_vertices: 0, degenerate_triangles: 2, duplicate_triangles: 1, unused_vertices: 2 });
    assert_eq!(
        c.warnings,
        vec![
            "m.obj:7: dropped 2 triangles of zero area or with a repeated vertex (the first from this face)",
            "m.obj:10: dropped 1 triangles that repeat the vertices of an earlier triangle (the first from this face)",
            "m.obj:8: dropped 2 vertices that no triangle with an area uses (the first: vertex 5)",
        ]
    );
}

#[test]
fn a_repaired_mesh_builds_a_model() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 0\nv 1 1 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\nf 4 5 6\nf 1 1 2\n";
    let c = repaired(text);
    let model = drape::ModelBuilder::new().cloth(drape::ClothSpec::mesh(c.mesh.positions, c.mesh.triangles)).build();
    assert!(model.is_ok(), "{model:?}");
    // Without the repair the core refuses it.
    let raw = crate::mesh::parse_obj_for_check("m.obj", text).unwrap().0;
    assert!(drape::ModelBuilder::new().cloth(drape::ClothSpec::mesh(raw.positions, raw.triangles)).build().is_err());
}

#[test]
fn what_cannot_be_repaired_is_refused_at_its_face() {
    assert_eq!(refused("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n"), "m.obj:4: none of the 2 triangles has an area: the mesh has no surface to simulate");
    // Three triangles on the edge 1-2.
    let fan = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n";
    assert_eq!(
        refused(fan),
        "m.obj:8: the edge between vertices 1 and 2 is shared by 3 or more triangles (faces on lines 6, 7, 8): a cloth must be a surface, at most two triangles per edge"
    );
    // Two vertices 1e-10 m apart, not bit-identical.
    let close = "v 0 0 0\nv 1e-10 0 0\nv 0 1 0\nf 1 2 3\n";
    assert!(refused(close).starts_with("m.obj:4: vertices 1 and 2 of this face are 1e-10 m apart"), "{}", refused(close));
}

#[test]
fn merging_that_makes_an_edge_of_three_triangles_is_refused() {
    // Three separate triangles whose first edges lie on the same segment.
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 0\nv 1 0 0\nv 0 -1 0\nv 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\nf 5 4 6\nf 7 8 9\n";
    assert!(refused(text).starts_with("m.obj:12: the edge between vertices 1 and 2 is shared by 3 or more triangles"), "{}", refused(text));
}

/// Found by the `obj_parse` fuzz target (artifact
/// `minimized-from-993b609ffd3c1f68a21206a94f52ad7219c31f95`): after merging
/// vertices 4 = 2 and 5 = 3, the faces 1 2 3 and 2 3 6 share the edge 2-3 and
/// their far corners 6 and 1 are 7e-10 m apart, so the core refused the bend
/// spring between them ("lie at the same place") after the repair passed it.
#[test]
fn fuzz_obj_parse_fold_flat_onto_itself_is_refused_at_its_face() {
    let text = "v 0 -1 .0000000007\nv 0 1 0\nv 1 -1 0\nv 0 1 0\nv 1 -1 0\nf 4 5 6\nv 0 -1 0\nf 1 2 3";
    let e = refused(text);
    assert!(e.starts_with("m.obj:8: this face and the one on line 6 fold flat onto each other: their far corners, vertices 6 and 1, are 7e-10 m apart"), "{e}");
    // Apart by more than that, the same pair of faces is a valid (sharply folded) cloth.
    let ok = repaired(&text.replace(".0000000007", ".001"));
    assert!(drape::ModelBuilder::new().cloth(drape::ClothSpec::mesh(ok.mesh.positions, ok.mesh.triangles)).build().is_ok());
}
