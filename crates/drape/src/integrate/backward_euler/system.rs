//! The linear system of one backward Euler step, A·Δv = b, as rows of
//! vertex blocks, cut into fixed chunks of vertices so that every product
//! and sum is made in the same order whatever the thread count.
//!
//! For a spring from i to j with direction n, length l, rest length l₀,
//! stiffness k and dashpot c, the force on i is linearised as
//! G·(x_j − x_i) + c·n·nᵀ·(v_j − v_i), with the stiffness Jacobian
//! G = k·n·nᵀ + α·(I − n·nᵀ) and α = k·max(0, 1 − l₀/l): the transverse
//! term of a compressed spring is negative and is clamped to 0 (Choi & Ko
//! 2002), which keeps A symmetric positive definite. The coupling block of
//! i and j is B = h·c·n·nᵀ + h²·G = β·n·nᵀ + γ·I.

use crate::collide::{ContactQuery, Response, Touch};
use crate::model::Model;
use crate::spring_law::{inv_sqrt, length_squared};
use glam::{Mat3, Vec3};

/// Vertices per chunk: the unit of parallel work and of the sums' order.
pub(super) const CHUNK: usize = 1024;

/// A vertex this close to a surface at the start of a step rests on it [m]:
/// well above the rounding of the response, which leaves vertices exactly
/// on the surface, and well below a step's motion.
const CONTACT_MARGIN: f32 = 1e-4;

/// The coupling block B = β·n·nᵀ + γ·I of one row entry.
#[derive(Debug, Clone, Copy, Default)]
struct Coupling {
    n: Vec3,
    beta: f32,
    gamma: f32,
}

impl Coupling {
    /// B as a matrix.
    fn block(&self) -> Mat3 {
        outer(self.n) * self.beta + Mat3::from_diagonal(Vec3::splat(self.gamma))
    }

    #[inline(always)]
    fn times(&self, p: Vec3) -> Vec3 {
        let n = self.n;
        let s = self.beta * (n.x * p.x + n.y * p.y + n.z * p.z);
        Vec3::new(n.x * s + self.gamma * p.x, n.y * s + self.gamma * p.y, n.z * s + self.gamma * p.z)
    }
}

/// n·nᵀ.
#[inline]
fn outer(n: Vec3) -> Mat3 {
    Mat3::from_cols(n * n.x, n * n.y, n * n.z)
}

/// What constrains a vertex's velocity change in the solve (Baraff &
/// Witkin's filter).
#[derive(Debug, Clone, Copy)]
enum Constraint {
    /// Pinned or held by the control: Δv is 0.
    Kinematic,
    /// A contact friction holds: it moves with its surface.
    Held(Touch),
    /// Resting on a surface: its normal velocity is the surface's.
    Surface(Touch),
    Free,
}

/// The rows of one chunk of vertices, and the conjugate gradient vectors
/// that belong to them.
#[derive(Debug, Clone, Default)]
pub(super) struct Rows {
    /// First vertex of the chunk.
    first: usize,
    /// Entries of the chunks before this one: its entries' global numbering starts here.
    entry_base: usize,
    /// Where each row's entries start in `other`, `spring` and `coupling`; one more than rows.
    offsets: Vec<u32>,
    /// The vertex at the spring's other end.
    other: Vec<u32>,
    spring: Vec<u32>,
    coupling: Vec<Coupling>,
    /// A's diagonal blocks.
    diag: Vec<Mat3>,
    /// False for kinematic vertices (pinned or held).
    free: Vec<bool>,
    /// The surface a free vertex rests on and presses into: its velocity
    /// along the normal is the surface's (a filtered constraint).
    contact: Vec<Option<Touch>>,
    /// Contacts whose friction holds them: they move with their surface in
    /// every direction (the step's second solve).
    stuck: Vec<bool>,
    /// How many are.
    pub contacts: u32,
    /// How many contacts the last [`Self::stick`] marked held.
    pub newly_held: u32,
    /// The block Jacobi preconditioner: the inverse diagonal blocks; zero
    /// for kinematic vertices, whose Δv is 0 (the filter).
    pre: Vec<Mat3>,
    /// Right-hand side [N·s], 0 for kinematic vertices.
    b: Vec<Vec3>,
    /// Solution Δv [m/s], residual [N·s] and preconditioned residual.
    x: Vec<Vec3>,
    r: Vec<Vec3>,
    pub z: Vec<Vec3>,
    /// The chunk's part of the last pass's two sums.
    pub sums: [f64; 2],
}

