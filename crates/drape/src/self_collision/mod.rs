//! Cloth–cloth collisions with marbles.
//!
//! A virtual sphere (marble) of radius r sits on every vertex. Two marbles
//! collide when their vertices are closer than 2r, unless the pair is exempt:
//! joined by a spring (structural, shear or bend), or — under
//! [`Exemption::SpringsAndRestDistance`], the default for meshes — of the same
//! cloth and closer than 2r at rest. The exemption lets r exceed half the edge
//! length, so the marbles cover the whole surface (see [`MarbleRadius`]).
//!
//! After the integrator and the cloth–object response, [`respond`] finds the
//! overlapping pairs and resolves them. The pairs come from a list of
//! candidates (the non-exempt pairs within 1.5·2r, found by the spatial hash
//! of [`spatial_hash`]) that is kept while no vertex has moved more than r/2
//! from where the list was made, relative to the cloth's common drift, and
//! rebuilt otherwise ([`MarbleStats::rebuilds`]); either way they are exactly
//! the pairs a brute-force search finds.
//!
//! * [`MarbleResponse::BackUp`] (default) backs the vertices up along their
//!   straight start → end paths, seen in the frame that moves with the
//!   colliding vertices; the time stays at the end of the step.
//!   **Guarantee:** if no two non-exempt marbles overlap at the start of the
//!   step, none overlaps at its end, whatever the iteration cap, up to the
//!   rounding of the frame's shift (a pair resting at exactly 2r can start
//!   a few ulps inside it; separation sweeps push such pairs apart). **Where
//!   it does not hold:** a pinned vertex cannot be backed up and does not
//!   move with the frame (a keyframed pin can drive its marble into another,
//!   and a free vertex's target can land in a pinned one's marble), pairs
//!   that overlapped at the start are only pushed apart by separation
//!   sweeps, and the cloth–object response the solver re-applies afterwards
//!   may push vertices together.
//!   Such overlaps are counted in [`MarbleStats::remaining_pairs`]; they are
//!   not sticky, the next steps push them apart. Only end positions are
//!   checked: a marble that passes entirely through another within one step
//!   (a step longer than 2r / relative speed) is not seen, and neither are
//!   crossings of triangles between vertices whose marbles stay apart — the
//!   radius default is chosen so that this needs a stretch well beyond the
//!   cloth's (see [`MarbleRadius`]).
//! * [`MarbleResponse::Separate`] pushes each pair apart to 2r; no guarantee,
//!   overlaps may remain after its sweeps.
//!
//! Then each colliding pair's relative velocity is zeroed or bounced
//! ([`VelocityResponse`]). The all-pairs search runs in parallel chunks whose
//! pairs are then sorted; everything after it is serial, pairs in sorted
//! order, so the result does not depend on the thread count. The
//! [`Workspace`] buffers are reused, so steps do not allocate once their
//! sizes have settled.

mod backup;
mod candidates;
mod counting_sort;
mod exemption;
mod separate;
mod settings;
pub mod spatial_hash;
mod velocity;

pub use settings::{Exemption, MarbleRadius, MarbleResponse, MarbleSettings, VelocityResponse};

use crate::model::Model;
use crate::state::State;
use candidates::Candidates;
use exemption::Exempt;
use glam::Vec3;
use spatial_hash::SpatialHash;

pub(crate) use exemption::no_overlap_at_start;

/// Relative margin over 2r that the responses aim at, so that rounding leaves
/// a resolved pair at or beyond 2r: 2⁻¹², invisible.
const MARGIN: f32 = 1.0 / 4096.0;

/// What the marble response did in a step (or a frame, merged).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MarbleStats {
    /// Overlapping non-exempt marble pairs found after integration.
    pub overlapping_pairs: u32,
    /// Vertices moved by the response.
    pub moved: u32,
    /// Overlapping pairs left after the response (0 for the back-up response
    /// when the step started without overlap).
    pub remaining_pairs: u32,
    /// The most pairs left after any one step of a merged report (a frame):
    /// the frame's worst [`Self::remaining_pairs`].
    pub most_remaining_pairs: u32,
    /// Refinement passes of the back-up, or sweeps of `separate`, used.
    pub passes: u32,
    /// Vertices the back-up sent all the way to their start because its
    /// pass cap was reached.
    pub reverted: u32,
    /// Times the candidate list was rebuilt (0 or 1 per step; summed over a frame).
    pub rebuilds: u32,
}

impl MarbleStats {
    pub fn merge(&mut self, later: &MarbleStats) {
        self.overlapping_pairs = self.overlapping_pairs.max(later.overlapping_pairs);
        self.moved = self.moved.max(later.moved);
        self.remaining_pairs = later.remaining_pairs;
        self.most_remaining_pairs = self.most_remaining_pairs.max(later.most_remaining_pairs);
        self.passes = self.passes.max(later.passes);
        self.reverted = self.reverted.max(later.reverted);
        self.rebuilds += later.rebuilds;
    }
}

/// How the pairs around moved vertices are found during a response.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) enum Finder {
    /// Filter the candidate list (every position involved is covered by it).
    #[default]
    List,
    /// Rebuild the hash over the current positions for every search.
    Hash,
}

