//! Lumped vertex areas and masses.

use glam::Vec3;

/// Area of each triangle [m²].
pub fn triangle_areas(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<f32> {
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .collect()
}

/// Each vertex's share of the area: a third of every triangle it belongs to [m²].
pub fn lumped_areas(vertex_count: usize, triangles: &[[u32; 3]], tri_areas: &[f32]) -> Vec<f32> {
    let mut area = vec![0.0f32; vertex_count];
    for (t, &a) in triangles.iter().zip(tri_areas) {
        for &v in t {
            area[v as usize] += a / 3.0;
        }
    }
    area
}