impl Rows {
    /// Every chunk's rows: the springs of each vertex in spring order.
    pub fn for_model(model: &Model) -> Vec<Rows> {
        let n = model.vertex_count();
        let s = model.springs();
        let mut per_vertex: Vec<Vec<(u32, u32)>> = vec![Vec::new(); n];
        for k in 0..s.len() {
            per_vertex[s.a[k] as usize].push((k as u32, s.b[k]));
            per_vertex[s.b[k] as usize].push((k as u32, s.a[k]));
        }
        let mut entry_base = 0;
        (0..n.div_ceil(CHUNK))
            .map(|c| {
                let first = c * CHUNK;
                let len = CHUNK.min(n - first);
                let mut rows = Rows { first, entry_base, offsets: vec![0], ..Rows::default() };
                for links in &per_vertex[first..first + len] {
                    for &(k, j) in links {
                        rows.spring.push(k);
                        rows.other.push(j);
                    }
                    rows.offsets.push(rows.other.len() as u32);
                }
                rows.coupling = vec![Coupling::default(); rows.other.len()];
                for v in [&mut rows.b, &mut rows.x, &mut rows.r, &mut rows.z] {
                    *v = vec![Vec3::ZERO; len];
                }
                rows.diag = vec![Mat3::ZERO; len];
                rows.pre = vec![Mat3::ZERO; len];
                rows.free = vec![false; len];
                rows.contact = vec![None; len];
                rows.stuck = vec![false; len];
                entry_base += rows.other.len();
                rows
            })
            .collect()
    }

    pub fn len(&self) -> usize {
        self.b.len()
    }

    /// Fills A and b = h·f₀ + h²·K·v₀ for the step of `h` seconds from `x`, `v`
    /// with forces `f` [N]; vertices with `inv_mass` 0 are kinematic. Sums
    /// b·b and the free vertices' Σm² [kg²].
    pub fn assemble(&mut self, model: &Model, inv_mass: &[f32], h: f32, x: &[Vec3], v: &[Vec3], f: &[Vec3]) {
        let s = model.springs();
        let drag = model.forces().drag;
        let h2 = h * h;
        self.sums = [0.0; 2];
        // Contacts are found anew each step, and only where colliders are in force.
        self.contacts = 0;
        self.contact.fill(None);
        self.stuck.fill(false);
        for r in 0..self.len() {
            let i = self.first + r;
            let mut diag = Mat3::from_diagonal(Vec3::splat(model.mass()[i] * h.mul_add(drag, 1.0)));
            let mut rhs = h * f[i];
            for e in self.offsets[r] as usize..self.offsets[r + 1] as usize {
                let (j, k) = (self.other[e] as usize, self.spring[e] as usize);
                let d = x[j] - x[i];
                let inv = inv_sqrt(length_squared(d.to_array()));
                let n = d * inv;
                let stiffness = s.stiffness[k];
                let alpha = if inv > 0.0 { stiffness * (1.0 - s.rest[k] * inv).max(0.0) } else { 0.0 };
                let (along, gamma) = (h2 * (stiffness - alpha), h2 * alpha);
                let c = Coupling { n, beta: h.mul_add(s.damping[k], along), gamma };
                let u = v[j] - v[i];
                rhs += n * (along * n.dot(u)) + gamma * u;
                diag += c.block();
                self.coupling[e] = c;
            }
            let free = inv_mass[i] != 0.0;
            self.free[r] = free;
            self.diag[r] = diag;
            self.pre[r] = if free { diag.inverse() } else { Mat3::ZERO };
            self.b[r] = if free { rhs } else { Vec3::ZERO };
            if free {
                self.sums[0] += rhs.length_squared() as f64;
                self.sums[1] += (model.mass()[i] as f64).powi(2);
            }
        }
    }

