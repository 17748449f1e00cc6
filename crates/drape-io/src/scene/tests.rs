//! Scene loading: defaults, conversions, and the place and wording of errors.

use super::*;
use drape::{PinMotion, Stiffness};
use glam::{Quat, Vec3};

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
/// The quad split along its diagonal into two triangles with their own
/// vertices (5 = 1, 6 = 3), plus a stray vertex 7 and a zero-area face.
const SEAM: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 0\nv 1 1 0\nv 0 1 0\nv 7 7 7\nf 1 2 3\nf 4 5 6\nf 1 2 2\n";
const FILES: EmbeddedFiles = EmbeddedFiles {
    files: &[("quad.obj", QUAD), ("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"), ("empty.obj", "v 0 0 0\n"), ("seam.obj", SEAM)],
};

fn load(text: &str) -> Result<Scene, SceneError> {
    parse_scene("s", "s.toml", text, &FILES)
}

fn error(text: &str) -> String {
    load(text).unwrap_err().to_string()
}

const GRID: &str = "[[cloth]]\ngrid = { width = 2.0, height = 1.0, nx = 5, ny = 3 }\n";

#[test]
fn defaults_come_from_the_core_and_the_grid_is_centred() {
    let s = load(GRID).unwrap();
    assert_eq!(s.timing, Timing { fps: 30.0, substeps: 80, frames: 90 });
    assert_eq!(s.solver, drape::SolverSettings::default());
    assert_eq!(*s.model.forces(), drape::ForceParams::default());
    assert_eq!(s.format, Format::Obj);
    let sum: Vec3 = s.model.rest_positions().iter().sum();
    assert!((sum / 15.0).length() < 1e-6, "centred on the origin");
    // Default density 0.2 kg/m² over 2 m².
    assert!((s.model.total_mass() - 0.4).abs() < 1e-5);
}

#[test]
fn every_section_is_read() {
    let text = r#"
description = "all of it"
[simulation]
integrator = "rk4"
fps = 24
substeps = 10
frames = 7
max_stretch = 3
collision_passes = 2
[forces]
gravity = [0, 0, -9.8]
drag = 0.5
wind = [1, 2, 3]
aero = 1.1
air_density = 1.0
[[cloth]]
name = "sheet"
mesh = "quad.obj"
mass = 2.0
stiffness = { model = "per-spring", structural = 100 }
damping = { bend = 0.3 }
velocity = [0, 1, 0]
[[cloth.pin]]
vertices = [0]
keyframes = [{ time = 0 }, { time = 1, translation = [0, 1, 0], rotation = [0, 90, 0] }]
pivot = [0, 0, 0]
[output]
format = "glb"
dir = "somewhere"
"#;
    let s = load(text).unwrap();
    assert_eq!(s.description, "all of it");
    assert_eq!(s.solver.integrator, drape::Integrator::RK4);
    assert_eq!((s.solver.max_stretch, s.solver.collision_passes), (3.0, 2));
    assert_eq!(s.timing, Timing { fps: 24.0, substeps: 10, frames: 7 });
    assert_eq!(s.model.forces().gravity, Vec3::new(0.0, 0.0, -9.8));
    assert_eq!((s.model.forces().drag, s.model.forces().aero_coefficient, s.model.forces().air_density), (0.5, 1.1, 1.0));
    assert_eq!(s.model.cloths()[0].name, "sheet");
    assert!((s.model.total_mass() - 2.0).abs() < 1e-5);
    // Per-spring stiffness is used as given for every structural spring.
    let k: Vec<f32> = (0..s.model.springs().len()).filter(|&i| s.model.springs().kind[i] == drape::SpringKind::Structural).map(|i| s.model.springs().stiffness[i]).collect();
    assert!(k.iter().all(|&k| k == 100.0), "{k:?}");
    assert_eq!(s.model.initial_velocities()[1], Vec3::Y);
    let PinMotion::Keyframes { keyframes, pivot } = &s.model.pins()[0].motion else { panic!("keyframed") };
    assert_eq!(*pivot, Some(Vec3::ZERO));
    // 90 degrees about +Y, written as a rotation vector in degrees.
    assert!(keyframes[1].rotation.angle_between(Quat::from_rotation_y(std::f32::consts::FRAC_PI_2)) < 1e-5);
    assert_eq!(keyframes[0].rotation, Quat::IDENTITY);
    assert_eq!((s.format, s.output_dir.as_deref()), (Format::Glb, Some(std::path::Path::new("somewhere"))));
    let _ = Stiffness::PerSpring(0.0);
}

