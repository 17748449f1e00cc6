//! Picking a cloth vertex under the mouse, and where a dragged vertex goes.

use glam::Vec3;

/// Where a ray first hits the triangles: (distance along the ray, triangle).
pub fn ray_hit(origin: Vec3, dir: Vec3, positions: &[Vec3], triangles: &[[u32; 3]]) -> Option<(f32, usize)> {
    let mut best: Option<(f32, usize)> = None;
    for (t, tri) in triangles.iter().enumerate() {
        let [a, b, c] = tri.map(|i| positions[i as usize]);
        // Möller–Trumbore, two-sided.
        let (e1, e2) = (b - a, c - a);
        let p = dir.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-12 {
            continue;
        }
        let inv = 1.0 / det;
        let s = origin - a;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            continue;
        }
        let q = s.cross(e1);
        let v = dir.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            continue;
        }
        let dist = e2.dot(q) * inv;
        if dist > 0.0 && best.is_none_or(|(d, _)| dist < d) {
            best = Some((dist, t));
        }
    }
    best
}

/// The vertex of the first triangle hit that is nearest the hit point, and that point.
pub fn pick_vertex(origin: Vec3, dir: Vec3, positions: &[Vec3], triangles: &[[u32; 3]]) -> Option<(u32, Vec3)> {
    let (dist, t) = ray_hit(origin, dir, positions, triangles)?;
    let hit = origin + dir * dist;
    let v = triangles[t].into_iter().min_by(|&a, &b| {
        let (da, db) = ((positions[a as usize] - hit).length_squared(), (positions[b as usize] - hit).length_squared());
        da.total_cmp(&db)
    })?;
    Some((v, hit))
}

/// Where the ray meets the plane through `point` facing `normal` (None when parallel or behind).
pub fn ray_plane(origin: Vec3, dir: Vec3, point: Vec3, normal: Vec3) -> Option<Vec3> {
    let den = dir.dot(normal);
    if den.abs() < 1e-9 {
        return None;
    }
    let t = (point - origin).dot(normal) / den;
    (t > 0.0).then(|| origin + dir * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_triangle_and_its_nearest_vertex_are_picked() {
        // Two parallel squares' halves: z = 0 (near) and z = -1 (far).
        let p = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 0.0, -1.0), Vec3::new(1.0, 0.0, -1.0), Vec3::new(0.0, 1.0, -1.0)];
        let t = [[3, 4, 5], [0, 1, 2]];
        let (v, hit) = pick_vertex(Vec3::new(0.8, 0.1, 5.0), Vec3::NEG_Z, &p, &t).unwrap();
        assert_eq!(v, 1);
        assert!((hit - Vec3::new(0.8, 0.1, 0.0)).length() < 1e-5);
        assert!(pick_vertex(Vec3::new(2.0, 2.0, 5.0), Vec3::NEG_Z, &p, &t).is_none());
        assert!(pick_vertex(Vec3::new(0.2, 0.2, 5.0), Vec3::Z, &p, &t).is_none(), "behind the eye");
    }

    #[test]
    fn rays_meet_planes_in_front_only() {
        let hit = ray_plane(Vec3::new(0.0, 0.0, 5.0), Vec3::NEG_Z, Vec3::new(0.0, 0.0, 1.0), Vec3::Z).unwrap();
        assert!((hit - Vec3::new(0.0, 0.0, 1.0)).length() < 1e-6);
        assert!(ray_plane(Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::Z).is_none());
        assert!(ray_plane(Vec3::ZERO, Vec3::NEG_Z, Vec3::Z, Vec3::Z).is_none());
    }
}
