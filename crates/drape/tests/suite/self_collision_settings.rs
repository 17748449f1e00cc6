//! Marble settings: defaults, bad input, and which pairs are exempt.

use drape::self_collision::spatial_hash::brute_force_pairs;
use drape::self_collision::{self as sc, Exemption, MarbleRadius, MarbleResponse, MarbleSettings, VelocityResponse};
use drape::*;

fn grid(n: u32) -> ClothSpec {
    ClothSpec::grid(GridSpec::new(1.0, 1.0, n, n))
}

fn build(cloths: Vec<ClothSpec>, s: MarbleSettings) -> Result<Model, ModelError> {
    cloths.into_iter().fold(ModelBuilder::new(), |b, c| b.cloth(c)).self_collision(Some(s)).build()
}

fn field_of(e: ModelError) -> String {
    e.field().to_string()
}

#[test]
fn the_default_radius_is_seven_tenths_of_the_edge() {
    let m = build(vec![grid(11)], MarbleSettings::default()).unwrap();
    let s = m.self_collision().unwrap();
    assert!((s.radius_m() - 0.07).abs() < 1e-6, "{}", s.radius_m());
    assert_eq!(s.resolve_radius(&m), s.radius_m());
    let m = build(vec![grid(11)], MarbleSettings::default().with_radius(MarbleRadius::Absolute(0.03))).unwrap();
    assert_eq!(m.self_collision().unwrap().radius_m(), 0.03);
}

#[test]
fn bad_values_name_their_field() {
    let radius = |r| MarbleSettings::default().with_radius(r);
    for r in [MarbleRadius::Absolute(-0.01), MarbleRadius::Absolute(0.0), MarbleRadius::Absolute(f32::NAN), MarbleRadius::RelativeToEdge(-0.5), MarbleRadius::RelativeToEdge(f32::INFINITY)] {
        let e = build(vec![grid(5)], radius(r)).unwrap_err();
        assert_eq!(e.field(), "self_collision.radius", "{r:?}: {e}");
    }
    let e = build(vec![grid(5)], radius(MarbleRadius::Absolute(-0.01))).unwrap_err();
    assert!(e.to_string().contains("positive radius in metres") && e.to_string().contains("-0.01"), "{e}");
    for restitution in [-0.1, 1.5, f32::NAN] {
        let s = MarbleSettings::default().with_velocity(VelocityResponse::Bounce { restitution });
        let e = build(vec![grid(5)], s).unwrap_err();
        assert_eq!(e.field(), "self_collision.restitution", "{restitution}: {e}");
        assert!(e.to_string().contains("[0, 1]"), "{e}");
    }
    for restitution in [0.0, 1.0] {
        build(vec![grid(5)], MarbleSettings::default().with_velocity(VelocityResponse::Bounce { restitution })).unwrap();
    }
    let e = build(vec![grid(5)], MarbleSettings::default().with_response(MarbleResponse::Separate { iterations: 0 })).unwrap_err();
    assert_eq!(field_of(e), "self_collision.iterations");
    let e = build(vec![grid(5)], MarbleSettings::default().with_response(MarbleResponse::BackUp { max_iterations: 5000 })).unwrap_err();
    assert_eq!(field_of(e), "self_collision.max_iterations");
}

#[test]
fn unknown_names_are_refused_with_the_valid_ones() {
    let e = MarbleResponse::from_name("bogus").unwrap_err();
    assert_eq!(e.field(), "self_collision.response");
    assert!(e.to_string().contains("back-up, separate") && e.to_string().contains("bogus"), "{e}");
    let e = VelocityResponse::from_name("sticky", 0.5).unwrap_err();
    assert_eq!(e.field(), "self_collision.velocity");
    assert!(e.to_string().contains("zero, bounce"), "{e}");
    assert_eq!(MarbleResponse::from_name("separate").unwrap(), MarbleResponse::Separate { iterations: 4 });
    assert_eq!(MarbleResponse::from_name("back-up").unwrap(), MarbleResponse::default());
    assert_eq!(VelocityResponse::from_name("bounce", 0.5).unwrap(), VelocityResponse::Bounce { restitution: 0.5 });
    assert_eq!(Exemption::parse("springs"), Some(Exemption::Springs));
    assert_eq!(Exemption::parse("nope"), None);
}

