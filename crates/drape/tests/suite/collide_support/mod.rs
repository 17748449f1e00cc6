//! Shared helpers of the collide_* integration tests: a small seeded random
//! generator, cloth models over colliders, and geometry oracles written
//! independently of the library (signed distance functions, brute-force
//! closest points on triangles, the generalised winding number).

use drape::collide::{Collider, ColliderMotion, Pose, Response, Shape};
use drape::*;

/// SplitMix64: deterministic and dependency-free.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        let u = (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
        lo + (hi - lo) * u
    }
    pub fn vec(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
    /// Uniform in the box [-h, h].
    pub fn in_box(&mut self, h: Vec3) -> Vec3 {
        Vec3::new(self.range(-h.x, h.x), self.range(-h.y, h.y), self.range(-h.z, h.z))
    }
    /// A random unit vector.
    pub fn dir(&mut self) -> Vec3 {
        loop {
            let v = self.vec(-1.0, 1.0);
            let l = v.length();
            if l > 0.1 && l <= 1.0 {
                return v / l;
            }
        }
    }
}

/// A square grid cloth of side `size` [m] with `n` × `n` vertices, centred
/// above `centre`, horizontal, front face up.
pub fn square(size: f32, n: u32, centre: Vec3) -> ClothSpec {
    let mut g = GridSpec::new(size, size, n, n);
    g.origin += centre;
    ClothSpec::grid(g)
}

/// The notes' figure: a square cloth pinned at the two corners of one edge.
pub fn pinned_at_two_corners(cloth: ClothSpec) -> ClothSpec {
    cloth.with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0, Corner::INJ0]))])
}

pub fn collider(shape: Shape, pose: Pose, response: Response) -> Collider {
    Collider::fixed("obj", shape, pose, response, "collider[0]").unwrap()
}

pub fn moving(shape: Shape, motion: ColliderMotion, response: Response, thickness: f32) -> Collider {
    Collider::new("obj", shape, motion, response, thickness, "collider[0]").unwrap()
}

pub fn model(cloth: ClothSpec, colliders: Vec<Collider>) -> Model {
    colliders.into_iter().fold(ModelBuilder::new().cloth(cloth), |b, c| b.collider(c)).build().unwrap()
}

/// Deepest penetration of any vertex into any collider (grown by its
/// thickness) at the state's time [m]; ≤ 0 when nothing is inside.
pub fn deepest(model: &Model, state: &State) -> f32 {
    let mut worst = f32::NEG_INFINITY;
    for c in model.colliders() {
        for (i, &x) in state.positions.iter().enumerate() {
            if !model.is_pinned(i) {
                worst = worst.max(c.penetration(x, state.time));
            }
        }
    }
    worst
}

/// Steps `steps` times; after every step asserts no vertex is deeper than
/// `tol` inside a collider and none is reported still inside. Returns the
/// largest contact count seen (so a test can check contact happened).
pub fn run_checked(model: &Model, state: &mut State, dt: f32, steps: u32, tol: f32) -> u32 {
    let mut solver = Solver::new(model, SolverSettings::default());
    let mut most = 0;
    for k in 0..steps {
        let r = solver.step(model, state, &Control::NONE, dt).unwrap();
        let d = deepest(model, state);
        assert!(d <= tol, "step {k}: a vertex is {d:e} m inside a collider");
        assert_eq!(r.contacts.still_inside, 0, "step {k}");
        most = most.max(r.contacts.contacts);
    }
    most
}

// ----- oracles -----

pub fn sdf_box(h: Vec3, p: Vec3) -> f32 {
    let q = p.abs() - h;
    q.max(Vec3::ZERO).length() + q.max_element().min(0.0)
}

pub fn sdf_cylinder(r: f32, hh: f32, p: Vec3) -> f32 {
    let d = glam::Vec2::new(glam::Vec2::new(p.x, p.z).length() - r, p.y.abs() - hh);
    d.max_element().min(0.0) + d.max(glam::Vec2::ZERO).length()
}

pub fn sdf_capsule(r: f32, hh: f32, p: Vec3) -> f32 {
    (p - Vec3::new(0.0, p.y.clamp(-hh, hh), 0.0)).length() - r
}

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5), in f64.
pub fn closest_on_triangle(p: glam::DVec3, a: glam::DVec3, b: glam::DVec3, c: glam::DVec3) -> glam::DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Distance from p to the closest of all triangles, by brute force.
pub fn brute_distance(positions: &[Vec3], triangles: &[[u32; 3]], p: Vec3) -> f64 {
    let p = p.as_dvec3();
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize].as_dvec3());
            (closest_on_triangle(p, a, b, c) - p).length()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Generalised winding number of a closed mesh around p (van Oosterom and
/// Strackee's solid angle of each triangle, summed, over 4π): ≈1 inside, ≈0 outside.
pub fn winding_number(positions: &[Vec3], triangles: &[[u32; 3]], p: Vec3) -> f64 {
    let p = p.as_dvec3();
    let total: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize].as_dvec3() - p);
            let (la, lb, lc) = (a.length(), b.length(), c.length());
            let num = a.dot(b.cross(c));
            let den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
            2.0 * num.atan2(den)
        })
        .sum();
    total / (4.0 * std::f64::consts::PI)
}
