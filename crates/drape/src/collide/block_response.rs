//! The response to one collider that neither moves nor turns, a sphere or
//! a floor (a plane whose normal is +Y), for a block of sixteen vertices at
//! once — the common cases of a cloth draped over a ball or lying on the
//! ground.
//!
//! Lane by lane it does exactly the arithmetic of the per-vertex path
//! (`respond::resolve_vertex` with the shape's `contact` and `apply`, whose
//! frame maps are then plain translations), as one loop over the lanes per
//! response that the compiler vectorises (checked in the assembly); so both
//! paths give the same bits, which the tests check. A lane this path does
//! not settle — a vertex at the very centre of a sphere, or one found inside
//! again after the move while more passes are allowed — is handed back to
//! the per-vertex path, untouched.

use super::ContactStats;
use super::response::Response;
use crate::forces::{LANES, Lane};

/// The shape of a [`BlockCollider`], in the collider's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum BlockShape {
    /// A sphere of this radius [m] about the origin.
    Sphere(f32),
    /// The plane y = 0, solid below.
    Floor,
}

/// One unmoving, unrotated collider and how vertices inside it respond.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BlockCollider {
    /// World position of the collider's origin [m].
    pub origin: [f32; 3],
    pub shape: BlockShape,
    /// The collider's thickness [m]: vertices are kept this far outside.
    pub thickness: f32,
    pub response: Response,
}

/// `contact` for one lane: whether `x` is deeper than `threshold` inside the
/// collider grown by its thickness, the collider-frame surface point, normal
/// and penetration depth; and whether the lane is degenerate (at a sphere's
/// centre, where the per-vertex path picks a direction, or not a number).
#[derive(Clone, Copy)]
struct Contact {
    hit: bool,
    degenerate: bool,
    point: [f32; 3],
    normal: [f32; 3],
    depth: f32,
}

