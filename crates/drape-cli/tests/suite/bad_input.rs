//! Each bad input exits with code 2 (or 1 for a simulation that blows up),
//! prints one error line that names the file, line and field, and leaves no
//! output file behind.

use crate::support;
use support::*;

/// Runs `drape run SCENE --out out` in a folder holding `files`, and checks
/// the exit code, that stderr is a single line, and that `out` was not created.
fn fails(name: &str, files: &[(&str, &str)], scene: &str, code: i32) -> String {
    let dir = scratch(name);
    for (path, text) in files {
        std::fs::write(dir.join(path), text).unwrap();
    }
    let o = drape(&dir, &["run", scene, "--out", "out", "--frames", "3"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(code), "exit code; stderr: {err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(err.starts_with("error: "), "{err}");
    assert!(!dir.join("out").exists(), "no output left: {:?}", files_under(&dir));
    assert!(stdout(&o).is_empty());
    err
}

fn scene_fails(name: &str, scene_text: &str) -> String {
    fails(name, &[("scene.toml", scene_text)], "scene.toml", 2)
}

const GRID: &str = "[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 8, ny = 8 }\n";

#[test]
fn missing_scene_file() {
    let e = fails("missing", &[], "nope.toml", 2);
    assert!(e.contains("nope.toml: cannot read the scene file"), "{e}");
}

#[test]
fn unknown_builtin_scene_name() {
    let e = fails("unknown-builtin", &[], "hangin", 2);
    assert!(e.contains("unknown scene `hangin`") && e.contains("hanging, flag"), "{e}");
}

#[test]
fn toml_syntax_error() {
    let e = scene_fails("syntax", "[simulation\nfps = 30\n");
    assert!(e.contains("scene.toml:1:12:"), "{e}");
}

#[test]
fn unknown_field() {
    let e = scene_fails("unknown-field", &format!("{GRID}thickness = 2\n"));
    assert!(e.contains("scene.toml:3:1: cloth[0].thickness: unknown field `thickness`"), "{e}");
}

#[test]
fn negative_and_zero_mass() {
    let e = scene_fails("negative-mass", &format!("{GRID}mass = -1\n"));
    assert!(e.contains("scene.toml:3:8: cloth[0].mass: expected a positive number of kilograms, got -1"), "{e}");
    let e = scene_fails("zero-mass", &format!("{GRID}mass = 0.0\n"));
    assert!(e.contains("scene.toml:3:8: cloth[0].mass: expected a positive number of kilograms, got 0"), "{e}");
    let e = scene_fails("zero-density", &format!("{GRID}density = 0.0\n"));
    assert!(e.contains("scene.toml:3:11: cloth[0].density: expected a positive number of kilograms per square metre, got 0"), "{e}");
}

#[test]
fn zero_or_one_vertex_resolution() {
    let e = scene_fails("nx0", "[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 0, ny = 8 }\n");
    assert!(e.contains("scene.toml:2:42: cloth[0].grid.nx: expected at least 2 vertices, got 0"), "{e}");
    let e = scene_fails("ny1", "[[cloth]]\n[cloth.grid]\nwidth = 1.0\nheight = 1.0\nnx = 4\nny = 1\n");
    assert!(e.contains("scene.toml:6:6: cloth[0].grid.ny: expected at least 2 vertices, got 1"), "{e}");
}

#[test]
fn nan_or_infinite_number() {
    let e = scene_fails("nan", &format!("[forces]\nwind = [nan, 0, 0]\n{GRID}"));
    assert!(e.contains("scene.toml:2:9: forces.wind[0]: expected a finite number, got nan"), "{e}");
    let e = scene_fails("inf", &format!("{GRID}mass = inf\n"));
    assert!(e.contains("scene.toml:3:8: cloth[0].mass: expected a finite number, got inf"), "{e}");
}

#[test]
fn pin_index_out_of_range() {
    let e = scene_fails("pin-range", &format!("{GRID}[[cloth.pin]]\nvertices = [0, 64]\n"));
    assert!(e.contains("scene.toml:4:12: cloth[0].pin[0].vertices: vertex index 64 is out of range"), "{e}");
    let e = scene_fails("pin-grid-range", &format!("{GRID}[[cloth.pin]]\ngrid = [[8, 0]]\n"));
    assert!(e.contains("scene.toml:4:8: cloth[0].pin[0].grid: grid coordinate (8, 0) is out of range"), "{e}");
}

const MESH_SCENE: &str = "[[cloth]]\nmesh = \"m.obj\"\n";

#[test]
fn obj_without_triangles() {
    let e = fails("obj-empty", &[("scene.toml", MESH_SCENE), ("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")], "scene.toml", 2);
    assert!(e.contains("m.obj:3: the file has no faces"), "{e}");
    assert!(e.contains("cloth[0].mesh at scene.toml:2:8"), "{e}");
}

#[test]
fn obj_with_out_of_range_index() {
    let e = fails("obj-range", &[("scene.toml", MESH_SCENE), ("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")], "scene.toml", 2);
    assert!(e.contains("m.obj:4: vertex index 4 is out of range: the file has 3 vertices"), "{e}");
}

#[test]
fn obj_with_non_finite_coordinate() {
    let e = fails("obj-nan", &[("scene.toml", MESH_SCENE), ("m.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n")], "scene.toml", 2);
    assert!(e.contains("m.obj:2: vertex coordinate 2 is not a finite number: `nan`"), "{e}");
}

#[test]
fn missing_mesh_file() {
    let e = fails("obj-missing", &[("scene.toml", MESH_SCENE)], "scene.toml", 2);
    assert!(e.contains("scene.toml:2:8: cloth[0].mesh: cannot read the mesh file `m.obj`"), "{e}");
}

#[test]
fn output_folder_that_cannot_be_written() {
    let dir = scratch("unwritable");
    std::fs::write(dir.join("somefile"), "x").unwrap();
    let o = drape(&dir, &["run", "hanging", "--out", "somefile/sub", "--frames", "2"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.contains("somefile/sub: cannot create the output folder"), "{e}");
    assert_eq!(files_under(&dir), vec!["somefile"]);
    // The same through the scene's [output] dir.
    let text = edited_hanging(|t| t.replace("dir = \"out/hanging\"", "dir = \"somefile/sub\""));
    std::fs::write(dir.join("scene.toml"), text).unwrap();
    let o = drape(&dir, &["run", "scene.toml", "--frames", "2"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("somefile/sub: cannot create the output folder"));
    assert_eq!(files_under(&dir), vec!["scene.toml", "somefile"]);
}

#[test]
fn a_scene_that_blows_up_leaves_no_frames() {
    // One pinned corner is yanked 50 m away at t = 0.3 s: the guard stops the
    // run when springs pass 10x their rest length, after frames 0..9 were written.
    let text = edited_hanging(|t| {
        t.replace(
            "corners = [\"i0j0\", \"iNj0\"]",
            "corners = [\"i0j0\"]\nkeyframes = [{ time = 0.3 }, { time = 0.31, translation = [50.0, 0.0, 0.0] }]\n[[cloth.pin]]\ncorners = [\"iNj0\"]",
        )
    });
    let dir = scratch("blowup");
    std::fs::write(dir.join("scene.toml"), text).unwrap();
    let o = drape(&dir, &["run", "scene.toml", "--out", "out", "--frames", "60"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    let last = e.lines().last().unwrap();
    assert!(last.starts_with("error: simulation blew up at step "), "{e}");
    assert!(last.contains("hint: use a smaller time step"), "{e}");
    // Progress lines show frames were simulated (and written) before the failure.
    assert!(e.contains("frame 9/60"), "{e}");
    assert!(!dir.join("out").exists(), "{:?}", files_under(&dir));
}

#[test]
fn bad_arguments_exit_2() {
    let dir = scratch("bad-args");
    for args in [&["run", "hanging", "--frames", "0"][..], &["run", "hanging", "--format", "gif"], &["run", "hanging", "--threads", "0"], &["frobnicate"]] {
        let o = drape(&dir, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
    assert!(files_under(&dir).is_empty());
}

const SPHERE: &str = "[[collider]]\nshape = \"sphere\"\nradius = 0.3\n";

#[test]
fn collider_with_an_open_mesh() {
    let cup = "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\nf 1 2 3 4\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
    let scene = format!("{GRID}[[collider]]\nshape = \"mesh\"\nmesh = \"cup.obj\"\n");
    let e = fails("collider-open", &[("scene.toml", &scene), ("cup.obj", cup)], "scene.toml", 2);
    assert!(e.contains("scene.toml:5:8: collider[0].mesh: ") && e.contains("cup.obj: the mesh is open"), "{e}");
}

#[test]
fn collider_mesh_with_an_index_out_of_range() {
    let tetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 9\n";
    let scene = format!("{GRID}[[collider]]\nshape = \"mesh\"\nmesh = \"t.obj\"\n");
    let e = fails("collider-index", &[("scene.toml", &scene), ("t.obj", tetra)], "scene.toml", 2);
    assert!(e.contains("t.obj:8: vertex index 9 is out of range: the file has 4 vertices (the mesh of collider[0].mesh at scene.toml:5:8)"), "{e}");
}

#[test]
fn collider_file_that_does_not_exist() {
    let e = scene_fails("collider-missing", &format!("{GRID}[[collider]]\nshape = \"mesh\"\nmesh = \"nowhere/torus.obj\"\n"));
    assert!(e.contains("scene.toml:5:8: collider[0].mesh: cannot read the mesh file `nowhere/torus.obj`"), "{e}");
}

#[test]
fn collider_with_a_negative_radius_or_size() {
    let e = scene_fails("collider-radius", &format!("{GRID}[[collider]]\nshape = \"sphere\"\nradius = -0.3\n"));
    assert!(e.contains("scene.toml:5:10: collider[0].radius: expected a positive radius in metres, got -0.3"), "{e}");
    let e = scene_fails("collider-size", &format!("{GRID}[[collider]]\nshape = \"box\"\nhalf_extents = [0.5, -0.1, 0.5]\n"));
    assert!(e.contains("scene.toml:5:16: collider[0].half_extents: expected three positive half extents in metres"), "{e}");
}

#[test]
fn collider_with_negative_friction() {
    let e = scene_fails("collider-mu", &format!("{GRID}{SPHERE}response = \"friction\"\nmu = -0.2\n"));
    assert!(e.contains("scene.toml:7:6: collider[0].mu: expected a non-negative friction coefficient, got -0.2"), "{e}");
}

#[test]
fn self_collision_with_a_negative_radius() {
    let e = scene_fails("marble-radius", &format!("{GRID}[self_collision]\nradius = -0.01\n"));
    assert!(e.contains("scene.toml:4:10: self_collision.radius: expected a positive radius in metres, got -0.01"), "{e}");
}

#[test]
fn self_collision_with_restitution_outside_0_1() {
    for (value, col) in [("1.5", 15), ("-0.1", 15)] {
        let e = scene_fails("marble-restitution", &format!("{GRID}[self_collision]\nvelocity = \"bounce\"\nrestitution = {value}\n"));
        assert!(e.contains(&format!("scene.toml:5:{col}: self_collision.restitution: expected a coefficient in [0, 1], got {value}")), "{e}");
    }
}

#[test]
fn self_collision_with_an_unknown_response_name() {
    let e = scene_fails("marble-response", &format!("{GRID}[self_collision]\nresponse = \"bounce-back\"\n"));
    assert!(e.contains("scene.toml:4:12: self_collision.response: expected one of back-up, separate, got \"bounce-back\""), "{e}");
    let e = scene_fails("collider-response", &format!("{GRID}{SPHERE}response = \"glue\"\n"));
    assert!(e.contains("scene.toml:6:12: collider[0].response: unknown variant `glue`, expected one of `stick`, `slide`, `friction`"), "{e}");
}