#[test]
fn core_errors_point_at_the_key_they_name() {
    let text = "[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 4, ny = 4 }\nmass = -1\n";
    assert_eq!(error(text), "s.toml:3:8: cloth[0].mass: expected a positive number of kilograms, got -1");
    let text = "[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 4, ny = 4 }\nmass = 0\n";
    assert_eq!(error(text), "s.toml:3:8: cloth[0].mass: expected a positive number of kilograms, got 0");
    let text = "[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 1, ny = 4 }\n";
    assert_eq!(error(text), "s.toml:2:42: cloth[0].grid.nx: expected at least 2 vertices, got 1");
    let text = "[forces]\ndrag = -2\n[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 4, ny = 4 }\n";
    assert_eq!(error(text), "s.toml:2:8: forces.drag: expected a non-negative rate in 1/s, got -2");
}

#[test]
fn pin_errors_name_the_pin() {
    let text = format!("{GRID}[[cloth.pin]]\ncorners = [\"i0j0\"]\n[[cloth.pin]]\nvertices = [3, 15]\n");
    let e = error(&text);
    assert!(e.starts_with("s.toml:6:12: cloth[0].pin[1].vertices: vertex index 15 is out of range"), "{e}");
    let text = format!("{GRID}[[cloth.pin]]\ncorners = [\"i0j0\", \"top\"]\n");
    assert_eq!(error(&text), "s.toml:4:20: cloth[0].pin[0].corners[1]: expected one of i0j0, iNj0, i0jN, iNjN, got `top`");
    let text = format!("{GRID}[[cloth.pin]]\ncorners = [\"i0j0\"]\nvertices = [1]\n");
    assert!(error(&text).starts_with("s.toml:3:1: cloth[0].pin[0]: expected exactly one of"), "{}", error(&text));
    let text = format!("{GRID}[[cloth.pin]]\ngrid = [[0, 0]]\npivot = [0, 0, 0]\n");
    assert!(error(&text).starts_with("s.toml:5:9: cloth[0].pin[0].pivot: a pivot only applies"), "{}", error(&text));
}

#[test]
fn serde_errors_carry_place_and_path() {
    assert_eq!(error("[simulation]\nfps = = 3\n"), "s.toml:2:7: extra `=`, expected nothing");
    let e = error(&format!("{GRID}colour = 3\n"));
    assert!(e.starts_with("s.toml:3:1: cloth[0].colour: unknown field `colour`, expected one of"), "{e}");
    let e = error("[simulation]\nframes = -3\n");
    assert!(e.starts_with("s.toml:2:10: simulation.frames: invalid value: integer `-3`"), "{e}");
    let e = error("[[cloth]]\ngrid = { width = 1.0, nx = 4, ny = 4 }\n");
    assert!(e.starts_with("s.toml:2:8: cloth[0].grid: missing field `height`"), "{e}");
    let e = error("[output]\nformat = \"gif\"\n");
    assert!(e.starts_with("s.toml:2:10: output.format: unknown variant `gif`"), "{e}");
}

#[test]
fn non_finite_numbers_are_refused() {
    assert_eq!(error("[forces]\ngravity = [0, nan, 0]\n"), "s.toml:2:15: forces.gravity[1]: expected a finite number, got nan");
    assert_eq!(error("[forces]\ndrag = -inf\n"), "s.toml:2:8: forces.drag: expected a finite number, got -inf");
    assert_eq!(error("[forces]\ndrag = +inf\n"), "s.toml:2:8: forces.drag: expected a finite number, got +inf");
}