    /// q = A·p on this chunk's rows (0 on kinematic rows); returns p·q over them.
    pub fn times(&self, p: &[Vec3], q: &mut [Vec3]) -> f64 {
        let mut dot = 0.0f64;
        for (r, q) in q.iter_mut().enumerate() {
            if !self.free[r] {
                *q = Vec3::ZERO;
                continue;
            }
            let i = self.first + r;
            let (lo, hi) = (self.offsets[r] as usize, self.offsets[r + 1] as usize);
            // Two sums, even and odd entries, so consecutive entries do not wait on each other.
            let (mut even, mut odd) = (Vec3::ZERO, Vec3::ZERO);
            let (cs, os) = (&self.coupling[lo..hi], &self.other[lo..hi]);
            for (c, o) in cs.chunks_exact(2).zip(os.chunks_exact(2)) {
                even += c[0].times(p[o[0] as usize]);
                odd += c[1].times(p[o[1] as usize]);
            }
            if cs.len() % 2 == 1 {
                even += cs[cs.len() - 1].times(p[os[os.len() - 1] as usize]);
            }
            let y = self.diag[r] * p[i] - (even + odd);
            *q = y;
            dot += p[i].dot(y) as f64;
        }
        dot
    }

    /// What constrains the velocity of the chunk's vertex `r` in the solve.
    #[inline]
    fn constraint(&self, r: usize) -> Constraint {
        match (self.free[r], self.contact[r]) {
            (false, _) => Constraint::Kinematic,
            (true, Some(t)) if self.stuck[r] => Constraint::Held(t),
            (true, Some(t)) => Constraint::Surface(t),
            (true, None) => Constraint::Free,
        }
    }

    /// `v` with the constrained parts removed: all of it for a kinematic or
    /// held vertex, the normal part for one resting on a surface.
    #[inline]
    fn filter(&self, r: usize, v: Vec3) -> Vec3 {
        match self.constraint(r) {
            Constraint::Kinematic | Constraint::Held(_) => Vec3::ZERO,
            Constraint::Surface(t) => v - t.normal * t.normal.dot(v),
            Constraint::Free => v,
        }
    }

    /// Finds the free vertices that rest on a surface at the start of the
    /// step (within [`CONTACT_MARGIN`], or through a triangle of theirs,
    /// `resting`) and that their start-of-step forces `f` [N] and
    /// velocities `v` would push into it; counts them.
    pub fn find_contacts(&mut self, model: &Model, query: &ContactQuery, resting: Option<&[Option<Touch>]>, h: f32, x: &[Vec3], v: &[Vec3], f: &[Vec3]) {
        let mut count = 0;
        for r in 0..self.len() {
            let i = self.first + r;
            if !self.free[r] {
                continue;
            }
            // Its own contact, or else the one of a triangle of it, whichever it presses into.
            let pressed = |t: &Touch| t.normal.dot(v[i] + (h / model.mass()[i]) * f[i] - t.velocity) < 0.0;
            let through_triangle = resting.and_then(|all| all[i]);
            if let Some(t) = query.touching(x[i], CONTACT_MARGIN).filter(pressed).or(through_triangle.filter(pressed)) {
                self.contact[r] = Some(t);
                count += 1;
                // The inverse of the filtered block S·D·S on the tangent plane
                // (S·D⁻¹·S would overshoot where D couples normal and tangent).
                let nn = outer(t.normal);
                let s = Mat3::IDENTITY - nn;
                let d = self.diag[r];
                self.pre[r] = s * (s * d * s + nn * d.diagonal().element_sum()).inverse() * s;
            }
        }
        self.contacts = count;
    }

