//! `[[collider]]` and `[self_collision]`: conversions and errors.

use super::*;
use drape::collide::{ColliderMotion, Response, Shape};
use drape::self_collision::{Exemption, MarbleRadius, MarbleResponse, VelocityResponse};
use glam::{Quat, Vec3};

/// A closed tetrahedron, an open one (a face missing), one with a bad index.
const TETRA: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
/// A unit cube without its top face.
const OPEN: &str = "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\n\
                    f 1 2 3 4\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
const BAD_INDEX: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 5\n";
/// The closed tetrahedron as flat-shaded exports write it: every face with
/// vertices of its own (12 vertices at 4 places), plus a zero-area face.
const SPLIT_TETRA: &str = "v 0 0 0\nv 0 1 0\nv 1 0 0\nv 0 0 0\nv 1 0 0\nv 0 0 1\nv 0 0 0\nv 0 0 1\nv 0 1 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n\
                           f 1 2 3\nf 4 5 6\nf 7 8 9\nf 10 11 12\nf 1 3 10\n";
const FILES: EmbeddedFiles = EmbeddedFiles { files: &[("tetra.obj", TETRA), ("cup.obj", OPEN), ("bad.obj", BAD_INDEX), ("split.obj", SPLIT_TETRA)] };
const CLOTH: &str = "[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 6, ny = 6, origin = [-0.5, 2.0, 0.5] }\n";

fn load(extra: &str) -> Result<Scene, SceneError> {
    parse_scene("s", "s.toml", &format!("{CLOTH}{extra}"), &FILES)
}

fn error(extra: &str) -> String {
    load(extra).unwrap_err().to_string()
}

#[test]
fn every_shape_and_motion_is_read() {
    let s = load(
        r#"
[[collider]]
shape = "sphere"
radius = 0.3
pose = { translation = [0, 1, 0], rotation = [0, 0, 90] }
response = "friction"
mu = 0.4
thickness = 0.01
[[collider]]
name = "floor"
shape = "plane"
response = "stick"
[[collider]]
shape = "box"
half_extents = [1, 2, 3]
velocity = [1, 0, 0]
angular_velocity = [0, 180, 0]
[[collider]]
shape = "cylinder"
radius = 0.1
half_height = 0.5
keyframes = [{ time = 0 }, { time = 1, translation = [0, 1, 0], rotation = [90, 0, 0] }]
[[collider]]
shape = "capsule"
radius = 0.1
half_height = 0.2
[[collider]]
shape = "mesh"
mesh = "tetra.obj"
"#,
    )
    .unwrap();
    let c = &s.model.colliders();
    assert_eq!(c.len(), 6);
    assert_eq!((c[0].name(), c[1].name(), c[2].name()), ("sphere0", "floor", "box2"));
    assert_eq!(*c[0].shape(), Shape::Sphere { radius: 0.3 });
    assert_eq!((c[0].response(), c[0].thickness()), (Response::Friction(0.4), 0.01));
    let p = c[0].pose_at(0.0);
    assert_eq!(p.translation, Vec3::Y);
    assert!(p.rotation.angle_between(Quat::from_rotation_z(std::f32::consts::FRAC_PI_2)) < 1e-6);
    assert_eq!((c[1].response(), c[1].shape().kind_name()), (Response::Stick, "plane"));
    assert_eq!(c[2].response(), Response::Slide, "the default");
    let ColliderMotion::Velocity { linear, angular, .. } = c[2].motion() else { panic!() };
    assert_eq!(*linear, Vec3::X);
    assert!((*angular - Vec3::new(0.0, std::f32::consts::PI, 0.0)).length() < 1e-6, "degrees per second");
    assert_eq!(*c[2].shape(), Shape::Box { half_extents: Vec3::new(1.0, 2.0, 3.0) });
    assert!((c[3].pose_at(0.5).translation - Vec3::new(0.0, 0.5, 0.0)).length() < 1e-6);
    assert_eq!(*c[4].shape(), Shape::Capsule { radius: 0.1, half_height: 0.2 });
    assert_eq!(c[5].shape().kind_name(), "mesh");
    assert!(s.model.self_collision().is_none());
}

