//! Guaranteed contact: cloth that never passes through itself or through
//! an object, however thin or fast (`[contact] mode = "guaranteed"`).
//!
//! After the integrator, the easy model's cloth–object response (with the
//! colliders grown to at least the contact thickness) and the marbles if
//! they are on, two stages run:
//!
//! 1. **Proximity** ([`proximity`], [`objects`]): point–triangle and
//!    edge–edge pairs of the cloth, and triangles and colliders, that end the
//!    step closer than the thickness are pushed apart to it, along the
//!    direction that separated them at the start, with Coulomb friction on
//!    their relative sliding (the layers' coefficient, or the collider's
//!    response). This is the physical response; it keeps layers a thickness
//!    apart so the fail-safe has room.
//! 2. **Fail-safe** ([`rounds`]): each vertex moves from its start toward its
//!    end in rounds that are each proved free of contact before they are
//!    taken — listed pairs may close by at most γ = 0.8 of their distance
//!    through relative motion, unlisted ones cannot meet because their boxes
//!    are apart or they are farther apart than their vertices can move within
//!    them, and no triangle comes nearer a collider than a lower bound
//!    on its distance allows ([`colliders`]). Vertices cut short stay where
//!    they got to, with a velocity that agrees with the move.
//!
//! **Guarantee**, if the step starts with no two cloth triangles that share
//! no vertex touching and no triangle touching a collider (the model's
//! validation refuses a start that does): the same holds at the end of the
//! step, and along the straight-line path of every round, up to f32
//! rounding of positions (distances and gaps are computed in f64 from the
//! f32 positions, and every pair's room is cut by eight units in the last
//! place of the largest coordinate involved, the collider's position included).
//! **Where it does not hold**: pinned or held vertices driven into the
//! cloth or into a collider, and a moving collider that closes on the cloth
//! faster than the cloth may move out of its way in a round. Both are
//! counted and the first such pair named ([`GuaranteeStats`]); the step goes on.
//!
//! This is the method of conservative motion bounds (as in Chen et al.
//! 2025, "Offset Geometric Contact"), with bounds on the relative approach
//! of each close pair along an axis that separates it rather than on each
//! vertex alone, so a cloth moving or sliding as a whole is never slowed.
//! Unlike the notes' back-up to the time of impact it needs no root finding
//! and catches edges and faces, not only vertices (ARCHITECTURE.md says why).

mod colliders;
mod distance;
mod objects;
mod pairs;
mod proximity;
mod rounds;
mod settings;

pub use settings::{ContactSettings, MAX_PASSES};

use crate::collide::{ContactQuery, Touch};
use crate::intersect::bvh::Aabb;
use crate::model::Model;
use crate::state::State;
use colliders::{Posed, Trees};
use glam::Vec3;
use pairs::Pairs;

/// What guaranteed contact did in a step (or a frame, merged).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GuaranteeStats {
    /// Cloth feature pairs pushed apart to the thickness.
    pub pushed_pairs: u32,
    /// Cloth triangles pushed out to the thickness from a collider.
    pub pushed_triangles: u32,
    /// Rounds the fail-safe took (the most in any step of a frame).
    pub rounds: u32,
    /// Vertices the fail-safe left short of where the step would have taken
    /// them (the most in any step of a frame).
    pub limited: u32,
    /// Conditions that could not be met — a pinned or held vertex, or a
    /// moving collider, driving into the cloth (summed over a frame).
    pub unsaved: u32,
    /// The first such condition.
    pub first_unsaved: Option<Unsaved>,
}

/// A condition guaranteed contact could not meet; vertices are the model's
/// ([`Model::cloth_of_vertex`] finds the cloth and its own index).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unsaved {
    /// Two cloth vertices whose features were driven into each other.
    Vertices(u32, u32),
    /// A cloth vertex whose triangle was driven into a collider (its index in the model).
    Collider { vertex: u32, collider: u32 },
}

impl Unsaved {
    /// In words, as a user reads the scene: each vertex as its cloth numbers
    /// it, the cloth and the collider by name.
    pub fn describe(&self, model: &Model) -> String {
        let vertex = |v: u32| match model.cloth_of_vertex(v) {
            Some((c, local)) => format!("vertex {local} of cloth \"{}\"", model.cloths()[c].name),
            None => format!("vertex {v}"),
        };
        match *self {
            Unsaved::Vertices(a, b) => format!("{} and {}", vertex(a), vertex(b)),
            Unsaved::Collider { vertex: v, collider } => {
                let name = model.colliders().get(collider as usize).map_or("?", |c| c.name());
                format!("{} and collider \"{name}\"", vertex(v))
            }
        }
    }
}

