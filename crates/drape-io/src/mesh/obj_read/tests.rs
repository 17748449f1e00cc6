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
fn lines_of_vertices_and_triangles_are_kept() {
    let text = "# quad\nv 0 0 0\nv 1 0 0\n\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 3 4\n";
    let o = parse_lines("m.obj", text, Mode::Strict).unwrap();
    assert_eq!(o.vertex_lines, vec![2, 3, 5, 6]);
    assert_eq!(o.triangle_lines, vec![7, 7, 8]);
}

#[test]
fn negative_indices_count_back_from_the_last_vertex() {
    let m = parse_obj("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -4 -3 -1\n").unwrap();
    assert_eq!(m.triangles, vec![[0, 1, 2], [0, 1, 3]]);
}

#[test]
fn the_check_parse_keeps_and_counts_what_the_strict_one_refuses() {
    let text = "v 0 0 0\nv 1 nan 0\nv 0 1 0\nv 0 0 inf\nv 1e30 0 0\nf 1 2 3\nf 1 1 3 4\nf 1 2 5\n";
    let (m, found) = parse_obj_for_check("m.obj", text).unwrap();
    assert_eq!(found, ObjFindings { non_finite_vertices: 2, repeated_vertex_faces: 1 });
    assert_eq!(m.triangles.len(), 4);
    assert!(m.positions[1].y.is_nan());
    assert_eq!(m.positions[4].x, 1e30);
    assert!(parse_obj_for_check("m.obj", "v 0 0 0\nf 1 2 3\n").is_err(), "out of range is still an error");
}

#[test]
fn the_cloth_parse_keeps_repeated_vertex_faces_only() {
    let o = parse_lines("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\nf 1 2 3\n", Mode::Cloth).unwrap();
    assert_eq!(o.mesh.triangles, vec![[0, 1, 1], [0, 1, 2]]);
    assert_eq!(o.found.repeated_vertex_faces, 1);
    assert!(parse_lines("m.obj", "v 0 0 nan\nf 1 1 1\n", Mode::Cloth).is_err());
    assert!(parse_lines("m.obj", "v 0 0 2e5\nf 1 1 1\n", Mode::Cloth).is_err());
}

#[test]
fn errors_name_the_line() {
    assert_eq!(message("v 0 0 0\nv 1 0 0\n"), "m.obj:2: the file has no faces (`f` lines): a mesh needs at least one triangle");
    assert_eq!(message(""), "m.obj:1: the file has no faces (`f` lines): a mesh needs at least one triangle");
    assert_eq!(message("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), "m.obj:4: vertex index 9 is out of range: the file has 3 vertices");
    assert!(message("v 0 0 0\nv 1 nan 0\n").starts_with("m.obj:2: vertex coordinate 2 is not a finite number"));
    assert!(message("v 0 0 inf\n").starts_with("m.obj:1: vertex coordinate 3 is not a finite number"));
    assert!(message("v 0 0 1e39\n").starts_with("m.obj:1: vertex coordinate 3 is not a finite number"));
    assert_eq!(
        message("v 0 -1e30 0\n"),
        "m.obj:1: vertex coordinate 2 is -1e30: expected at most 1e5 m in magnitude (drape works in metres; scale the mesh)"
    );
    assert!(message("v 0 0 0\nf 0 1 1\n").starts_with("m.obj:2: vertex index 0 is not valid"));
    assert!(message("v 0 0 0\nf -2 1 1\n").starts_with("m.obj:2: relative vertex index -2 is out of range"));
    assert!(message("v 0 0 0\nv 1 0 0\nf 1 2\n").starts_with("m.obj:3: a face needs at least 3 vertices"));
    assert!(message("v 0 0\n").starts_with("m.obj:1: a vertex needs 3 coordinates"));
    assert!(message("v 0 0 x\n").starts_with("m.obj:1: expected a number"));
    assert!(message("v 0 0 0\nv 1 0 0\nf 1 2 2\n").starts_with("m.obj:3: the face uses vertex 2 twice"));
}

/// Found by reading the code while writing the fuzz targets: negating the
/// most negative `i64` overflowed (a panic in debug builds).
#[test]
fn most_negative_relative_index_is_an_error_not_an_overflow() {
    let e = message("v 0 0 0\nf -9223372036854775808 1 1\n");
    assert!(e.starts_with("m.obj:2: relative vertex index -9223372036854775808 is out of range"), "{e}");
}
