//! Closest points and distances between the features of triangles
//! (point–triangle, segment–segment, and what is built from them), in f64 so
//! that the only rounding the guarantee has to allow for is the storing of
//! positions in f32.

use glam::DVec3;

/// The point of triangle `t` closest to `p`, and its barycentric weights.
/// A degenerate triangle (a segment or a point) answers its closest edge point.
pub(crate) fn closest_on_triangle(p: DVec3, t: [DVec3; 3]) -> (DVec3, [f64; 3]) {
    let [a, b, c] = t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, [1.0, 0.0, 0.0]);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, [1.0 - v, v, 0.0]);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, [0.0, 1.0 - w, w]);
    }
    let sum = va + vb + vc;
    if !(sum > 0.0 && sum.is_finite()) {
        return closest_on_edges(p, t);
    }
    let (v, w) = (vb / sum, vc / sum);
    (a + ab * v + ac * w, [1.0 - v - w, v, w])
}

/// The closest point to `p` on the three edges of `t`.
fn closest_on_edges(p: DVec3, t: [DVec3; 3]) -> (DVec3, [f64; 3]) {
    let mut best = (t[0], [1.0, 0.0, 0.0]);
    let mut best_d = f64::INFINITY;
    for k in 0..3 {
        let (i, j) = (k, (k + 1) % 3);
        let s = closest_on_segment(p, t[i], t[j]);
        let q = t[i] + (t[j] - t[i]) * s;
        let d = (p - q).length_squared();
        if d < best_d {
            let mut w = [0.0; 3];
            w[i] = 1.0 - s;
            w[j] = s;
            best = (q, w);
            best_d = d;
        }
    }
    best
}

/// The parameter s ∈ [0, 1] of the point a + s(b − a) closest to `p`.
pub(crate) fn closest_on_segment(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let l = ab.length_squared();
    if l > 0.0 { ((p - a).dot(ab) / l).clamp(0.0, 1.0) } else { 0.0 }
}