    /// Sets Δv to its constrained part: the surface's normal velocity
    /// relative to `v0` for a vertex in contact, 0 elsewhere.
    pub fn prescribe(&mut self, v0: &[Vec3]) {
        for k in 0..self.len() {
            let i = self.first + k;
            self.x[k] = match self.constraint(k) {
                Constraint::Held(t) => t.velocity - v0[i],
                Constraint::Surface(t) => t.normal * t.normal.dot(t.velocity - v0[i]),
                Constraint::Kinematic | Constraint::Free => Vec3::ZERO,
            };
        }
    }

    /// Starts the iteration from the prescribed Δv, with `q` = A·Δv when some
    /// of it is not 0: r = S·(b − q); sums r·r (second).
    pub fn start(&mut self, q: Option<&[Vec3]>) {
        let mut rr = 0.0f64;
        for k in 0..self.len() {
            let b = match q {
                Some(q) => self.b[k] - q[self.first + k],
                None => self.b[k],
            };
            self.r[k] = self.filter(k, b);
            rr += self.r[k].length_squared() as f64;
        }
        self.sums = [0.0, rr];
    }

    /// The block Jacobi preconditioner: z = S·D⁻¹·r; sums r·z (first).
    pub fn jacobi(&mut self) {
        let mut rz = 0.0f64;
        for k in 0..self.len() {
            self.z[k] = self.filter(k, self.pre[k] * self.r[k]);
            rz += self.r[k].dot(self.z[k]) as f64;
        }
        self.sums[0] = rz;
    }

    /// z from the chunk of a preconditioned vector `z` (global); sums r·z (first).
    pub fn take_z(&mut self, z: &[Vec3]) {
        let mut rz = 0.0f64;
        for k in 0..self.len() {
            self.z[k] = z[self.first + k];
            rz += self.r[k].dot(self.z[k]) as f64;
        }
        self.sums[0] = rz;
    }

    /// This chunk's residual into `r` (its part of a global vector).
    pub fn copy_residual(&self, r: &mut [Vec3]) {
        r.copy_from_slice(&self.r);
    }

    /// The chunk's part of a damped block Jacobi sweep on a global vector:
    /// z += ω·S·D⁻¹·(r − S·q), `q` = A·z (none when z is 0).
    pub fn smooth(&self, omega: f32, r: &[Vec3], q: Option<&[Vec3]>, z: &mut [Vec3]) {
        for (k, z) in z.iter_mut().enumerate() {
            let i = self.first + k;
            let res = match q {
                Some(q) => r[i] - self.filter(k, q[i]),
                None => r[i],
            };
            *z += self.filter(k, omega * (self.pre[k] * res));
        }
    }

    /// The chunk's part of t = r − S·q (`q` = A·z).
    pub fn residual(&self, r: &[Vec3], q: &[Vec3], t: &mut [Vec3]) {
        for (k, t) in t.iter_mut().enumerate() {
            let i = self.first + k;
            *t = r[i] - self.filter(k, q[i]);
        }
    }

    /// The filter S of each of the chunk's vertices as a matrix, into `s`.
    pub fn projectors(&self, s: &mut [Mat3]) {
        for (k, s) in s.iter_mut().enumerate() {
            *s = match self.constraint(k) {
                Constraint::Kinematic | Constraint::Held(_) => Mat3::ZERO,
                Constraint::Surface(t) => Mat3::IDENTITY - outer(t.normal),
                Constraint::Free => Mat3::IDENTITY,
            };
        }
    }

