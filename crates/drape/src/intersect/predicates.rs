//! Exact orientation predicates on f32 points. Each is first evaluated in
//! f64 with an error bound far above the worst rounding (Shewchuk's bounds are
//! 7.8·10⁻¹⁶ and 3.3·10⁻¹⁶ of the permanent; we use 10⁻¹⁴); only when the
//! value is within that bound of zero is it recomputed exactly with
//! expansions. The sign returned is therefore always the sign of the exact
//! determinant of the f32 inputs.

use super::expansion::{Expansion, difference};
use glam::Vec3;

const ERR_3D: f64 = 1e-14;
const ERR_2D: f64 = 1e-14;

/// The terms of a [`difference`].
fn terms(x: &([f64; 2], usize)) -> &[f64] {
    &x.0[..x.1]
}

/// Sign of det[a − d, b − d, c − d]: positive when d lies below the plane of
/// a, b, c seen with a → b → c counter-clockwise (Shewchuk's convention),
/// 0 when the four points are coplanar.
pub fn orient3d(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> i8 {
    let (a, b, c, d) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3(), d.as_dvec3());
    let (u, v, w) = (a - d, b - d, c - d);
    let m1 = v.y * w.z - v.z * w.y;
    let m2 = v.z * w.x - v.x * w.z;
    let m3 = v.x * w.y - v.y * w.x;
    let det = u.x * m1 + u.y * m2 + u.z * m3;
    let perm = u.x.abs() * ((v.y * w.z).abs() + (v.z * w.y).abs())
        + u.y.abs() * ((v.z * w.x).abs() + (v.x * w.z).abs())
        + u.z.abs() * ((v.x * w.y).abs() + (v.y * w.x).abs());
    if det.abs() > ERR_3D * perm {
        return if det > 0.0 { 1 } else { -1 };
    }
    if perm == 0.0 {
        // Every product has a factor that is exactly 0 (a difference of f32
        // values is 0 only when they are equal, and products of them never
        // underflow in f64): a flat cloth in a coordinate plane.
        return 0;
    }
    let u = [difference(a.x, d.x), difference(a.y, d.y), difference(a.z, d.z)];
    let v = [difference(b.x, d.x), difference(b.y, d.y), difference(b.z, d.z)];
    let w = [difference(c.x, d.x), difference(c.y, d.y), difference(c.z, d.z)];
    let t = terms;
    let mut e = Expansion::default();
    // det = Σ over the permutations (i, j, k) of sign · u_i · v_j · w_k.
    for (i, j, k, s) in [(0, 1, 2, 1.0), (1, 2, 0, 1.0), (2, 0, 1, 1.0), (0, 2, 1, -1.0), (1, 0, 2, -1.0), (2, 1, 0, -1.0)] {
        e.add_product(&[t(&u[i]), t(&v[j]), t(&w[k])], s);
    }
    e.sign()
}

/// Sign of (a − c) × (b − c) in the plane: positive when a, b, c turn
/// counter-clockwise, 0 when they are collinear.
pub fn orient2d(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> i8 {
    let f = |p: [f32; 2]| [p[0] as f64, p[1] as f64];
    let (a, b, c) = (f(a), f(b), f(c));
    let l = (a[0] - c[0]) * (b[1] - c[1]);
    let r = (a[1] - c[1]) * (b[0] - c[0]);
    let det = l - r;
    if det.abs() > ERR_2D * (l.abs() + r.abs()) {
        return if det > 0.0 { 1 } else { -1 };
    }
    if l == 0.0 && r == 0.0 {
        return 0; // both products have an exact zero factor (see orient3d)
    }
    let (ax, ay) = (difference(a[0], c[0]), difference(a[1], c[1]));
    let (bx, by) = (difference(b[0], c[0]), difference(b[1], c[1]));
    let t = terms;
    let mut e = Expansion::default();
    e.add_product(&[t(&ax), t(&by)], 1.0);
    e.add_product(&[t(&ay), t(&bx)], -1.0);
    e.sign()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact integer determinant for points with integer coordinates.
    fn orient3d_int(p: [[i64; 3]; 4]) -> i8 {
        let s = |a: [i64; 3], b: [i64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]].map(|x| x as i128);
        let (u, v, w) = (s(p[0], p[3]), s(p[1], p[3]), s(p[2], p[3]));
        let det = u[0] * (v[1] * w[2] - v[2] * w[1]) + u[1] * (v[2] * w[0] - v[0] * w[2]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
        det.signum() as i8
    }

    #[test]
    fn agrees_with_integer_arithmetic_on_near_degenerate_points() {
        // Large integer coordinates (exact in f32 up to 2^24) on and near a plane.
        let mut seed = 12345u64;
        let mut rnd = |m: i64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 33) as i64 % (2 * m + 1)) - m
        };
        for _ in 0..2000 {
            let big = 1 << 22;
            let (a, b, c) = ([rnd(big), rnd(big), rnd(big)], [rnd(big), rnd(big), rnd(big)], [rnd(big), rnd(big), rnd(big)]);
            // d = a + s(b − a) + t(c − a) + small offset: coplanar when the offset is 0.
            let (s, t, off) = (rnd(3), rnd(3), rnd(1));
            let d: [i64; 3] = std::array::from_fn(|k| a[k] + s * (b[k] - a[k]) + t * (c[k] - a[k]) + if k == 0 { off } else { 0 });
            if d.iter().any(|x| x.abs() >= 1 << 24) {
                continue;
            }
            let v = |p: [i64; 3]| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32);
            assert_eq!(orient3d(v(a), v(b), v(c), v(d)), orient3d_int([a, b, c, d]), "{a:?} {b:?} {c:?} {d:?}");
        }
    }

    #[test]
    fn orient2d_sees_exact_collinearity() {
        let a = [0.1f32, 0.1];
        let b = [0.3f32, 0.3];
        let c = [0.7f32, 0.7];
        // All three lie on y = x exactly (same f32 in both coordinates).
        assert_eq!(orient2d(a, b, c), 0);
        assert_eq!(orient2d(a, b, [0.7, f32::from_bits(0.7f32.to_bits() + 1)]), 1);
        assert_eq!(orient2d(a, b, [0.7, f32::from_bits(0.7f32.to_bits() - 1)]), -1);
    }
}