/// Scratch buffers of the marble response, reused from step to step, and the
/// candidate list it keeps across steps.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    pub(crate) hash: SpatialHash,
    pub(crate) list: Candidates,
    pub(crate) finder: Finder,
    /// Overlapping pairs being resolved.
    pub(crate) pairs: Vec<(u32, u32)>,
    /// Every pair that collided in this step (for the velocity response).
    pub(crate) contacts: Vec<(u32, u32)>,
    /// Pairs that overlap between their back-up targets.
    pub(crate) stuck: Vec<(u32, u32)>,
    /// Back-up target of each vertex: its start moved with the colliding
    /// vertices, or its end if pinned.
    pub(crate) base: Vec<Vec3>,
    /// Where each vertex of `moved_list` was before the response moved it.
    pub(crate) ends: Vec<Vec3>,
    /// Per vertex: fraction of its displacement kept in this pass (1 = all).
    pub(crate) scale: Vec<f32>,
    /// Per vertex: moved in this step.
    pub(crate) moved: Vec<bool>,
    pub(crate) moved_list: Vec<u32>,
    /// Per vertex: in `active` (separation sweeps), or counted once (the
    /// frame's displacement); all false between uses.
    pub(crate) flag: Vec<bool>,
    /// Vertices moved in the last pass or sweep.
    pub(crate) active: Vec<u32>,
    /// Counters of this step, for [`MarbleStats`].
    pub(crate) passes: u32,
    pub(crate) reverted: u32,
}

impl Workspace {
    fn prepare(&mut self, n: usize) {
        self.scale.resize(n, 1.0);
        self.moved.resize(n, false);
        self.flag.resize(n, false);
        self.moved_list.clear();
        self.ends.clear();
        self.contacts.clear();
        self.stuck.clear();
        self.passes = 0;
        self.reverted = 0;
    }

    /// The overlapping pairs with an end in `self.active`, at `positions`,
    /// into `self.pairs`: from the candidate list while it covers the moved
    /// vertices, else (from then on in this step) from a rebuilt hash.
    pub(crate) fn find_touching(&mut self, positions: &[Vec3], d: f32, exempt: &Exempt) {
        if self.finder == Finder::List && !self.list.covers_vertices(positions, &self.active) {
            self.finder = Finder::Hash;
        }
        match self.finder {
            Finder::List => self.list.touching(positions, &self.active, &mut self.flag, &mut self.pairs),
            Finder::Hash => {
                self.hash.build(positions, d);
                self.hash.pairs_touching(positions, &self.active, d, |a, b| exempt.collides(a, b), &mut self.pairs);
            }
        }
    }
}

/// True when vertices `a` and `b` never collide under `settings` (validated
/// on `model`): joined by a spring, or exempt by rest distance.
pub fn is_exempt(model: &Model, settings: &MarbleSettings, a: u32, b: u32) -> bool {
    Exempt::new(model, settings).is_exempt(a, b)
}

/// The overlapping non-exempt marble pairs (i < j, sorted) at `positions`,
/// into `out`. `positions` has one entry per model vertex.
pub fn overlapping_pairs(model: &Model, settings: &MarbleSettings, positions: &[Vec3], ws: &mut Workspace, out: &mut Vec<(u32, u32)>) {
    let d = 2.0 * settings.radius_m();
    out.clear();
    if d.is_nan() || d <= 0.0 {
        return;
    }
    let exempt = Exempt::new(model, settings);
    ws.hash.build(positions, d);
    ws.hash.pairs(positions, d, |a, b| exempt.collides(a, b), out);
}

/// Finds and resolves overlapping marbles at the end of a step of `dt`
/// seconds. `start` holds the positions at the start of the step; vertices
/// with `inv_mass` 0 (pinned or held) are never moved.
pub(crate) fn respond(model: &Model, settings: &MarbleSettings, inv_mass: &[f32], start: &[Vec3], dt: f32, state: &mut State, ws: &mut Workspace) -> MarbleStats {
    let d = 2.0 * settings.radius_m();
    if d.is_nan() || d <= 0.0 {
        return MarbleStats::default(); // not validated: nothing to do
    }
    ws.prepare(model.vertex_count());
    let backing_up = matches!(settings.response, MarbleResponse::BackUp { .. });
    let exempt = Exempt::new(model, settings);
    let keep = |a: u32, b: u32| exempt.collides(a, b);
    ws.list.set_drift(&state.positions);
    let mut rebuilds = 0;
    if !ws.list.covers(&state.positions, d) {
        ws.list.rebuild(&mut ws.hash, &state.positions, d, keep);
        rebuilds = 1;
    }
    ws.list.overlapping(&state.positions, &mut ws.pairs);
    let found = ws.pairs.len() as u32;
    if found == 0 {
        return MarbleStats { rebuilds, ..MarbleStats::default() };
    }
    // The list must also cover the back-up targets: the backed-up positions
    // lie between them and the end positions.
    ws.finder = Finder::List;
    if backing_up {
        let shift = backup::common_displacement(inv_mass, start, &state.positions, ws);
        backup::set_targets(inv_mass, start, &state.positions, shift, ws);
        if !ws.list.covers(&ws.base, d) && rebuilds == 0 {
            ws.list.rebuild(&mut ws.hash, &state.positions, d, keep);
            rebuilds = 1;
        }
        if !ws.list.covers(&ws.base, d) {
            ws.finder = Finder::Hash;
        }
    }
    let positions = &mut state.positions;
    let remaining = match settings.response {
        MarbleResponse::BackUp { max_iterations } => backup::resolve(&exempt, inv_mass, start, positions, max_iterations, d, ws),
        MarbleResponse::Separate { iterations } => separate::resolve(&exempt, inv_mass, start, positions, iterations, d, ws),
    };
    velocity::apply(settings.velocity, inv_mass, dt, &state.positions, &mut state.velocities, ws);
    for &v in &ws.moved_list {
        ws.moved[v as usize] = false;
    }
    MarbleStats { overlapping_pairs: found, moved: ws.moved_list.len() as u32, remaining_pairs: remaining, most_remaining_pairs: remaining, passes: ws.passes, reverted: ws.reverted, rebuilds }
}