#[test]
fn spring_connected_pairs_are_never_reported_even_with_a_radius_beyond_the_edge() {
    // r = 1.05·h: 2r reaches past structural (h), shear (1.41·h) and bend
    // (2·h) neighbours, all joined by springs, and stops short of the
    // knight's move (2.24·h), which no spring joins.
    let n = 9;
    let s = MarbleSettings::default().with_radius(MarbleRadius::RelativeToEdge(1.05));
    let model = build(vec![grid(n)], s).unwrap();
    let s = model.self_collision().cloned().unwrap();
    let d = 2.0 * s.radius_m();
    let raw = brute_force_pairs(&model.rest_positions(), d, |_, _| true);
    assert!(raw.len() > 300, "{} pairs within 2r", raw.len());
    assert!(raw.iter().all(|&(a, b)| model.connected(a, b)));
    let (mut ws, mut pairs) = (sc::Workspace::default(), Vec::new());
    sc::overlapping_pairs(&model, &s, &model.rest_positions(), &mut ws, &mut pairs);
    assert!(pairs.is_empty(), "{pairs:?}");
    // Crumpled to 30 % of its size with a twist: now many pairs are close;
    // the reported ones are exactly the close pairs no spring joins.
    let crumpled: Vec<Vec3> = model
        .rest_positions()
        .iter()
        .enumerate()
        .map(|(i, p)| Vec3::new(p.x * 0.3, 0.05 * ((i * 7919) % 13) as f32 / 13.0, p.z * 0.3))
        .collect();
    sc::overlapping_pairs(&model, &s, &crumpled, &mut ws, &mut pairs);
    let raw = brute_force_pairs(&crumpled, d, |_, _| true);
    let expect: Vec<_> = raw.iter().copied().filter(|&(a, b)| !model.connected(a, b)).collect();
    assert!(expect.len() > 100 && expect.len() < raw.len());
    assert_eq!(pairs, expect);
}

#[test]
fn a_radius_whose_marbles_overlap_at_rest_is_refused() {
    // 2r = 2.4·h exceeds the knight's move 2.24·h.
    let e = build(vec![grid(9)], MarbleSettings::default().with_radius(MarbleRadius::RelativeToEdge(1.2))).unwrap_err();
    assert_eq!(e.field(), "self_collision.radius");
    assert!(e.to_string().contains("overlap"), "{e}");
}

/// One mesh cloth of two separate triangles 1 cm apart: close at rest, no spring between them.
fn two_triangles() -> ClothSpec {
    let p = vec![
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::new(1.01, 0.0, 0.0),
        Vec3::new(2.01, 0.0, 0.0),
        Vec3::new(1.01, 0.0, -1.0),
    ];
    ClothSpec::mesh(p, vec![[0, 1, 2], [3, 4, 5]])
}

#[test]
fn meshes_exempt_pairs_close_at_rest_by_default_and_grids_do_not() {
    let model = build(vec![two_triangles()], MarbleSettings::default()).unwrap();
    let s = model.self_collision().cloned().unwrap();
    assert!(sc::is_exempt(&model, &s, 1, 3), "1 cm apart at rest, same mesh cloth");
    assert!(!model.connected(1, 3));
    assert!(!sc::is_exempt(&model, &s, 0, 4), "2 m apart at rest");
    // The springs-only rule on the same mesh starts with overlapping marbles: refused.
    let e = build(vec![two_triangles()], MarbleSettings::default().with_exemption(Exemption::Springs)).unwrap_err();
    assert_eq!(e.field(), "self_collision.radius");
    assert!(e.to_string().contains("springs-and-rest-distance"), "{e}");
    // On a grid, auto means springs only: a knight's-move pair is not exempt.
    let model = build(vec![grid(9)], MarbleSettings::default()).unwrap();
    let s = model.self_collision().cloned().unwrap();
    assert!(!sc::is_exempt(&model, &s, 0, 9 + 2));
    assert!(sc::is_exempt(&model, &s, 0, 2), "bend spring");
}

#[test]
fn distance_never_exempts_pairs_of_different_cloths() {
    let mut upper = GridSpec::new(1.0, 1.0, 5, 5);
    upper.origin.y = 0.05; // 5 cm above the other; 2r = 0.3 m
    let mut b = ClothSpec::grid(upper);
    b.name = "upper".into();
    let s = MarbleSettings::default().with_exemption(Exemption::SpringsAndRestDistance);
    let e = build(vec![grid(5), b], s).unwrap_err();
    assert_eq!(e.field(), "self_collision.radius");
    assert!(e.to_string().contains("\"upper\"") && e.to_string().contains("further apart"), "{e}");
}
