//! What `drape run` reports for scenes with colliders and marbles, the
//! self-intersection option, `drape check`, and the torus mesh generator.

use crate::support;
use support::*;

#[test]
fn collider_scenes_report_contacts_per_frame_and_in_the_summary() {
    let dir = scratch("contacts");
    let o = drape(&dir, &["run", "drape-on-sphere", "--frames", "8", "--out", "o"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (err, out) = (stderr(&o), stdout(&o));
    let contacts: Vec<u32> = err
        .lines()
        .filter_map(|l| l.split("contacts ").nth(1))
        .map(|rest| rest.split_whitespace().next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(contacts.len(), 8, "{err}");
    assert_eq!(contacts[0], 0, "the cloth starts 10 cm above the ball");
    assert!(contacts[7] > 20, "it has landed by frame 8: {contacts:?}");
    assert!(err.contains("max penetration ") && err.contains("still inside 0"), "{err}");
    assert!(out.contains("contacts: at most ") && out.contains(", at most 0 vertices still inside after it"), "{out}");
}

#[test]
fn marble_scenes_report_overlaps() {
    let dir = scratch("marbles");
    let o = drape(&dir, &["run", "pinned-middle", "--frames", "3", "--out", "o"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o).matches("marble overlaps ").count(), 3, "{}", stderr(&o));
    assert!(stdout(&o).contains("marbles: at most "), "{}", stdout(&o));
}

#[test]
fn check_intersections_counts_crossings_per_frame() {
    let dir = scratch("intersections");
    let o = drape(&dir, &["run", "pinned-middle-no-self", "--frames", "24", "--out", "o", "--check-intersections"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let counts: Vec<usize> = stderr(&o)
        .lines()
        .filter_map(|l| l.split("self-intersections ").nth(1))
        .map(|n| n.trim().parse().unwrap())
        .collect();
    assert_eq!(counts.len(), 24);
    assert_eq!(counts[0], 0, "a flat cloth does not cross itself");
    assert!(counts.iter().any(|&c| c > 0), "without marbles it passes through itself within 0.8 s: {counts:?}");
    let out = stdout(&o);
    assert!(out.contains(&format!("self-intersecting triangle pairs: {} at the end", counts[23])), "{out}");
}

#[test]
fn check_reports_a_clean_mesh() {
    let o = drape(&scenes_dir().join("meshes"), &["check", "torus.obj"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("torus.obj: 1152 vertices, 2304 triangles"), "{out}");
    assert!(out.contains("non-finite values: 0 ") && out.contains("intersecting triangle pairs (sharing no vertex): 0"), "{out}");
}

#[test]
fn check_finds_crossing_triangles_and_non_finite_values() {
    let dir = scratch("check");
    // Two triangles that pierce each other, and a third far away.
    let crossing = "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0.5 0.5 -1\nv 0.5 0.5 1\nv 1.5 0.5 0\nv 9 9 9\nv 10 9 9\nv 9 10 9\nf 1 2 3\nf 4 5 6\nf 7 8 9\n";
    std::fs::write(dir.join("x.obj"), crossing).unwrap();
    let o = drape(&dir, &["check", "x.obj"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("x.obj: 9 vertices, 3 triangles"));
    assert!(stdout(&o).contains("intersecting triangle pairs (sharing no vertex): 1"), "{}", stdout(&o));
    assert!(stderr(&o).contains("check failed"), "{}", stderr(&o));
    std::fs::write(dir.join("nan.obj"), "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 1 1 0\nf 1 2 4\nf 1 4 3\n").unwrap();
    let o = drape(&dir, &["check", "nan.obj"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("non-finite values: 1 vertices"), "{}", stdout(&o));
    assert!(stdout(&o).contains("triangles skipped by the intersection test (degenerate or not finite): 1"), "{}", stdout(&o));
    for (name, text, expect) in [("none.obj", None, "none.obj: cannot read the mesh file"), ("empty.obj", Some("v 0 0 0\n"), "empty.obj:1: the file has no faces")] {
        if let Some(t) = text {
            std::fs::write(dir.join(name), t).unwrap();
        }
        let o = drape(&dir, &["check", name]);
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains(expect), "{}", stderr(&o));
    }
}

/// A scene is checked as it starts: a clean one passes; a sphere moved up
/// through the sheet shows edges and vertices in it, and fails.
#[test]
fn check_counts_a_scenes_cloth_in_its_colliders() {
    let o = drape(&scenes_dir(), &["check", "drape-on-sphere"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("drape-on-sphere: 1 cloths, 1024 vertices, 1922 triangles, 1 colliders"), "{out}");
    assert!(out.contains("cloth edges passing into a collider: 0") && out.contains("cloth vertices inside a collider: 0"), "{out}");
    let dir = scratch("check-scene");
    let text = std::fs::read_to_string(scenes_dir().join("drape-on-sphere.toml")).unwrap();
    let through = text.replace("translation = [0.0, 0.0, 0.0]", "translation = [0.0, 0.3, 0.0]");
    assert_ne!(through, text);
    std::fs::write(dir.join("through.toml"), through).unwrap();
    let o = drape(&dir, &["check", "through.toml"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let count = |label: &str| -> usize { stdout(&o).lines().find_map(|l| l.strip_prefix(label)).unwrap_or_else(|| panic!("{}", stdout(&o))).trim().parse().unwrap() };
    // The sheet at y = 0.4 cuts the ball (centre 0.3, radius 0.3) in a disc of radius 0.28 m.
    assert!(count("cloth vertices inside a collider:") > 150, "{}", stdout(&o));
    assert!(count("cloth edges passing into a collider:") > 500, "{}", stdout(&o));
    assert!(stderr(&o).contains("through: check failed at the start"), "{}", stderr(&o));
    let o = drape(&dir, &["check", "no-such-scene"]);
    assert_eq!(o.status.code(), Some(2));
}

/// A held vertex in a moving ball's way cannot be saved: the run goes on,
/// and the summary names the first such condition as a user reads the
/// scene (the vertex as its cloth numbers it, the cloth and the ball by name).
#[test]
fn a_held_vertex_driven_into_a_moving_collider_is_named_in_the_summary() {
    let dir = scratch("unsaved");
    let scene = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/scenes/held_vertex_in_a_rising_ball.toml");
    let o = drape(&dir, &["run", scene.to_str().unwrap(), "--out", "out"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let line = out.lines().find(|l| l.starts_with("guaranteed contact:")).unwrap_or_else(|| panic!("{out}"));
    assert!(!line.contains("; 0 conditions"), "{line}");
    let first = line.split("(the first: ").nth(1).unwrap_or_else(|| panic!("{line}"));
    let v: u32 = first.strip_prefix("vertex ").and_then(|r| r.split(' ').next()).and_then(|n| n.parse().ok()).unwrap_or_else(|| panic!("{line}"));
    let (i, j) = (v % 21, v / 21);
    assert!(i.abs_diff(10) <= 1 && j.abs_diff(10) <= 1, "the held middle (10, 10) or next to it: {line}");
    assert!(first.contains(" of cloth \"sheet\" and collider \"ball\" by t = "), "{line}");
}

#[test]
fn the_committed_torus_mesh_is_what_its_generator_writes() {
    let dir = scratch("torus");
    let committed = std::fs::read_to_string(scenes_dir().join("meshes/torus.obj")).unwrap();
    let command = committed.lines().find_map(|l| l.strip_prefix("# generated by: drape ")).expect("the file names its command");
    let args: Vec<&str> = command.split_whitespace().collect();
    let o = drape(&dir, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(dir.join("torus.obj")).unwrap(), committed);
}

#[test]
fn init_writes_a_mesh_scene_with_its_mesh_and_it_runs() {
    let dir = scratch("init-mesh");
    let o = drape(&dir, &["init", "mesh-drape", "mine.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(files_under(&dir), vec!["meshes", "meshes/torus.obj", "mine.toml"]);
    let o = drape(&dir, &["run", "mine.toml", "--frames", "1", "--out", "o", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn check_intersections_counts_cloth_edges_inside_colliders() {
    let dir = scratch("collider-crossings");
    let o = drape(&dir, &["run", "drape-on-sphere", "--frames", "6", "--out", "o", "--check-intersections"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let counts: Vec<usize> = stderr(&o).lines().filter_map(|l| l.split("edges inside colliders ").nth(1)).map(|n| n.trim().parse().unwrap()).collect();
    assert_eq!(counts, vec![0; 6], "{}", stderr(&o));
    assert!(stdout(&o).contains("cloth edges inside colliders (deeper than 1 % of their length): 0 at the end"), "{}", stdout(&o));
}
