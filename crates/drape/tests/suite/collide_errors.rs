//! Bad collider input is refused with an error that names the field and
//! says what was expected.

use drape::collide::mesh::torus;
use drape::collide::{Collider, ColliderMotion, MeshShape, Pose, PoseKeyframe, Response, Shape};
use drape::{ModelError, Quat, Vec3};

fn make(shape: Shape, motion: ColliderMotion, response: Response, thickness: f32) -> Result<Collider, ModelError> {
    Collider::new("c", shape, motion, response, thickness, "collider[2]")
}

fn refused(r: Result<Collider, ModelError>, field: &str, words: &[&str]) {
    let e = r.expect_err("accepted bad input");
    assert_eq!(e.field(), field, "{e}");
    assert!(matches!(e, ModelError::InvalidCollider { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "not one line: {msg}");
    for w in words {
        assert!(msg.contains(w), "{msg:?} does not say {w:?}");
    }
}

fn still() -> ColliderMotion {
    ColliderMotion::Static(Pose::IDENTITY)
}

#[test]
fn negative_or_zero_sizes_are_refused() {
    refused(make(Shape::Sphere { radius: -1.0 }, still(), Response::Slide, 0.0), "collider[2].radius", &["positive", "-1"]);
    refused(make(Shape::Sphere { radius: f32::NAN }, still(), Response::Slide, 0.0), "collider[2].radius", &["positive"]);
    refused(make(Shape::Box { half_extents: Vec3::new(1.0, 0.0, 1.0) }, still(), Response::Slide, 0.0), "collider[2].half_extents", &["positive"]);
    refused(make(Shape::Cylinder { radius: 0.5, half_height: -0.1 }, still(), Response::Slide, 0.0), "collider[2].half_height", &["positive"]);
    refused(make(Shape::Cylinder { radius: 0.0, half_height: 1.0 }, still(), Response::Slide, 0.0), "collider[2].radius", &["positive"]);
    refused(make(Shape::Capsule { radius: 0.5, half_height: -1.0 }, still(), Response::Slide, 0.0), "collider[2].half_height", &["non-negative"]);
    refused(make(Shape::Sphere { radius: 1.0 }, still(), Response::Slide, -0.01), "collider[2].thickness", &["non-negative", "metres"]);
    // A capsule of zero half height is a sphere, and allowed.
    assert!(make(Shape::Capsule { radius: 0.5, half_height: 0.0 }, still(), Response::Slide, 0.0).is_ok());
}

/// The field is the scene file's key, `mu`.
#[test]
fn negative_friction_is_refused_and_zero_is_slide() {
    refused(make(Shape::Plane, still(), Response::Friction(-0.1), 0.0), "collider[2].mu", &["non-negative", "-0.1"]);
    refused(make(Shape::Plane, still(), Response::Friction(f32::INFINITY), 0.0), "collider[2].mu", &["non-negative"]);
    assert_eq!(make(Shape::Plane, still(), Response::Friction(0.0), 0.0).unwrap().response(), Response::Slide);
}

#[test]
fn bad_poses_and_motions_are_refused() {
    let pose = |t: Vec3, q: Quat| ColliderMotion::Static(Pose::new(t, q));
    refused(make(Shape::Plane, pose(Vec3::new(f32::NAN, 0.0, 0.0), Quat::IDENTITY), Response::Slide, 0.0), "collider[2].pose.translation", &["finite"]);
    refused(make(Shape::Plane, pose(Vec3::ZERO, Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)), Response::Slide, 0.0), "collider[2].pose.rotation", &["non-zero"]);
    let spin = ColliderMotion::Velocity { start: Pose::IDENTITY, linear: Vec3::ZERO, angular: Vec3::new(0.0, f32::INFINITY, 0.0) };
    refused(make(Shape::Plane, spin, Response::Slide, 0.0), "collider[2].angular_velocity", &["rad/s"]);
    let keys = ColliderMotion::Keyframes(vec![
        PoseKeyframe { time: 1.0, pose: Pose::IDENTITY },
        PoseKeyframe { time: 0.5, pose: Pose::IDENTITY },
    ]);
    refused(make(Shape::Plane, keys, Response::Slide, 0.0), "collider[2].keyframes[1].time", &["later"]);
    refused(make(Shape::Plane, ColliderMotion::Keyframes(vec![]), Response::Slide, 0.0), "collider[2].keyframes", &["at least one"]);
    // A rotation that is not unit length is normalised, not refused.
    let c = make(Shape::Plane, pose(Vec3::ZERO, Quat::from_xyzw(0.0, 0.0, 0.0, 2.0)), Response::Slide, 0.0).unwrap();
    assert_eq!(c.pose_at(0.0).rotation, Quat::IDENTITY);
}

fn mesh_refused(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>, words: &[&str]) {
    let e = MeshShape::new(positions, triangles, "collider[1].mesh").expect_err("accepted a bad mesh");
    assert_eq!(e.field(), "collider[1].mesh");
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "{msg}");
    for w in words {
        assert!(msg.contains(w), "{msg:?} does not say {w:?}");
    }
}