impl GuaranteeStats {
    pub fn merge(&mut self, later: &GuaranteeStats) {
        self.pushed_pairs = self.pushed_pairs.max(later.pushed_pairs);
        self.pushed_triangles = self.pushed_triangles.max(later.pushed_triangles);
        self.rounds = self.rounds.max(later.rounds);
        self.limited = self.limited.max(later.limited);
        // Saturating: a resumed run's sum comes from a file.
        self.unsaved = self.unsaved.saturating_add(later.unsaved);
        self.first_unsaved = self.first_unsaved.or(later.first_unsaved);
    }
}

/// Scratch of guaranteed contact and the layouts it derives (mesh
/// colliders' hierarchies), reused from step to step.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    trees: Trees,
    pairs: Pairs,
    boxes: Vec<Aabb>,
    moved: Vec<bool>,
    proximity: proximity::Scratch,
    objects: objects::Scratch,
    rounds: rounds::Scratch,
    resting: Vec<Option<Touch>>,
}

impl Workspace {
    /// Per vertex, the collider surface that a cloth triangle of it rests on
    /// at the start of the step (`state`), carried over the step of `dt`
    /// seconds, for an implicit integrator to hold it along
    /// ([`objects::resting`]); `inv_mass` is 0 for pinned and held vertices.
    pub(crate) fn resting(&mut self, model: &Model, settings: &ContactSettings, contacts: &ContactQuery, inv_mass: &[f32], state: &State, dt: f32) -> &[Option<Touch>] {
        objects::resting(&posed(Some(contacts)), &mut self.trees, model.triangles(), inv_mass, &state.positions, settings.thickness, dt, &mut self.objects, &mut self.resting);
        &self.resting
    }
}

/// The colliders in force over the step, posed at its start and end.
fn posed<'m>(contacts: Option<&ContactQuery<'m>>) -> Vec<Posed<'m>> {
    contacts.map_or_else(Vec::new, |q| q.posed().map(|(index, collider, from, to, response)| Posed { index, collider, from, to, response }).collect())
}

/// The two stages on the end-of-step `state`; `start` holds the positions
/// at the start of the step, `inv_mass` is 0 for pinned and held vertices.
pub(crate) fn respond(model: &Model, settings: &ContactSettings, contacts: Option<&ContactQuery>, inv_mass: &[f32], start: &[Vec3], dt: f32, state: &mut State, ws: &mut Workspace) -> GuaranteeStats {
    let triangles = model.triangles();
    let edges = model.edges();
    let n = start.len();
    // Proximity: the pairs whose boxes over the step overlap. The boxes also
    // hold the cloth's mean displacement and a thickness more than proximity
    // needs, so the fail-safe's first round can usually reuse the pairs.
    let mean = rounds::mean_displacement(model.mass(), inv_mass, start, &state.positions);
    let grow = Vec3::splat(1.5 * settings.thickness);
    ws.boxes.clear();
    ws.boxes.extend(start.iter().zip(&state.positions).map(|(&a, &b)| {
        let h = Aabb::of(&[a, b, a + mean]);
        Aabb { min: h.min - grow, max: h.max + grow }
    }));
    pairs::find(start, &ws.boxes, triangles, edges, &mut ws.pairs);
    ws.moved.clear();
    ws.moved.resize(n, false);
    let layers = proximity::Layers { triangles, edges, inv_mass, thickness: settings.thickness, friction: settings.friction, iterations: settings.iterations };
    let pushed_pairs = proximity::resolve(&layers, &ws.pairs, start, &mut state.positions, &mut ws.moved, &mut ws.proximity);
    let posed = posed(contacts);
    let pushed_triangles = objects::resolve(&posed, &mut ws.trees, triangles, inv_mass, start, &mut state.positions, settings.thickness, settings.iterations, &mut ws.moved, &mut ws.objects);
    let inv_dt = 1.0 / dt;
    for v in (0..n).filter(|&v| ws.moved[v]) {
        state.velocities[v] = (state.positions[v] - start[v]) * inv_dt;
    }
    let step = rounds::Step { triangles, edges, mass: model.mass(), inv_mass, thickness: settings.thickness, max_rounds: settings.max_rounds };
    let o = rounds::run(&step, &posed, &mut ws.trees, (&ws.boxes, &ws.pairs), start, dt, &mut state.positions, &mut state.velocities, &mut ws.rounds);
    GuaranteeStats { pushed_pairs, pushed_triangles, rounds: o.rounds, limited: o.limited, unsaved: o.unsaved, first_unsaved: o.first_unsaved }
}