    /// The blocks of A' = S·A·S + (I − S)·M (the filtered system, with the
    /// filtered-out directions kept positive definite by the masses), handed to
    /// `add(i, entry, block)`: `entry` the global number of an off-diagonal
    /// entry of row i, or `None` for its diagonal. `s` holds every vertex's S.
    pub fn filtered_blocks(&self, model: &Model, s: &[Mat3], mut add: impl FnMut(usize, Option<usize>, Mat3)) {
        for r in 0..self.len() {
            let i = self.first + r;
            let si = s[i];
            let m = model.mass()[i];
            add(i, None, si * self.diag[r] * si + (Mat3::IDENTITY - si) * m);
            for e in self.offsets[r] as usize..self.offsets[r + 1] as usize {
                let b = self.coupling[e].block();
                add(i, Some(self.entry_base + e), -(si * b * s[self.other[e] as usize]));
            }
        }
    }

    /// The chunk's entries in their global order: (row vertex, other vertex, spring).
    pub fn links(&self) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        (0..self.len()).flat_map(move |r| (self.offsets[r] as usize..self.offsets[r + 1] as usize).map(move |e| (self.first + r, self.other[e] as usize, self.spring[e] as usize)))
    }

    /// The chunk's part of x += α·p, r −= α·S·q; sums r·r (second).
    pub fn update(&mut self, alpha: f32, p: &[Vec3], q: &[Vec3]) {
        let mut rr = 0.0f64;
        for k in 0..self.len() {
            let i = self.first + k;
            self.x[k] += alpha * p[i];
            let dq = self.filter(k, alpha * q[i]);
            self.r[k] -= dq;
            rr += self.r[k].length_squared() as f64;
        }
        self.sums = [0.0, rr];
    }

    /// This chunk's Δv into `p`.
    pub fn copy_solution(&self, p: &mut [Vec3]) {
        p.copy_from_slice(&self.x);
    }

    /// How much of its tangential velocity relative to its surface a contact
    /// keeps after friction: none when it sticks. `v` is its new velocity,
    /// `q` = A·Δv (the normal impulse the constraint applied is n·(q − b)).
    fn friction(&self, model: &Model, k: usize, t: &Touch, v: Vec3, q: &[Vec3]) -> f32 {
        let i = self.first + k;
        let vr = v - t.velocity;
        let tangential = vr - t.normal * t.normal.dot(vr);
        match t.response {
            Response::Stick => 0.0,
            Response::Slide => 1.0,
            Response::Friction(mu) => {
                let impulse = t.normal.dot(q[i] - self.b[k]).max(0.0);
                let (reduce, speed) = (mu * impulse / model.mass()[i], tangential.length());
                if speed <= reduce { 0.0 } else { 1.0 - reduce / speed }
            }
        }
    }

    /// Marks the contacts that friction holds after a solve (`q` = A·Δv,
    /// `v0` the start-of-step velocities), so that the next solve moves them
    /// with their surfaces and their neighbours see them held; counts them.
    pub fn stick(&mut self, model: &Model, v0: &[Vec3], q: &[Vec3]) {
        let mut count = 0;
        for k in 0..self.len() {
            let Some(t) = self.contact[k] else { continue };
            if !self.stuck[k] && self.friction(model, k, &t, v0[self.first + k] + self.x[k], q) == 0.0 {
                self.stuck[k] = true;
                self.pre[k] = Mat3::ZERO;
                count += 1;
            }
        }
        self.newly_held = count;
    }

    /// The new velocities v₀ + Δv of the chunk into `v`, each sliding
    /// contact then slowed along its surface by its response, Coulomb
    /// friction bounded by the normal impulse n·(A·Δv − b) the constraint
    /// applied (`q` = A·Δv, when some vertex is in contact). Stuck contacts
    /// already move with their surfaces.
    pub fn velocities(&self, model: &Model, q: Option<&[Vec3]>, v: &mut [Vec3]) {
        for (k, v) in v.iter_mut().enumerate() {
            *v += self.x[k];
            let (Some(t), Some(q)) = (self.contact[k], q) else { continue };
            if self.stuck[k] {
                continue;
            }
            let keep = self.friction(model, k, &t, *v, q);
            let vr = *v - t.velocity;
            let vn = t.normal.dot(vr);
            *v = t.velocity + t.normal * vn + (vr - t.normal * vn) * keep;
        }
    }
}