#[test]
fn collider_errors_name_the_key() {
    let e = error("[[collider]]\nshape = \"sphere\"\nradius = -0.3\n");
    assert_eq!(e, "s.toml:5:10: collider[0].radius: expected a positive radius in metres, got -0.3");
    let e = error("[[collider]]\nshape = \"box\"\nhalf_extents = [1, 0, 1]\n");
    assert!(e.starts_with("s.toml:5:16: collider[0].half_extents: expected three positive half extents"), "{e}");
    let e = error("[[collider]]\nshape = \"sphere\"\nradius = 1\nresponse = \"friction\"\nmu = -0.1\n");
    assert_eq!(e, "s.toml:7:6: collider[0].mu: expected a non-negative friction coefficient, got -0.1");
    let e = error("[[collider]]\nshape = \"sphere\"\nradius = 1\nresponse = \"friction\"\nmu = inf\n");
    assert_eq!(e, "s.toml:7:6: collider[0].mu: expected a finite number, got inf", "an infinite μ is refused, at the scene's key");
    let e = error("[[collider]]\nshape = \"sphere\"\nradius = 1\nresponse = \"friction\"\n");
    assert!(e.starts_with("s.toml:3:1: collider[0]: `response = \"friction\"` needs the friction coefficient `mu`"), "{e}");
    let e = error("[[collider]]\nshape = \"sphere\"\nradius = 1\nmu = 0.3\n");
    assert!(e.starts_with("s.toml:6:6: collider[0].mu: `mu` only applies to `response = \"friction\"`"), "{e}");
    let e = error("[[collider]]\nshape = \"sphere\"\n");
    assert!(e.starts_with("s.toml:3:1: collider[0]: a sphere collider needs `radius`"), "{e}");
    let e = error("[[collider]]\nshape = \"plane\"\nradius = 1\n");
    assert!(e.starts_with("s.toml:5:10: collider[0].radius: `radius` does not apply to a plane"), "{e}");
    let e = error("[[collider]]\nshape = \"cone\"\n");
    assert!(e.starts_with("s.toml:4:9: collider[0].shape: unknown variant `cone`"), "{e}");
    let e = error("[[collider]]\nshape = \"plane\"\nthickness = -1\n");
    assert!(e.starts_with("s.toml:5:13: collider[0].thickness: expected a non-negative thickness"), "{e}");
    let e = error("[[collider]]\nshape = \"plane\"\nvelocity = [1, 0, 0]\nkeyframes = [{ time = 0 }]\n");
    assert!(e.starts_with("s.toml:5:12: collider[0].velocity: `velocity` cannot be combined with `keyframes`"), "{e}");
    let e = error("[[collider]]\nshape = \"sphere\"\nradius = 1e20\n");
    assert!(e.starts_with("s.toml:5:10: collider[0].radius: expected at most 1e5 m in magnitude"), "{e}");
    let e = error("[[collider]]\nshape = \"plane\"\npose = { translation = [0, 1e9, 0] }\n");
    assert!(e.starts_with("s.toml:5:24: collider[0].pose.translation: expected at most 1e5 m"), "{e}");
    let e = error("[[collider]]\nshape = \"plane\"\nkeyframes = [{ time = 1 }, { time = 0.5 }]\n");
    assert!(e.starts_with("s.toml:5:37: collider[0].keyframes[1].time: expected a time later than"), "{e}");
}

/// A collider mesh split at its edges is repaired like a cloth mesh (exact
/// duplicates merged, zero-area triangles dropped), with the warnings naming
/// the collider; unrepaired it would be an open surface and refused.
#[test]
fn collider_meshes_split_at_their_edges_are_repaired_with_warnings() {
    let s = load("[[collider]]\nshape = \"mesh\"\nmesh = \"split.obj\"\n").unwrap();
    let Shape::Mesh(m) = s.model.colliders()[0].shape() else { panic!("a mesh collider") };
    let whole = load("[[collider]]\nshape = \"mesh\"\nmesh = \"tetra.obj\"\n").unwrap();
    let Shape::Mesh(w) = whole.model.colliders()[0].shape() else { panic!("a mesh collider") };
    assert_eq!(m.bounds(), w.bounds());
    for p in [Vec3::new(0.1, 0.1, 0.1), Vec3::new(0.5, 0.5, 0.5), Vec3::new(-0.2, 0.3, 0.1)] {
        let (a, b) = (s.model.colliders()[0].project(p, 0.0), whole.model.colliders()[0].project(p, 0.0));
        assert_eq!((a.inside, a.point), (b.inside, b.point), "at {p}");
    }
    assert_eq!(s.warnings.len(), 2, "{:?}", s.warnings);
    assert_eq!(s.warnings[0], "split.obj (built in):4: merged 8 vertices into an earlier vertex at exactly the same place (first: vertex 4 = vertex 1) (the mesh of collider[0].mesh)");
    assert!(s.warnings[1].starts_with("split.obj (built in):17: dropped 1 triangles of zero area") && s.warnings[1].ends_with("(the mesh of collider[0].mesh)"), "{}", s.warnings[1]);
}