fn small_torus() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    torus(0.5, 0.2, 8, 6, "torus").unwrap()
}

#[test]
fn an_open_mesh_is_refused() {
    let (p, mut t) = small_torus();
    t.remove(5);
    mesh_refused(p, t, &["open", "no interior"]);
}

#[test]
fn an_inconsistently_wound_mesh_is_refused() {
    let (p, mut t) = small_torus();
    t[7].swap(1, 2);
    mesh_refused(p, t, &["inconsistently wound", "7"]);
}

#[test]
fn a_non_manifold_mesh_is_refused() {
    // Two tetrahedra glued along an edge share it four times.
    let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(-1.0, 0.0, 0.0), Vec3::new(0.0, -1.0, 0.0)];
    let tet = |a, b, c, d| vec![[a, c, b], [a, b, d], [a, d, c], [b, c, d]];
    let mut t = tet(0, 1, 2, 3);
    t.extend(tet(0, 3, 4, 5));
    let e = MeshShape::new(p, t, "m").unwrap_err().to_string();
    assert!(e.contains("non-manifold") || e.contains("more than two"), "{e}");
}

#[test]
fn an_out_of_range_index_is_refused() {
    let (p, mut t) = small_torus();
    let n = p.len() as u32;
    t[3][1] = n + 4;
    mesh_refused(p, t, &["triangle 3", "out of range", &format!("{}", n + 4), &format!("{n} vertices")]);
}

#[test]
fn non_finite_degenerate_and_empty_meshes_are_refused() {
    let (mut p, t) = small_torus();
    p[2].y = f32::NAN;
    mesh_refused(p, t.clone(), &["vertex 2", "non-finite"]);
    let (mut p, t) = small_torus();
    let [a, b, _] = t[0];
    p[b as usize] = p[a as usize];
    mesh_refused(p, t, &["zero area"]);
    mesh_refused(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2], [0, 2, 1]], &["at least 4 triangles"]);
    let (p, mut t) = small_torus();
    t[0] = [t[0][0], t[0][0], t[0][2]];
    mesh_refused(p, t, &["twice"]);
}

#[test]
fn bad_torus_parameters_are_refused() {
    let e = torus(0.2, 0.5, 8, 8, "collider[0].torus").unwrap_err();
    assert_eq!(e.field(), "collider[0].torus.major_radius");
    assert_eq!(torus(1.0, -0.1, 8, 8, "t").unwrap_err().field(), "t.minor_radius");
    assert_eq!(torus(1.0, 0.1, 2, 8, "t").unwrap_err().field(), "t.segments_around");
    assert_eq!(torus(1.0, 0.1, 8, 2, "t").unwrap_err().field(), "t.segments_tube");
}