#[test]
fn scene_level_choices_are_checked() {
    assert_eq!(error("[simulation]\nintegrator = \"leapfrog\"\n"), "s.toml:2:14: simulation.integrator: expected one of explicit-euler, symplectic-euler, verlet, rk4, backward-euler, got `leapfrog`");
    assert_eq!(error("[simulation]\nsubsteps = 0\n"), "s.toml:2:12: simulation.substeps: expected at least 1 step per frame, got 0");
    assert_eq!(error("[simulation]\nfps = 0\n"), "s.toml:2:7: simulation.fps: expected a positive number of frames per second, got 0");
    assert_eq!(error(""), "s.toml:1:1: cloth: expected at least one cloth, got none");
    let e = error(&format!("{GRID}mass = 1\ndensity = 1\n"));
    assert_eq!(e, "s.toml:4:11: cloth[0].density: expected either `mass` (kg) or `density` (kg/m²), not both");
    assert!(error("[[cloth]]\nname = \"x\"\n").starts_with("s.toml:1:1: cloth[0]: expected a `grid"));
}

#[test]
fn mesh_errors_name_the_mesh_file_and_the_scene_key() {
    let e = error("[[cloth]]\nmesh = \"bad.obj\"\n");
    assert_eq!(e, "bad.obj (built in):4: vertex index 7 is out of range: the file has 3 vertices (the mesh of cloth[0].mesh at s.toml:2:8)");
    let e = error("[[cloth]]\nmesh = \"empty.obj\"\n");
    assert!(e.starts_with("empty.obj (built in):1: the file has no faces"), "{e}");
    let e = error("[[cloth]]\nmesh = \"nowhere.obj\"\n");
    assert!(e.starts_with("s.toml:2:8: cloth[0].mesh: cannot read the mesh file `nowhere.obj`"), "{e}");
}

#[test]
fn descriptions_are_read_without_validation() {
    assert_eq!(scene_description("description = \"hi\"\n[x]\ny = 1\n").as_deref(), Some("hi"));
    assert_eq!(scene_description("[x]\n"), None);
}

#[test]
fn cloth_meshes_are_repaired_with_warnings_and_pins_follow_the_repair() {
    let s = load("[[cloth]]\nmesh = \"seam.obj\"\n[[cloth.pin]]\nvertices = [3, 5]\n").unwrap();
    assert_eq!(s.model.vertex_count(), 4, "duplicates merged, the stray vertex dropped");
    assert_eq!(s.model.triangles(), vec![[0, 1, 2], [0, 2, 3]]);
    // File vertex 3 is a copy of vertex 0, file vertex 5 is the repaired mesh's vertex 3.
    assert_eq!(s.model.pins()[0].vertices, vec![0, 3]);
    assert_eq!(s.warnings.len(), 3, "{:?}", s.warnings);
    assert_eq!(s.warnings[0], "seam.obj (built in):4: merged 2 vertices into an earlier vertex at exactly the same place (first: vertex 4 = vertex 1) (the mesh of cloth[0].mesh)");
    assert!(s.warnings[1].starts_with("seam.obj (built in):10: dropped 1 triangles of zero area"), "{}", s.warnings[1]);
    assert!(s.warnings[2].starts_with("seam.obj (built in):7: dropped 1 vertices that no triangle"), "{}", s.warnings[2]);
    let e = error("[[cloth]]\nmesh = \"seam.obj\"\n[[cloth.pin]]\nvertices = [6]\n");
    assert_eq!(e, "s.toml:4:12: cloth[0].pin[0].vertices: vertex 6 was dropped by the mesh repair (no triangle with an area uses it); pin another vertex");
    let e = error("[[cloth]]\nmesh = \"seam.obj\"\n[[cloth.pin]]\nvertices = [7]\n");
    assert_eq!(e, "s.toml:4:12: cloth[0].pin[0].vertices: vertex index 7 is out of range: the mesh file has 7 vertices (0..6)");
    assert!(load(GRID).unwrap().warnings.is_empty());
}

#[test]
fn the_scene_source_is_kept_and_loads_the_same_model_again() {
    let text = "[[cloth]]\nmesh = \"seam.obj\"\n[[cloth]]\nmesh = \"quad.obj\"\n[[cloth]]\nmesh = \"quad.obj\"\n";
    let s = load(text).unwrap();
    assert_eq!((s.source.name.as_str(), s.source.label.as_str(), s.source.text.as_str()), ("s", "s.toml", text));
    assert_eq!(s.source.files, vec![("seam.obj".to_string(), SEAM.to_string()), ("quad.obj".to_string(), QUAD.to_string())]);
    let again = s.source.plan("stored").unwrap().build().unwrap();
    assert_eq!(again.source, s.source, "loading from a stored source keeps it as it was");
    assert_eq!((again.model.rest_positions(), again.model.triangles()), (s.model.rest_positions(), s.model.triangles()));
}