#[test]
fn collider_mesh_errors_name_the_file() {
    let e = error("[[collider]]\nshape = \"mesh\"\nmesh = \"cup.obj\"\n");
    assert!(e.starts_with("s.toml:5:8: collider[0].mesh: cup.obj (built in): "), "{e}");
    assert!(e.contains("the mesh is open"), "{e}");
    let e = error("[[collider]]\nshape = \"mesh\"\nmesh = \"bad.obj\"\n");
    assert_eq!(e, "bad.obj (built in):8: vertex index 5 is out of range: the file has 4 vertices (the mesh of collider[0].mesh at s.toml:5:8)");
    let e = error("[[collider]]\nshape = \"mesh\"\nmesh = \"gone.obj\"\n");
    assert!(e.starts_with("s.toml:5:8: collider[0].mesh: cannot read the mesh file `gone.obj`"), "{e}");
}

#[test]
fn self_collision_settings_are_read_with_core_defaults() {
    let s = load("[self_collision]\n").unwrap();
    let m = s.model.self_collision().unwrap();
    assert_eq!((m.radius, m.exemption, m.response, m.velocity), (MarbleRadius::default(), Exemption::Auto, MarbleResponse::default(), VelocityResponse::Zero));
    let s = load("[self_collision]\nradius = 0.05\nexemption = \"springs\"\nresponse = \"separate\"\niterations = 3\nvelocity = \"bounce\"\nrestitution = 0.5\n").unwrap();
    let m = s.model.self_collision().unwrap();
    assert_eq!(m.radius, MarbleRadius::Absolute(0.05));
    assert!((m.radius_m() - 0.05).abs() < 1e-7);
    assert_eq!((m.exemption, m.response), (Exemption::Springs, MarbleResponse::Separate { iterations: 3 }));
    assert_eq!(m.velocity, VelocityResponse::Bounce { restitution: 0.5 });
    let s = load("[self_collision]\nradius_factor = 0.7\nmax_iterations = 5\n").unwrap();
    let m = s.model.self_collision().unwrap();
    assert_eq!((m.radius, m.response), (MarbleRadius::RelativeToEdge(0.7), MarbleResponse::BackUp { max_iterations: 5 }));
    assert!(load("[self_collision]\nenabled = false\n").unwrap().model.self_collision().is_none());
}

#[test]
fn self_collision_errors_name_the_key() {
    assert_eq!(error("[self_collision]\nradius = -0.01\n"), "s.toml:4:10: self_collision.radius: expected a positive radius in metres, got -0.01");
    assert_eq!(error("[self_collision]\nradius_factor = 0\n"), "s.toml:4:17: self_collision.radius_factor: expected a positive multiple of the mean edge length, got 0");
    assert_eq!(
        error("[self_collision]\nvelocity = \"bounce\"\nrestitution = 1.5\n"),
        "s.toml:5:15: self_collision.restitution: expected a coefficient in [0, 1], got 1.5"
    );
    assert_eq!(
        error("[self_collision]\nvelocity = \"bounce\"\nrestitution = -0.5\n"),
        "s.toml:5:15: self_collision.restitution: expected a coefficient in [0, 1], got -0.5"
    );
    assert_eq!(error("[self_collision]\nresponse = \"shove\"\n"), "s.toml:4:12: self_collision.response: expected one of back-up, separate, got \"shove\"");
    assert_eq!(error("[self_collision]\nvelocity = \"stop\"\n"), "s.toml:4:12: self_collision.velocity: expected one of zero, bounce, got \"stop\"");
    assert!(error("[self_collision]\nexemption = \"none\"\n").starts_with("s.toml:4:13: self_collision.exemption: expected one of auto"));
    assert!(error("[self_collision]\nrestitution = 0.5\n").starts_with("s.toml:4:15: self_collision.restitution: `restitution` only applies"));
    assert!(error("[self_collision]\nvelocity = \"bounce\"\n").starts_with("s.toml:3:1: self_collision: `velocity = \"bounce\"` needs `restitution`"));
    assert!(error("[self_collision]\niterations = 3\n").starts_with("s.toml:4:14: self_collision.iterations:"));
    assert!(error("[self_collision]\nresponse = \"separate\"\niterations = 0\n").starts_with("s.toml:5:14: self_collision.iterations: expected an iteration count"));
    assert!(error("[self_collision]\nradius = 0.1\nradius_factor = 0.5\n").starts_with("s.toml:5:17: self_collision.radius_factor: expected either"));
    assert!(error("[self_collision]\nsize = 1\n").starts_with("s.toml:4:1: self_collision.size: unknown field `size`"));
}