/// The closest points of segments p1q1 and p2q2: parameters (s, t) ∈ [0, 1]²
/// of p1 + s(q1 − p1) and p2 + t(q2 − p2). Parallel and degenerate segments
/// answer one of their closest pairs.
pub(crate) fn closest_between_segments(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> (f64, f64) {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    if a <= 0.0 && e <= 0.0 {
        return (0.0, 0.0);
    }
    if a <= 0.0 {
        return (0.0, (f / e).clamp(0.0, 1.0));
    }
    let c = d1.dot(r);
    if e <= 0.0 {
        return ((-c / a).clamp(0.0, 1.0), 0.0);
    }
    let b = d1.dot(d2);
    let denom = a * e - b * b;
    let mut s = if denom > 1e-12 * a * e { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
    let mut t = (b * s + f) / e;
    if t < 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    (s, t)
}

/// Distance between segments p1q1 and p2q2.
pub(crate) fn segment_segment(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> f64 {
    let (s, t) = closest_between_segments(p1, q1, p2, q2);
    (p1 + (q1 - p1) * s).distance(p2 + (q2 - p2) * t)
}

/// Distance from `p` to triangle `t`.
pub(crate) fn point_triangle(p: DVec3, t: [DVec3; 3]) -> f64 {
    p.distance(closest_on_triangle(p, t).0)
}

/// Distance between segment ab and triangle `t` (0 when they meet).
pub(crate) fn segment_triangle(a: DVec3, b: DVec3, t: [DVec3; 3]) -> f64 {
    if segment_crosses(a, b, t) {
        return 0.0;
    }
    let mut d = point_triangle(a, t).min(point_triangle(b, t));
    for k in 0..3 {
        d = d.min(segment_segment(a, b, t[k], t[(k + 1) % 3]));
    }
    d
}

/// Distance between two triangles (0 when they meet).
pub(crate) fn triangle_triangle(t: [DVec3; 3], u: [DVec3; 3]) -> f64 {
    if (0..3).any(|k| segment_crosses(t[k], t[(k + 1) % 3], u) || segment_crosses(u[k], u[(k + 1) % 3], t)) {
        return 0.0;
    }
    let mut d = f64::INFINITY;
    for k in 0..3 {
        d = d.min(point_triangle(t[k], u)).min(point_triangle(u[k], t));
        for j in 0..3 {
            d = d.min(segment_segment(t[k], t[(k + 1) % 3], u[j], u[(j + 1) % 3]));
        }
    }
    d
}

/// The closest points of segment ab and triangle `t` (on the segment, on the
/// triangle); `None` when they meet.
pub(crate) fn closest_segment_triangle(a: DVec3, b: DVec3, t: [DVec3; 3]) -> Option<(DVec3, DVec3)> {
    if segment_crosses(a, b, t) {
        return None;
    }
    let mut best = (a, closest_on_triangle(a, t).0);
    let mut consider = |p: DVec3, q: DVec3| {
        if p.distance_squared(q) < best.0.distance_squared(best.1) {
            best = (p, q);
        }
    };
    consider(b, closest_on_triangle(b, t).0);
    for k in 0..3 {
        let (c, d) = (t[k], t[(k + 1) % 3]);
        let (s, u) = closest_between_segments(a, b, c, d);
        consider(a + (b - a) * s, c + (d - c) * u);
    }
    (best.0 != best.1).then_some(best)
}

/// The closest points of triangles `t` and `u` (on `t`, on `u`); `None` when they meet.
pub(crate) fn closest_triangle_triangle(t: [DVec3; 3], u: [DVec3; 3]) -> Option<(DVec3, DVec3)> {
    let mut best: Option<(DVec3, DVec3)> = None;
    for k in 0..3 {
        let (on_u, on_t) = closest_segment_triangle(u[k], u[(k + 1) % 3], t)?;
        let (on_t2, on_u2) = closest_segment_triangle(t[k], t[(k + 1) % 3], u)?;
        for (p, q) in [(on_t, on_u), (on_t2, on_u2)] {
            if best.is_none_or(|(a, b)| p.distance_squared(q) < a.distance_squared(b)) {
                best = Some((p, q));
            }
        }
    }
    best
}

/// Segment ab meets triangle `t`, by the exact predicates: the positions
/// compared are f32 values (cloth vertices, and colliders' triangles in their
/// own frame), so nothing is lost to the conversion.
fn segment_crosses(a: DVec3, b: DVec3, t: [DVec3; 3]) -> bool {
    crate::intersect::segment_intersects_triangle(a.as_vec3(), b.as_vec3(), &t.map(|p| p.as_vec3()))
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::testing::Xorshift32;

    fn v(seed: &mut Xorshift32) -> DVec3 {
        2.0 * DVec3::new(seed.centred() as f64, seed.centred() as f64, seed.centred() as f64)
    }

    /// The closest points are no farther than any sampled pair of points.
    #[test]
    fn distances_are_minima_of_sampled_points() {
        let mut seed = Xorshift32::new(0x9e37_79b9);
        for _ in 0..300 {
            let (t, u) = ([v(&mut seed), v(&mut seed), v(&mut seed)], [v(&mut seed), v(&mut seed), v(&mut seed)]);
            let (a, b, p) = (v(&mut seed), v(&mut seed), v(&mut seed));
            let (q, w) = closest_on_triangle(p, t);
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12 && w.iter().all(|&x| x >= -1e-12));
            assert!(q.distance(t[0] * w[0] + t[1] * w[1] + t[2] * w[2]) < 1e-12);
            let (dpt, dss, dst, dtt) = (point_triangle(p, t), segment_segment(a, b, u[0], u[1]), segment_triangle(a, b, t), triangle_triangle(t, u));
            for i in 0..=12 {
                for j in 0..=12 - i {
                    let (x, y) = (i as f64 / 12.0, j as f64 / 12.0);
                    let on_t = t[0] * (1.0 - x - y) + t[1] * x + t[2] * y;
                    let on_u = u[0] * (1.0 - x - y) + u[1] * x + u[2] * y;
                    assert!(dpt <= p.distance(on_t) + 1e-12);
                    assert!(dst <= (a + (b - a) * x).distance(on_t) + 1e-12);
                    assert!(dtt <= on_t.distance(u[0] * 0.2 + u[1] * 0.3 + u[2] * 0.5) + 1e-12);
                    assert!(dtt <= on_u.distance(t[0] * 0.6 + t[1] * 0.3 + t[2] * 0.1) + 1e-12);
                    assert!(dss <= (a + (b - a) * x).distance(u[0] + (u[1] - u[0]) * y) + 1e-12);
                }
            }
        }
    }

    #[test]
    fn known_distances() {
        let t = [DVec3::ZERO, DVec3::X, DVec3::Y];
        assert_eq!(point_triangle(DVec3::new(0.25, 0.25, 2.0), t), 2.0);
        assert!((point_triangle(DVec3::new(1.0, 1.0, 0.0), t) - 0.5f64.sqrt()).abs() < 1e-15);
        assert_eq!(segment_triangle(DVec3::new(0.2, 0.2, -1.0), DVec3::new(0.2, 0.2, 1.0), t), 0.0);
        assert_eq!(segment_segment(DVec3::new(0.0, 0.0, 1.0), DVec3::new(1.0, 0.0, 1.0), DVec3::new(0.5, -1.0, 0.0), DVec3::new(0.5, 1.0, 0.0)), 1.0);
        let lifted = t.map(|p| p + DVec3::new(0.1, 0.1, 0.3));
        assert!((triangle_triangle(t, lifted) - 0.3).abs() < 1e-15);
        let pierced = [DVec3::new(0.2, 0.2, -1.0), DVec3::new(0.2, 0.2, 1.0), DVec3::new(3.0, 3.0, 0.0)];
        assert_eq!(triangle_triangle(t, pierced), 0.0);
    }
}