#[test]
fn the_plan_knows_the_size_before_building() {
    let p = plan_scene("s", "s.toml", "[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 7000, ny = 7000 }\n[[cloth]]\nmesh = \"quad.obj\"\n", &FILES).unwrap();
    assert_eq!(p.size.vertices, 7000 * 7000 + 4);
    assert_eq!(p.size.triangles, 2 * 6999 * 6999 + 2);
    let g = plan_scene("s", "s.toml", "[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 5, ny = 3 }\n", &FILES).unwrap();
    let built = g.clone().build().unwrap();
    assert_eq!(g.size.springs, built.model.springs().len() as u64, "exact for grids");
}

#[test]
fn time_steps_and_lengths_out_of_range_are_refused() {
    assert_eq!(error("[simulation]\nfps = 1e-39\n"), "s.toml:2:7: simulation.fps: expected fps and substeps that give a positive, finite time step 1/(fps × substeps), got inf s");
    let e = error("[simulation]\nfps = 3e38\nsubsteps = 4000000000\n");
    assert!(e.starts_with("s.toml:3:12: simulation.substeps: expected fps and substeps that give a positive, finite time step"), "{e}");
    let e = error("[[cloth]]\ngrid = { width = 1e30, height = 1.0, nx = 4, ny = 4 }\n");
    assert_eq!(e, "s.toml:2:18: cloth[0].grid.width: expected at most 1e5 m in magnitude (drape works in metres), got 1e30");
    let e = error("[[cloth]]\ngrid = { width = 1, height = 1.0, nx = 4, ny = 4, origin = [0, -2e5, 0] }\n");
    assert!(e.starts_with("s.toml:2:60: cloth[0].grid.origin: expected at most 1e5 m"), "{e}");
}

#[test]
fn implicit_solve_controls_and_materials_are_read_and_checked() {
    let s = load(&format!("[simulation]\nintegrator = \"backward-euler\"\ntolerance = 1e-4\nmax_iterations = 50\n{GRID}material = \"denim\"\ndensity = 0.5\n")).unwrap();
    assert_eq!(s.solver.integrator, drape::Integrator::BACKWARD_EULER);
    assert_eq!((s.solver.implicit.tolerance, s.solver.implicit.max_iterations), (1e-4, 50));
    // The preset's stiffness, the density given instead of the preset's.
    let denim = drape::Material::DENIM;
    let stiffest = (0..s.model.springs().len()).map(|i| s.model.springs().stiffness[i]).fold(0.0f32, f32::max);
    let from_default = load(GRID).unwrap();
    let default_stiffest = (0..from_default.model.springs().len()).map(|i| from_default.model.springs().stiffness[i]).fold(0.0f32, f32::max);
    let drape::Stiffness::Modulus(y) = denim.stiffness.structural else { panic!("a modulus") };
    assert!((stiffest / default_stiffest - y / 500.0).abs() < 1e-3 * y / 500.0, "{stiffest} vs {default_stiffest}");
    assert!((s.model.total_mass() - 0.5 * 2.0).abs() < 1e-5);
    for (text, field, expected) in [
        ("tolerance = 0", "simulation.tolerance", "between 0 and 1"),
        ("tolerance = -1e-3", "simulation.tolerance", "between 0 and 1"),
        ("tolerance = nan", "simulation.tolerance", "finite number"),
        ("tolerance = 1.5", "simulation.tolerance", "between 0 and 1"),
        ("max_iterations = 0", "simulation.max_iterations", "expected 1 to 100000"),
        ("max_iterations = 100001", "simulation.max_iterations", "expected 1 to 100000"),
    ] {
        let e = error(&format!("[simulation]\n{text}\n{GRID}"));
        assert!(e.starts_with("s.toml:2:") && e.contains(field) && e.contains(expected), "{text}: {e}");
    }
    let e = error(&format!("{GRID}material = \"wool\"\n"));
    assert!(e.contains("cloth[0].material") && e.contains("cotton, silk, denim, jersey") && e.contains("`wool`"), "{e}");
}
