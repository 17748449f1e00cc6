//! The viewer's simulation, without a window: grabbing pulls a vertex,
//! toggles reach the step through its control (the model stays as
//! built), reset goes back to the start.

use drape::collide::Response;
use drape::{MarbleControl, SolverSettings, Vec3};
use drape_render::viewer::{Controls, Grab, ModelSimulation, Simulation};

fn sim() -> ModelSimulation {
    ModelSimulation::new(drape_render::demo::drape_on_sphere(10), SolverSettings::default(), drape::Clock::new(1.0 / 60.0, 40)).unwrap()
}

#[test]
fn a_grabbed_vertex_follows_the_mouse_and_is_released() {
    let mut s = sim();
    let v = 0u32;
    let start = s.scene().positions[v as usize];
    let target = start + Vec3::new(0.0, 0.3, 0.0);
    let mass = s.model().inv_mass()[v as usize];
    assert!(s.can_grab(v));
    s.set_grab(Some(Grab { vertex: v, target }));
    for _ in 0..10 {
        s.advance().unwrap();
        assert_eq!(s.control().held.first().map(|h| h.0), Some(v), "held vertices are kinematic, through the control");
    }
    let held = s.scene().positions[v as usize];
    assert!((held - target).length() < 1e-3, "the vertex reached the target: {held} vs {target}");
    // Its neighbours were pulled up too, against gravity.
    let neighbour = s.scene().positions[1];
    assert!(neighbour.y > start.y, "neighbour at {neighbour}");
    s.set_grab(None);
    assert!(s.control().held.is_empty());
    assert_eq!(s.model().inv_mass()[v as usize], mass, "the model is never written");
    for _ in 0..30 {
        s.advance().unwrap();
    }
    assert!(s.scene().positions[v as usize].y < held.y - 0.05, "released, it falls: {}", s.scene().positions[v as usize]);
}

#[test]
fn a_fast_pull_is_limited_per_step_and_never_blows_up() {
    let mut s = sim();
    s.set_grab(Some(Grab { vertex: 5, target: Vec3::new(0.0, 50.0, 0.0) }));
    let before = s.scene().positions[5];
    let stats = s.advance().unwrap();
    let moved = (s.scene().positions[5] - before).length();
    let limit = s.model().mean_edge_length() * 0.2 * stats.steps as f32;
    assert!(moved <= limit * 1.001 && moved > 0.5 * limit, "moved {moved} in a frame, limit {limit}");
}

#[test]
fn toggles_change_the_control_and_reset_returns_to_the_start() {
    let mut s = sim();
    assert_eq!(s.controls(), Controls { self_collision: false, response: None });
    s.set_controls(Controls { self_collision: true, response: Some(Response::Stick) }).unwrap();
    assert!(matches!(s.control().marbles, MarbleControl::On(_)));
    assert_eq!(s.control().response, Some(Response::Stick));
    s.set_controls(Controls { self_collision: false, response: None }).unwrap();
    assert_eq!(s.control().marbles, MarbleControl::Off);
    assert_eq!(s.control().response, None, "each collider's own response is back");
    assert_eq!(s.model().colliders()[0].response(), Response::Friction(0.3), "the model is never written");
    let first = s.scene().positions.to_vec();
    let stats = s.advance().unwrap();
    assert_eq!(stats.steps, 40);
    assert!((stats.time - 1.0 / 60.0).abs() < 1e-9);
    assert_ne!(s.scene().positions, &first[..]);
    s.reset();
    assert_eq!(s.scene().positions, &first[..]);
}

#[test]
fn pinned_vertices_cannot_be_grabbed() {
    use drape::{ClothSpec, Corner, GridSpec, ModelBuilder, PinSelector, PinSpec};
    let cloth = ClothSpec::grid(GridSpec::new(1.0, 1.0, 4, 4)).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0]))]);
    let model = ModelBuilder::new().cloth(cloth).build().unwrap();
    let pinned = (0..model.vertex_count()).find(|&v| model.is_pinned(v)).unwrap() as u32;
    let mut s = ModelSimulation::new(model, SolverSettings::default(), drape::Clock::new(1.0 / 60.0, 10)).unwrap();
    assert!(!s.can_grab(pinned));
    s.set_grab(Some(Grab { vertex: pinned, target: Vec3::ONE }));
    assert!(!s.can_grab(99), "past the last vertex");
    assert!(ModelSimulation::new(drape_render::demo::drape_on_sphere(4), SolverSettings::default(), drape::Clock::new(0.0, 10)).is_err());
}