impl BlockCollider {
    #[inline(always)]
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(a > b)` is true for NaN, as the per-vertex path treats it
    fn contact(&self, x: [f32; 3], threshold: f32) -> Contact {
        let th = self.thickness;
        let p = [x[0] - self.origin[0], x[1] - self.origin[1], x[2] - self.origin[2]];
        match self.shape {
            BlockShape::Sphere(r) => {
                // sphere::culls with margin th − threshold, then sphere::project.
                let reach = r + (th - threshold);
                let d2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
                // Not culled (NaN is not culled either: the per-vertex path then takes the centre case).
                let near = !(d2 > reach * reach);
                let d = d2.sqrt();
                let normal = [p[0] / d, p[1] / d, p[2] / d];
                let point = [normal[0] * r, normal[1] * r, normal[2] * r];
                let depth = th - (d - r);
                Contact { hit: near & (depth > threshold), degenerate: near & !(d2 > 0.0), point, normal, depth }
            }
            BlockShape::Floor => {
                // plane::culls with margin th − threshold, then plane::project.
                let near = !(p[1] > th - threshold);
                let depth = th - p[1];
                Contact { hit: near & (depth > threshold), degenerate: false, point: [p[0], 0.0, p[2]], normal: [0.0, 1.0, 0.0], depth }
            }
        }
    }

    /// Resolves the lanes `todo` of the block of end-of-step positions and
    /// velocities `x`, `v` (start-of-step positions `s`) in place, with
    /// `passes` (≥ 1) response passes per vertex, and adds their statistics;
    /// returns the lanes left to the per-vertex path, which it has not touched.
    ///
    /// A function of its own, not inlined, with one loop over the lanes per
    /// response: inlined into the stencil, or with the `match` inside the
    /// loop, the compiler left it scalar or cut the lanes into pieces of 8,
    /// 4, 2 and 1 instead of whole vectors.
    pub fn resolve(&self, todo: u32, passes: u32, s: [&Lane; 3], x: &mut [Lane; 3], v: &mut [Lane; 3], stats: &mut ContactStats) -> u32 {
        resolve_lanes(self, todo, passes, s, x, v, stats)
    }
}

crate::simd::multiversion! {
    #[inline(never)]
    fn resolve_lanes(block: &BlockCollider, todo: u32, passes: u32, s: [&Lane; 3], x: &mut [Lane; 3], v: &mut [Lane; 3], stats: &mut ContactStats) -> u32 => resolve_body
}

/// Per lane of a block: moved position and velocity, and the flags.
struct Outcome {
    x: [Lane; 3],
    v: [Lane; 3],
    /// 1.0 where the lane is in contact, inside again after the move, degenerate; else 0.0.
    hit: Lane,
    again: Lane,
    odd: Lane,
    depth: Lane,
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn resolve_body(isa: impl crate::simd::Isa, block: &BlockCollider, todo: u32, passes: u32, s: [&Lane; 3], x: &mut [Lane; 3], v: &mut [Lane; 3], stats: &mut ContactStats) -> u32 {
    let o = match block.response {
        Response::Stick => block.lanes::<STICK>(0.0, s, x, v),
        Response::Slide => block.lanes::<SLIDE>(0.0, s, x, v),
        Response::Friction(mu) => block.lanes::<FRICTION>(mu, s, x, v),
    };
    let (hit, again, odd) = (isa.mask_nonzero(&o.hit) & todo, isa.mask_nonzero(&o.again), isa.mask_nonzero(&o.odd) & todo);
    let handed_back = odd | if passes > 1 { hit & again } else { 0 };
    let done = hit & !handed_back;
    stats.contacts += done.count_ones();
    if passes == 1 {
        stats.still_inside += (done & again).count_ones();
    }
    // A select in every lane, not a loop over the set bits: its trip count
    // changed from block to block and its branches missed (a fifth of this
    // function's time).
    let mut deepest = stats.max_penetration;
    for l in 0..LANES {
        let take = done & (1 << l) != 0;
        for k in 0..3 {
            x[k][l] = if take { o.x[k][l] } else { x[k][l] };
            v[k][l] = if take { o.v[k][l] } else { v[k][l] };
        }
        deepest = if take { deepest.max(o.depth[l]) } else { deepest };
    }
    stats.max_penetration = deepest;
    handed_back
}

const STICK: u8 = 0;
const SLIDE: u8 = 1;
const FRICTION: u8 = 2;

impl BlockCollider {
    /// The response `KIND` (friction coefficient `mu`) of every lane, in one loop over the lanes.
    #[inline(always)]
    fn lanes<const KIND: u8>(&self, mu: f32, s: [&Lane; 3], x: &[Lane; 3], v: &[Lane; 3]) -> Outcome {
        let mut o = Outcome { x: [[0.0; LANES]; 3], v: [[0.0; LANES]; 3], hit: [0.0; LANES], again: [0.0; LANES], odd: [0.0; LANES], depth: [0.0; LANES] };
        let th = self.thickness;
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        for l in 0..LANES {
            let xl = [x[0][l], x[1][l], x[2][l]];
            let vl = [v[0][l], v[1][l], v[2][l]];
            let sl = [s[0][l], s[1][l], s[2][l]];
            let c = self.contact(xl, 0.0);
            let n = c.normal;
            // Frame::world(point) + n·thickness.
            let surface: [f32; 3] = std::array::from_fn(|k| (self.origin[k] + c.point[k]) + n[k] * th);
            let (target, vel, extra_odd) = match KIND {
                STICK => {
                    let back = self.contact(sl, rounding(sl));
                    let target: [f32; 3] = std::array::from_fn(|k| if back.hit { surface[k] } else { sl[k] });
                    (target, [0.0; 3], back.degenerate)
                }
                SLIDE => (surface, contact_velocity(vl, n, 1.0), false),
                _ => {
                    // The surface is at rest: relative velocity is velocity.
                    let vr = vl;
                    let vn = dot(n, vr);
                    let vt: [f32; 3] = std::array::from_fn(|k| vr[k] - n[k] * vn);
                    let speed = dot(vt, vt).sqrt();
                    let reduce = mu * super::respond::outward(-vn);
                    let d: [f32; 3] = std::array::from_fn(|k| surface[k] - sl[k]);
                    let nd = dot(n, d);
                    let tangential: [f32; 3] = std::array::from_fn(|k| d[k] - n[k] * nd);
                    let all = speed <= reduce && reduce > 0.0;
                    let ratio = if speed > 0.0 { reduce / speed } else { 0.0 };
                    let kept = 1.0 - ratio;
                    let target: [f32; 3] = std::array::from_fn(|k| if all { surface[k] - tangential[k] } else { surface[k] - tangential[k] * ratio });
                    (target, contact_velocity(vl, n, if all { 0.0 } else { kept }), false)
                }
            };
            let after = self.contact(target, rounding(target));
            for k in 0..3 {
                o.x[k][l] = target[k];
                o.v[k][l] = vel[k];
            }
            (o.hit[l], o.again[l], o.depth[l]) = (flag(c.hit), flag(after.hit), c.depth);
            o.odd[l] = flag(c.degenerate | (c.hit & (extra_odd | after.degenerate)));
        }
        o
    }
}

#[inline(always)]
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `respond::rounding`, lane-wise.
#[inline(always)]
fn rounding(x: [f32; 3]) -> f32 {
    let max = |a: f32, b: f32| if a > b { a } else { b };
    2.0 * f32::EPSILON * (1.0 + max(x[0].abs(), max(x[1].abs(), x[2].abs())))
}

/// `respond::contact_velocity` with a surface at rest.
#[inline(always)]
fn contact_velocity(v: [f32; 3], n: [f32; 3], keep: f32) -> [f32; 3] {
    let vr: [f32; 3] = std::array::from_fn(|k| v[k] - 0.0);
    let vn = dot(n, vr);
    let out = super::respond::outward(vn);
    std::array::from_fn(|k| (0.0 + n[k] * out) + (vr[k] - n[k] * vn) * keep)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{Collider, ColliderMotion, ContactQuery, Pose, Shape};
    use crate::{ClothSpec, GridSpec, ModelBuilder};
    use glam::Vec3;

    /// Lanes chosen to reach every branch: outside, grazing, inside, deep,
    /// exactly at the centre, not a number, moving every way, at rest.
    fn block(centre: Vec3, r: f32) -> ([Lane; 3], [Lane; 3], [Lane; 3]) {
        let (mut s, mut x, mut v) = ([[0.0f32; LANES]; 3], [[0.0f32; LANES]; 3], [[0.0f32; LANES]; 3]);
        for l in 0..LANES {
            let dir = Vec3::new((l as f32 * 0.7).sin(), (l as f32 * 1.3).cos(), 0.3 * l as f32 - 2.0).normalize();
            let depth = [1.5, 1.01, 1.0, 0.999, 0.9, 0.5, 0.1, 0.0][l % 8];
            let p = centre + dir * (r * depth);
            let q = p + Vec3::new(0.01 * l as f32, 0.05, -0.02) * if l % 3 == 0 { 0.0 } else { 1.0 };
            // Lane 4 at rest inside; lane 11 inside, leaving along the normal
            // (no tangential speed and no load: no friction).
            let vel = match l {
                4 => Vec3::ZERO,
                11 => dir * 1.5,
                _ => Vec3::new(1.0 - l as f32 * 0.2, -2.0 + 0.3 * l as f32, 0.5),
            };
            for k in 0..3 {
                (x[k][l], s[k][l], v[k][l]) = (p[k], q[k], vel[k]);
            }
        }
        for k in 0..3 {
            x[k][7] = centre[k];
            x[k][13] = f32::NAN;
        }
        (s, x, v)
    }

    #[test]
    fn a_block_at_once_gives_the_bits_of_one_vertex_at_a_time() {
        let (centre, r) = (Vec3::new(0.2, -0.5, 0.1), 0.4);
        for shape in [Shape::Sphere { radius: r }, Shape::Plane] {
            for response in [Response::Slide, Response::Stick, Response::Friction(0.5), Response::Friction(50.0)] {
                for passes in [1, 4] {
                    let c = Collider::new("c", shape.clone(), ColliderMotion::Static(Pose::at(centre)), response, 0.01, "c").unwrap();
                    let model = ModelBuilder::new().cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, 4, 4))).collider(c).build().unwrap();
                    let contacts = ContactQuery::new(&model, &crate::Control::NONE, 0.0, 0.01, passes).unwrap();
                    assert!(contacts.block(0).is_some(), "{shape:?}: a fixed, unrotated one takes the block path");
                    let (s, x0, v0) = block(centre, r);
                    let (mut x, mut v) = (x0, v0);
                    let mut stats = ContactStats::default();
                    // The block collider itself, on every lane (NaN included, which `candidates` never passes on).
                    let back = contacts.block(0).unwrap().resolve(u32::MAX >> 16, passes, [&s[0], &s[1], &s[2]], &mut x, &mut v, &mut stats);
                    if let Shape::Sphere { .. } = shape {
                        assert!(back & (1 << 7) != 0 && back & (1 << 13) != 0, "{response:?}: the centre and NaN lanes go back, {back:b}");
                    }
                    assert!(stats.contacts >= 6, "{shape:?}, {response:?}: the block settled only {} lanes", stats.contacts);
                    let mut want = ContactStats::default();
                    for l in 0..LANES {
                        let lane = |a: &[Lane; 3]| Vec3::new(a[0][l], a[1][l], a[2][l]);
                        let (mut xs, mut vs) = (lane(&x0), lane(&v0));
                        contacts.resolve(lane(&s), &mut xs, &mut vs, &mut want);
                        let bits = |p: Vec3| p.to_array().map(f32::to_bits);
                        if back & (1 << l) != 0 {
                            assert_eq!((bits(lane(&x)), bits(lane(&v))), (bits(lane(&x0)), bits(lane(&v0))), "lane {l} handed back untouched");
                            // What the caller then does for it.
                            let (mut xb, mut vb) = (lane(&x0), lane(&v0));
                            contacts.resolve(lane(&s), &mut xb, &mut vb, &mut stats);
                        } else {
                            assert_eq!((bits(lane(&x)), bits(lane(&v))), (bits(xs), bits(vs)), "{shape:?}, {response:?}, {passes} passes, lane {l}");
                        }
                    }
                    assert_eq!(stats, want, "{shape:?}, {response:?}, {passes} passes");
                    assert!(want.contacts >= 6, "{shape:?}, {response:?}: many lanes are inside, {want:?}");
                }
            }
        }
    }

    /// A turned or moving plane or sphere, and other shapes, keep the per-vertex path.
    #[test]
    fn only_fixed_unrotated_spheres_and_floors_take_the_block_path() {
        let turned = Pose::new(Vec3::ZERO, glam::Quat::from_rotation_x(0.3));
        let moving = ColliderMotion::Velocity { start: Pose::IDENTITY, linear: Vec3::new(0.0, 1e-6, 0.0), angular: Vec3::ZERO };
        for (shape, motion, block) in [
            (Shape::Plane, ColliderMotion::Static(Pose::IDENTITY), true),
            (Shape::Plane, ColliderMotion::Static(turned), false),
            (Shape::Plane, moving.clone(), false),
            (Shape::Sphere { radius: 0.2 }, moving, false),
            (Shape::Box { half_extents: Vec3::splat(0.1) }, ColliderMotion::Static(Pose::IDENTITY), false),
        ] {
            let c = Collider::new("c", shape.clone(), motion, Response::Slide, 0.0, "c").unwrap();
            let model = ModelBuilder::new().cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, 4, 4))).collider(c).build().unwrap();
            let contacts = ContactQuery::new(&model, &crate::Control::NONE, 0.0, 0.01, 4).unwrap();
            assert_eq!(contacts.block(0).is_some(), block, "{shape:?}");
        }
    }
}
